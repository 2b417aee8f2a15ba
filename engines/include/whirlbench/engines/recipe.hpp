// Contact recipes (`whirlbench recipe`): the engine-neutral parts every plugin's
// Engine::recipe() shares, and the bench's measurement of a recipe through the interface.
//
// A recipe answers: which native parameters make this engine's contact a Kelvin-Voigt wall of
// stiffness K (N/m) and damping ratio eta for a contact of effective mass M_eff (kg) stepped at
// h (s)? The effective mass is the user's: for two bodies, 1/M_eff = 1/m1 + 1/m2 along the
// contact normal (plus the rotational terms (r x n)^T I^-1 (r x n) of each body when the normal
// misses its centre of mass); against a static wall, M_eff is the moving body's mass.
#pragma once

#include <string>
#include <vector>

#include "whirlbench/engines/contact_mapping.hpp"
#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines {

// Throws InvalidParameter naming the field, its value and range: stiffness (0, inf) N/m,
// damping_ratio [0, 1), effective_mass (0, inf) kg, time_step (0, inf) s, friction [0, inf).
void validate(const RecipeRequest& request);

// T = pi sqrt(M_eff / K) (s), the project's contact time scale (h is quoted as h/T).
double contact_time_scale(const RecipeRequest& request);
// The Kelvin-Voigt contact duration, released at zero force (eq 25 corrected), in s.
double contact_duration(const RecipeRequest& request);

// A recipe with the engine-neutral fields filled: engine, variant, mapping, contact law, the
// targets X(eta) (eq 7 corrected) and the classic exp(-pi eta / sqrt(1 - eta^2)), the contact
// duration and its steps, largest_step = the contact duration (a contact shorter than one step
// begins and ends inside it: no step map resolves it), and the effective-mass note. Validates the
// request and the variant (EngineInfo::variant). The plugin adds its parameters and notes.
Recipe begin_recipe(const EngineInfo& info, const RecipeRequest& request);

// Fills what begin_recipe fills and a plugin's Engine::recipe left out, from the engine's own
// capabilities and the request (the bench calls it on every recipe, so a plugin that builds its
// Recipe by hand is reported like one that starts from begin_recipe): engine and variant names
// when empty; contact law and mapping_applies from the variant's capabilities (a rigid contact,
// an exact integrator or the engine's own defaults: the mapping does not apply); X(eta), the
// classic restitution, the contact duration and its steps; largest_step (the contact duration
// where the mapping applies, else no limit) and K', c' (K and c) when left at 0; the
// effective-mass note when absent. Idempotent on a recipe from begin_recipe.
void complete_recipe(const EngineInfo& info, const RecipeRequest& request, Recipe& recipe);

// Throws InvalidParameter("time_step", h, ...) when h >= recipe.largest_step, the message naming
// the largest usable h and why (`why`: the limit's reason in words).
void require_resolvable_step(const Recipe& recipe, const RecipeRequest& request,
                             const std::string& why);

// The wall of an ERP/CFM engine (ODE's soft_erp / soft_cfm, Bullet's per-contact ERP and CFM or
// setContactStiffnessAndDamping): the request's K', c' under its mapping (contact_mapping.hpp),
// written into the recipe's stiffness_effective and damping_effective, and their ERP and CFM.
// Throws InvalidParameter("damping_ratio") where (K', c') has no ERP/CFM form (the matched
// mapping at eta = 0), the range naming `engine` (e.g. "ODE"), and ("time_step") from
// require_resolvable_step where h is at or beyond the contact duration.
ErpCfm erp_cfm_recipe(const RecipeRequest& request, const std::string& engine, Recipe& recipe);

// The effective-mass note every recipe carries.
std::string effective_mass_note();

// For rigid (impulsive) engines: the notes explaining that the restitution coefficient to hand
// the engine is X(eta) of eq 7 (corrected), not the classic exp(-pi eta / sqrt(1 - eta^2)),
// because a Kelvin-Voigt contact lets go when its force returns to zero, before the penetration
// does; both numbers are given. Rigid plugins append these to their recipe's notes.
std::vector<std::string> rigid_restitution_notes(double eta);

// What the bench measures for a recipe, through the Engine interface only: the bench's
// restitution scenario (a normal impact on the bore wall, u- = 0.5 r|omega|, 8 contact-onset
// phases within a step, kappa = K/(M omegaB^2) = 1e4 so the bending load is a small perturbation)
// at the request's K, eta, M_eff (the disk's mass) and h, against the exact integrator of the same
// scene; with mu > 0 also the sticking scenario's oblique impact at v- = 1 - q/2 (inside the
// sticking plateau, q = mu (1 + X) u-), where the exact answer sticks. `search_usable_step`: also
// the largest step of the bench's grid h/T in {0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1}
// up to which the restitution error stays within kRecipeUsableError.
// Throws what the engine's reset throws (InvalidParameter, UnsupportedFeature).
RecipeMeasurement measure_recipe(Engine& engine, const RecipeRequest& request,
                                 bool search_usable_step);

// 10 %: the bench's usable-step level (restitution experiment): a 10 % error in X moves the number
// of impacts before contact, ln(u_min/u0)/ln X, by about 10 %/|ln X|.
inline constexpr double kRecipeUsableError = 0.10;
// 2 % of q: the sticking experiment's band for calling an impact a stick (|v+ - 1| <= 0.02 q).
inline constexpr double kRecipeStickBand = 0.02;

}  // namespace whirlbench::engines
