// Purpose: prove the closed-form free flight (next_wall_crossing, propagate_free_flight) against
// an independent numerical solution of z'' + 2 xi z' + z = 0 (Boost.Odeint, Dormand-Prince 5(4)
// with dense output, tolerance 1e-12) with its own event location, over many random states:
// every return is found at the right time, no return is missed, no false return is reported.
#include <gtest/gtest.h>

#include <array>
#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/flight_law.hpp"

namespace whirlbench {
namespace {

using State = std::array<double, 4>;
namespace odeint = boost::numeric::odeint;

struct Oscillator {
  double xi;
  void operator()(const State& s, State& d, double /*t*/) const {
    d[0] = s[2];
    d[1] = s[3];
    d[2] = -2.0 * xi * s[2] - s[0];
    d[3] = -2.0 * xi * s[3] - s[1];
  }
};

double radius2_minus_one(const State& s) {
  return s[0] * s[0] + s[1] * s[1] - 1.0;
}

// The reference: the first outward crossing of |z| = 1 found on the numerical solution, by
// sampling the dense output (8 points per step) and refining the bracketing pair by TOMS 748.
struct Reference {
  std::optional<double> tau;  // the crossing, if any
  State at_crossing{};
  bool ambiguous = false;  // a sampled maximum of |z|^2 - 1 within 1e-6 of zero: near-grazing,
                           // where the sampled reference cannot decide reliably
};

// Sampled local maxima of |z|^2 - 1 this close to zero make the case near-grazing. The dense
// output at tolerance 1e-12 resolves |z|^2 to ~1e-11, so 1e-6 leaves a wide margin while the
// samples (8 per step of ~0.05) see maxima to ~1e-5 of their true height; near-grazing cases are
// therefore decided by the parabola through the three samples around each maximum as well.
constexpr double kAmbiguity = 1.0e-6;

Reference reference_crossing(double xi, const FreeFlightState& s0, double horizon) {
  Reference ref;
  auto stepper = odeint::make_dense_output(1.0e-12, 1.0e-12, odeint::runge_kutta_dopri5<State>());
  const Oscillator sys{xi};
  stepper.initialize(State{s0.x, s0.y, s0.vx, s0.vy}, 0.0, 1.0e-3);
  double f_prev = radius2_minus_one(State{s0.x, s0.y, s0.vx, s0.vy});
  double f_prev2 = f_prev;
  double t_prev = 0.0;
  bool inside_seen = f_prev < 0.0;  // an outward crossing needs a point inside the wall first
  bool crossed = false;
  int samples = 0;  // the starting point is no maximum to judge
  State x{};
  while (stepper.current_time() < horizon) {
    const auto [t0, t1] = stepper.do_step(sys);
    for (int i = 1; i <= 8; ++i) {
      const double t = t0 + (t1 - t0) * i / 8.0;
      stepper.calc_state(t, x);
      const double f = radius2_minus_one(x);
      // A local maximum at the previous sample: near-grazing if its height (sampled, or of the
      // parabola through the three samples) is near zero.
      if (++samples >= 2 && f_prev >= f_prev2 && f_prev >= f) {
        const double curvature = f_prev2 - 2.0 * f_prev + f;
        double peak = f_prev;
        if (curvature < 0.0) peak = f_prev - 0.125 * (f - f_prev2) * (f - f_prev2) / curvature;
        if (std::abs(peak) < kAmbiguity || std::abs(f_prev) < kAmbiguity) ref.ambiguous = true;
        if (crossed) return ref;  // the maximum after the crossing has been checked
      }
      if (!crossed && inside_seen && f_prev < 0.0 && f >= 0.0) {
        auto g = [&](double tt) {
          State y;
          stepper.calc_state(tt, y);
          return radius2_minus_one(y);
        };
        std::uintmax_t it = 200;
        const auto r = boost::math::tools::toms748_solve(
            g, t_prev, t, f_prev, f, boost::math::tools::eps_tolerance<double>(50), it);
        ref.tau = 0.5 * (r.first + r.second);
        stepper.calc_state(*ref.tau, ref.at_crossing);
        crossed = true;
      }
      if (f < 0.0) inside_seen = true;
      f_prev2 = f_prev;
      f_prev = f;
      t_prev = t;
    }
    // E = |z|^2 + |z'|^2 never increases (dE/dtau = -4 xi |z'|^2): once E < 1 the disk stays
    // inside the wall for good.
    const State& c = stepper.current_state();
    const double energy = c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3];
    if (!crossed && inside_seen && energy < 1.0 - 1.0e-9) return ref;
  }
  return ref;
}

struct Sampler {
  std::mt19937_64 rng{20240611};
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  FreeFlightState polar(double rho, double theta, double v_rho, double v_theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    return {rho * c, rho * s, v_rho * c - v_theta * s, v_rho * s + v_theta * c};
  }
};

// Tolerances of the comparison: the reference solves at 1e-12 and refines on its dense output
// (interpolation error ~1e-11 in |z|^2); a crossing with radial speed rho' >= 1e-3 (guaranteed
// away from grazing by kAmbiguity: near a maximum of height >= 1e-6, |d|z|^2/dtau| at the
// crossing is >~ 2e-3) shifts by ~1e-11 / 2e-3 ~ 5e-9 in time.
constexpr double kTimeTolerance = 2.0e-8;   // measured worst: 4e-11
constexpr double kStateTolerance = 2.0e-8;  // same origin: the state error follows the time error

void check_case(double xi, const FreeFlightState& s, int& compared, int& returns, int& ambiguous) {
  const double horizon = (xi == 0.0) ? 3.0 * 2.0 * 3.14159265358979 : 600.0;
  const Reference ref = reference_crossing(xi, s, horizon);
  const std::optional<double> tau = next_wall_crossing(xi, s);
  if (ref.ambiguous) {
    ++ambiguous;
    return;
  }
  ++compared;
  SCOPED_TRACE(testing::Message() << "xi=" << xi << " state=(" << s.x << ", " << s.y << ", " << s.vx
                                  << ", " << s.vy << ")");
  ASSERT_EQ(tau.has_value(), ref.tau.has_value())
      << "closed form " << (tau ? *tau : -1.0) << " vs reference " << (ref.tau ? *ref.tau : -1.0);
  if (!tau) return;
  ++returns;
  EXPECT_NEAR(*tau, *ref.tau, kTimeTolerance * (1.0 + *ref.tau));
  const FreeFlightState at = propagate_free_flight(xi, s, *tau);
  EXPECT_NEAR(at.x, ref.at_crossing[0], kStateTolerance * (1.0 + *ref.tau));
  EXPECT_NEAR(at.y, ref.at_crossing[1], kStateTolerance * (1.0 + *ref.tau));
  EXPECT_NEAR(at.vx, ref.at_crossing[2], kStateTolerance * (1.0 + *ref.tau));
  EXPECT_NEAR(at.vy, ref.at_crossing[3], kStateTolerance * (1.0 + *ref.tau));
  // The closed-form crossing is on the wall to rounding (TOMS 748 to full precision; the end of
  // the bracket returned is the one at or outside the wall) and moves outward.
  const double r2 = at.x * at.x + at.y * at.y;
  EXPECT_GE(r2, 1.0 - 8.0 * std::numeric_limits<double>::epsilon());
  EXPECT_LE(r2, 1.0 + 64.0 * std::numeric_limits<double>::epsilon() * (1.0 + *tau));
  EXPECT_GT(at.x * at.vx + at.y * at.vy, 0.0);
}

TEST(FreeFlight, RandomStatesInsideTheWallMatchOdeint) {
  Sampler rnd;
  const std::array<double, 6> xis{0.0, 0.005, 0.05, 0.1, 0.4, 0.9};
  int compared = 0, returns = 0, ambiguous = 0, total = 0;
  for (double xi : xis) {
    for (int i = 0; i < 150; ++i) {
      const double rho = std::sqrt(rnd.uniform(0.0, 1.0));  // uniform over the disk
      const FreeFlightState s =
          rnd.polar(rho, rnd.uniform(-3.2, 3.2), rnd.uniform(-2.5, 2.5), rnd.uniform(-2.5, 2.5));
      ++total;
      check_case(xi, s, compared, returns, ambiguous);
      if (HasFatalFailure()) return;
    }
  }
  // Both outcomes occur often, and the near-grazing cases left undecided are rare.
  EXPECT_GT(returns, total / 5);
  EXPECT_GT(compared - returns, total / 20);
  EXPECT_LT(ambiguous, total / 50);
  RecordProperty("compared", compared);
  RecordProperty("returns", returns);
}

TEST(FreeFlight, StatesOnOrJustOutsideTheWallMatchOdeint) {
  // After a contact exit at zero force the disk is slightly outside the wall moving inward; a
  // state on the wall moving outward must not report tau = 0 but the next return from inside.
  Sampler rnd;
  const std::array<double, 4> xis{0.0, 0.02, 0.1, 0.5};
  int compared = 0, returns = 0, ambiguous = 0, total = 0;
  for (double xi : xis) {
    for (int i = 0; i < 100; ++i) {
      const int kind = i % 3;
      const double rho = kind == 0 ? 1.0 : 1.0 + rnd.uniform(0.0, 1.0e-3);
      const double v_rho = kind == 2 ? rnd.uniform(0.01, 1.5) : -rnd.uniform(0.01, 1.5);
      const FreeFlightState s =
          rnd.polar(rho, rnd.uniform(-3.2, 3.2), v_rho, rnd.uniform(-2.0, 2.0));
      ++total;
      check_case(xi, s, compared, returns, ambiguous);
      if (HasFatalFailure()) return;
    }
  }
  EXPECT_GT(returns, total / 5);
  EXPECT_LT(ambiguous, total / 50);
}

TEST(FreeFlight, PropagationMatchesOdeint) {
  Sampler rnd;
  for (double xi : {0.0, 0.1, 0.7}) {
    for (int i = 0; i < 20; ++i) {
      const FreeFlightState s{rnd.uniform(-1, 1), rnd.uniform(-1, 1), rnd.uniform(-2, 2),
                              rnd.uniform(-2, 2)};
      const double tau = rnd.uniform(0.0, 20.0);
      State x{s.x, s.y, s.vx, s.vy};
      odeint::integrate_adaptive(
          odeint::make_controlled(1.0e-13, 1.0e-13, odeint::runge_kutta_dopri5<State>()),
          Oscillator{xi}, x, 0.0, tau, 1.0e-3);
      const FreeFlightState p = propagate_free_flight(xi, s, tau);
      // Tolerance: the reference's global error at local tolerance 1e-13 over ~20 time units
      // (a few thousand steps) stays below ~1e-10.
      EXPECT_NEAR(p.x, x[0], 1.0e-10);
      EXPECT_NEAR(p.y, x[1], 1.0e-10);
      EXPECT_NEAR(p.vx, x[2], 1.0e-10);
      EXPECT_NEAR(p.vy, x[3], 1.0e-10);
    }
  }
}

TEST(FreeFlight, UndampedFlightConservesSpeedAndAngularMomentum) {
  // xi = 0: |z'|^2 + |z|^2 and Im(conj(z) z') are invariants, so from the wall the next impact
  // comes back with the same normal and tangential speeds: the content of eq 11.
  Sampler rnd;
  for (int i = 0; i < 50; ++i) {
    const double u = rnd.uniform(0.01, 2.0), v = rnd.uniform(-2.0, 2.0);
    const FreeFlightState s = rnd.polar(1.0, rnd.uniform(-3.2, 3.2), -u, v);
    const std::optional<double> tau = next_wall_crossing(0.0, s);
    ASSERT_TRUE(tau.has_value()) << "an undamped flight from the wall always returns";
    const FreeFlightState e = propagate_free_flight(0.0, s, *tau);
    const double rho = std::hypot(e.x, e.y);
    const double v_rho = (e.x * e.vx + e.y * e.vy) / rho;
    const double v_theta = (e.x * e.vy - e.y * e.vx) / rho;
    // Rounding only: the closed form evaluates cos and sin of ~tau (< 10) to a few ulps.
    EXPECT_NEAR(v_rho, u, 1.0e-13);
    EXPECT_NEAR(v_theta, v, 1.0e-13);
  }
}

TEST(FreeFlight, GrazingIsDecidedDeterministically) {
  // On the wall with no radial speed and |v| < 1: a maximum of |z| exactly at the wall. With
  // damping every later maximum is lower: no return. Without damping the orbit is an ellipse
  // touching the wall every half period pi (of tau): the next touch is reported at tau = pi.
  const FreeFlightState touching{1.0, 0.0, 0.0, 0.5};
  EXPECT_FALSE(next_wall_crossing(0.1, touching).has_value());
  const std::optional<double> undamped = next_wall_crossing(0.0, touching);
  ASSERT_TRUE(undamped.has_value());
  EXPECT_NEAR(*undamped, 3.14159265358979323846, 1.0e-12);  // rounding of the phase only
  // At rest inside: never returns. On a circle inside (xi = 0, |z| = 0.5, speed 0.5): never.
  EXPECT_FALSE(next_wall_crossing(0.0, {0.3, 0.2, 0.0, 0.0}).has_value());
  EXPECT_FALSE(next_wall_crossing(0.0, {0.5, 0.0, 0.0, 0.5}).has_value());
  // On a circle outside the wall (xi = 0): it never comes inside, so it never crosses outward.
  EXPECT_FALSE(next_wall_crossing(0.0, {1.5, 0.0, 0.0, 1.5}).has_value());
  // Exactly at a minimum inside, rising afterwards: the maximum of the ellipse with semi-axes
  // 0.5 and 2 is outside the wall, reached after a quarter period.
  const std::optional<double> from_minimum = next_wall_crossing(0.0, {0.5, 0.0, 0.0, 2.0});
  ASSERT_TRUE(from_minimum.has_value());
  // x = 0.5 cos t, y = 2 sin t: |z|^2 = 1 at sin^2 t = 0.75 / 3.75 = 0.2.
  EXPECT_NEAR(*from_minimum, std::asin(std::sqrt(0.2)), 1.0e-14);
}

TEST(FreeFlight, BadInputThrows) {
  const FreeFlightState s{0.5, 0.0, 1.0, 0.0};
  EXPECT_THROW(next_wall_crossing(1.0, s), InvalidParameter);
  EXPECT_THROW(next_wall_crossing(-0.01, s), InvalidParameter);
  EXPECT_THROW(next_wall_crossing(std::nan(""), s), InvalidParameter);
  EXPECT_THROW(next_wall_crossing(0.1, {std::nan(""), 0.0, 0.0, 0.0}), InvalidParameter);
  EXPECT_THROW(next_wall_crossing(0.1, {0.0, 0.0, std::numeric_limits<double>::infinity(), 0.0}),
               InvalidParameter);
  EXPECT_THROW(propagate_free_flight(0.1, s, std::nan("")), InvalidParameter);
  EXPECT_THROW(propagate_free_flight(1.5, s, 1.0), InvalidParameter);
}

}  // namespace
}  // namespace whirlbench
