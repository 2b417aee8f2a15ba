// Bullet's contact recipe (`whirlbench recipe --engine bullet`): the numbers engine_impl.cpp hands
// Bullet for the scene's wall, for any body pair of effective mass M_eff. Variant
// "sequential_impulse": the contact-mapping's (K', c') through setContactStiffnessAndDamping, or
// the same wall as per-contact ERP/CFM; variant "shipped": Bullet's rigid defaults, handed only
// the restitution X(eta) and the friction.
#include "whirlbench/engines/recipe.hpp"

#include <cmath>
#include <string>

#include "engine_impl.hpp"

namespace whirlbench::engines::bullet {

Recipe BulletEngine::recipe(const RecipeRequest& request) const {
  Recipe r = begin_recipe(info(), request);
  const double mu = request.friction;
  if (r.variant == kShippedVariant) {
    // Bullet's defaults: no contact spring, the solver's ERP2 and global CFM, split impulse and
    // speculative contacts on. Only restitution and friction carry the wall.
    r.parameters = {
        {"restitution", r.restitution_target, "-",
         "btCollisionObject::setRestitution on one body, 1 on the other (combined by product)"},
        {"friction", mu, "-",
         "btCollisionObject::setFriction on one body, 1 on the other (combined by product)"},
    };
    r.notes.push_back(
        "variant shipped: Bullet as its users get it, a rigid contact (no stiffness or damping "
        "set; btContactSolverInfo m_erp2, m_globalCfm, split impulse and speculative contacts at "
        "Bullet's defaults). K and h do not enter: the contact lasts one step whatever K is");
    for (const std::string& note : rigid_restitution_notes(request.damping_ratio)) {
      r.notes.push_back(note);
    }
    r.notes.push_back(
        "Bullet's threshold is btContactSolverInfo::m_restitutionVelocityThreshold, 0.2 m/s by "
        "default: the bench measures this variant at Bullet's defaults, so at the impact of "
        "docs/recipes.md's rows of K 1e4 (u- = 0.1 m/s) the restitution is dropped and the bounce "
        "left is m_erp2's push-out alone, 0.1 u- (-86.6 % at eta 0.1)");
    r.notes.push_back(
        "btContactSolverInfo::m_erp2 (0.2 by default) pushes the impact step's penetration d out "
        "at m_erp2 d/h in the velocity itself (split impulse takes only penetrations deeper than "
        "m_splitImpulsePenetrationThreshold, -0.04 m): about 0.1 u- on top of X u- for an onset "
        "uniform within the step (+13.4 % at eta 0.1 above the threshold, the rows of K 1e6)");
    r.notes.push_back(
        "speculative rows (the default contact processing threshold) stop a body at the surface "
        "before it touches: on a sphere and a plane the bounce is lost altogether");
    r.notes.push_back(
        "for X(eta) from Bullet's rigid contact set m_restitutionVelocityThreshold = 0, m_erp2 = 0 "
        "(a penetration is then never corrected) and setContactProcessingThreshold(0) on both "
        "bodies: the flat-wall test (engines/bullet/recipe_test.cpp) measures X to 1e-9 then");
    return r;
  }
  const ErpCfm ec = erp_cfm_recipe(request, "Bullet", r);
  r.parameters = {
      {"contact_stiffness", r.stiffness_effective, "N/m",
       "btCollisionObject::setContactStiffnessAndDamping(stiffness, damping) on one body (form "
       "A); the other body setContactStiffnessAndDamping(BT_LARGE_FLOAT, 0)"},
      {"contact_damping", r.damping_effective, "N s/m",
       "the damping argument of setContactStiffnessAndDamping (form A)"},
      {"contact_erp", ec.erp, "-",
       "btManifoldPoint::m_contactERP with m_contactPointFlags |= BT_CONTACT_FLAG_HAS_CONTACT_ERP, "
       "set in a contact callback (form B, instead of form A)"},
      {"contact_cfm", ec.cfm, "m/(N s)",
       "btManifoldPoint::m_contactCFM with BT_CONTACT_FLAG_HAS_CONTACT_CFM (form B; Bullet "
       "multiplies it by 1/h itself)"},
      {"friction", mu, "-",
       "btCollisionObject::setFriction on one body, 1 on the other (combined by product)"},
      {"restitution", 0.0, "-",
       "btCollisionObject::setRestitution on both bodies: the damping gives the bounce"},
      {"contact_processing_threshold", 0.0, "m",
       "btCollisionObject::setContactProcessingThreshold on both bodies: no speculative rows"},
  };
  r.notes.push_back(
      "form A and form B are the same wall: Bullet turns (K, c) into ERP = hK/(hK + c), CFM = "
      "1/(hK + c) per point (btSequentialImpulseConstraintSolver::setupContactConstraint); "
      "stiffness combines in series and damping adds over the two bodies, and a body that never "
      "called setContactStiffnessAndDamping adds c = 0.1 N s/m, hence (BT_LARGE_FLOAT, 0) on the "
      "other body");
  r.notes.push_back(
      "set btContactSolverInfo::m_splitImpulse = false (world->getSolverInfo()): with split "
      "impulse the position error of a penetration deeper than "
      "m_splitImpulsePenetrationThreshold (-0.04 m by default) goes to a separate position solve "
      "and the spring term is lost for it");
  r.notes.push_back(
      "step with stepSimulation(h, 0, h) (exactly one internal step of h): the recipe is for h; "
      "Bullet's default fixed substep 1/60 s would use another h");
  r.notes.push_back(
      "when n points of one manifold share the contact, give each K'/n and c'/n (form B: ERP "
      "unchanged, CFM times n) for the wall of one (K', c'); the bench's faceted-bore trials did "
      "better without the share (engines info)");
  if (request.mapping == ContactMapping::matched) {
    r.notes.push_back(
        "matched: K', c' make Bullet's backward-Euler step reproduce the exact damped "
        "oscillation over each step (c' < 0 is expected at small eta; ERP > 1 likewise)");
  }
  return r;
}

}  // namespace whirlbench::engines::bullet
