// Purpose: Box2D's contact recipe works outside the disk-in-bore scene. A circle (fixed rotation)
// meets a static edge in a Box2D world of its own, built here as a Box2D user would with the
// restitution, restitution threshold and friction Box2dEngine::recipe returns (the wall built the
// recipe's 0.01 m skin beyond the intended surface, sleeping off); the restitution and the
// tangential result are measured (recipe_check.hpp) against the flat wall's exact answers: X(eta)
// (eq 7 corrected; Box2D's contact is rigid, so its Newton restitution is the whole answer) and
// Coulomb's v_t+ = max(0, v_t- - mu (1 + X) v_n-).
#include "whirlbench/engines/recipe.hpp"

#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "engine_impl.hpp"
#include "whirlbench/engines/recipe_check.hpp"

namespace whirlbench::engines::box2d {
namespace {

// The recipe's `index`-th parameter of that name (Box2D's recipe names the moving body's value
// first and the wall's second).
// A circle of radius 0.1 m and the request's mass above the wall surface y = 0, moving in x-y.
class WallScene : public FlatWallScene {
 public:
  using FlatWallScene::FlatWallScene;

  void reset(double gap0, double vn, double vt) {
    world_ = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
    world_->SetAllowSleeping(false);  // the recipe's note
    b2BodyDef wall_def;
    b2Body* wall = world_->CreateBody(&wall_def);
    b2EdgeShape edge;
    // The recipe's note: the edge's skin b2_polygonRadius lies outside it, so the edge goes that
    // far behind the intended surface y = 0.
    edge.SetTwoSided(b2Vec2(-100.0f, -b2_polygonRadius), b2Vec2(100.0f, -b2_polygonRadius));
    b2FixtureDef wf;
    wf.shape = &edge;
    wf.restitution = static_cast<float>(recipe_parameter(recipe_, "restitution", 1));
    wf.restitutionThreshold = static_cast<float>(recipe_parameter(recipe_, "restitutionThreshold"));
    wf.friction = static_cast<float>(recipe_parameter(recipe_, "friction", 1));
    wall->CreateFixture(&wf);

    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position.Set(0.0f, static_cast<float>(kRadius + gap0));
    bd.linearVelocity.Set(static_cast<float>(vt), static_cast<float>(-vn));
    bd.fixedRotation = true;  // no rotation: the friction acts on the translation alone
    bd.allowSleep = false;
    body_ = world_->CreateBody(&bd);
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(kRadius);
    b2FixtureDef cf;
    cf.shape = &circle;
    cf.density = static_cast<float>(q_.effective_mass / (std::numbers::pi * kRadius * kRadius));
    cf.restitution = static_cast<float>(recipe_parameter(recipe_, "restitution", 0));
    cf.restitutionThreshold = static_cast<float>(recipe_parameter(recipe_, "restitutionThreshold"));
    cf.friction = static_cast<float>(recipe_parameter(recipe_, "friction", 0));
    body_->CreateFixture(&cf);
  }

  WallState step() {
    world_->Step(static_cast<float>(q_.time_step), kVelocityIterations, kPositionIterations);
    WallState s;
    const b2Vec2 v = body_->GetLinearVelocity();
    s.normal_velocity = v.y;
    s.tangential_velocity = v.x;
    for (b2Contact* c = world_->GetContactList(); c != nullptr; c = c->GetNext()) {
      const b2Manifold* m = c->GetManifold();
      for (int i = 0; c->IsTouching() && i < m->pointCount; ++i) {
        if (m->points[i].normalImpulse > 0.0f) s.in_contact = true;
      }
    }
    return s;
  }

  double mass() const { return body_->GetMass(); }

 private:
  static constexpr int kVelocityIterations = 8, kPositionIterations = 3;  // Box2D's testbed's
  std::unique_ptr<b2World> world_;
  b2Body* body_ = nullptr;
};

// K (flat_wall_request's) does not enter a rigid contact: it sets h through T.
WallDropResult drop(const RecipeRequest& q, double vn, double vt) {
  return drop_on_flat_wall<Box2dEngine, WallScene>(q, vn, vt);
}

struct Case {
  double steps_per_T, eta, vn;
};
class Box2dRecipe : public ::testing::TestWithParam<Case> {};

// The rigid contact's Newton restitution is X(eta) (eq 7 corrected), the Kelvin-Voigt wall's own
// answer on a flat wall, at any h and at an impact below Box2D's default 1 m/s threshold.
// 1e-5: Box2D's float32 (X and v_n carry 6e-8 relative rounding each; the impulse adds a few
// more; measured |error| up to 1.1e-7 over these cases), 40 times below the classic restitution's
// offset (2 % at eta 0.1) and 2 % of the bench's own error at T/20 (-0.116 %, docs/recipes.md).
TEST_P(Box2dRecipe, NewtonRestitutionIsX) {
  const Case c = GetParam();
  const RecipeRequest q = flat_wall_request(c.steps_per_T, c.eta, 0.0);
  const WallDropResult wall = drop(q, c.vn, 0.0);
  std::printf(
      "box2d flat wall, eta %g, h = T/%g, u- %g m/s: restitution %.7f (X %.7f), error "
      "%+.2e, contact %.1f steps\n",
      c.eta, c.steps_per_T, c.vn, wall.restitution, restitution_coefficient(c.eta),
      wall.restitution_error, wall.contact_steps);
  EXPECT_NEAR(wall.restitution_error, 0.0, 1e-5);
  EXPECT_GE(wall.contact_steps, 1.0);  // an impulse of one step, observed
  EXPECT_LE(wall.contact_steps, 2.0);
}

INSTANTIATE_TEST_SUITE_P(Steps, Box2dRecipe,
                         ::testing::Values(Case{20.0, 0.1, 0.5}, Case{50.0, 0.1, 0.5},
                                           Case{20.0, 0.4, 0.5}, Case{20.0, 0.1, 0.1}));

// Friction: a sliding impact loses mu (1 + X) v_n- of its tangential speed; a slow one sticks.
// 1e-5 m/s: float32 rounding of impulses near 1 N s (8 velocity iterations converge on one point).
TEST(Box2dRecipeFriction, FrictionIsCoulombs) {
  const FrictionCheck f = check_coulomb_friction(flat_wall_request(20.0, 0.1, 0.2), drop);
  std::printf("box2d flat wall, mu 0.2: %s\n", f.text().c_str());
  EXPECT_TRUE(f.is_coulombs(1e-5)) << f.text();
}

}  // namespace
}  // namespace whirlbench::engines::box2d
