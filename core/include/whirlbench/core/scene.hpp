// The disk-in-bore scene: a plain struct in SI units with its dimensionless groups.
// Conventions (scales, signs, the contact point): core/conventions.hpp.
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

// Dimensionless description of a scene (the paper's groups). Lengths by L = R - r, time by
// omegaB, so a scaled scene maps onto many SI scenes; Scene::from_scaled picks one.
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
  ScaledParameters scaled() const;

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
