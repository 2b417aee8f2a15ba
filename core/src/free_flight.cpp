// The free flight between impacts in closed form (paper Section 3: "the free trajectory of the
// disk is an exponential elliptic spiral"; Appendix B derives the same motion approximately).
//
// z'' + 2 xi z' + z = 0, z = x + i y (scaled units, core/conventions.hpp):
//   z(tau) = e^{-xi tau} (A cos(wd tau) + B sin(wd tau)),  wd = sqrt(1 - xi^2),
//   A = z0,  B = (w0 + xi z0) / wd,  w0 = z'(0).
// Hence, with theta = wd tau and phi = 2 theta,
//   e^{2 xi tau} |z|^2 = |A|^2 + (|B|^2 - |A|^2) sin^2(theta) + Re(A conj(B)) sin(phi).
//
// Relative to the start. Formed from z, |z|^2 - 1 carries the rounding of |z|^2, ~1e-16: a
// flight leaving the wall at inward speed U dips inside it by only ~U^2, so its relative error
// grows like 1e-16 / U^2, and below U ~ 1e-8 the verdict itself goes wrong. With
// a = |z0|^2 - 1, rho = Re(conj(z0) w0), m = |w0|^2 - 1 (computed once, each to an ulp of its own
// size) and x = 2 xi tau = xi phi / wd, the identities
//   wd Re(A conj(B)) = rho + xi |z0|^2,   wd^2 (|B|^2 - |A|^2) = c2 + 2 xi^2,
//   c2 = m + 2 xi rho + (2 xi^2 - 1) a,
// give, with s = sin(theta) / wd,
//   e^{2 xi tau} (|z|^2 - 1) = a + (rho + xi a) sin(phi) / wd + (c2 + 2 xi^2) s^2
//                              + xi sin(phi) / wd - (e^x - 1).
// Near tau = 0 the damping terms cancel twice: xi sin(phi) / wd against x at first order, and
// 2 xi^2 s^2 against x^2 / 2 at second. Taking e^x = 1 + x + x^2 / 2 + ..., and using
// phi / wd = 2 tau, s - tau = -(theta - sin theta) / wd, both cancellations are done exactly:
//   |z|^2 - 1 = e^{-x} [a + (rho + xi a) sin(phi) / wd + c2 s^2
//                       - (xi / wd) ((phi - sin phi) + 2 xi (theta - sin theta) (s + tau))]
//               - (1 - e^{-x} (1 + x + x^2 / 2)),
// with phi - sin phi, theta - sin theta and the last bracket by series for small arguments. The
// terms of each order in tau now share their sign (the third-order ones are all negative), except
// the start's own a, rho and c2: near tau = 0 every term carries its own relative precision, and
// undamped the same holds near each half period pi, where sin(tau) is small again. The root of
// |z|^2 - 1 is then as well conditioned as the start state allows: a dip of U^2 = 1e-24 is
// resolved to the last bits.
//
// Extrema, relative to the start. (e^{2 xi tau} / 2) d|z|^2/dtau = e^{2 xi tau} Re(conj(z) z') is
//   G(phi) = rho - K1 (1 - cos phi) + K2 sin phi,
//   K1 = rho + xi (1 + a) + xi (c2 + 2 xi^2) / (2 wd^2),  K2 = (m - a) / (2 wd),
// and with t = tan(phi / 2), (1 + t^2) G = (rho - 2 K1) t^2 + 2 K2 t + rho: the extrema of |z|
// are the two roots of this quadratic, one maximum and one minimum per period pi / wd of tau. (At
// a start on the wall this is the corrected eq 26 quadratic, typo 3 of flight_law.hpp, in the
// unit of the damped frequency.) Solved the stable way (q = -(K2 + sign(K2) sqrt(disc)); roots
// q / (rho - 2 K1) and rho / q), the root near phi = 0 has the relative precision of rho, so a
// slow flight's minimum just after the start, or the undamped maximum just before the next half
// period, is placed to a fraction of its own small distance. The root where (1 + t^2) G rises
// through zero is the minimum. A non-positive discriminant means |z| never increases.
//
// Bracketing. The periodic factor takes the same value at every maximum, so successive maxima of
// |z|^2 decrease as e^{-2 xi tau}: once one maximum lies inside the wall, every later one does
// too. The next outward crossing of |z| = 1 is thus bracketed on the rising stretch between a
// minimum (or tau = 0) and the following maximum, and solved there by TOMS 748 on the
// start-relative |z|^2 - 1; if the first maximum that follows a point inside the wall is inside,
// the flight never returns. This is exact: no missed return, no false one.
//
// Grazing, decided deterministically: a maximum of |z|^2 within 8 ulps of 1 counts as touching
// the wall, and the crossing time returned is that maximum's. A state that sits exactly at an
// extremum (|Re(conj(z0) w0)| <= 16 ulps of |z0| |w0|, the rounding of a state computed at an
// extremum) is treated as being at it, and the search starts from the next extremum, so that a
// caller restarting a flight from a touching point moves on. A flight leaving the wall more
// slowly than that (inward speed below ~4e-15 |w0|) is therefore a tangential start.
#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <utility>

#include "free_flight_detail.hpp"
#include "whirlbench/core/conventions.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/flight_law.hpp"

namespace whirlbench::detail {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kTwoPi = 2.0 * kPi;
// A maximum of |z|^2 this close to 1 is a touch of the wall (see the file comment).
constexpr double kGrazeTolerance = 8.0 * kEps;

// The closed-form extrema of |z|^2 in the phase phi = 2 wd tau: the roots of the half-angle
// quadratic of the file comment, as phases in [-pi, pi].
struct Extrema {
  bool exist = false;
  double phi_max = 0.0;  // a maximum; the others are 2 pi apart
  double phi_min = 0.0;  // a minimum; the others are 2 pi apart
};

Extrema extrema_of(const FreeOscillator& o) {
  const double xi = o.xi;
  const double k1 = o.rho + xi * (1.0 + o.a) + 0.5 * xi * (o.c2 + 2.0 * xi * xi) / (o.wd * o.wd);
  const double k2 = 0.5 * (o.m - o.a) / o.wd;
  const double lead = o.rho - 2.0 * k1;  // (rho - 2 K1) t^2 + 2 K2 t + rho = 0
  const double disc = k2 * k2 - lead * o.rho;
  Extrema e;
  if (!(disc > 0.0)) return e;  // |z| never increases (a double root is an inflection)
  const double q = -(k2 + std::copysign(std::sqrt(disc), k2));
  // The root at which (1 + t^2) G rises through zero, 2 (lead t + K2) = +2 sqrt(disc), is the
  // minimum: q / lead when K2 < 0, rho / q otherwise. lead = 0 puts a root at t = inf, phi = pi.
  const double t_far = q / lead, t_near = o.rho / q;
  const double t_min = k2 < 0.0 ? t_far : t_near;
  const double t_max = k2 < 0.0 ? t_near : t_far;
  e.exist = true;
  e.phi_max = 2.0 * std::atan(t_max);
  e.phi_min = 2.0 * std::atan(t_min);
  return e;
}

// A rising stretch of |z|^2: from the minimum at phase lo (< 0: the stretch starts at tau = 0)
// to the maximum at phase hi. Later stretches are whole periods 2 pi later; each phase is formed
// from its base in one addition, so that the phases keep the precision of the roots.
struct Stretch {
  double lo_base = 0.0, hi_base = 0.0;
  double periods = 0.0;
  double lo() const { return lo_base + kTwoPi * periods; }
  double hi() const { return hi_base + kTwoPi * periods; }
};

// The stretch that starts at the k-th minimum (phase phi_min + 2 pi k).
Stretch stretch_from_minimum(const Extrema& e, double k) {
  const double hi_offset = e.phi_max > e.phi_min ? 0.0 : kTwoPi;
  return {e.phi_min, e.phi_max + hi_offset, k};
}

// The first rising stretch to search. Uses the sign of d|z|^2/dtau at tau = 0, 2 rho, to decide
// where the state is; within rounding of zero the state is at an extremum, the nearer one in
// phase.
Stretch first_rising_stretch(const FreeOscillator& o, const Extrema& e) {
  const double tol = 16.0 * kEps * std::abs(o.z0) * std::abs(o.w0);
  if (std::abs(o.rho) <= tol) {
    // At an extremum: at a maximum the next rising stretch starts at the following minimum.
    if (std::abs(e.phi_max) <= std::abs(e.phi_min))
      return stretch_from_minimum(e, e.phi_min > e.phi_max ? 0.0 : 1.0);
    return stretch_from_minimum(e, 0.0);
  }
  if (o.rho > 0.0) {
    // Rising: the stretch ends at the next maximum, in (0, 2 pi]; its minimum lies before the
    // start (the root nearer phi = 0 has the exact sign of rho / q, so neither phase is
    // misplaced across the start by rounding).
    const double hi = e.phi_max > 0.0 ? e.phi_max : e.phi_max + kTwoPi;
    const double lo = e.phi_min < hi ? e.phi_min : e.phi_min - kTwoPi;
    return {lo, hi, 0.0};
  }
  // Falling: the stretch starts at the next minimum, in (0, 2 pi].
  return stretch_from_minimum(e, e.phi_min > 0.0 ? 0.0 : 1.0);
}

// Root of |z|^2 - 1 on [lo, hi] where it rises from below zero to above: the end of the final
// TOMS 748 bracket at which |z| >= 1 (so the returned state is not inside the wall).
double rising_root(const FreeOscillator& o, double lo, double hi, double f_lo, double f_hi) {
  auto f = [&o](double t) { return o.radius_squared_minus_one(t); };
  std::uintmax_t iterations = 200;
  boost::math::tools::eps_tolerance<double> tol(std::numeric_limits<double>::digits);
  const std::pair<double, double> r =
      boost::math::tools::toms748_solve(f, lo, hi, f_lo, f_hi, tol, iterations);
  if (f(r.first) >= 0.0) return r.first;
  return r.second;
}

// Root of |z|^2 - 1 on [lo, hi] where it falls from >= 0 to <= 0: the end of the bracket at which
// |z| <= 1.
double falling_root(const FreeOscillator& o, double lo, double hi, double f_lo, double f_hi) {
  if (f_lo <= 0.0) return lo;
  if (f_hi == 0.0) return hi;
  auto f = [&o](double t) { return o.radius_squared_minus_one(t); };
  std::uintmax_t iterations = 200;
  boost::math::tools::eps_tolerance<double> tol(std::numeric_limits<double>::digits);
  const std::pair<double, double> r =
      boost::math::tools::toms748_solve(f, lo, hi, f_lo, f_hi, tol, iterations);
  if (f(r.first) <= 0.0) return r.first;
  return r.second;
}

}  // namespace

double next_wall_crossing_time(const FreeOscillator& o) {
  const Extrema e = extrema_of(o);
  if (!e.exist) return -1.0;         // |z| is non-increasing for all tau: no outward crossing
  const double to_tau = 0.5 / o.wd;  // tau = phi / (2 wd)
  const double period_tau = kTwoPi * to_tau;
  Stretch st = first_rising_stretch(o, e);
  for (int guard = 0; guard < 64; ++guard) {
    const double tau_lo = std::max(st.lo(), 0.0) * to_tau;
    const double tau_hi = st.hi() * to_tau;
    const double f_hi = o.radius_squared_minus_one(tau_hi);
    // This maximum is inside the wall: so is every later one (they decrease as e^{-2 xi tau}).
    if (f_hi < -kGrazeTolerance) return -1.0;
    const double f_lo = o.radius_squared_minus_one(tau_lo);
    if (f_lo < 0.0) {
      if (f_hi <= 0.0) return tau_hi;  // grazing: the maximum touches the wall
      return rising_root(o, tau_lo, tau_hi, f_lo, f_hi);
    }
    // The stretch starts on or outside the wall (a flight begun outside it): no outward crossing
    // here. Skip to the first later minimum that lies inside the wall.
    st.periods += 1.0;
    const double g_min = o.radius_squared_minus_one(st.lo() * to_tau);
    if (g_min >= 0.0) {
      if (o.xi == 0.0) return -1.0;  // periodic: the orbit never comes inside the wall
      // (1 + g_min) e^{-2 xi k T} < 1 needs k > ln(1 + g_min) / (2 xi T).
      const double k = std::ceil(std::log1p(g_min) / (2.0 * o.xi * period_tau));
      st.periods += std::max(0.0, k);
    }
  }
  return -1.0;  // not reached: the skip lands inside the wall within a few stretches
}

double first_time_back_at_wall_or_turning(const FreeOscillator& o) {
  const double f0 = o.radius_squared_minus_one(0.0);
  if (f0 <= 0.0) return 0.0;
  const Extrema e = extrema_of(o);
  const double to_tau = 0.5 / o.wd;
  if (!e.exist) {
    // Monotone |z|: constant (xi = 0, circular) or decreasing to 0 (xi > 0).
    if (o.xi == 0.0) return std::numeric_limits<double>::infinity();
    double hi = 0.25 * kTwoPi * to_tau;
    double f_hi = o.radius_squared_minus_one(hi);
    while (f_hi > 0.0) {
      hi *= 2.0;
      f_hi = o.radius_squared_minus_one(hi);
    }
    return falling_root(o, 0.0, hi, f0, f_hi);
  }
  // The next minimum after tau = 0 (if the state rises first, the one after the next maximum).
  Stretch st = first_rising_stretch(o, e);
  if (st.lo() <= 0.0) st.periods += 1.0;
  const double tau_min = st.lo() * to_tau;
  // Between tau = 0 and that minimum the radius falls (after at most one maximum). Find the
  // stretch [tau_a, tau_min] that falls from the last point at or above the wall.
  const double f_min = o.radius_squared_minus_one(tau_min);
  if (f_min > 0.0) return tau_min;  // turns outward before reaching the wall
  double tau_a = std::max(0.0, (st.hi() - kTwoPi) * to_tau);  // the maximum before it
  double f_a = o.radius_squared_minus_one(tau_a);
  if (f_a < 0.0) {  // rounding at tau = 0 of a state exactly at its maximum
    tau_a = 0.0;
    f_a = f0;
  }
  return falling_root(o, tau_a, tau_min, f_a, f_min);
}

}  // namespace whirlbench::detail

namespace whirlbench {
namespace {

void validate(double xi, const FreeFlightState& s) {
  require_in_range("xi", xi, 0.0, 1.0, true, false);
  require_finite("x", s.x);
  require_finite("y", s.y);
  require_finite("vx", s.vx);
  require_finite("vy", s.vy);
}

}  // namespace

std::optional<double> next_wall_crossing(double xi, const FreeFlightState& s) {
  validate(xi, s);
  const double tau = detail::next_wall_crossing_time(detail::FreeOscillator(xi, s));
  if (tau < 0.0) return std::nullopt;
  return tau;
}

FreeFlightState propagate_free_flight(double xi, const FreeFlightState& s, double tau) {
  validate(xi, s);
  require_finite("tau", tau);
  return detail::FreeOscillator(xi, s).state(tau);
}

}  // namespace whirlbench
