// Conversions between the SI world of engines (Scene, Sample, InitialState) and the scaled model
// of core/full_model.hpp. Scales and signs: core/conventions.hpp (lengths by L = R - r, time by
// omegaB, velocities by L omegaB; theta positive in the rolling direction).
#pragma once

#include "whirlbench/core/flight_law.hpp"
#include "whirlbench/core/full_model.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines {

// The disk centre in polar form about the bore centre (SI).
struct PolarKinematics {
  double rho = 0.0;                  // m
  double theta = 0.0;                // rad, in (-pi, pi]
  double radial_velocity = 0.0;      // m/s, positive outward
  double tangential_velocity = 0.0;  // m/s, rho theta_dot, positive in the rolling direction
};
PolarKinematics polar(double x, double y, double vx, double vy);
PolarKinematics polar(const Sample& s);

// Scene -> the integrator's scaled parameters (mu, eta, xi, omega_bar, kappa).
ModelParameters model_parameters(const Scene& scene);
// SI polar state <-> scaled Cartesian state.
ModelState model_state(const Scene& scene, const InitialState& s);
InitialState initial_state(const Scene& scene, const ModelState& s);
// A sample's position and velocity, scaled, for the closed-form free flight.
FreeFlightState free_flight_state(const Scene& scene, const Sample& s);

// The free bending oscillator (no contact) in SI, exact for either sign of t: each Cartesian
// component obeys x'' + 2 xi omegaB x' + omegaB^2 x = 0 (paper eqs 1-2 without contact forces).
InitialState propagate_free_si(const Scene& scene, const InitialState& s, double t);

// The free-flight acceleration of the disk centre at (x, y, vx, vy) (SI, m/s^2).
void free_acceleration(const Scene& scene, double x, double y, double vx, double vy, double& ax,
                       double& ay);

}  // namespace whirlbench::engines
