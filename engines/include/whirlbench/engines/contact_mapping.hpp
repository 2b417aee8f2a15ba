// Handing the Kelvin-Voigt wall (K, c) to an engine that solves, per contact row,
//   J v1 + CFM F = (ERP / h) delta0,  F >= 0                  (ODE and Bullet alike)
// with v1 the end-of-step velocity, delta0 the penetration at the start of the step and F the
// contact force (N). With ERP = h K / (h K + c) and CFM = 1 / (h K + c) this is exactly
//   F = K (delta0 + h vn1) + c vn1,   vn1 = -J v1 the penetration rate at the end of the step,
// i.e. a backward-Euler Kelvin-Voigt step (paper eq 3), released when F would be negative.
// Engine-neutral: both adapters use these, so the two engines see the same numbers.
#pragma once

#include <map>
#include <string>

#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines {

struct SpringDamper {
  double stiffness = 0.0;  // K or K' (N/m)
  double damping = 0.0;    // c or c' (N s/m); c' may be negative for the matched mapping
};

// settings_used()'s entries for the effective spring-damper an adapter hands its engine:
// "contact_stiffness_effective" (K', N/m) and "contact_damping_effective" (c', N s/m), exact.
void add_spring_damper_settings(std::map<std::string, std::string>& settings_used,
                                const SpringDamper& sd);

struct ErpCfm {
  double erp = 0.0;  // dimensionless; may exceed 1 for the matched mapping
  double cfm = 0.0;  // (m/s) / N: velocity error per unit force, before any engine's own scaling
                     // (ODE and Bullet multiply it by 1/h internally for their impulse rows)
};

// textbook: (K, c) unchanged, c = 2 eta sqrt(Meff K).
// matched (discretisation-matched, ENGINE-NOTES): with w = sqrt(K/Meff), wd = w sqrt(1 - eta^2),
// e = exp(eta w h), cs = cos(wd h):  K' = Meff/h^2 (e^2 - 2 e cs + 1),  c' = 2 Meff/h (e cs - 1),
// so that the backward-Euler step with (K', c') has the exact eigenvalues exp((-eta w +- i wd) h)
// of the continuous oscillator. Then h K' + c' = Meff (e^2 - 1) / h.
// At eta = 0 the limit exists and is used: K' = 2 Meff (1 - cos(w h)) / h^2, c' = -h K' (an
// explicit spring: the force no longer depends on the end-of-step velocity).
// Throws InvalidParameter for non-finite or non-positive K, Meff, h, or eta outside [0, 1).
SpringDamper effective_spring_damper(ContactMapping mapping, double stiffness, double eta,
                                     double effective_mass, double time_step);

// ERP = h K / (h K + c), CFM = 1 / (h K + c).
// Throws InvalidParameter when h K + c <= 0: a soft constraint cannot express it. This is the
// matched mapping at eta = 0, where CFM = h / (Meff (e^2 - 1)) is infinite (e = 1): the matched
// one-step map is then an explicit spring, which has no ERP/CFM form; use eta > 0.
ErpCfm erp_cfm(const SpringDamper& sd, double time_step);

// Contact stiffness and damping per unit effective mass, for an engine whose explicit
// (symplectic Euler) step takes an acceleration-level spring-damper a = -k depth - b rate
// (MuJoCo's solref (-k, -b)).
struct UnitSpringDamper {
  double stiffness = 0.0;  // k (1/s^2)
  double damping = 0.0;    // b (1/s)
};
// textbook: k = K/Meff, b = 2 eta sqrt(K/Meff) (paper eq 3). matched to the symplectic Euler
// step: with w = sqrt(K/Meff), wd = w sqrt(1 - eta^2), q = exp(-eta w h), the step's det
// 1 - h b = q^2 and trace 2 - h b - h^2 k = 2 q cos(wd h), so that its eigenvalues are the
// continuous oscillator's exp((-eta w +- i wd) h). Throws InvalidParameter for non-finite or
// non-positive K, Meff, h, or eta outside [0, 1).
UnitSpringDamper unit_spring_damper(ContactMapping mapping, double stiffness, double eta,
                                    double effective_mass, double time_step);

}  // namespace whirlbench::engines
