// Handing the Kelvin-Voigt wall (K, c) to an engine that solves, per contact row,
//   J v1 + (CFM / h) f = (ERP / h) delta0,  f >= 0           (ODE and Bullet alike)
// Engine-neutral: both adapters use these, so the two engines see the same numbers.
#pragma once

#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines {

struct SpringDamper {
  double stiffness = 0.0;  // K or K' (N/m)
  double damping = 0.0;    // c or c' (N s/m); c' may be negative for the matched mapping
};

struct ErpCfm {
  double erp = 0.0;  // dimensionless; may exceed 1 for the matched mapping
  double cfm = 0.0;  // m / N (per unit force, before any engine-specific scaling)
};

// textbook: (K, c) unchanged. matched: with w = sqrt(K/Meff), wd = w sqrt(1 - eta^2),
// e = exp(eta w h), cs = cos(wd h):  K' = Meff/h^2 (e^2 - 2 e cs + 1),  c' = 2 Meff/h (e cs - 1).
// The matched mapping is undefined at eta = 0; its eta -> 0 limit is used there.
SpringDamper effective_spring_damper(ContactMapping mapping, double stiffness, double eta,
                                     double effective_mass, double time_step);

// ERP = h K / (h K + c), CFM = 1 / (h K + c).
ErpCfm erp_cfm(const SpringDamper& sd, double time_step);

}  // namespace whirlbench::engines
