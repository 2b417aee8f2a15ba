// MuJoCo's contact recipe (`whirlbench recipe --engine mujoco`): solref in MuJoCo's direct form
// and solimp, as engine_impl.cpp builds the scene's wall, for any body pair of effective mass
// M_eff. Both variants take the same numbers; "compensated" is whirlbench's own edit of MuJoCo's
// step (engine_impl.hpp), which a MuJoCo model cannot express.
#include "whirlbench/engines/recipe.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine_impl.hpp"
#include "whirlbench/core/errors.hpp"

namespace whirlbench::engines::mujoco {

namespace {
std::string g(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}
}  // namespace

Recipe MujocoEngine::recipe(const RecipeRequest& request) const {
  Recipe r = begin_recipe(info(), request);
  const double eta = request.damping_ratio;
  const double w = std::sqrt(request.stiffness / request.effective_mass);  // rad/s
  std::string why =
      "the largest h is the contact duration (eq 25 corrected): a longer step begins and ends the "
      "contact inside one step";
  if (request.mapping == ContactMapping::textbook) {
    // MuJoCo's explicit (symplectic Euler) step of x'' = -k x - b x' is stable while
    // h^2 k < 4 - 2 h b (|trace| < 1 + det, det = 1 - h b): with k = w^2, b = 2 eta w that is
    // w h < 2 (sqrt(1 + eta^2) - eta).
    const double stable = 2.0 * (std::sqrt(1.0 + eta * eta) - eta) / w;
    if (stable < r.largest_step) {
      r.largest_step = stable;
      why =
          "MuJoCo's explicit step with the textbook k = K/M, b = c/M is unstable beyond "
          "w h = 2 (sqrt(1 + eta^2) - eta), w = sqrt(K/M_eff); the matched mapping has no such "
          "limit";
    }
  }
  require_resolvable_step(r, request, why);
  const UnitSpringDamper u = unit_spring_damper(request.mapping, request.stiffness, eta,
                                                request.effective_mass, request.time_step);
  r.stiffness_effective = u.stiffness * request.effective_mass;
  r.damping_effective = u.damping * request.effective_mass;
  const double d = kImpedance;
  r.parameters = {
      {"solref[0]", -u.stiffness, "1/s^2",
       "solref=\"" + g(-u.stiffness) + " " + g(-u.damping) +
           "\" on both geoms (or a <pair>, or mjModel::geom_solref): the direct form, -k with "
           "k = K'/M_eff, a stiffness per unit effective mass"},
      {"solref[1]", -u.damping, "1/s", "the same attribute's second value: -b with b = c'/M_eff"},
      {"solimp[0]", d, "-",
       "solimp=\"" + g(d) + " " + g(d) + " " + g(kImpedanceWidth) + " 0.5 2\": dmin = mjMAXIMP"},
      {"solimp[1]", d, "-", "dmax = dmin: a flat impedance (width, midpoint, power unused)"},
      {"friction", std::max(request.friction, mjMINMU), "-",
       "friction=\"mu 0 0\" with condim=\"3\" (condim=\"1\" when mu = 0)"},
      {"margin", 0.0, "m", "margin=\"0\" gap=\"0\" on both geoms"},
  };
  r.notes.push_back(
      "MuJoCo 2.2 reads a negative solref as (-k/dmax^2 stiffness, -b/dmax damping) of the "
      "reference acceleration aref = -B vel - K d pos; with the solve J a = (1 - d) J a0 + d aref "
      "this is exactly x'' = -k x - b x' + (1 - d) g along the normal (engine_impl.hpp). The "
      "effective mass behind it is MuJoCo's diagApprox (body_invweight0): when it differs from "
      "the row's true 1/M_eff, the weight d moves by (1 - d) diagApprox/A, below 1e-4 times "
      "their ratio");
  r.notes.push_back("integrator=\"Euler\" at timestep=\"" + g(request.time_step) +
                    "\": the matched k', b' are for MuJoCo's symplectic Euler step, not "
                    "for its implicit or RK4 integrators; cone=\"elliptic\"; this is not the "
                    "ODE/Bullet matched pair (their step is "
                    "backward Euler, MuJoCo's explicit)");
  r.notes.push_back(
      "friction is not Coulomb's in MuJoCo 2.2: the friction rows take the normal row's b as "
      "their velocity reference, so sticking is gradual (slip decays as exp(-b t))");
  if (r.variant == "compensated") {
    r.notes.push_back(
        "variant compensated: whirlbench adds J a0 to each contact's normal efc_aref between "
        "mj_fwdVelocity and mj_fwdConstraint so the external load acts in full along the normal; "
        "no MuJoCo attribute does this, and without it (variant native) the load acts with the "
        "weight 1 - d = 1e-4");
  }
  return r;
}

}  // namespace whirlbench::engines::mujoco
