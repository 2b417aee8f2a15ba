// Purpose: DART's contact recipe works outside the disk-in-bore scene. A sphere (planar joint)
// meets a static box in a DART world of its own, with DART's own collision detection
// (DARTCollisionDetector: sphere-box contacts) and its own ContactConstraint, handed the global
// ERP / CFM / error allowance / maximum error-reduction velocity and the restitution and friction
// coefficients DartEngine::recipe returns, as a DART user would; the restitution is measured
// (recipe_check.hpp) against the flat wall's exact answer X(eta) (eq 7 corrected).
// Variant soft: the matched recipe within the error the bench reports for DART at that h, and
// better than the textbook one. Variant rigid: the Newton restitution coefficient X(eta), and the
// compile-time bounce threshold the recipe's note names. The kv variant's ContactConstraint
// subclass is the adapter's own (engine_impl.hpp), not a native parameter, so it is not rebuilt
// here; DART's friction is not Coulomb's in the soft variant (Capabilities::coulomb_friction
// false: the global CFM softens the friction rows), so its tangential result is not checked.
#include "whirlbench/engines/recipe.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <dart/collision/dart/DARTCollisionDetector.hpp>
#include <dart/constraint/ConstraintSolver.hpp>
#include <dart/constraint/ContactConstraint.hpp>
#include <dart/dynamics/BoxShape.hpp>
#include <dart/dynamics/PlanarJoint.hpp>
#include <dart/dynamics/SphereShape.hpp>
#include <dart/dynamics/WeldJoint.hpp>
#include <dart/simulation/World.hpp>
#include <stdexcept>
#include <string>

#include "engine_impl.hpp"
#include "whirlbench/engines/recipe_check.hpp"

namespace whirlbench::engines::dart_engine {
namespace {

namespace dd = ::dart::dynamics;
using ::dart::constraint::ContactConstraint;

bool has(const Recipe& r, const std::string& name) {
  for (const auto& p : r.parameters) {
    if (p.name == name) return true;
  }
  return false;
}
// A sphere of radius 0.1 m and the request's mass above the box face y = 0, moving in x-y.
class WallScene : public FlatWallScene {
 public:
  using FlatWallScene::FlatWallScene;

  void reset(double gap0, double vn, double vt) {
    world_ = ::dart::simulation::World::create("flat wall");
    world_->setGravity(Eigen::Vector3d::Zero());
    world_->setTimeStep(q_.time_step);
    world_->getConstraintSolver()->setCollisionDetector(
        ::dart::collision::DARTCollisionDetector::create());
    // The recipe's globals, as its "where" says.
    ContactConstraint::setErrorReductionParameter(recipe_parameter(recipe_, "erp"));
    ContactConstraint::setConstraintForceMixing(recipe_parameter(recipe_, "cfm"));
    if (has(recipe_, "max_error_reduction_velocity")) {
      ContactConstraint::setMaxErrorReductionVelocity(
          recipe_parameter(recipe_, "max_error_reduction_velocity"));
    }
    if (has(recipe_, "error_allowance")) {
      ContactConstraint::setErrorAllowance(recipe_parameter(recipe_, "error_allowance"));
    }

    auto wall = dd::Skeleton::create("wall");
    auto wall_pair = wall->createJointAndBodyNodePair<dd::WeldJoint>();
    Eigen::Isometry3d below = Eigen::Isometry3d::Identity();
    below.translation() = Eigen::Vector3d(0.0, -0.5, 0.0);  // the 1 m box's top face at y = 0
    wall_pair.first->setTransformFromParentBodyNode(below);
    auto* wall_shape =
        wall_pair.second->createShapeNodeWith<dd::CollisionAspect, dd::DynamicsAspect>(
            std::make_shared<dd::BoxShape>(Eigen::Vector3d(20.0, 1.0, 20.0)));
    wall_shape->getDynamicsAspect()->setRestitutionCoeff(1.0);  // multiplied: the sphere's alone
    wall_shape->getDynamicsAspect()->setFrictionCoeff(1.0);     // the minimum: the sphere's
    wall->setMobile(false);
    world_->addSkeleton(wall);

    body_ = dd::Skeleton::create("sphere");
    auto pair = body_->createJointAndBodyNodePair<dd::PlanarJoint>();
    pair.first->setXYPlane();
    const double I = 0.4 * q_.effective_mass * kRadius * kRadius;
    pair.second->setInertia(dd::Inertia(q_.effective_mass, Eigen::Vector3d::Zero(),
                                        (Eigen::Vector3d(I, I, I)).asDiagonal()));
    auto* shape = pair.second->createShapeNodeWith<dd::CollisionAspect, dd::DynamicsAspect>(
        std::make_shared<dd::SphereShape>(kRadius));
    shape->getDynamicsAspect()->setRestitutionCoeff(recipe_parameter(recipe_, "restitution_coeff"));
    shape->getDynamicsAspect()->setFrictionCoeff(recipe_parameter(recipe_, "friction_coeff"));
    world_->addSkeleton(body_);
    body_->setPositions(Eigen::Vector3d(0.0, kRadius + gap0, 0.0));
    body_->setVelocities(Eigen::Vector3d(vt, -vn, 0.0));
  }

  WallState step() {
    world_->step();
    WallState s;
    const auto& result = world_->getLastCollisionResult();
    for (std::size_t i = 0; i < result.getNumContacts(); ++i) {
      if (result.getContact(i).force.norm() > 0.0) s.in_contact = true;
    }
    const Eigen::VectorXd v = body_->getVelocities();
    s.normal_velocity = v[1];
    s.tangential_velocity = v[0];
    return s;
  }

 private:
  ::dart::simulation::WorldPtr world_;
  dd::SkeletonPtr body_;
};

RecipeRequest request(double steps_per_T, ContactMapping mapping, const std::string& variant) {
  RecipeRequest q = flat_wall_request(steps_per_T, 0.1, 0.0);
  q.mapping = mapping;
  q.variant = variant;
  return q;
}

WallDropResult drop(const RecipeRequest& q, double vn) {
  WallScene scene(DartEngine().recipe(q), q);
  return measure_wall_drop(scene, q, vn, 0.0);
}

class DartRecipe : public ::testing::TestWithParam<double> {};

// The soft variant's matched recipe: the flat-wall restitution error within the error the bench
// reports for DART at that h (measure_recipe, the bore scenario) plus kSceneSpread.
// kSceneSpread = 5e-4, as for Bullet, ODE and MuJoCo (engines/ode/recipe_test.cpp): about 15 times
// the flat wall's own error of the same backward-Euler contact row (measured here at M_eff 2 kg:
// printed below), so that a recipe off by a tenth of a percent in K' or c' fails.
constexpr double kSceneSpread = 5.0e-4;
TEST_P(DartRecipe, SoftMatchedRestitutionWithinTheBenchError) {
  const double n = GetParam();
  const RecipeRequest q = request(n, ContactMapping::matched, "soft");
  DartEngine engine;
  const MatchedRecipeCheck c =
      check_matched_recipe(engine, q, request(n, ContactMapping::textbook, "soft"),
                           [](const RecipeRequest& r) { return drop(r, 0.5); });
  ASSERT_TRUE(c.bench.measured);
  std::printf("dart:soft flat wall, eta 0.1, h = T/%g: %s\n", n, c.text().c_str());
  EXPECT_TRUE(c.within_bench_error(kSceneSpread)) << c.text();
  EXPECT_TRUE(c.beats_textbook()) << c.text();
  EXPECT_GT(c.matched.contact_steps, 0.5 * contact_duration(q) / q.time_step);  // a spring
}

INSTANTIATE_TEST_SUITE_P(Steps, DartRecipe, ::testing::Values(20.0, 50.0), [](const auto& tp) {
  return "h_T_over_" + std::to_string(static_cast<int>(tp.param));
});

// The rigid variant: DART's impulsive contact with the recipe's restitution coefficient gives
// X(eta) when X u- is above DART_BOUNCING_VELOCITY_THRESHOLD (0.1 m/s, compile-time; the
// recipe's note), and no bounce below it. The recipe's CFM (relative, A_ii *= 1 + cfm) softens the
// one impulse (1 + X) M u- by 1/(1 + cfm), so v+ = X u- - cfm (1 + X) u-: the error is
// -cfm (1 + X)/X (-2.34e-9 at eta 0.1), met to 1e-12 (rounding of one boxed-LCP solve).
TEST(DartRigidRecipe, NewtonRestitutionIsXAboveTheThreshold) {
  const RecipeRequest q = request(20.0, ContactMapping::matched, "rigid");
  const WallDropResult fast = drop(q, 0.5);  // X u- = 0.37 m/s
  const WallDropResult slow = drop(q, 0.1);  // X u- = 0.074 m/s, below 0.1
  std::printf(
      "dart:rigid flat wall, eta 0.1, h = T/20: u- 0.5 m/s restitution %.9f (X %.9f, "
      "error %+.2e), u- 0.1 m/s restitution %.6f\n",
      fast.restitution, restitution_coefficient(q.damping_ratio), fast.restitution_error,
      slow.restitution);
  const double X = restitution_coefficient(q.damping_ratio);
  EXPECT_NEAR(fast.restitution_error,
              -recipe_parameter(DartEngine().recipe(q), "cfm") * (1.0 + X) / X, 1e-12);
  EXPECT_LT(slow.restitution, 0.01);  // the threshold: a plastic impact
}

}  // namespace
}  // namespace whirlbench::engines::dart_engine
