// The law of impact (paper Section 3 and Appendix A, eqs 6-10 and 25, corrected).
// Conventions: core/conventions.hpp. u > 0 normal speed, v tangential velocity in the rolling
// direction, both divided by r |omega|; rolling is v = 1.
#pragma once

#include <string_view>

namespace whirlbench {

// Coefficient of restitution of the Kelvin-Voigt contact released at zero force (eq 7).
// Eq 7's "arctan + pi" branch holds only for eta < sqrt(2)/2; this is the branch-free form
//   X = exp(-eta phi / sqrt(1 - eta^2)),  phi = atan2(2 eta sqrt(1 - eta^2), 2 eta^2 - 1),
// valid on 0 <= eta < 1. Throws InvalidParameter outside [0, 1) (the overdamped case is refused).
double restitution_coefficient(double eta);

// Contact duration in units of sqrt(M / K) (eq 25, corrected: the printed form lacks the factor
// 1 / sqrt(1 - eta^2)): tau_I = phi / sqrt(1 - eta^2), with phi as above.
double contact_duration(double eta);

// Restitution if contact were ended at zero penetration instead: exp(-pi eta / sqrt(1 - eta^2)).
// Used to check that an engine releases at zero force.
double restitution_at_zero_penetration(double eta);

enum class ImpactRegime {
  reverse_slip,  // v- < 1 - q: slip throughout, v+ = v- + q (eq 8)
  stick,         // 1 - q <= v- <= 1 + q: the slip reaches zero, v+ = 1 (eq 9)
  forward_slip,  // v- > 1 + q: slip throughout, v+ = v- - q (eq 10)
};
std::string_view to_string(ImpactRegime regime);

struct ImpactOutcome {
  double u_plus = 0.0;  // normal speed after impact, X u- (eq 7)
  double v_plus = 0.0;  // tangential velocity after impact (eqs 8-10)
  double q = 0.0;       // mu (1 + X) u-, the half-width of the sticking plateau
  ImpactRegime regime = ImpactRegime::stick;
};

// The tangential impact map (u-, v-) -> (u+, v+) (eqs 7-10; the paper's Section 3 cites "eq 4" for
// it, meaning eqs 8-10). Requires mu >= 0, eta in [0, 1), u- >= 0, all finite.
ImpactOutcome apply_impact_law(double mu, double eta, double u_minus, double v_minus);

}  // namespace whirlbench
