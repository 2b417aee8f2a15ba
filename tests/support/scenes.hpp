// Test set-up shared by the suites: the scaled parameters and the documented SI scene they
// build their cases from, written once.
#pragma once

#include <cmath>

#include "whirlbench/core/full_model.hpp"
#include "whirlbench/core/scene.hpp"

namespace whirlbench::test {

// The integrator's scaled parameters (radius_ratio left at its default; the integrator does not
// read it).
inline ScaledParameters params(double mu, double eta, double xi, double omega_bar, double kappa) {
  return ScaledParameters{.mu = mu, .eta = eta, .xi = xi, .omega_bar = omega_bar, .kappa = kappa};
}

// The documented scene's scaled parameters at friction mu: eta = xi = 0.1, omega_bar = 2,
// kappa = 1e4, r / (R - r) = 5.
inline ScaledParameters documented_parameters(double mu = 0.0) {
  ScaledParameters p = params(mu, 0.1, 0.1, 2.0, 1.0e4);
  p.radius_ratio = 5.0;
  return p;
}

// The documented SI scene (SiReference: M = 1 kg, R - r = 0.1 m, omegaB = 10 rad/s) at friction
// mu, eta = xi = 0.1, omega_bar = 2, kappa = 1e4, r / (R - r) = 5: r |omega| = 2 m/s,
// T = pi sqrt(M / K) = 3.14 ms.
inline Scene documented_scene(double mu = 0.0) {
  return Scene::from_scaled(documented_parameters(mu));
}

// r |omega| (m/s), the velocity scale of the impact law.
inline double spin_speed(const Scene& s) {
  return s.disk_radius * std::abs(s.spin);
}

// The exact integrator from just before an impact with (u0, v0) (state_before_impact), with the
// default options but for the scaled time limit tau_max.
inline ModelResult simulate_from_impact(const ScaledParameters& p, double u0, double v0,
                                        double tau_max) {
  IntegratorOptions o;
  o.tau_max = tau_max;
  return simulate(p, state_before_impact(p, u0, v0), o);
}

}  // namespace whirlbench::test
