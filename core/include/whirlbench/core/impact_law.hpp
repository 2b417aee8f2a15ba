// The law of impact (paper Section 3 and Appendix A, eqs 6-10 and 25, corrected).
//
// Conventions (core/conventions.hpp): u > 0 is the normal speed (positive both before and after
// the impact, as in the paper's eq 6), v the tangential velocity in the rolling direction, both
// divided by r |omega|; rolling is v = 1 and the slip of the contact point is v - 1.
//
// The impact is that of the rotating disk on a flat plane (the paper's Fig 3): in the normal
// direction the Kelvin-Voigt contact M x'' + c x' + K x = 0, c = 2 eta sqrt(M K) (eq 3), entered
// at zero force with x' = V_n and released when the force K x + c x' returns to zero (not when
// the penetration does: only this rule makes eqs 7-10 consistent). In the tangential direction
// Coulomb friction |F_t| <= mu N opposes the slip (eqs 4-5); once the slip reaches zero on the
// flat plane nothing drives it off again, so the contact sticks to its end. The normal impulse is
// M (1 + X) V_n, hence the tangential impulse is at most q = mu (1 + X) u- (in units of M
// r|omega|).
//
// Corrections to the printed paper:
//   - eq 7, X = exp(-a eta [arctan(2 b eta) + pi]), a = 1/sqrt(1 - eta^2),
//     b = 1/[a (2 eta^2 - 1)], is right only for eta < sqrt(2)/2: at eta = sqrt(2)/2 the
//     arctangent's argument is infinite and above it the "+ pi" picks the wrong branch (the
//     release phase exceeds pi). The branch-free form with atan2 below holds on [0, 1).
//   - eq 25, tau_I = arctan(...) + pi, lacks the factor 1/sqrt(1 - eta^2): the release phase
//     phi is reached at time phi / omega_d, omega_d = sqrt(1 - eta^2) sqrt(K/M).
//   - Section 3 refers to "the impact law, Eq. (4)" where it means eqs 8-10.
#pragma once

#include <string_view>

namespace whirlbench {

// Phase of the damped contact oscillation at release (zero force), in radians, in (pi/2, pi]:
//   phi = atan2(2 eta sqrt(1 - eta^2), 2 eta^2 - 1)   (the bracket of eq 7 / eq 25, branch-free)
// Requires 0 <= eta < 1.
double release_phase(double eta);

// Coefficient of restitution of the Kelvin-Voigt contact released at zero force (eq 7,
// corrected to a branch-free form valid on 0 <= eta < 1):
//   X = exp(-eta phi / sqrt(1 - eta^2)).
// Throws InvalidParameter outside [0, 1) (the overdamped case eta >= 1 is refused).
double restitution_coefficient(double eta);

// Contact duration in units of sqrt(M / K) (eq 25, corrected: the printed form lacks the factor
// 1 / sqrt(1 - eta^2)): tau_I = phi / sqrt(1 - eta^2). Multiply by sqrt(M/K) for seconds.
double contact_duration(double eta);

// Restitution if contact were ended at zero penetration instead: exp(-pi eta / sqrt(1 - eta^2)).
// Used to check that an engine releases at zero force.
double restitution_at_zero_penetration(double eta);

// The printed forms, evaluated literally, kept so that tests can show where they fail: right
// below eta = sqrt(2)/2, wrong above it (the arctangent changes sign, "+ pi" then overshoots the
// release phase by pi); at 2 eta^2 - 1 = 0 exactly, b is infinite and IEEE arithmetic gives
// arctan(+/-inf), again a wrong branch on one side. Eq 25 as printed also lacks 1/sqrt(1-eta^2).
double restitution_coefficient_printed(double eta);  // eq 7 as printed
double contact_duration_printed(double eta);         // eq 25 as printed

enum class ImpactRegime {
  reverse_slip,  // v- < 1 - q: slip throughout, v+ = v- + q (eq 8)
  stick,         // 1 - q <= v- <= 1 + q: the slip reaches zero, v+ = 1 (eq 9; edges included)
  forward_slip,  // v- > 1 + q: slip throughout, v+ = v- - q (eq 10)
};
std::string_view to_string(ImpactRegime regime);

struct ImpactOutcome {
  double u_plus = 0.0;  // normal speed after impact, X u- (eq 7), / (r |omega|)
  double v_plus = 0.0;  // tangential velocity after impact (eqs 8-10), / (r |omega|)
  double q = 0.0;       // mu (1 + X) u-, the half-width of the sticking plateau
  ImpactRegime regime = ImpactRegime::stick;
};

// The impact map (u-, v-) -> (u+, v+) (eqs 7-10 with q = mu (1 + X) u-). On the plateau edges
// v- = 1 -/+ q the slip reaches zero exactly at release; they are classified as stick (both
// formulas give v+ = 1 there). Requires mu >= 0, 0 <= eta < 1, u- >= 0, v- finite; throws
// InvalidParameter otherwise.
ImpactOutcome apply_impact_law(double mu, double eta, double u_minus, double v_minus);

// As above with the restitution X already known (hot loops compute X once). X in [0, 1].
ImpactOutcome apply_impact_law_with_restitution(double mu, double X, double u_minus,
                                                double v_minus);

}  // namespace whirlbench
