// The closed-form free flight of the isotropic damped oscillator z'' + 2 xi z' + z = 0 (scaled
// units, z = x + i y; the flight between impacts, paper Section 3 and Appendix B), shared by
// free_flight.cpp and the full-model integrator. Internal to the core library.
#pragma once

#include <cmath>
#include <complex>

#include "whirlbench/core/flight_law.hpp"

namespace whirlbench::detail {

// x1 y1 + x2 y2 + c as if computed in twice the working precision (error-free products by fma
// and error-free sums, the "Dot2" scheme of Ogita, Rump and Oishi 2005): to about an ulp of the
// result, however much the terms cancel, unless the result is below ~1e-32 of the terms.
inline double accurate_dot2(double x1, double y1, double x2, double y2, double c) {
  const double p1 = x1 * y1, e1 = std::fma(x1, y1, -p1);
  const double p2 = x2 * y2, e2 = std::fma(x2, y2, -p2);
  const double s = p1 + p2, b = s - p1, e3 = (p1 - (s - b)) + (p2 - b);
  const double t = s + c, bt = t - s, e4 = (s - (t - bt)) + (c - bt);
  return t + ((e1 + e2) + (e3 + e4));
}

// 1 - (1 + x + x^2 / 2) / e^x without cancellation for small x: the series
// sum_{k >= 3} (-1)^{k+1} (k - 1)(k - 2) / 2 x^k / k! below |x| = 1 (first neglected term
// < 1e-20 relative), the closed form above (where cancellation costs at most a factor 8).
inline double one_minus_taylor2_over_exp(double x) {
  if (std::abs(x) < 1.0) {
    double power_over_factorial = x * x * x / 6.0, sum = 0.0;  // x^k / k!
    for (int k = 3; k <= 26; ++k) {
      sum += ((k % 2 == 0) ? -0.5 : 0.5) * ((k - 1) * (k - 2)) * power_over_factorial;
      power_over_factorial *= x / (k + 1);
    }
    return sum;
  }
  return -std::expm1(-x) - x * (1.0 + 0.5 * x) * std::exp(-x);
}

// phi - sin(phi) without cancellation for small phi (Taylor series below |phi| = 0.1, first
// neglected term < 1e-17 relative).
inline double phi_minus_sin(double phi) {
  if (std::abs(phi) < 0.1) {
    const double p2 = phi * phi;
    double term = phi * p2 / 6.0, sum = 0.0;
    for (int k = 4; k <= 14; k += 2) {
      sum += term;
      term *= -p2 / (k * (k + 1));
    }
    return sum;
  }
  return phi - std::sin(phi);
}

// z(tau) = e^{-xi tau} (z0 cos(wd tau) + (w0 + xi z0) sin(wd tau) / wd),
// z'(tau) = e^{-xi tau} (w0 cos(wd tau) - (z0 + xi w0) sin(wd tau) / wd),  wd = sqrt(1 - xi^2),
// from the start state z0 = z(0), w0 = z'(0). Written with w0 itself (not recovered from the
// coefficient of the sine) so that a small velocity component keeps its relative precision.
//
// |z|^2 - 1 is evaluated relative to the start (derivation in free_flight.cpp): from
//   a = |z0|^2 - 1,  rho = Re(conj(z0) w0) = |z0| |z|'(0),  m = |w0|^2 - 1,
// each computed once to about an ulp of its own size (accurate_dot2), and with
// c2 = m + 2 xi rho + (2 xi^2 - 1) a, theta = wd tau, phi = 2 theta, s = sin(theta) / wd,
// x = 2 xi tau,
//   |z|^2 - 1 = e^{-x} [a + (rho + xi a) sin(phi) / wd + c2 s^2
//                       - (xi / wd) ((phi - sin phi) + 2 xi (theta - sin theta) (s + tau))]
//               - (1 - e^{-x} (1 + x + x^2 / 2)),
// whose terms of each order in tau share their sign except where the start state itself decides
// (a, rho, c2): each carries its own relative precision near tau = 0 and, undamped, near each
// half period, where sin(tau) is small again. A flight that leaves the wall at inward speed U is
// resolved as well at U = 1e-12 (a dip of ~1e-24) as at U = 1.
struct FreeOscillator {
  double xi = 0.0;
  double wd = 1.0;
  std::complex<double> z0, w0;
  std::complex<double> sin_coef_z, sin_coef_w;  // (w0 + xi z0) / wd, (z0 + xi w0) / wd
  double a = -1.0, rho = 0.0, m = -1.0;         // |z0|^2 - 1, Re(conj(z0) w0), |w0|^2 - 1
  double linear = 0.0;                          // rho + xi a
  double c2 = 0.0;                              // m + 2 xi rho + (2 xi^2 - 1) a

  FreeOscillator() = default;
  FreeOscillator(double xi_, const FreeFlightState& s)
      : xi(xi_),
        wd(std::sqrt((1.0 - xi_) * (1.0 + xi_))),
        z0(s.x, s.y),
        w0(s.vx, s.vy),
        sin_coef_z((w0 + xi_ * z0) / wd),
        sin_coef_w((z0 + xi_ * w0) / wd),
        a(accurate_dot2(s.x, s.x, s.y, s.y, -1.0)),
        rho(accurate_dot2(s.x, s.vx, s.y, s.vy, 0.0)),
        m(accurate_dot2(s.vx, s.vx, s.vy, s.vy, -1.0)),
        linear(rho + xi_ * a),
        c2(m + 2.0 * xi_ * rho + (2.0 * xi_ * xi_ - 1.0) * a) {}

  std::complex<double> position(double tau) const {
    const double e = std::exp(-xi * tau);
    const double c = std::cos(wd * tau), s = std::sin(wd * tau);
    return e * (z0 * c + sin_coef_z * s);
  }
  std::complex<double> velocity(double tau) const {
    const double e = std::exp(-xi * tau);
    const double c = std::cos(wd * tau), s = std::sin(wd * tau);
    return e * (w0 * c - sin_coef_w * s);
  }
  FreeFlightState state(double tau) const {
    const double e = std::exp(-xi * tau);
    const double c = std::cos(wd * tau), s = std::sin(wd * tau);
    const std::complex<double> z = e * (z0 * c + sin_coef_z * s);
    const std::complex<double> w = e * (w0 * c - sin_coef_w * s);
    return {z.real(), z.imag(), w.real(), w.imag()};
  }
  // |z(tau)|^2 - 1 relative to the start (the form above): accurate to a few ulps of its
  // largest term, which near tau = 0 is of the size of the result itself.
  double radius_squared_minus_one(double tau) const {
    const double theta = wd * tau;
    const double sn = std::sin(theta), cs = std::cos(theta);
    const double s = sn / wd;
    const double periodic = a + linear * (2.0 * sn * cs / wd) + c2 * s * s;
    if (xi == 0.0) return periodic;
    const double x = 2.0 * xi * tau;
    const double higher =
        (xi / wd) * (phi_minus_sin(2.0 * theta) + 2.0 * xi * phi_minus_sin(theta) * (s + tau));
    return std::exp(-x) * (periodic - higher) - one_minus_taylor2_over_exp(x);
  }
};

// The next time tau > 0 at which |z| reaches 1 from inside, given the oscillator; see
// next_wall_crossing. Returns a negative value when there is none.
double next_wall_crossing_time(const FreeOscillator& osc);

// For a flight that starts outside the wall (|z| > 1, e.g. just after a contact exit at zero
// force), the first time |z| comes back to 1 or, if |z| turns outward again before reaching 1,
// the time of that minimum of |z|. Returns +inf when |z| never decreases to 1 or turns (xi = 0
// circular orbits outside the wall).
double first_time_back_at_wall_or_turning(const FreeOscillator& osc);

}  // namespace whirlbench::detail
