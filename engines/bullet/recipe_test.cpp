// Purpose: Bullet's contact recipe works outside the disk-in-bore scene. A sphere (no rotation)
// meets a static plane in Bullet's own scene built here; the recipe BulletEngine::recipe returns
// is applied as a Bullet user would (setContactStiffnessAndDamping, friction, split impulse off),
// and the restitution and the tangential result are measured (recipe_check.hpp) against the flat
// wall's exact answers: X(eta) (eq 7 corrected) and Coulomb's v_t+ = max(0, v_t- - mu (1 + X)
// v_n-).
#include "whirlbench/engines/recipe.hpp"

#include <btBulletCollisionCommon.h>
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "engine_impl.hpp"
#include "whirlbench/engines/recipe_check.hpp"

namespace whirlbench::engines::bullet {
namespace {

// How the recipe is handed to Bullet: form A (setContactStiffnessAndDamping), form B (per-contact
// ERP/CFM in a contact-added callback), or the shipped variant's (restitution and friction only,
// everything else at Bullet's defaults).
enum class Form { stiffness_damping, contact_erp_cfm, shipped };

// Form B: Bullet calls gContactAddedCallback for every point its narrow phase adds or refreshes
// in a pair where one body has CF_CUSTOM_MATERIAL_CALLBACK, before the solver reads the point.
double g_contact_erp = 0.0, g_contact_cfm = 0.0;
bool contact_erp_cfm(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                     const btCollisionObjectWrapper*, int, int) {
  cp.m_contactERP = static_cast<btScalar>(g_contact_erp);
  cp.m_contactCFM = static_cast<btScalar>(g_contact_cfm);
  cp.m_contactPointFlags |= BT_CONTACT_FLAG_HAS_CONTACT_ERP | BT_CONTACT_FLAG_HAS_CONTACT_CFM;
  return true;
}

// A sphere of radius 0.1 m and the request's mass above the plane y = 0, moving in the x-y plane.
class WallScene {
 public:
  WallScene(const Recipe& recipe, const RecipeRequest& q, Form form = Form::stiffness_damping)
      : recipe_(recipe), q_(q), form_(form) {}
  // Bullet's btContactSolverInfo, to change one default in the shipped form.
  std::function<void(btContactSolverInfo&)> solver_info_edit;
  bool speculative = true;  // shipped form: Bullet's default contact processing threshold

  void reset(double gap0, double vn, double vt) {
    bullet_.world.reset();
    sphere_.reset();
    plane_.reset();
    build_dynamics_world(bullet_);
    if (form_ != Form::shipped) bullet_.world->getSolverInfo().m_splitImpulse = false;  // the note
    if (solver_info_edit) solver_info_edit(bullet_.world->getSolverInfo());
    plane_shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0, 1, 0), 0);
    sphere_shape_ = std::make_unique<btSphereShape>(kRadius);
    btRigidBody::btRigidBodyConstructionInfo pc(0, nullptr, plane_shape_.get());
    plane_ = std::make_unique<btRigidBody>(pc);
    btTransform start;
    start.setIdentity();
    start.setOrigin(btVector3(0, kRadius + gap0, 0));
    // Local inertia 0: Bullet reads it as infinite, so the sphere slides without rolling.
    btRigidBody::btRigidBodyConstructionInfo sc(q_.effective_mass, nullptr, sphere_shape_.get());
    sc.m_startWorldTransform = start;
    sphere_ = std::make_unique<btRigidBody>(sc);
    sphere_->setActivationState(DISABLE_DEACTIVATION);
    sphere_->setAngularFactor(btVector3(0, 0, 0));
    sphere_->setLinearVelocity(btVector3(vt, -vn, 0));
    // The recipe, as its "where" says.
    sphere_->setFriction(recipe_parameter(recipe_, "friction"));
    plane_->setFriction(1);
    if (form_ == Form::shipped) {
      sphere_->setRestitution(recipe_parameter(recipe_, "restitution"));
      plane_->setRestitution(1);
      if (!speculative) {
        sphere_->setContactProcessingThreshold(0);
        plane_->setContactProcessingThreshold(0);
      }
    } else {
      if (form_ == Form::stiffness_damping) {
        sphere_->setContactStiffnessAndDamping(recipe_parameter(recipe_, "contact_stiffness"),
                                               recipe_parameter(recipe_, "contact_damping"));
        plane_->setContactStiffnessAndDamping(BT_LARGE_FLOAT, 0);
      } else {
        g_contact_erp = recipe_parameter(recipe_, "contact_erp");
        g_contact_cfm = recipe_parameter(recipe_, "contact_cfm");
        gContactAddedCallback = contact_erp_cfm;
        sphere_->setCollisionFlags(sphere_->getCollisionFlags() |
                                   btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
      }
      sphere_->setRestitution(recipe_parameter(recipe_, "restitution"));
      plane_->setRestitution(0);
      const double threshold = recipe_parameter(recipe_, "contact_processing_threshold");
      sphere_->setContactProcessingThreshold(threshold);
      plane_->setContactProcessingThreshold(threshold);
    }
    bullet_.world->addRigidBody(plane_.get());
    bullet_.world->addRigidBody(sphere_.get());
  }

  WallState step() {
    bullet_.world->stepSimulation(q_.time_step, 0, q_.time_step);
    WallState s;
    const btVector3& v = sphere_->getLinearVelocity();
    s.normal_velocity = v.y();
    s.tangential_velocity = v.x();
    for (int i = 0; i < bullet_.dispatcher->getNumManifolds(); ++i) {
      const btPersistentManifold* m = bullet_.dispatcher->getManifoldByIndexInternal(i);
      for (int j = 0; j < m->getNumContacts(); ++j) {
        if (m->getContactPoint(j).getAppliedImpulse() > 0) s.in_contact = true;
      }
    }
    return s;
  }

 private:
  static constexpr double kRadius = 0.1;  // m
  Recipe recipe_;
  RecipeRequest q_;
  Form form_;
  std::unique_ptr<btStaticPlaneShape> plane_shape_;
  std::unique_ptr<btSphereShape> sphere_shape_;
  std::unique_ptr<btRigidBody> plane_, sphere_;
  DynamicsWorld bullet_;  // declared last: its world goes first, before the bodies it holds
};

RecipeRequest request(double steps_per_T, ContactMapping mapping, double mu,
                      const std::string& variant = "") {
  RecipeRequest q = flat_wall_request(steps_per_T, 0.1, mu);
  q.mapping = mapping;
  q.variant = variant;
  return q;
}

WallDropResult drop(const RecipeRequest& q, double vn, double vt,
                    Form form = Form::stiffness_damping,
                    const std::function<void(btContactSolverInfo&)>& edit = {},
                    bool speculative = true) {
  WallScene scene(BulletEngine().recipe(q), q, form);
  scene.solver_info_edit = edit;
  scene.speculative = speculative;
  const WallDropResult r = measure_wall_drop(scene, q, vn, vt);
  gContactAddedCallback = nullptr;
  return r;
}

class BulletRecipe : public ::testing::TestWithParam<double> {};

// The matched recipe's flat-wall restitution error is within the error the bench reports for
// Bullet at that h (measure_recipe, the bore scenario) plus kSceneSpread.
// kSceneSpread = 5e-4: about 15 times the flat wall's own error, which onset phases and release on
// the step grid leave (measured with this suite at eta 0.1, M_eff 1 kg: |error| 3.3e-5 at T/20 and
// 9e-6 at T/50 for Bullet and ODE, 2.8e-5 and 4e-6 for MuJoCo), so that a recipe off by a tenth of
// a percent in K' or c' fails where the bench's own error is small.
constexpr double kSceneSpread = 5.0e-4;
TEST_P(BulletRecipe, MatchedRestitutionWithinTheBenchError) {
  const double n = GetParam();
  BulletEngine engine;
  const MatchedRecipeCheck c = check_matched_recipe(
      engine, request(n, ContactMapping::matched, 0.0), request(n, ContactMapping::textbook, 0.0),
      [](const RecipeRequest& q) { return drop(q, 0.5, 0.0); });
  ASSERT_TRUE(c.bench.measured);
  std::printf("bullet flat wall, eta 0.1, h = T/%g: %s\n", n, c.text().c_str());
  EXPECT_TRUE(c.within_bench_error(kSceneSpread)) << c.text();
  // The textbook recipe loses energy in Bullet's backward-Euler step: the matched one must beat it.
  EXPECT_TRUE(c.beats_textbook()) << c.text();
}

// Friction: a sliding impact loses mu (1 + X) v_n- of its tangential speed (Coulomb, the
// engine's own X); a slow one sticks (v_t+ = 0). 1e-9 m/s: rounding of the per-step impulses.
TEST_P(BulletRecipe, FrictionIsCoulombs) {
  const RecipeRequest q = request(GetParam(), ContactMapping::matched, 0.2);
  const FrictionCheck f = check_coulomb_friction(
      q, [](const RecipeRequest& r, double vn, double vt) { return drop(r, vn, vt); });
  EXPECT_TRUE(f.is_coulombs(1e-9)) << f.text();
}

// Form B (per-contact ERP/CFM set in a contact callback) is the same wall as form A: Bullet turns
// form A's (K', c') into exactly these ERP = hK'/(hK' + c'), CFM = 1/(hK' + c') per point. The
// two flat-wall restitutions agree to rounding (1e-9: the ERP/CFM round trip in double precision,
// measured 0 at T/20 and T/50), and form B meets the matched tolerance on its own.
TEST_P(BulletRecipe, FormBIsFormA) {
  const double n = GetParam();
  const RecipeRequest q = request(n, ContactMapping::matched, 0.0);
  const WallDropResult a = drop(q, 0.5, 0.0, Form::stiffness_damping);
  const WallDropResult b = drop(q, 0.5, 0.0, Form::contact_erp_cfm);
  const RecipeMeasurement bench = measure_bench_recipe<BulletEngine>(q);
  std::printf(
      "bullet flat wall, form B, eta 0.1, h = T/%g: matched error %+.4f %% (form A %+.4f %%), "
      "contact %.1f steps\n",
      n, 100.0 * b.restitution_error, 100.0 * a.restitution_error, b.contact_steps);
  EXPECT_NEAR(b.restitution, a.restitution, 1e-9);
  EXPECT_GT(b.contact_steps, 0.5 * contact_duration(q) / q.time_step);  // a spring, not an impulse
  EXPECT_LE(std::abs(b.restitution_error), std::abs(bench.restitution_error) + kSceneSpread);
}

INSTANTIATE_TEST_SUITE_P(Steps, BulletRecipe, ::testing::Values(20.0, 50.0), [](const auto& tp) {
  return "h_T_over_" + std::to_string(static_cast<int>(tp.param));
});

// The shipped variant's recipe (restitution X(eta) and friction only, Bullet's defaults for the
// rest) on the flat wall, each of Bullet's defaults in turn: the bench's -86.6 % (docs/recipes.md,
// bullet:shipped at K 1e4, where the bench's impact is u- = 0.1 m/s) and +13.4 % (K 1e6, u- =
// 1 m/s) explained.
// - m_restitutionVelocityThreshold 0.2 m/s: an approach slower than it gets restitution 0;
// - m_erp2 0.2: the impact step's penetration d is pushed out at 0.2 d/h in the velocity (split
//   impulse takes only penetrations deeper than m_splitImpulsePenetrationThreshold, 0.04 m); with
//   the onset phases (k + 1/2)/8 of a step the mean d is u- h/2, so the push-out adds 0.1 u-;
// - the contact processing threshold (BT_LARGE_FLOAT): speculative rows ahead of the wall stop
//   the approach at the surface and the bounce is lost (the bench's exact bore reports no point
//   ahead of the wall, so it does not show there).
// With all three off, the rigid contact gives X(eta) itself.
TEST(BulletShippedRecipe, WhatBulletsDefaultsDoToTheBounce) {
  const RecipeRequest q = request(20.0, ContactMapping::matched, 0.0, "shipped");
  const double X = restitution_coefficient(q.damping_ratio);
  const auto no_threshold = [](btContactSolverInfo& si) { si.m_restitutionVelocityThreshold = 0; };
  const auto rigid = [](btContactSolverInfo& si) {
    si.m_restitutionVelocityThreshold = 0;
    si.m_erp2 = 0;
  };
  const bool speculative = true, none = false;
  const WallDropResult slow = drop(q, 0.1, 0.0, Form::shipped, {}, none);
  const WallDropResult fast = drop(q, 1.0, 0.0, Form::shipped, {}, none);
  const WallDropResult slow_nt = drop(q, 0.1, 0.0, Form::shipped, no_threshold, none);
  const WallDropResult slow_rigid = drop(q, 0.1, 0.0, Form::shipped, rigid, none);
  const WallDropResult fast_rigid = drop(q, 1.0, 0.0, Form::shipped, rigid, none);
  const WallDropResult spec = drop(q, 1.0, 0.0, Form::shipped, rigid, speculative);
  std::printf(
      "bullet shipped flat wall, eta 0.1 (X %.5f), h = %.4g s, no speculative rows: defaults "
      "u- 0.1 m/s restitution %.6f (%+.2f %%), 1 m/s %.6f (%+.2f %%); threshold 0: 0.1 m/s %+.2f "
      "%%; threshold 0 and erp2 0: 0.1 m/s %+.2e %%, 1 m/s %+.2e %%; with speculative rows "
      "(threshold 0, erp2 0): 1 m/s %.6f\n",
      X, q.time_step, slow.restitution, 100.0 * slow.restitution_error, fast.restitution,
      100.0 * fast.restitution_error, 100.0 * slow_nt.restitution_error,
      100.0 * slow_rigid.restitution_error, 100.0 * fast_rigid.restitution_error, spec.restitution);
  // 1e-6: the push-out's mean over the 8 phases is 0.1 u- up to the one-step rounding of the
  // position in double precision (measured |deviation| below 1e-7).
  constexpr double kPushOut = 0.2 * 0.5;  // m_erp2 x the mean depth u- h / 2, over h, per u-
  EXPECT_NEAR(slow.restitution, kPushOut, 1e-6);      // below the threshold: the push-out alone
  EXPECT_NEAR(fast.restitution, X + kPushOut, 1e-6);  // above it: X and the push-out
  EXPECT_NEAR(slow_nt.restitution, X + kPushOut, 1e-6);
  // Threshold 0 and no positional correction: X(eta), up to the one-step impulse's rounding.
  EXPECT_NEAR(slow_rigid.restitution_error, 0.0, 1e-9);
  EXPECT_NEAR(fast_rigid.restitution_error, 0.0, 1e-9);
  EXPECT_LT(spec.restitution, 0.01);  // speculative rows: the bounce is gone
}

}  // namespace
}  // namespace whirlbench::engines::bullet
