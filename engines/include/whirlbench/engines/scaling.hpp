// Conversions of engine samples (SI) for the observer and the scenarios. The scene's own SI <->
// scaled conversions (Scene::scaled, scaled_state, si_state) and polar() live in core/scene.hpp.
// Scales and signs: core/conventions.hpp (lengths by L = R - r, time by omegaB, velocities by
// L omegaB; theta positive in the rolling direction).
#pragma once

#include "whirlbench/core/flight_law.hpp"
#include "whirlbench/core/full_model.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines {

// A sample's position and velocity, scaled, for the closed-form free flight.
FreeFlightState free_flight_state(const Scene& scene, const Sample& s);

// The free bending oscillator (no contact) in SI, exact for either sign of t: each Cartesian
// component obeys x'' + 2 xi omegaB x' + omegaB^2 x = 0 (paper eqs 1-2 without contact forces).
InitialState propagate_free_si(const Scene& scene, const InitialState& s, double t);

// The free-flight acceleration of the disk centre at (x, y, vx, vy) (SI, m/s^2).
void free_acceleration(const Scene& scene, double x, double y, double vx, double vy, double& ax,
                       double& ay);

}  // namespace whirlbench::engines
