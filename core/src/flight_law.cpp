#include "whirlbench/core/flight_law.hpp"

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "name_table.hpp"
#include "whirlbench/core/conventions.hpp"
#include "whirlbench/core/errors.hpp"

namespace whirlbench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTwoPi = 2.0 * kPi;

void validate_flight(double omega_bar, double u_plus, double v_plus) {
  require_positive("omega_bar", omega_bar);
  require_in_range("u_plus", u_plus, 0.0, kInf, true, false);
  require_finite("v_plus", v_plus);
}

void validate_flight(double xi, double omega_bar, double u_plus, double v_plus) {
  require_in_range("xi", xi, 0.0, 1.0, true, false);
  validate_flight(omega_bar, u_plus, v_plus);
}

// expm1(x) - x and x - sin(x) without cancellation for small x (Taylor series; the first
// neglected term is below 1e-17 relative on the ranges used).
double expm1_minus_x(double x) {
  if (std::abs(x) < 0.05) {
    double term = 0.5 * x * x, sum = 0.0;
    for (int k = 3; k <= 11; ++k) {
      sum += term;
      term *= x / k;
    }
    return sum;
  }
  return std::expm1(x) - x;
}
double x_minus_sin(double x) {
  if (std::abs(x) < 0.1) {
    const double x2 = x * x;
    double term = x * x2 / 6.0, sum = 0.0;
    for (int k = 4; k <= 14; k += 2) {
      sum += term;
      term *= -x2 / (k * (k + 1));
    }
    return sum;
  }
  return x - std::sin(x);
}

// Sets the sign convention of the azimuth: it sweeps with the sign of v+ by at most pi.
double azimuth_sweep(double y, double x, double v_plus) {
  double a = std::atan2(y, x);
  if (v_plus < 0.0 && a > 0.0) a -= kTwoPi;  // only at a sweep of exactly -pi
  return a;
}

// u+ = 0 is a tangential start at the wall. The orbit's curvature decides (|z|^2)'' = 2 (Y^2 - 1)
// at tau = 0; if Y^2 = 1, (|z|^2)''' = -8 xi. Returns true and fills `out` when the general
// formulas do not apply.
bool tangential_start(double xi, double omega_bar, double v_plus, FlightOutcome& out) {
  const double Y2 = (v_plus * omega_bar) * (v_plus * omega_bar);
  if (Y2 > 1.0 || (Y2 == 1.0 && xi == 0.0)) {
    out.impact = true;
    out.tau = 0.0;
    out.u_minus = 0.0;
    out.v_minus = v_plus;
    out.dtheta = 0.0;
    out.note = "tangential start pressing on the wall: no flight";
    return true;
  }
  if (xi > 0.0) {
    // The start is the largest radius of the orbit; later maxima decay as e^{-2 xi tau}.
    out.impact = false;
    out.note = "tangential start at the orbit's largest radius: no return";
    return true;
  }
  // xi = 0, |Y| < 1: the ellipse touches the wall again half a period later, opposite.
  out.impact = true;
  out.tau = kPi;
  out.u_minus = 0.0;
  out.v_minus = v_plus;
  out.dtheta = v_plus < 0.0 ? -kPi : kPi;
  out.note = "tangential start: the orbit touches the wall again opposite";
  return true;
}

// Appendix B corrected (typos 1-3), in the time unit 1/(c omegaB): c = sqrt(1 - xi^2) makes it
// the exact solution (typo 5), c = 1 is the paper's approximation. Written relative to the wall
// (|z|^2 - 1 and z . z' without cancellation), it stays accurate for the shallowest flights.
FlightOutcome wall_relative_flight(double xi, double omega_bar, double u_plus, double v_plus,
                                   bool damped_frequency) {
  FlightOutcome out;
  if (u_plus == 0.0 && tangential_start(xi, omega_bar, v_plus, out)) return out;
  // Correction 5: time in units of the damped frequency, s = c tau, when damped_frequency.
  const double c = damped_frequency ? std::sqrt((1.0 - xi) * (1.0 + xi)) : 1.0;
  const double U = u_plus * omega_bar / c;  // inward speed (s units)
  const double Y = v_plus * omega_bar / c;  // Y of Appendix B
  const double xs = xi / c;                 // xi of Appendix B
  const double X = U - xs;                  // X of Appendix B: u+ omega_bar - xi
  const double S = X * X + Y * Y;

  // Extrema of |z|^2 (typo 3): t = tan(theta/2) solves a t^2 + b t + k = 0.
  const double a = xs * S - X, b = 1.0 - S - 2.0 * xs * X, k = U;  // k = X + xi
  const double D = b * b - 4.0 * a * k;
  if (!(D > 0.0)) return out;  // |z| never rises again (a double root is an inflection)
  const double q = -0.5 * (b + std::copysign(std::sqrt(D), b));
  auto phase = [](double t) {  // theta = 2 atan(t), mapped into (0, 2 pi]
    const double th = 2.0 * std::atan(t);
    return th > 0.0 ? th : th + kTwoPi;
  };
  const double th1 = phase(q / a), th2 = phase(k / q);
  // |z| falls after the impact: the first extremum is the minimum, the second the maximum.
  const double th_min = std::min(th1, th2), th_max = std::max(th1, th2);

  // Eqs 26-27 corrected (typo 1: -2X sin), as
  //   fbar(theta) = -[(1 - S) cos theta - 2 X sin theta + (1 + S) - 2 e^{xi theta}] / 2
  //               = (1 - S) sin^2(theta/2) + U sin theta + (e^{xi theta} - 1 - xi theta)
  //                 + xi (theta - sin theta),
  // which is free of cancellation for short flights; |z| > 1 exactly where fbar < 0.
  auto fbar = [&](double th) {
    const double sh = std::sin(0.5 * th);
    return (1.0 - S) * sh * sh + U * std::sin(th) + expm1_minus_x(xs * th) + xs * x_minus_sin(th);
  };
  const double f_max = fbar(th_max);
  if (!(f_max < 0.0)) return out;  // eq 26 corrected: the maximum stays inside the wall
  const double f_min = fbar(th_min);
  double th = th_max;
  if (f_min > 0.0) {
    std::uintmax_t iterations = 200;
    const auto r = boost::math::tools::toms748_solve(
        fbar, th_min, th_max, f_min, f_max,
        boost::math::tools::eps_tolerance<double>(std::numeric_limits<double>::digits), iterations);
    th = 0.5 * (r.first + r.second);
  } else {
    th = th_min;  // rounding at a vanishing dip
  }

  const double s = 0.5 * th;  // flight time in the variant's time unit
  out.impact = true;
  out.tau = s / c;
  // Eq 28 corrected (typo 2: prefactor c / (2 omega_bar)); its bracket rewritten as
  //   -2 U + (2 X - xi (S - 1)) (1 - cos theta) + (S - 1 + 2 xi X) sin theta.
  const double sh = std::sin(s);
  const double bracket = -2.0 * U + (2.0 * X - xs * (S - 1.0)) * 2.0 * sh * sh +
                         (S - 1.0 + 2.0 * xs * X) * std::sin(th);
  const double decay = std::exp(-xs * th);  // e^{-2 xi s}
  out.u_minus = c / (2.0 * omega_bar) * decay * bracket;
  out.v_minus = c / (2.0 * omega_bar) * decay * 2.0 * Y;  // = v+ e^{-2 xi tau}
  out.dtheta = azimuth_sweep(Y * std::sin(s), std::cos(s) - X * std::sin(s), v_plus);
  return out;
}

// Below this inward speed U = u+ omega_bar a flight is shallow: it dips inside the wall by only
// ~U^2, and |z|^2 - 1 computed from z (as next_wall_crossing does, to a few ulps of |z|^2) has a
// relative error ~1e-16 / U^2. Measured against the wall-relative form: 1e-13 relative at
// U = 1e-2, 4e-9 at 1e-4, 3e-5 at 1e-6, and wrong verdicts (false no-returns, or a return found
// a period late) below ~1e-8.
constexpr double kShallowInwardSpeed = 1.0e-2;

FlightOutcome flight_exact(double xi, double omega_bar, double u_plus, double v_plus) {
  FlightOutcome out;
  if (u_plus == 0.0 && tangential_start(xi, omega_bar, v_plus, out)) return out;
  if (u_plus * omega_bar < kShallowInwardSpeed) {
    // The same exact solution, evaluated relative to the wall.
    return wall_relative_flight(xi, omega_bar, u_plus, v_plus, true);
  }
  const FreeFlightState start{1.0, 0.0, -u_plus * omega_bar, v_plus * omega_bar};
  const std::optional<double> tau = next_wall_crossing(xi, start);
  if (!tau) return out;  // the flight never returns: loss of contact
  const FreeFlightState s = propagate_free_flight(xi, start, *tau);
  const double r = std::hypot(s.x, s.y);
  out.impact = true;
  out.tau = *tau;
  out.u_minus = (s.x * s.vx + s.y * s.vy) / (r * omega_bar);  // radial, outward positive
  out.v_minus = (s.x * s.vy - s.y * s.vx) / (r * omega_bar);  // (z x z') / |z|
  out.dtheta = azimuth_sweep(s.y, s.x, v_plus);
  return out;
}

}  // namespace

namespace {

constexpr detail::NameTable<FlightMethod, 3> kMethodNames{{{
    {FlightMethod::exact, "exact"},
    {FlightMethod::appendix_b, "appendix-b"},
    {FlightMethod::appendix_b_printed, "appendix-b-printed"},
}}};

}  // namespace

std::string to_string(FlightMethod method) {
  return std::string(kMethodNames.name(method, "exact"));
}

std::optional<FlightMethod> parse_flight_method(std::string_view text) {
  return kMethodNames.parse(text);
}

FlightOutcome flight_undamped(double omega_bar, double u_plus, double v_plus) {
  validate_flight(omega_bar, u_plus, v_plus);
  const double U = u_plus * omega_bar, Y = v_plus * omega_bar;
  FlightOutcome out;
  if (u_plus == 0.0 && tangential_start(0.0, omega_bar, v_plus, out)) return out;
  // |z|^2 - 1 = (1 - S) (cos 2t - 1)/2 - U sin 2t = -2 sin t [(1 - S) sin t + 2 U cos t] / 2,
  // so the ellipse is back at the wall at tan t = 2 U / (S - 1).
  const double S = U * U + Y * Y;
  const double t = std::atan2(2.0 * U, S - 1.0);
  out.impact = true;
  out.tau = t;
  out.u_minus = u_plus;  // eq 11: the ellipse is symmetric about its chord's bisector
  out.v_minus = v_plus;  // eq 11: angular momentum is conserved at xi = 0
  out.dtheta = azimuth_sweep(Y * std::sin(t), std::cos(t) - U * std::sin(t), v_plus);
  return out;
}

FlightOutcome flight_appendix_b(double xi, double omega_bar, double u_plus, double v_plus,
                                bool damped_frequency) {
  validate_flight(xi, omega_bar, u_plus, v_plus);
  return wall_relative_flight(xi, omega_bar, u_plus, v_plus, damped_frequency);
}

std::optional<bool> appendix_b_printed_predicts_impact(double xi, double omega_bar, double u_plus,
                                                       double v_plus) {
  validate_flight(xi, omega_bar, u_plus, v_plus);
  const double X = u_plus * omega_bar - xi, Y = v_plus * omega_bar, S = X * X + Y * Y;
  const double A = 1.0 + S - 2.0 * xi * X;  // as printed
  const double B = -X + xi * S;             // as printed
  const double disc = B * B - 4.0 * A * Y;  // as printed
  if (!(disc >= 0.0) || A == 0.0) return std::nullopt;
  const double Z = 2.0 * std::atan((-B + std::sqrt(disc)) / (2.0 * A));
  // Eq 26 as printed.
  return (1.0 - S) * std::cos(Z) + 2.0 * X * std::sin(Z) + (1.0 + S) -
             2.0 * std::exp(xi * (Z + kTwoPi)) >
         0.0;
}

FlightOutcome flight_appendix_b_printed(double xi, double omega_bar, double u_plus, double v_plus) {
  FlightOutcome out;
  out.dtheta = kNaN;
  const std::optional<bool> verdict =
      appendix_b_printed_predicts_impact(xi, omega_bar, u_plus, v_plus);
  if (!verdict) {
    out.evaluable = false;
    out.note = "eq 26 as printed: B^2 - 4 A Y < 0 or A = 0, Z is undefined";
    return out;
  }
  if (!*verdict) {
    out.note = "eq 26 as printed predicts no further impact";
    return out;
  }
  const double X = u_plus * omega_bar - xi, Y = v_plus * omega_bar, S = X * X + Y * Y;
  // Eq 27 as printed, divided by tau so that its root at tau = 0 is removed:
  //   G(tau) = [(1 - S) cos 2tau + 2 X sin 2tau + (1 + S) - 2 e^{2 xi tau}] / tau.
  auto G = [&](double t) {
    if (t == 0.0) return 4.0 * X - 4.0 * xi;  // the limit G'(0) of the undivided form
    return ((1.0 - S) * std::cos(2.0 * t) + 2.0 * X * std::sin(2.0 * t) + (1.0 + S) -
            2.0 * std::exp(2.0 * xi * t)) /
           t;
  };
  // Smallest root in (0, pi] by a scan of 512 intervals and TOMS 748 on the first sign change.
  constexpr int n = 512;
  double t0 = 0.0, g0 = G(0.0), root = kNaN;
  for (int i = 1; i <= n; ++i) {
    const double t1 = kPi * i / n, g1 = G(t1);
    if (g1 == 0.0) {
      root = t1;
      break;
    }
    if ((g0 < 0.0) != (g1 < 0.0)) {
      std::uintmax_t iterations = 200;
      const auto r = boost::math::tools::toms748_solve(
          G, t0, t1, g0, g1, boost::math::tools::eps_tolerance<double>(52), iterations);
      root = 0.5 * (r.first + r.second);
      break;
    }
    t0 = t1;
    g0 = g1;
  }
  if (!std::isfinite(root)) {
    out.evaluable = false;
    out.note = "eq 27 as printed has no root in (0, pi]";
    return out;
  }
  // Eq 28 as printed, prefactor omega_bar / 2.
  const double e = std::exp(-2.0 * xi * root);
  out.impact = true;
  out.tau = root;
  out.u_minus = 0.5 * omega_bar * e *
                ((-2.0 * X + xi * (S - 1.0)) * std::cos(2.0 * root) +
                 (S - 1.0 + 2.0 * xi * X) * std::sin(2.0 * root) - xi * (S + 1.0));
  out.v_minus = 0.5 * omega_bar * e * 2.0 * Y;
  out.note = "Appendix B as printed (no azimuth given)";
  return out;
}

FlightOutcome flight_map(double xi, double omega_bar, double u_plus, double v_plus,
                         FlightMethod method) {
  validate_flight(xi, omega_bar, u_plus, v_plus);
  switch (method) {
    case FlightMethod::exact:
      return flight_exact(xi, omega_bar, u_plus, v_plus);
    case FlightMethod::appendix_b:
      return flight_appendix_b(xi, omega_bar, u_plus, v_plus, true);
    case FlightMethod::appendix_b_printed:
      return flight_appendix_b_printed(xi, omega_bar, u_plus, v_plus);
  }
  return flight_exact(xi, omega_bar, u_plus, v_plus);
}

}  // namespace whirlbench
