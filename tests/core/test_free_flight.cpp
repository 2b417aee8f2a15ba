// Purpose: prove the closed-form free flight (next_wall_crossing, propagate_free_flight) against
// an independent numerical solution of z'' + 2 xi z' + z = 0 (Boost.Odeint, Dormand-Prince 5(4)
// with dense output, tolerance 1e-12) with its own event location, over many random states:
// every return is found at the right time, no return is missed, no false return is reported.
// Slow flights from the wall (inward speed 1e-2 down to 1e-12, dipping inside by only ~speed^2)
// are beyond any double-precision integrator; they are proved against a 50-digit Taylor-series
// solution of the same equation, to the last bits of the double-precision return time.
#include <gtest/gtest.h>

#include <array>
#include <boost/math/tools/toms748_solve.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "support/dense_root.hpp"
#include "support/near.hpp"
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
        ref.tau = test::dense_output_root(stepper, radius2_minus_one, t_prev, t, f_prev, f, 200);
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
  EXPECT_CLOSE(at, ref.at_crossing, kStateTolerance * (1.0 + *ref.tau));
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

// ---- Slow flights: a 50-digit reference ----
//
// A flight leaving the wall with inward speed U dips inside it by only ~U^2, so |z|^2 - 1 along
// it must be resolved far below the rounding of |z|^2 itself (1e-24 at U = 1e-12). The reference
// solves z'' + 2 xi z' + z = 0 in 50-digit arithmetic by Taylor series (no closed form involved)
// and locates the crossing by its own scan for the extrema of |z|^2.
using Real = boost::multiprecision::cpp_bin_float_50;

// One Cartesian component q of the solution (the components decouple) and its rate q'.
struct Component {
  Real q, v;
};

// The component after time h, from the Taylor series of the solution about the start: with
// q(t) = sum c_k t^k the equation gives c_{k+2} = -(2 xi (k + 1) c_{k+1} + c_k) / ((k + 1)(k + 2)),
// here for the terms u_k = c_k h^k. Summed until two successive terms of q' fall below 1e-55 of
// the state's size (the type carries ~50 digits; h <= 1/4 makes the terms fall like 4^-k / k!).
Component taylor_advance(const Real& xi, const Component& s, const Real& h) {
  constexpr int kMaxTerms = 200;
  static const std::vector<Real> inverse = [] {  // 1 / ((k + 1)(k + 2))
    std::vector<Real> r;
    for (int k = 0; k < kMaxTerms; ++k) r.push_back(Real(1) / ((k + 1) * (k + 2)));
    return r;
  }();
  if (h == 0) return s;
  const Real small_term = Real(1.0e-55) * (1 + abs(s.q) + abs(s.v)) * h;
  const Real damping = 2 * xi * h, h2 = h * h;
  Real u_k = s.q, u_k1 = s.v * h;   // u_k, u_{k+1}
  Real q = u_k + u_k1, v_h = u_k1;  // q and h q'
  bool small_before = false;
  for (int k = 0; k < kMaxTerms; ++k) {
    const Real u_k2 = -(damping * u_k1 * (k + 1) + h2 * u_k) * inverse[k];
    const Real dv_h = u_k2 * (k + 2);
    q += u_k2;
    v_h += dv_h;
    const bool small = abs(dv_h) < small_term;
    if (small && small_before) break;
    small_before = small;
    u_k = u_k1;
    u_k1 = u_k2;
  }
  return {q, v_h / h};
}

struct SeriesPoint {
  Component x, y;
  Real radius2_minus_one() const { return x.q * x.q + y.q * y.q - 1; }
  Real radial_rate() const { return x.q * x.v + y.q * y.v; }  // |z| |z|' = Re(conj(z) z')
  Real energy() const { return x.q * x.q + y.q * y.q + x.v * x.v + y.v * y.v; }
};

// The 50-digit solution from the exact double-precision start state, kept at nodes 1/4 apart
// and evaluated between them by one Taylor step.
class SeriesFlight {
 public:
  SeriesFlight(double xi, const FreeFlightState& s) : xi_(xi) {
    nodes_.push_back({{Real(s.x), Real(s.vx)}, {Real(s.y), Real(s.vy)}});
  }
  SeriesPoint at(const Real& tau) {
    const auto n = static_cast<std::size_t>(floor(tau * 4));
    while (nodes_.size() <= n) {
      const SeriesPoint& last = nodes_.back();
      const Real h(0.25);
      nodes_.push_back({taylor_advance(xi_, last.x, h), taylor_advance(xi_, last.y, h)});
    }
    const Real h = tau - Real(n) / 4;
    return {taylor_advance(xi_, nodes_[n].x, h), taylor_advance(xi_, nodes_[n].y, h)};
  }

 private:
  Real xi_;
  std::vector<SeriesPoint> nodes_;
};

// A maximum of |z|^2 within this distance below 1 counts as touching the wall: the convention
// next_wall_crossing documents, applied to the reference so that both answer the same question.
constexpr double kGrazeConvention = 8.0 * std::numeric_limits<double>::epsilon();

struct SeriesReference {
  bool decided = false;     // false: neither a crossing nor proof of none within the horizon
  std::optional<Real> tau;  // the first outward crossing (or touch) of |z| = 1
};

// Scans cells of 1/16 (the extrema of |z|^2 in the cases tested are at least 0.35 apart, found
// with cells of 1/256, so no cell holds two) for sign changes of Re(conj(z) z'), locates each
// extremum to 150 bits, and looks for the first rise of |z|^2 - 1 from below zero to zero or above.
// No return is proved by the energy E = |z|^2 + |z'|^2, which never increases (dE/dtau = -4 xi
// |z'|^2): once E < 1 the disk never reaches the wall. Undamped, |z|^2 has period pi: two periods
// without a crossing prove there is none.
SeriesReference series_reference(double xi, SeriesFlight& flight) {
  SeriesReference ref;
  auto g = [&flight](const Real& t) { return flight.at(t).radius2_minus_one(); };
  auto d = [&flight](const Real& t) { return flight.at(t).radial_rate(); };
  auto solve = [](auto f, const Real& lo, const Real& hi, const Real& f_lo, const Real& f_hi) {
    std::uintmax_t iterations = 300;
    const auto r = boost::math::tools::toms748_solve(
        f, lo, hi, f_lo, f_hi, boost::math::tools::eps_tolerance<Real>(150), iterations);
    return Real((r.first + r.second) / 2);
  };
  auto found = [&](const Real& t) {
    ref.decided = true;
    ref.tau = t;
  };
  // A piece [lo, hi] on which |z| rises; at_maximum: hi is a maximum of |z|.
  auto rising_piece = [&](const Real& lo, const Real& hi, const Real& g_lo, const Real& g_hi,
                          bool at_maximum) {
    if (!(g_lo < 0)) return false;
    if (g_hi >= 0) {
      found(solve(g, lo, hi, g_lo, g_hi));
      return true;
    }
    if (at_maximum && g_hi >= -kGrazeConvention) {
      found(hi);
      return true;
    }
    return false;
  };
  const Real cell = Real(1) / 16;
  const Real horizon = xi == 0.0 ? Real(2 * 3.14159265358979) : Real(40);
  Real t0 = 0;
  SeriesPoint p0 = flight.at(t0);
  Real g0 = p0.radius2_minus_one(), d0 = p0.radial_rate();
  while (t0 < horizon) {
    const Real t1 = t0 + cell;
    const SeriesPoint p1 = flight.at(t1);
    const Real g1 = p1.radius2_minus_one(), d1 = p1.radial_rate();
    if ((d0 < 0) != (d1 < 0)) {
      const Real te = solve(d, t0, t1, d0, d1);
      const Real ge = g(te);
      if (d0 > 0 && rising_piece(t0, te, g0, ge, true)) return ref;
      if (d1 > 0 && rising_piece(te, t1, ge, g1, false)) return ref;
    } else if (d0 > 0 && rising_piece(t0, t1, g0, g1, false)) {
      return ref;
    }
    if (xi > 0.0 && p1.energy() < 1) {
      ref.decided = true;
      return ref;
    }
    t0 = t1;
    g0 = g1;
    d0 = d1;
  }
  ref.decided = xi == 0.0;
  return ref;
}

// The return time to a few ulps: the closed form evaluates |z|^2 - 1 to a few ulps of its largest
// term, and near a slow flight's return the terms share their signs (a dip of U^2 is not the
// difference of two numbers of size 1), so that is a few ulps of |d|z|^2/dtau| tau; TOMS 748 then
// ends on adjacent doubles. Measured worst: 3.6 ulps (8.0e-16).
constexpr double kSlowTimeTolerance = 8.0 * std::numeric_limits<double>::epsilon();
// At azimuth 0 each component of the state keeps its relative precision (~4 roundings: sine,
// cosine, exponential, products); the radial speed U is their sum with terms up to
// 2 v^2 / (v^2 - 1) U (6.5 U at v = 1.2), so <~ 26 ulps. Measured worst: 8 ulps (1.8e-15).
constexpr double kSlowSpeedTolerance = 32.0 * std::numeric_limits<double>::epsilon();
// At azimuth 0.7 the components are of size |z'| and the radial speed U << |z'| is what is left
// of their sum: the rounding of the double-precision state itself, a few ulps of |z'|, is the
// floor. Measured worst: 0.8 ulp of |z'| (1.8e-16 |z'|).
constexpr double kRotatedSpeedTolerance = 8.0 * std::numeric_limits<double>::epsilon();

TEST(FreeFlight, SlowFlightsFromTheWallMatchA50DigitSeriesSolution) {
  // Leaving the wall at inward speed U: with |v| > 1 the orbit presses outward and is back after
  // ~2 U / (v^2 - 1); with |v| < 1 an undamped orbit is back just before the opposite side
  // (tau ~ pi), having risen above the wall by only ~U^2, and a damped one never returns. At the
  // circular-orbit speed |v| = 1 the dip is decided by U^2 - 2 xi U alone (undamped: back at
  // tau = atan(2 / U)). At azimuth 0.7 the start is on the wall only to rounding (|z0|^2 - 1 ~
  // 1e-16, which outweighs U^2 for U < 1e-8): outside, such a start may cross inward first or
  // stay outside for a whole period; inside, the undamped maximum near the opposite side can fall
  // just short of the wall (a touch, by the grazing convention).
  const std::array<double, 3> xis{0.0, 0.1, 0.5};
  const std::array<double, 2> azimuths{0.0, 0.7};
  const std::array<double, 6> tangential{3.0, 1.2, 1.0, 0.5, -0.8, -2.0};
  Sampler rnd;
  double worst_time = 0.0, worst_speed = 0.0, worst_rotated_speed = 0.0;
  int short_returns = 0, late_returns = 0, none = 0;
  for (double xi : xis) {
    for (double theta : azimuths) {
      for (double v : tangential) {
        for (int decade = 2; decade <= 12; ++decade) {
          const double u = std::pow(10.0, -decade);
          const FreeFlightState s = rnd.polar(1.0, theta, -u, v);
          SCOPED_TRACE(testing::Message()
                       << "xi=" << xi << " azimuth=" << theta << " v=" << v << " u=" << u);
          SeriesFlight flight(xi, s);
          const SeriesReference ref = series_reference(xi, flight);
          ASSERT_TRUE(ref.decided) << "the reference reached its horizon undecided";
          const std::optional<double> tau = next_wall_crossing(xi, s);
          ASSERT_EQ(tau.has_value(), ref.tau.has_value())
              << "closed form " << (tau ? *tau : -1.0) << " vs reference "
              << (ref.tau ? static_cast<double>(*ref.tau) : -1.0);
          if (!tau) {
            ++none;
            continue;
          }
          const double tau_ref = static_cast<double>(*ref.tau);
          ++(tau_ref < 0.5 ? short_returns : late_returns);
          const double time_error = std::abs(static_cast<double>((*tau - *ref.tau) / *ref.tau));
          EXPECT_LE(time_error, kSlowTimeTolerance) << *tau << " vs " << tau_ref;
          worst_time = std::max(worst_time, time_error);
          // The state there against the reference at the same (double) time, which isolates
          // the state's own error from the time's: the radial speed, formed exactly from it.
          const FreeFlightState at = propagate_free_flight(xi, s, *tau);
          const Real x(at.x), y(at.y), vx(at.vx), vy(at.vy);
          const double speed = static_cast<double>((x * vx + y * vy) / sqrt(x * x + y * y));
          const SeriesPoint p = flight.at(Real(*tau));
          const double speed_ref =
              static_cast<double>(p.radial_rate() / sqrt(p.radius2_minus_one() + 1));
          const double speed_error = std::abs(speed - speed_ref);
          if (theta == 0.0) {
            EXPECT_LE(speed_error, kSlowSpeedTolerance * speed_ref) << speed << " vs " << speed_ref;
            worst_speed = std::max(worst_speed, speed_error / speed_ref);
          } else {
            const double scale = std::hypot(at.vx, at.vy);
            EXPECT_LE(speed_error, kRotatedSpeedTolerance * scale) << speed << " vs " << speed_ref;
            worst_rotated_speed = std::max(worst_rotated_speed, speed_error / scale);
          }
        }
      }
    }
  }
  // Every kind of outcome occurs often: short returns, returns near the opposite side (or after a
  // period outside), and no return.
  EXPECT_GT(short_returns, 100);
  EXPECT_GT(late_returns, 50);
  EXPECT_GT(none, 100);
  RecordProperty("worst_relative_time_error", testing::PrintToString(worst_time));
  RecordProperty("worst_relative_speed_error", testing::PrintToString(worst_speed));
  RecordProperty("worst_rotated_speed_error", testing::PrintToString(worst_rotated_speed));
  std::printf(
      "slow flights: %d short returns, %d late, %d none; worst relative error of the time %.3g, "
      "of the radial speed %.3g (azimuth 0), %.3g of |z'| (azimuth 0.7)\n",
      short_returns, late_returns, none, worst_time, worst_speed, worst_rotated_speed);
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
      EXPECT_CLOSE(p, x, 1.0e-10);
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
