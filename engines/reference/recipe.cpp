// The reference engine's contact recipe: the Kelvin-Voigt law itself. The exact integrator takes K
// and the damping ratio eta directly (Scene::contact_stiffness, Scene::contact_damping) and
// integrates the contact exactly between samples, so neither the step nor a mapping enters.
#include "whirlbench/engines/recipe.hpp"

#include <cmath>

#include "engine_impl.hpp"

namespace whirlbench::engines::reference {

Recipe ReferenceEngine::recipe(const RecipeRequest& request) const {
  Recipe r = begin_recipe(info(), request);
  const double c =
      2.0 * request.damping_ratio * std::sqrt(request.effective_mass * request.stiffness);
  r.parameters = {
      {"contact_stiffness", request.stiffness, "N/m", "Scene::contact_stiffness (K)"},
      {"contact_damping", request.damping_ratio, "-",
       "Scene::contact_damping (eta; the integrator forms c = 2 eta sqrt(M K), paper eq 3)"},
      {"contact_damping_coefficient", c, "N s/m", "c = 2 eta sqrt(M_eff K): the law's damping"},
      {"friction", request.friction, "-", "Scene::friction (mu, eqs 4-5)"},
  };
  r.notes.push_back(
      "the Kelvin-Voigt law F = K x + c x', released when F returns to zero (eq 3): integrated "
      "exactly between samples, so h only sets the sampling and the mapping does not apply");
  return r;
}

}  // namespace whirlbench::engines::reference
