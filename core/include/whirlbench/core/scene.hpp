// The disk-in-bore scene: a plain struct in SI units with its dimensionless groups, and the one
// place where SI and scaled quantities are converted into each other (Scene::scaled,
// Scene::from_scaled, Scene::scaled_state, Scene::si_state). Conventions (scales, signs, the
// contact point): core/conventions.hpp.
#pragma once

#include <string>

#include "whirlbench/core/conventions.hpp"

namespace whirlbench {

// The disk centre's initial state, polar coordinates about the bore centre (SI).
struct InitialState {
  double rho = 0.0;        // m, distance of the disk centre from the bore centre
  double theta = 0.0;      // rad, azimuth (positive in the rolling direction)
  double rho_dot = 0.0;    // m/s, positive outward
  double theta_dot = 0.0;  // rad/s, positive in the rolling direction
};

// Scaled state of the disk centre (Cartesian, bore frame): x + i y = rho e^{i theta} / (R - r),
// velocities divided by (R - r) omegaB. The state of the exact integrator (core/full_model.hpp).
struct ModelState {
  double x = 0.0, y = 0.0;    // position / (R - r)
  double vx = 0.0, vy = 0.0;  // velocity / ((R - r) omegaB)
};

// A point's position and velocity in polar form about the bore centre, in the units of its
// Cartesian input (SI in, SI out).
struct PolarKinematics {
  double rho = 0.0;                  // distance from the bore centre
  double theta = 0.0;                // rad, in (-pi, pi]
  double radial_velocity = 0.0;      // positive outward
  double tangential_velocity = 0.0;  // rho theta_dot, positive in the rolling direction
};
PolarKinematics polar(double x, double y, double vx, double vy);
// The InitialState of a disk centre at (x, y) (m) moving at (vx, vy) (m/s); theta_dot is 0 at the
// bore centre.
InitialState initial_state_at(double x, double y, double vx, double vy);

// A planar force (N) in the bore frame.
struct PlanarForce {
  double x = 0.0, y = 0.0;
};

// Dimensionless description of a scene (the paper's groups). Lengths by L = R - r, time by
// omegaB, so a scaled scene maps onto many SI scenes; Scene::from_scaled picks one. The exact
// integrator (core/full_model.hpp) reads mu, eta, xi, omega_bar and kappa; radius_ratio only
// matters to engines (their disk has a size).
struct ScaledParameters {
  double mu = 0.2;            // Coulomb friction coefficient (eqs 4-5)
  double eta = 0.1;           // contact damping ratio, c = 2 eta sqrt(M K) (eq 3), in [0, 1)
  double xi = 0.1;            // bending-mode damping ratio (eqs 1-2), in [0, 1)
  double omega_bar = 2.0;     // r |omega| / ((R - r) omegaB), > 0 (Section 4)
  double kappa = 1.0e4;       // K / (M omegaB^2), scaled contact stiffness
  double radius_ratio = 5.0;  // r / (R - r): not given by the paper; engines need it
};

// SI reference values used to turn a ScaledParameters into a Scene. The defaults are the project's
// documented SI scene: engines are not scale-free (Bullet's margins and thresholds are in metres).
struct SiReference {
  double mass = 1.0;                // M (kg)
  double gap = 0.1;                 // R - r (m)
  double bending_frequency = 10.0;  // omegaB (rad/s)
};

struct Scene {
  double mass = 1.0;                 // M (kg)
  double disk_radius = 0.5;          // r (m)
  double bore_radius = 0.6;          // R (m), > r
  double contact_stiffness = 1.0e6;  // K (N/m)
  double contact_damping = 0.1;      // eta, dimensionless damping ratio in [0, 1)
  double friction = 0.2;             // mu, dimensionless, >= 0
  double spin = -4.0;                // omega (rad/s), constant; negative by convention
  double bending_frequency = 10.0;   // omegaB (rad/s), > 0
  double bending_damping = 0.1;      // xi, dimensionless damping ratio in [0, 1)
  InitialState initial{};            // SI initial state of the disk centre

  // Dimensionless groups.
  double gap() const { return bore_radius - disk_radius; }  // L = R - r (m)
  double omega_bar() const;                                 // r |omega| / (L omegaB)
  double kappa() const;                                     // K / (M omegaB^2)
  double alpha() const;                        // xi / mu (Section 4); infinite when mu = 0
  double beta() const;                         // sqrt(1 + alpha^2)
  double radius_ratio() const;                 // r / L
  double contact_damping_coefficient() const;  // c = 2 eta sqrt(M K) (N s/m)
  double contact_time_scale() const;           // T = pi sqrt(M / K) (s)
  // The Kelvin-Voigt contact's duration tau_I(eta) sqrt(M / K) (s), eq 25 corrected
  // (core/impact_law.hpp contact_duration).
  double contact_duration() const;
  // The bending mode's restoring and damping force on the disk centre at SI position (x, y) (m)
  // and velocity (vx, vy) (m/s): -M omegaB^2 p - 2 xi omegaB M v (N), paper eqs 1-2 in
  // Cartesian form.
  PlanarForce bending_force(double x, double y, double vx, double vy) const;

  // SI <-> scaled.
  ScaledParameters scaled() const;                       // mu, eta, xi, omega_bar, kappa, r / L
  ModelState scaled_state(const InitialState& s) const;  // SI polar -> scaled Cartesian
  ModelState scaled_initial_state() const { return scaled_state(initial); }
  InitialState si_state(const ModelState& m) const;  // scaled Cartesian -> SI polar

  // A scene from scaled quantities and an SI reference (default: the documented SI scene).
  // The spin is negative (conventions); the initial state is left at rest at the centre.
  static Scene from_scaled(const ScaledParameters& p, const SiReference& si = {});
};

// Throws InvalidParameter naming the field, its value and the valid range: NaN and infinities,
// r >= R, non-positive mass, radii, stiffness or bending frequency, eta or xi outside [0, 1),
// spin >= 0 (omega < 0 is the convention; mirror a counter-clockwise scene),
// mu < 0, omega = 0, an initial state that is not finite or lies outside the bore's reach.
void validate(const Scene& scene);
void validate(const ScaledParameters& p);

}  // namespace whirlbench
