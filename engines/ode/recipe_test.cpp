// Purpose: ODE's contact recipe works outside the disk-in-bore scene. A sphere (no rotation)
// meets a plane in ODE's own scene built here; the recipe OdeEngine::recipe returns is applied as
// an ODE user would (soft_erp / soft_cfm in every dContact, n times soft_cfm when n points share
// the contact), and the restitution and the tangential result are measured (recipe_check.hpp)
// against the flat wall's exact answers: X(eta) (eq 7 corrected) and Coulomb's
// v_t+ = max(0, v_t- - mu (1 + X) v_n-).
#include "whirlbench/engines/recipe.hpp"

#include <gtest/gtest.h>
#include <ode/ode.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "engine_impl.hpp"
#include "whirlbench/engines/recipe_check.hpp"

namespace whirlbench::engines::ode {
namespace {

// A sphere of radius 0.1 m and the request's mass above the plane y = 0, moving in the x-y plane.
class WallScene {
 public:
  WallScene(const Recipe& recipe, const RecipeRequest& q, bool quickstep)
      : recipe_(recipe), q_(q), quickstep_(quickstep) {
    ensure_ode_initialised();
  }
  ~WallScene() { destroy(); }
  WallScene(const WallScene&) = delete;
  WallScene& operator=(const WallScene&) = delete;

  void reset(double gap0, double vn, double vt) {
    destroy();
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0, 0, 0);
    dWorldSetQuickStepNumIterations(world_, 50);
    group_ = dJointGroupCreate(0);
    plane_ = dCreatePlane(nullptr, 0, 1, 0, 0);
    body_ = dBodyCreate(world_);
    dMass m;
    const double I = 1e12 * q_.effective_mass * kRadius * kRadius;  // no rotation
    dMassSetParameters(&m, q_.effective_mass, 0, 0, 0, I, I, I, 0, 0, 0);
    dBodySetMass(body_, &m);
    sphere_ = dCreateSphere(nullptr, kRadius);
    dGeomSetBody(sphere_, body_);
    dBodySetPosition(body_, 0, kRadius + gap0, 0);
    dBodySetLinearVel(body_, vt, -vn, 0);
  }

  WallState step() {
    std::array<dContactGeom, 8> geoms{};
    const int n = dCollide(sphere_, plane_, static_cast<int>(geoms.size()), geoms.data(),
                           static_cast<int>(sizeof(dContactGeom)));
    std::array<dJointFeedback, 8> feedback{};
    for (int i = 0; i < n; ++i) {
      dContact c;
      std::memset(&c, 0, sizeof c);
      c.geom = geoms[static_cast<std::size_t>(i)];
      // The recipe, as its "where" says.
      c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
      c.surface.soft_erp = recipe_parameter(recipe_, "soft_erp");
      c.surface.soft_cfm = recipe_parameter(recipe_, "soft_cfm") * n;
      c.surface.mu = recipe_parameter(recipe_, "mu");
      dJointID j = dJointCreateContact(world_, group_, &c);
      dJointAttach(j, body_, nullptr);
      dJointSetFeedback(j, &feedback[static_cast<std::size_t>(i)]);
    }
    dBodySetAngularVel(body_, 0, 0, 0);
    if (quickstep_) {
      dWorldQuickStep(world_, q_.time_step);
    } else {
      dWorldStep(world_, q_.time_step);
    }
    WallState s;
    for (int i = 0; i < n; ++i) s.in_contact |= feedback[static_cast<std::size_t>(i)].f1[1] > 0;
    dJointGroupEmpty(group_);
    const dReal* v = dBodyGetLinearVel(body_);
    s.normal_velocity = v[1];
    s.tangential_velocity = v[0];
    return s;
  }

 private:
  void destroy() {
    if (sphere_ != nullptr) dGeomDestroy(sphere_);
    if (plane_ != nullptr) dGeomDestroy(plane_);
    if (group_ != nullptr) dJointGroupDestroy(group_);
    if (world_ != nullptr) dWorldDestroy(world_);
    sphere_ = plane_ = nullptr;
    group_ = nullptr;
    world_ = nullptr;
  }
  static constexpr double kRadius = 0.1;  // m
  Recipe recipe_;
  RecipeRequest q_;
  bool quickstep_;
  dWorldID world_ = nullptr;
  dJointGroupID group_ = nullptr;
  dGeomID plane_ = nullptr, sphere_ = nullptr;
  dBodyID body_ = nullptr;
};

RecipeRequest request(double steps_per_T, ContactMapping mapping, double mu,
                      const std::string& variant) {
  RecipeRequest q = flat_wall_request(steps_per_T, 0.1, mu);
  q.mapping = mapping;
  q.variant = variant;
  return q;
}

WallDropResult drop(const RecipeRequest& q, double vn, double vt) {
  WallScene scene(OdeEngine().recipe(q), q, q.variant == "quickstep");
  return measure_wall_drop(scene, q, vn, vt);
}

struct Case {
  double steps_per_T;
  std::string variant;
};

class OdeRecipe : public ::testing::TestWithParam<Case> {};

// The matched recipe's flat-wall restitution error is within the error the bench reports for ODE
// at that h (measure_recipe, the bore scenario) plus kSceneSpread.
// kSceneSpread = 5e-4: about 15 times the flat wall's own error, which onset phases and release on
// the step grid leave (measured with this suite at eta 0.1, M_eff 1 kg: |error| 3.3e-5 at T/20 and
// 9e-6 at T/50 for Bullet and ODE, 2.8e-5 and 4e-6 for MuJoCo), so that a recipe off by a tenth of
// a percent in K' or c' fails where the bench's own error is small.
constexpr double kSceneSpread = 5.0e-4;
TEST_P(OdeRecipe, MatchedRestitutionWithinTheBenchError) {
  const Case c = GetParam();
  const RecipeRequest q = request(c.steps_per_T, ContactMapping::matched, 0.0, c.variant);
  const WallDropResult wall = drop(q, 0.5, 0.0);
  OdeEngine engine;
  const RecipeMeasurement bench = measure_recipe(engine, q, false);
  ASSERT_TRUE(bench.measured);
  const WallDropResult textbook =
      drop(request(c.steps_per_T, ContactMapping::textbook, 0.0, c.variant), 0.5, 0.0);
  std::printf(
      "ode:%s flat wall, eta 0.1, h = T/%g: matched error %+.4f %% (bench %+.4f %%), "
      "textbook %+.4f %%, contact %.1f steps\n",
      c.variant.c_str(), c.steps_per_T, 100.0 * wall.restitution_error,
      100.0 * bench.restitution_error, 100.0 * textbook.restitution_error, wall.contact_steps);
  EXPECT_LE(std::abs(wall.restitution_error), std::abs(bench.restitution_error) + kSceneSpread)
      << "flat wall " << wall.restitution << " against X(eta) "
      << restitution_coefficient(q.damping_ratio);
  EXPECT_LT(std::abs(wall.restitution_error), std::abs(textbook.restitution_error));
}

// Friction: a sliding impact loses mu (1 + X) v_n- of its tangential speed (Coulomb, the
// engine's own X); a slow one sticks (v_t+ = 0). 1e-9 m/s: rounding of the per-step impulses
// (quickstep: 50 iterations of one contact converge to it).
TEST_P(OdeRecipe, FrictionIsCoulombs) {
  const Case c = GetParam();
  const RecipeRequest q = request(c.steps_per_T, ContactMapping::matched, 0.2, c.variant);
  const FrictionCheck f = check_coulomb_friction(q, drop);
  EXPECT_TRUE(f.is_coulombs(1e-9)) << f.text();
}

INSTANTIATE_TEST_SUITE_P(Steps, OdeRecipe,
                         ::testing::Values(Case{20.0, "step"}, Case{50.0, "step"},
                                           Case{20.0, "quickstep"}, Case{50.0, "quickstep"}),
                         [](const auto& tp) {
                           return tp.param.variant + "_h_T_over_" +
                                  std::to_string(static_cast<int>(tp.param.steps_per_T));
                         });

}  // namespace
}  // namespace whirlbench::engines::ode
