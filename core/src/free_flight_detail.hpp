// The closed-form free flight of the isotropic damped oscillator z'' + 2 xi z' + z = 0 (scaled
// units, z = x + i y; the flight between impacts, paper Section 3 and Appendix B), shared by
// free_flight.cpp and the full-model integrator. Internal to the core library.
#pragma once

#include <cmath>
#include <complex>

#include "whirlbench/core/flight_law.hpp"

namespace whirlbench::detail {

// z(tau) = e^{-xi tau} (A cos(wd tau) + B sin(wd tau)), wd = sqrt(1 - xi^2), A = z0,
// B = (w0 + xi z0) / wd, w0 = z'(0).
struct FreeOscillator {
  double xi = 0.0;
  double wd = 1.0;
  std::complex<double> A, B;

  FreeOscillator() = default;
  FreeOscillator(double xi_, const FreeFlightState& s)
      : xi(xi_),
        wd(std::sqrt((1.0 - xi_) * (1.0 + xi_))),
        A(s.x, s.y),
        B((std::complex<double>(s.vx, s.vy) + xi_ * std::complex<double>(s.x, s.y)) / wd) {}

  std::complex<double> position(double tau) const {
    const double e = std::exp(-xi * tau);
    return e * (A * std::cos(wd * tau) + B * std::sin(wd * tau));
  }
  std::complex<double> velocity(double tau) const {
    const double e = std::exp(-xi * tau);
    const double c = std::cos(wd * tau), s = std::sin(wd * tau);
    return e * ((wd * B - xi * A) * c - (xi * B + wd * A) * s);
  }
  FreeFlightState state(double tau) const {
    const double e = std::exp(-xi * tau);
    const double c = std::cos(wd * tau), s = std::sin(wd * tau);
    const std::complex<double> z = e * (A * c + B * s);
    const std::complex<double> w = e * ((wd * B - xi * A) * c - (xi * B + wd * A) * s);
    return {z.real(), z.imag(), w.real(), w.imag()};
  }
  // |z(tau)|^2 - 1, evaluated from z itself (accurate to a few ulps of |z|^2).
  double radius_squared_minus_one(double tau) const { return std::norm(position(tau)) - 1.0; }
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
