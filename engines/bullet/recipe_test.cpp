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
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "engine_impl.hpp"
#include "whirlbench/engines/recipe_check.hpp"

namespace whirlbench::engines::bullet {
namespace {

double parameter(const Recipe& r, const std::string& name) {
  for (const auto& p : r.parameters) {
    if (p.name == name) return p.value;
  }
  throw std::runtime_error("the recipe has no parameter " + name);
}

// A sphere of radius 0.1 m and the request's mass above the plane y = 0, moving in the x-y plane.
class WallScene {
 public:
  WallScene(const Recipe& recipe, const RecipeRequest& q) : recipe_(recipe), q_(q) {}

  void reset(double gap0, double vn, double vt) {
    world_.reset();
    sphere_.reset();
    plane_.reset();
    configuration_ = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher_ = std::make_unique<btCollisionDispatcher>(configuration_.get());
    broadphase_ = std::make_unique<btDbvtBroadphase>();
    solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
    world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                       solver_.get(), configuration_.get());
    world_->setGravity(btVector3(0, 0, 0));
    world_->getSolverInfo().m_splitImpulse = false;  // the recipe's note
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
    sphere_->setContactStiffnessAndDamping(parameter(recipe_, "contact_stiffness"),
                                           parameter(recipe_, "contact_damping"));
    plane_->setContactStiffnessAndDamping(BT_LARGE_FLOAT, 0);
    sphere_->setFriction(parameter(recipe_, "friction"));
    plane_->setFriction(1);
    sphere_->setRestitution(parameter(recipe_, "restitution"));
    plane_->setRestitution(0);
    const double threshold = parameter(recipe_, "contact_processing_threshold");
    sphere_->setContactProcessingThreshold(threshold);
    plane_->setContactProcessingThreshold(threshold);
    world_->addRigidBody(plane_.get());
    world_->addRigidBody(sphere_.get());
  }

  WallState step() {
    world_->stepSimulation(q_.time_step, 0, q_.time_step);
    WallState s;
    const btVector3& v = sphere_->getLinearVelocity();
    s.normal_velocity = v.y();
    s.tangential_velocity = v.x();
    for (int i = 0; i < dispatcher_->getNumManifolds(); ++i) {
      const btPersistentManifold* m = dispatcher_->getManifoldByIndexInternal(i);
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
  std::unique_ptr<btDefaultCollisionConfiguration> configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btStaticPlaneShape> plane_shape_;
  std::unique_ptr<btSphereShape> sphere_shape_;
  std::unique_ptr<btRigidBody> plane_, sphere_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
};

RecipeRequest request(double steps_per_T, ContactMapping mapping, double mu) {
  RecipeRequest q;
  q.stiffness = 1.0e6;  // N/m
  q.damping_ratio = 0.1;
  q.effective_mass = 2.0;  // kg (not 1, so that a recipe that drops M_eff fails)
  q.time_step = contact_time_scale(q) / steps_per_T;
  q.mapping = mapping;
  q.friction = mu;
  return q;
}

WallDropResult drop(const RecipeRequest& q, double vn, double vt) {
  BulletEngine engine;
  WallScene scene(engine.recipe(q), q);
  return measure_wall_drop(
      q, vn, vt, [&](double g, double n, double t) { scene.reset(g, n, t); },
      [&] { return scene.step(); });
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
  const RecipeRequest q = request(n, ContactMapping::matched, 0.0);
  const WallDropResult wall = drop(q, 0.5, 0.0);
  BulletEngine engine;
  const RecipeMeasurement bench = measure_recipe(engine, q, false);
  ASSERT_TRUE(bench.measured);
  const WallDropResult textbook = drop(request(n, ContactMapping::textbook, 0.0), 0.5, 0.0);
  std::printf(
      "bullet flat wall, eta 0.1, h = T/%g: matched error %+.4f %% (bench %+.4f %%), "
      "textbook %+.4f %%, contact %.1f steps\n",
      n, 100.0 * wall.restitution_error, 100.0 * bench.restitution_error,
      100.0 * textbook.restitution_error, wall.contact_steps);
  EXPECT_LE(std::abs(wall.restitution_error), std::abs(bench.restitution_error) + kSceneSpread)
      << "flat wall " << wall.restitution << " against X(eta) "
      << restitution_coefficient(q.damping_ratio);
  // The textbook recipe loses energy in Bullet's backward-Euler step: the matched one must beat it.
  EXPECT_LT(std::abs(wall.restitution_error), std::abs(textbook.restitution_error));
}

// Friction: a sliding impact loses mu (1 + X) v_n- of its tangential speed (Coulomb, the
// engine's own X); a slow one sticks (v_t+ = 0). 1e-9 m/s: rounding of the per-step impulses.
TEST_P(BulletRecipe, FrictionIsCoulombs) {
  const RecipeRequest q = request(GetParam(), ContactMapping::matched, 0.2);
  const WallDropResult sliding = drop(q, 0.5, 1.0);
  EXPECT_NEAR(sliding.tangential_after, sliding.tangential_expected, 1e-9);
  EXPECT_LT(sliding.tangential_after, 0.9);  // friction acted (1 - 0.2 * 1.73 * 0.5 = 0.83)
  const WallDropResult sticking = drop(q, 0.5, 0.05);
  EXPECT_NEAR(sticking.tangential_after, 0.0, 1e-9) << "sticking did not survive";
}

INSTANTIATE_TEST_SUITE_P(Steps, BulletRecipe, ::testing::Values(20.0, 50.0), [](const auto& tp) {
  return "h_T_over_" + std::to_string(static_cast<int>(tp.param));
});

}  // namespace
}  // namespace whirlbench::engines::bullet
