// whirlbench conventions, shared by every part of the project.
//
// The model (paper eqs 1-5): a rigid disk of radius r (m) and mass M (kg) spinning at a constant
// rate omega (rad/s) inside a circular bore of radius R (m). A bending mode of frequency omegaB
// (rad/s) and damping ratio xi pulls the disk centre back to the bore centre; the wall is a
// Kelvin-Voigt contact of stiffness K (N/m) and damping c = 2 eta sqrt(M K) (N s/m) with Coulomb
// friction mu, sliding or sticking.
//
// Units and scales (paper Section 4, corrected as in the notes on the paper):
//   - SI everywhere in Scene and in engine observations.
//   - Scaled lengths divide by L = R - r (the radial gap); scaled time is tau = omegaB t;
//     velocities divide by L omegaB; forces by M omegaB^2 L (not K L: eq 16 requires this scale).
//   - kappa = K / (M omegaB^2) is the scaled contact stiffness.
//   - omega < 0 (the disk spins clockwise), so omega_bar = r |omega| / (L omegaB) > 0.
//     The rolling direction is +theta (counter-clockwise in the bore frame used here, which is the
//     paper's frame mirrored so that the case Omega > 0, omega < 0 of Section 4 reads positive).
//   - Impact variables: u = V_n / (r |omega|) > 0 is the normal speed (always positive, as in the
//     paper's eq 6), v = V_theta / (r |omega|) the tangential velocity, positive in the rolling
//     direction. In scaled units the normal speed is u omega_bar and the tangential velocity is
//     v omega_bar. Rolling is v = 1; the slip of the contact point is v - 1.
//   - The contact point is on the disk's surface, at distance r from its centre: the slip velocity
//     is rho theta_dot - r |omega| (SI), rho_bar theta' - omega_bar (scaled), and rolling means it
//     is zero. With this convention the finite-stiffness precession threshold moves from eq 20 by
//     O(1/kappa) (core/precession.hpp, rolling_threshold_finite_stiffness).
//   - Contact lasts while the Kelvin-Voigt force is compressive: it ends when the force returns to
//     zero, not when the penetration does. Only with this rule are eqs 7-10 consistent.
//   - Forces: F_rho is positive outward (a wall force is negative), F_theta positive in the
//     rolling direction. N = -F_rho >= 0 is the normal force's magnitude.
#pragma once

namespace whirlbench {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace whirlbench
