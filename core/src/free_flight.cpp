// The free flight between impacts in closed form (paper Section 3: "the free trajectory of the
// disk is an exponential elliptic spiral"; Appendix B derives the same motion approximately).
//
// z'' + 2 xi z' + z = 0, z = x + i y (scaled units, core/conventions.hpp):
//   z(tau) = e^{-xi tau} (A cos(wd tau) + B sin(wd tau)),  wd = sqrt(1 - xi^2),
//   A = z0,  B = (w0 + xi z0) / wd.
// Hence, with phi = 2 wd tau,
//   |z|^2 = e^{-2 xi tau} (P + Q cos phi + S sin phi),
//   P = (|A|^2 + |B|^2) / 2,  Q = (|A|^2 - |B|^2) / 2,  S = Re(A conj(B)),
// and d|z|^2/dtau = 2 e^{-2 xi tau} g(phi) with
//   g(phi) = (wd S - xi Q) cos phi - (wd Q + xi S) sin phi - xi P = R cos(phi + psi) - xi P,
//   R = hypot(wd S - xi Q, wd Q + xi S) = hypot(Q, S),  psi = atan2(wd Q + xi S, wd S - xi Q).
// The extrema of |z| are therefore in closed form, two per period pi / wd of tau:
//   maxima at phi + psi = +alpha (mod 2 pi), minima at phi + psi = -alpha (mod 2 pi),
//   alpha = acos(xi P / R),
// and there are none when xi P >= R (|z| then never increases). The periodic factor takes the
// same value at every maximum, so successive maxima of |z|^2 decrease as e^{-2 xi tau}: once one
// maximum lies inside the wall, every later one does too. The next outward crossing of |z| = 1 is
// thus bracketed on the rising stretch between a minimum (or tau = 0) and the following maximum,
// and solved there by TOMS 748; if the first maximum that follows a point inside the wall is
// inside, the flight never returns. This is exact: no missed return, no false one.
//
// Grazing, decided deterministically: a maximum of |z|^2 within 8 ulps of 1 counts as touching
// the wall, and the crossing time returned is that maximum's. A state that sits exactly at an
// extremum (d|z|^2/dtau zero to rounding) is treated as being at it, and the search starts from
// the next extremum, so that a caller restarting a flight from a touching point moves on.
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

// Positive remainder in [0, 2 pi).
double wrap_positive(double phi) {
  double r = std::fmod(phi, kTwoPi);
  if (r < 0.0) r += kTwoPi;
  return r;
}

// The closed-form extrema of |z|^2 in the phase phi = 2 wd tau.
struct Extrema {
  bool exist = false;
  double alpha = 0.0;  // half the phase width of a rising stretch: a maximum follows a minimum
                       // after 2 alpha, the next minimum follows after 2 pi - 2 alpha
  double psi = 0.0;
};

Extrema extrema_of(const FreeOscillator& o) {
  const double a2 = std::norm(o.A), b2 = std::norm(o.B);
  const double P = 0.5 * (a2 + b2), Q = 0.5 * (a2 - b2);
  const double S = (o.A * std::conj(o.B)).real();
  const double ca = o.wd * S - o.xi * Q, cb = o.wd * Q + o.xi * S;
  const double R = std::hypot(ca, cb);
  Extrema e;
  if (!(R > 0.0) || o.xi * P >= R) return e;  // |z| never increases
  e.exist = true;
  e.alpha = std::acos(o.xi * P / R);
  e.psi = std::atan2(cb, ca);
  return e;
}

// The phase of the first minimum of |z|^2 that begins the first rising stretch to search (it may
// be negative: the stretch then starts at phi = 0). Uses the sign of d|z|^2/dtau at tau = 0,
// 2 Re(conj(z0) w0), to decide where the state is; within rounding of zero the state is at an
// extremum, the nearer one in phase.
double first_minimum_phase(const FreeOscillator& o, const Extrema& e) {
  const std::complex<double> z0 = o.A, w0 = o.velocity(0.0);
  const double g0 = (std::conj(z0) * w0).real();
  const double tol = 16.0 * kEps * std::abs(z0) * std::abs(w0);
  const double width = 2.0 * e.alpha;  // phase from a minimum to the next maximum
  const double max_near = std::remainder(e.alpha - e.psi, kTwoPi);   // in [-pi, pi]
  const double min_near = std::remainder(-e.alpha - e.psi, kTwoPi);  // in [-pi, pi]
  if (std::abs(g0) <= tol) {
    // At an extremum: at a maximum the next rising stretch starts at the following minimum.
    if (std::abs(max_near) <= std::abs(min_near)) return max_near + kTwoPi - width;
    return min_near;
  }
  if (g0 > 0.0) {
    // Rising: the next maximum is within (0, 2 alpha]; a value just past 2 alpha is rounding of
    // a maximum at phi = 0.
    double phi_max = wrap_positive(e.alpha - e.psi);
    if (phi_max > width) phi_max = (phi_max > 0.5 * (width + kTwoPi)) ? 0.0 : phi_max;
    return phi_max - width;
  }
  // Falling: the next minimum is within (0, 2 pi - 2 alpha].
  double phi_min = wrap_positive(-e.alpha - e.psi);
  if (phi_min > kTwoPi - width) phi_min = (phi_min > kTwoPi - 0.5 * width) ? 0.0 : phi_min;
  return phi_min;
}

// Root of |z|^2 - 1 on [lo, hi] where it rises from below zero to above: the end of the final
// TOMS 748 bracket at which |z| >= 1 (so the returned state is never inside the wall).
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
  double phi_min = first_minimum_phase(o, e);
  for (int guard = 0; guard < 64; ++guard) {
    const double tau_lo = std::max(phi_min, 0.0) * to_tau;
    const double tau_hi = (phi_min + 2.0 * e.alpha) * to_tau;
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
    phi_min += kTwoPi;
    const double m = o.radius_squared_minus_one(phi_min * to_tau) + 1.0;
    if (m >= 1.0) {
      if (o.xi == 0.0) return -1.0;  // periodic: the orbit never comes inside the wall
      // m e^{-2 xi k T} < 1 needs k > ln(m) / (2 xi T).
      const double k = std::ceil(std::log(m) / (2.0 * o.xi * period_tau));
      phi_min += kTwoPi * std::max(0.0, k);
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
  double phi_min = first_minimum_phase(o, e);
  if (phi_min <= 0.0) phi_min += kTwoPi;
  const double tau_min = phi_min * to_tau;
  // Between tau = 0 and that minimum the radius falls (after at most one maximum). Find the
  // stretch [tau_a, tau_min] that falls from the last point at or above the wall.
  const double f_min = o.radius_squared_minus_one(tau_min);
  if (f_min > 0.0) return tau_min;  // turns outward before reaching the wall
  double tau_a = std::max(0.0, (phi_min - kTwoPi + 2.0 * e.alpha) * to_tau);  // the maximum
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
