// ODE's contact recipe (`whirlbench recipe --engine ode`): the soft_erp / soft_cfm engine_impl.cpp
// hands ODE for the scene's wall, for any body pair of effective mass M_eff. Both variants (step,
// quickstep) take the same numbers; quickstep also needs enough iterations.
#include "whirlbench/engines/recipe.hpp"

#include <string>

#include "engine_impl.hpp"

namespace whirlbench::engines::ode {

Recipe OdeEngine::recipe(const RecipeRequest& request) const {
  Recipe r = begin_recipe(info(), request);
  const ErpCfm ec = erp_cfm_recipe(request, "ODE", r);
  r.parameters = {
      {"soft_erp", ec.erp, "-",
       "dContact::surface.soft_erp, with dContactSoftERP in surface.mode (in the near callback, "
       "for every dContact handed to dJointCreateContact)"},
      {"soft_cfm", ec.cfm, "m/(N s)",
       "dContact::surface.soft_cfm, with dContactSoftCFM in surface.mode; when n contact points "
       "of one body pair are created in a step, n times this value on each (K'/n, c'/n per "
       "point: soft_erp unchanged)"},
      {"mu", request.friction, "-",
       "dContact::surface.mu, with dContactApprox1 in surface.mode (the friction bound mu times "
       "the same step's normal force)"},
  };
  r.notes.push_back(
      "ODE solves J v1 + (soft_cfm / h) lambda = (soft_erp / h) depth per contact row, which with "
      "soft_erp = hK/(hK + c), soft_cfm = 1/(hK + c) is a backward-Euler Kelvin-Voigt step "
      "released at zero force (engines/contact_mapping.hpp)");
  r.notes.push_back(
      "keep dWorldSetContactMaxCorrectingVel at dInfinity (ODE's default) and "
      "dWorldSetContactSurfaceLayer at 0: either changes the depth term; no dContactBounce "
      "(the damping gives the bounce)");
  r.notes.push_back(
      "step with dWorldStep(world, h) or dWorldQuickStep(world, h) at exactly this h: ERP and "
      "CFM are per step");
  if (r.variant == "quickstep") {
    r.notes.push_back(
        "quickstep: dWorldSetQuickStepNumIterations high enough for the contact rows to converge "
        "(the bench measures at 50); fewer iterations leave the spring partly unsolved");
  }
  if (request.mapping == ContactMapping::matched) {
    r.notes.push_back(
        "matched: K', c' make ODE's backward-Euler step reproduce the exact damped oscillation "
        "over each step (soft_erp > 1 and c' < 0 are expected at small eta)");
  }
  return r;
}

}  // namespace whirlbench::engines::ode
