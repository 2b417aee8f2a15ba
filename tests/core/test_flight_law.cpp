// Purpose: prove the flight map (exact, eq 11 at xi = 0, Appendix B corrected) against an
// independent numerical integration of z'' + 2 xi z' + z = 0 with event location at |z| = 1,
// including near-grazing and no-return flights, measure how corrected Appendix B compares with
// the exact map with and without the damped-frequency rescaling, and show that the printed
// Appendix B (eqs 26-28) is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "event_integration.hpp"
#include "support/near.hpp"
#include "whirlbench/core/conventions.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/flight_law.hpp"

namespace {

// The independent Odeint checks (event_integration.hpp) and the comparison (support/near.hpp).
using namespace whirlbench::testing;
using namespace whirlbench::test;
using whirlbench::FlightMethod;
using whirlbench::FlightOutcome;
using whirlbench::kPi;
using Oscillator = WallOscillator;

double horizon(double xi) {
  return whirlbench::testing::flight_horizon(xi);
}

struct FlightCase {
  double xi, omega_bar, u, v;
};

std::vector<FlightCase> grid() {
  std::vector<FlightCase> g;
  for (double xi : {0.0, 0.02, 0.1, 0.3, 0.6}) {
    for (double w : {0.5, 1.15, 2.5, 4.35}) {
      for (double u : {0.002, 0.05, 0.3, 1.0, 2.5}) {
        for (double v : {-1.5, -0.4, 0.0, 0.25, 0.7, 1.0, 1.3, 2.0}) g.push_back({xi, w, u, v});
      }
    }
  }
  return g;
}

// Event times from rtol 1e-12 integration and last-bit bisection on the dense output: ~1e-11
// for these returns (the slowest crossing in the grid has d|z|^2/dtau ~ 1e-3); 1e-8 leaves a
// factor of ~100 or more.
constexpr double kFlightTol = 1.0e-8;

TEST(FlightLaw, ExactMapMatchesNumericalFlightOverGrid) {
  int impacts = 0, returns_none = 0, skipped = 0;
  for (const auto& c : grid()) {
    SCOPED_TRACE(::testing::Message()
                 << "xi=" << c.xi << " w=" << c.omega_bar << " u=" << c.u << " v=" << c.v);
    const FlightOutcome ex = whirlbench::flight_map(c.xi, c.omega_bar, c.u, c.v);
    const NumericalFlight num = integrate_flight(c.xi, c.omega_bar, c.u, c.v);
    if (!num.impact && num.max_excursion > -1e-9) {
      ++skipped;  // too close to grazing for the sampled integration; see the grazing test
      continue;
    }
    ASSERT_EQ(ex.impact, num.impact) << "max excursion " << num.max_excursion;
    if (!num.impact) {
      ++returns_none;
      continue;
    }
    ++impacts;
    EXPECT_NEAR(ex.tau, num.tau, kFlightTol);
    EXPECT_NEAR(ex.u_minus, num.u_minus, kFlightTol);
    EXPECT_NEAR(ex.v_minus, num.v_minus, kFlightTol);
    if (c.v != 0.0) {
      EXPECT_NEAR(ex.dtheta, num.dtheta, kFlightTol);
    } else {
      // A radial flight passes through the centre, where the integrated azimuth cannot follow:
      // it arrives opposite, at dtheta = pi.
      EXPECT_NEAR(ex.dtheta, kPi, kFlightTol);
      EXPECT_NEAR(std::cos(ex.dtheta), -1.0, kFlightTol);
    }
    EXPECT_GT(ex.u_minus, 0.0);
    // Angular momentum decays as e^{-2 xi tau} exactly (a check on the integration too).
    EXPECT_NEAR(num.v_minus, c.v * std::exp(-2.0 * c.xi * num.tau), kFlightTol);
  }
  // The grid must exercise both verdicts and decide nearly every case.
  EXPECT_GT(impacts, 300);
  EXPECT_GT(returns_none, 100);
  EXPECT_EQ(skipped, 0);
}

// A flight built to touch the wall within eps: the tangent point (|z| = 1 + eps, radial
// velocity 0) integrated backward to the previous inward crossing of |z| = 1, rotated to
// theta = 0 and read as (u+, v+) at omega_bar = 1.
struct GrazingStart {
  bool found;
  double u, v, tau_to_tangent;
};

GrazingStart grazing_start(double xi, double eps, double tangential_speed) {
  const S6 tangent{1.0 + eps, 0.0, 0.0, tangential_speed, 0.0, eps * (2.0 + eps)};
  double tau_to_tangent = 0.0;
  whirlbench::testing::EventHit<6> hit;
  if (xi > 0.0) {
    // Backward, |z|^2 - 1 rising from below through 0 is an inward crossing in forward time
    // (the previous maximum is larger by e^{2 xi pi / wd}: a clear crossing).
    hit = integrate_to_event<6>(Oscillator{xi}, tangent, 0.0, -horizon(xi), wall, +1,
                                flight_settings());
    tau_to_tangent = -hit.t;
  } else {
    // Undamped, every maximum touches equally; the previous one may be too brief for the
    // sampled search, so start just after this one: the next tangent point is half a period on.
    if (eps < 0.0) return {false, 0, 0, 0};
    hit = integrate_to_event<6>(Oscillator{xi}, tangent, 0.0, horizon(xi), wall, -1,
                                flight_settings());
    tau_to_tangent = kPi - hit.t;
  }
  if (!hit.found) return {false, 0, 0, 0};
  const S6& s = hit.x;
  const double r = std::hypot(s[0], s[1]);
  const double radial = (s[0] * s[2] + s[1] * s[3]) / r;
  const double tangential = (s[0] * s[3] - s[1] * s[2]) / r;
  return {true, -radial, tangential, tau_to_tangent};
}

TEST(FlightLaw, NearGrazingFlightsNeitherMissedNorInvented) {
  // Tangential speeds below 1 make the tangent point the orbit's largest radius.
  int returns = 0, misses = 0;
  for (double xi : {0.0, 0.05, 0.3}) {
    for (double w : {0.3, 0.6, 0.9}) {
      for (double eps : {1e-4, 1e-6, 1e-8, -1e-8, -1e-6, -1e-4}) {
        SCOPED_TRACE(::testing::Message() << "xi=" << xi << " w=" << w << " eps=" << eps);
        const GrazingStart g = grazing_start(xi, eps, w);
        if (xi == 0.0 && eps < 0.0) continue;  // undamped: such an orbit never meets the wall
        ASSERT_TRUE(g.found);
        ASSERT_GT(g.u, 0.0);
        const FlightOutcome ex = whirlbench::flight_map(xi, 1.0, g.u, g.v);
        // The backward integration puts the start within ~1e-12 of the constructed orbit, far
        // inside the smallest eps.
        EXPECT_EQ(ex.impact, eps > 0.0);
        if (eps < 0.0) {
          ++misses;
          continue;
        }
        ++returns;
        // The return precedes the tangent point by the time |z| takes to rise the last eps,
        // sqrt(2 eps / (1 - w^2)) to leading order.
        EXPECT_LT(ex.tau, g.tau_to_tangent);
        EXPECT_NEAR(ex.tau, g.tau_to_tangent, 3.0 * std::sqrt(2.0 * eps / (1.0 - w * w)));
        // A forward integration resolves the excursion when it lasts longer than its sampling
        // (eps >= 1e-6). Near a tangency the crossing's slope is ~sqrt(eps): the 1e-12 state
        // error becomes ~1e-12 / sqrt(eps) in time and u-.
        if (eps < 1e-6) continue;
        const NumericalFlight num = integrate_flight(xi, 1.0, g.u, g.v);
        ASSERT_TRUE(num.impact);
        EXPECT_NEAR(ex.tau, num.tau, 1e-10 / std::sqrt(eps));
        EXPECT_NEAR(ex.u_minus, num.u_minus, 1e-10 / std::sqrt(eps));
      }
    }
  }
  EXPECT_EQ(returns, 27);
  EXPECT_EQ(misses, 18);  // xi = 0 has no near-miss
}

TEST(FlightLaw, ShallowFlightsMatchNumericalFlight) {
  // Small inward speeds, on both sides of the switch to the wall-relative evaluation
  // (u omega_bar = 1e-2), pressing outward (|v| omega_bar > 1: short flights) or not.
  for (double xi : {0.0, 0.1, 0.5}) {
    for (double v : {1.2, 3.0, -2.0}) {
      for (double u : {0.0101, 0.0099, 1e-3, 1e-4, 1e-6, 1e-8}) {
        SCOPED_TRACE(::testing::Message() << "xi=" << xi << " v=" << v << " u=" << u);
        const FlightOutcome ex = whirlbench::flight_map(xi, 1.0, u, v);
        const NumericalFlight num = integrate_flight(xi, 1.0, u, v);
        ASSERT_EQ(ex.impact, num.impact);
        if (!ex.impact) continue;
        // q integrated with rtol 1e-12 relative to its own small size: times and speeds to
        // ~1e-11 relative; 1e-8 leaves margin.
        EXPECT_CLOSE(ex.tau, num.tau, relative(1e-8));
        EXPECT_NEAR(ex.u_minus, num.u_minus, 1e-8 * u);
        EXPECT_NEAR(ex.v_minus, num.v_minus, 1e-10);
        EXPECT_CLOSE(ex.dtheta, num.dtheta, (Tolerance{1e-14, 1e-8}));
      }
    }
  }
  // Apex starts (|v| omega_bar < 1) with xi > 0 never return; with xi = 0 they cross the bore.
  for (double u : {1e-3, 1e-6, 1e-9}) {
    EXPECT_FALSE(whirlbench::flight_map(0.1, 1.0, u, 0.3).impact);
    const FlightOutcome f = whirlbench::flight_map(0.0, 1.0, u, 0.3);
    ASSERT_TRUE(f.impact);
    // Eq 11. The return is near theta = 2 pi, resolved to an ulp of 2 pi (9e-16): u- carries an
    // absolute error of a few 1e-16 (measured 7e-16 at u = 1e-9).
    EXPECT_CLOSE(f.u_minus, u, (Tolerance{4e-15, 1e-12}));
  }
}

TEST(FlightLaw, UndampedIdentityEq11) {
  for (double w : {0.5, 1.0, 2.0, 4.35}) {
    for (double u : {1e-6, 1e-4, 0.1, 1.0, 3.0}) {
      for (double v : {-2.0, -0.3, 0.6, 1.0, 1.7}) {
        SCOPED_TRACE(::testing::Message() << "w=" << w << " u=" << u << " v=" << v);
        const FlightOutcome ex = whirlbench::flight_map(0.0, w, u, v);
        const FlightOutcome cf = whirlbench::flight_undamped(w, u, v);
        ASSERT_TRUE(ex.impact);
        // Eq 11: (u-, v-) = (u+, v+); the exact map reproduces it to rounding (plus a few
        // 1e-16 absolute for shallow flights, whose phase at return is resolved to an ulp).
        EXPECT_CLOSE(ex.u_minus, u, (Tolerance{4e-15, 1e-12}));
        EXPECT_CLOSE(ex.v_minus, v, (Tolerance{1e-12, 1e-12}));
        EXPECT_NEAR(cf.tau, ex.tau, 1e-12);
        EXPECT_NEAR(cf.dtheta, ex.dtheta, 1e-12);
        // A shallow return with |v| omega_bar < 1 stays outside the wall for ~4 u omega_bar near
        // the opposite side: too short for the sampled integration below u omega_bar = 1e-3.
        if (u * w < 1e-3) continue;
        const NumericalFlight num = integrate_flight(0.0, w, u, v);
        ASSERT_TRUE(num.impact);
        EXPECT_NEAR(cf.tau, num.tau, kFlightTol);
        EXPECT_NEAR(cf.dtheta, num.dtheta, kFlightTol);
        EXPECT_NEAR(num.u_minus, u, kFlightTol);
        EXPECT_NEAR(num.v_minus, v, kFlightTol);
      }
    }
  }
}

TEST(FlightLaw, TangentialStart) {
  // u+ = 0: pressing outward (|v| omega_bar > 1) gives no flight; inside it, no return with
  // damping and a touch opposite without.
  FlightOutcome f = whirlbench::flight_map(0.1, 2.0, 0.0, 1.0);
  EXPECT_TRUE(f.impact);
  EXPECT_EQ(f.tau, 0.0);
  f = whirlbench::flight_map(0.1, 2.0, 0.0, 0.3);
  EXPECT_FALSE(f.impact);
  f = whirlbench::flight_map(0.0, 2.0, 0.0, 0.3);
  EXPECT_TRUE(f.impact);
  EXPECT_NEAR(f.tau, kPi, 1e-15);
  EXPECT_NEAR(f.dtheta, kPi, 1e-15);
  // Continuity: a tiny u+ behaves like the limit.
  const FlightOutcome g = whirlbench::flight_map(0.0, 2.0, 1e-9, 0.3);
  EXPECT_NEAR(g.tau, kPi, 1e-8);
}

// Largest differences between a method and the exact map over a grid of returning flights.
struct Discrepancy {
  double tau = 0, u = 0, v = 0, dtheta = 0;
  int verdicts_differ = 0, compared = 0;
  double worst() const { return std::fmax(std::fmax(tau, u), std::fmax(v, dtheta)); }
};

Discrepancy compare_with_exact(double xi, bool damped_frequency) {
  Discrepancy d;
  for (double w : {0.5, 1.15, 2.5, 4.35}) {
    for (double u : {0.01, 0.05, 0.3, 1.0, 2.5}) {
      for (double v : {-1.5, -0.4, 0.0, 0.25, 0.7, 1.0, 1.3, 2.0}) {
        const FlightOutcome ex = whirlbench::flight_map(xi, w, u, v);
        const FlightOutcome ab = whirlbench::flight_appendix_b(xi, w, u, v, damped_frequency);
        if (ex.impact != ab.impact) {
          ++d.verdicts_differ;
          continue;
        }
        if (!ex.impact) continue;
        ++d.compared;
        d.tau = std::fmax(d.tau, std::abs(ex.tau - ab.tau));
        d.u = std::fmax(d.u, std::abs(ex.u_minus - ab.u_minus));
        d.v = std::fmax(d.v, std::abs(ex.v_minus - ab.v_minus));
        d.dtheta = std::fmax(d.dtheta, std::abs(ex.dtheta - ab.dtheta));
      }
    }
  }
  return d;
}

TEST(FlightLaw, CorrectedAppendixBWithDampedFrequencyIsExact) {
  for (double xi : {0.0, 0.02, 0.1, 0.3, 0.6, 0.9}) {
    SCOPED_TRACE(::testing::Message() << "xi=" << xi);
    const Discrepancy d = compare_with_exact(xi, true);
    std::printf(
        "appendix B rescaled, xi = %.2f: max |d tau| %.2e |d u| %.2e |d v| %.2e "
        "|d theta| %.2e over %d flights, %d verdicts differ\n",
        xi, d.tau, d.u, d.v, d.dtheta, d.compared, d.verdicts_differ);
    EXPECT_EQ(d.verdicts_differ, 0);
    EXPECT_GT(d.compared, 60);
    // Two independent evaluations of the same exact solution: measured worst 2e-14 on this
    // grid (xi <= 0.9; the root solvers stop at the last bit); 1e-12 leaves margin for rounding
    // near shallow returns.
    EXPECT_LT(d.worst(), 1e-12);
  }
}

// The largest difference from the exact map (tau, u-, dtheta) of one returning flight.
double appendix_b_error(double xi, double w, double u, double v, bool damped_frequency) {
  const FlightOutcome ex = whirlbench::flight_map(xi, w, u, v);
  const FlightOutcome ab = whirlbench::flight_appendix_b(xi, w, u, v, damped_frequency);
  if (!ex.impact || !ab.impact) return -1.0;
  return std::fmax(std::abs(ex.tau - ab.tau),
                   std::fmax(std::abs(ex.u_minus - ab.u_minus), std::abs(ex.dtheta - ab.dtheta)));
}

TEST(FlightLaw, CorrectedAppendixBWithPaperFrequencyIsOffByXiSquared) {
  // With omegaB taken for the damped frequency the solution obeys z'' + 2 xi z' + (1 + xi^2) z
  // = 0: the error is O(xi^2). On each flight that returns clearly (u- omega_bar > 0.05 at
  // xi = 0.1), halving xi from 0.02 to 0.01 divides the error by 4: measured 4.00 to 4.20.
  int flights = 0;
  for (double w : {0.5, 1.15, 2.5, 4.35}) {
    for (double u : {0.01, 0.05, 0.3, 1.0, 2.5}) {
      for (double v : {-1.5, -0.4, 0.0, 0.25, 0.7, 1.0, 1.3, 2.0}) {
        const FlightOutcome at_01 = whirlbench::flight_map(0.1, w, u, v);
        if (!at_01.impact || at_01.u_minus * w < 0.05) continue;
        const double e2 = appendix_b_error(0.02, w, u, v, false);
        const double e1 = appendix_b_error(0.01, w, u, v, false);
        ASSERT_GT(e1, 0.0);
        ++flights;
        EXPECT_GT(e2 / e1, 3.8) << "w=" << w << " u=" << u << " v=" << v;
        EXPECT_LT(e2 / e1, 4.4) << "w=" << w << " u=" << u << " v=" << v;
      }
    }
  }
  EXPECT_GT(flights, 60);
  for (double xi : {0.2, 0.1, 0.05, 0.025}) {
    const Discrepancy d = compare_with_exact(xi, false);
    std::printf(
        "appendix B unscaled, xi = %.3f: max |d tau| %.2e |d u| %.2e |d v| %.2e "
        "|d theta| %.2e, worst/xi^2 = %.2f, %d verdicts differ\n",
        xi, d.tau, d.u, d.v, d.dtheta, d.worst() / (xi * xi), d.verdicts_differ);
    EXPECT_GT(d.worst(), 0.1 * xi * xi);  // the paper's frequency is not exact
  }
}

TEST(FlightLaw, PrintedEq26VerdictIsOftenWrong) {
  // Over a broad grid, how often the printed impact test (eq 26 with its +2X sin and the
  // printed Z) agrees with the exact map, and how often it cannot be evaluated at all.
  int right = 0, wrong = 0, not_evaluable = 0;
  int forward = 0, forward_not_evaluable = 0;  // v+ > 0: forward whirl
  for (int i = 0; i < 10; ++i) {
    const double xi = 0.01 + 0.05 * i;
    for (double w : {0.3, 0.6, 1.0, 1.5, 2.0, 3.0, 4.35, 6.0, 10.0}) {
      for (double u : {0.001, 0.01, 0.03, 0.1, 0.2, 0.4, 0.7, 1.0, 2.0, 4.0}) {
        for (int j = 0; j <= 20; ++j) {
          const double v = -2.0 + 0.2 * j;
          const auto printed = whirlbench::appendix_b_printed_predicts_impact(xi, w, u, v);
          if (v > 1e-9) {
            ++forward;
            if (!printed) ++forward_not_evaluable;
          }
          if (!printed) {
            ++not_evaluable;
            continue;
          }
          const bool exact = whirlbench::flight_map(xi, w, u, v).impact;
          (*printed == exact ? right : wrong) += 1;
        }
      }
    }
  }
  const int total = right + wrong + not_evaluable;
  const double fraction = static_cast<double>(right) / total;
  const double forward_fraction = static_cast<double>(forward_not_evaluable) / forward;
  std::printf(
      "printed eq 26: right %d, wrong %d, not evaluable %d of %d: %.3f right "
      "(%.3f of the evaluable); not evaluable for %.3f of the v+ > 0 flights\n",
      right, wrong, not_evaluable, total, fraction, static_cast<double>(right) / (right + wrong),
      forward_fraction);
  // The notes report "about a third"; measured 0.320. A fraction this far from 1 cannot come
  // from rounding.
  EXPECT_LT(fraction, 0.6);
  // Beyond the notes: for forward whirl (v+ > 0) the printed Z is undefined almost always
  // (B^2 - 4 A Y < 0; measured 0.969 of such flights).
  EXPECT_GT(forward_fraction, 0.9);
}

TEST(FlightLaw, PrintedEq28ViolatesEq11) {
  // At xi = 0 the printed prefactor omega_bar / 2 gives v- = omega_bar^2 v+ instead of v+.
  // (u+, v+) = (1, -0.8) is one where the printed appendix can be evaluated at all: with v+ > 0
  // its Z is undefined at xi = 0 (B^2 < 4 A Y).
  for (double w : {0.5, 2.0, 4.35}) {
    SCOPED_TRACE(::testing::Message() << "w=" << w);
    const FlightOutcome p =
        whirlbench::flight_map(0.0, w, 1.0, -0.8, FlightMethod::appendix_b_printed);
    ASSERT_TRUE(p.evaluable);
    ASSERT_TRUE(p.impact);
    const NumericalFlight num = integrate_flight(0.0, w, 1.0, -0.8);
    EXPECT_NEAR(num.v_minus, -0.8, kFlightTol);
    EXPECT_GT(std::abs(p.v_minus - num.v_minus), 0.1);
    EXPECT_NEAR(p.v_minus, w * w * -0.8, 1e-12);
  }
}

TEST(FlightLaw, PrintedAppendixBSaysWhenItCannotBeEvaluated) {
  int not_evaluable = 0, evaluated = 0;
  for (double u : {0.05, 0.3, 1.0}) {
    for (double v : {-1.0, -0.2, 0.3, 1.2}) {
      const FlightOutcome p =
          whirlbench::flight_map(0.1, 2.0, u, v, FlightMethod::appendix_b_printed);
      if (!p.evaluable) {
        ++not_evaluable;
        EXPECT_FALSE(p.note.empty());
      } else {
        ++evaluated;
      }
    }
  }
  EXPECT_GT(not_evaluable, 0);
  EXPECT_GT(evaluated, 0);
}

TEST(FlightLaw, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(whirlbench::flight_map(1.0, 2.0, 0.5, 0.5), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::flight_map(-0.1, 2.0, 0.5, 0.5), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::flight_map(0.1, 0.0, 0.5, 0.5), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::flight_map(0.1, 2.0, -0.5, 0.5), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::flight_map(0.1, 2.0, 0.5, nan), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::flight_undamped(2.0, nan, 0.5), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::flight_appendix_b(0.1, -2.0, 0.5, 0.5), whirlbench::InvalidParameter);
}

}  // namespace
