// Purpose: Simbody's contact recipe works outside the disk-in-bore scene. A point mass on a
// MobilizedBody::Translation meets the flat wall y = 0 (a sphere of radius 0.1 m against a
// half-space) in a Simbody system of its own; the wall is a Force::Custom written as a Simbody
// user would write the recipe's law (N = K x + c x', released at N <= 0, regularised friction
// mu N v_t / max(|v_t|, vt)) with the stiffness, dissipation, friction and transition velocity
// SimbodyEngine::recipe returns, stepped by RungeKuttaMersonIntegrator at its fixed_step_size.
// The restitution is measured (recipe_check.hpp) against the flat wall's exact answer X(eta)
// (eq 7 corrected), and a sliding impact's tangential loss against Coulomb's mu (1 + X) v_n-.
// Sticking is not checked: the friction is regularised (Capabilities::coulomb_friction false),
// and its ramp at vt = 1e-3 m/s is far too stiff for a fixed explicit step.
#include "whirlbench/engines/recipe.hpp"

#include <Simbody.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "engine_impl.hpp"
#include "whirlbench/engines/recipe_check.hpp"

namespace whirlbench::engines::simbody {
namespace {

constexpr double kRadius = 0.1;  // m

// The recipe's wall: a Kelvin-Voigt normal force released at zero force, and regularised friction.
class FlatWall : public SimTK::Force::Custom::Implementation {
 public:
  FlatWall(const SimTK::MobilizedBody& body, double K, double c, double mu, double vt)
      : body_(body), K_(K), c_(c), mu_(mu), vt_(vt) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const SimTK::Vec3 p = body_.getBodyOriginLocation(state);
    const SimTK::Vec3 v = body_.getBodyOriginVelocity(state);
    const double x = kRadius - p[1];  // penetration (m)
    if (x <= 0.0) return;
    const double N = K_ * x - c_ * v[1];
    if (N <= 0.0) return;  // released at zero force
    const double friction = -mu_ * N * v[0] / std::max(std::abs(v[0]), vt_);
    body_.applyForceToBodyPoint(state, SimTK::Vec3(0), SimTK::Vec3(friction, N, 0), bodyForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  SimTK::MobilizedBody body_;
  double K_, c_, mu_, vt_;
};

class WallScene : public FlatWallScene {
 public:
  using FlatWallScene::FlatWallScene;

  void reset(double gap0, double vn, double vt) {
    system_ = std::make_unique<SimTK::MultibodySystem>();
    matter_ = std::make_unique<SimTK::SimbodyMatterSubsystem>(*system_);
    forces_ = std::make_unique<SimTK::GeneralForceSubsystem>(*system_);
    const SimTK::Body::Rigid body(
        SimTK::MassProperties(q_.effective_mass, SimTK::Vec3(0), SimTK::UnitInertia(1)));
    body_ = SimTK::MobilizedBody::Translation(matter_->Ground(), body);
    // The recipe, as its "where" says.
    SimTK::Force::Custom(*forces_, new FlatWall(body_, recipe_parameter(recipe_, "stiffness"),
                                                recipe_parameter(recipe_, "dissipation"),
                                                recipe_parameter(recipe_, "friction"),
                                                recipe_parameter(recipe_, "transition_velocity")));
    SimTK::State state = system_->realizeTopology();
    body_.setQToFitTranslation(state, SimTK::Vec3(0, kRadius + gap0, 0));
    body_.setUToFitLinearVelocity(state, SimTK::Vec3(vt, -vn, 0));
    integrator_ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(*system_);
    integrator_->setFixedStepSize(recipe_parameter(recipe_, "fixed_step_size"));
    integrator_->initialize(state);
    steps_ = 0;
  }

  WallState step() {
    ++steps_;
    integrator_->stepTo(static_cast<double>(steps_) * q_.time_step);
    const SimTK::State& s = integrator_->getState();
    system_->realize(s, SimTK::Stage::Velocity);
    const SimTK::Vec3 p = body_.getBodyOriginLocation(s);
    const SimTK::Vec3 v = body_.getBodyOriginVelocity(s);
    WallState w;
    w.normal_velocity = v[1];
    w.tangential_velocity = v[0];
    w.in_contact =
        kRadius - p[1] > 0.0 && recipe_parameter(recipe_, "stiffness") * (kRadius - p[1]) -
                                        recipe_parameter(recipe_, "dissipation") * v[1] >
                                    0.0;
    return w;
  }

 private:
  std::unique_ptr<SimTK::MultibodySystem> system_;
  std::unique_ptr<SimTK::SimbodyMatterSubsystem> matter_;
  std::unique_ptr<SimTK::GeneralForceSubsystem> forces_;
  SimTK::MobilizedBody body_;
  std::unique_ptr<SimTK::RungeKuttaMersonIntegrator> integrator_;
  long long steps_ = 0;
};

RecipeRequest request(double steps_per_T, double mu) {
  RecipeRequest q = flat_wall_request(steps_per_T, 0.1, mu);
  q.mapping = ContactMapping::matched;  // Simbody has no textbook recipe
  return q;
}

WallDropResult drop(const RecipeRequest& q, double vn, double vt) {
  return drop_on_flat_wall<SimbodyEngine, WallScene>(q, vn, vt);
}

class SimbodyRecipe : public ::testing::TestWithParam<double> {};

// The flat-wall restitution error within the error the bench reports for Simbody at that h
// (measure_recipe, the bore scenario) plus kSceneSpread = 1e-4: 2.6 times the flat wall's own
// error at T/20 (measured -3.8e-5; -4.1e-6 at T/50: RK-Merson at a fixed step, the release found on
// the step grid), so that a dissipation off by a tenth of a percent (X off by 2.4e-4, measured)
// fails.
constexpr double kSceneSpread = 1.0e-4;
TEST_P(SimbodyRecipe, RestitutionWithinTheBenchError) {
  const double n = GetParam();
  const RecipeRequest q = request(n, 0.0);
  const WallDropResult wall = drop(q, 0.5, 0.0);
  const RecipeMeasurement bench = measure_bench_recipe<SimbodyEngine>(q);
  std::printf(
      "simbody flat wall, eta 0.1, h = T/%g: error %+.5f %% (bench %+.5f %%), contact "
      "%.1f steps\n",
      n, 100.0 * wall.restitution_error, 100.0 * bench.restitution_error, wall.contact_steps);
  EXPECT_LE(std::abs(wall.restitution_error), std::abs(bench.restitution_error) + kSceneSpread)
      << "flat wall " << wall.restitution << " against X(eta) "
      << restitution_coefficient(q.damping_ratio);
}

// Sliding friction: an impact sliding at 1 m/s (a thousand times vt, so the regularised law is
// Coulomb's all along) loses mu (1 + X) v_n- of its tangential speed. 1e-3 m/s: the release found
// on the step grid moves X, hence the loss, by the restitution's error above (1e-4 or less).
TEST_P(SimbodyRecipe, SlidingFrictionIsCoulombs) {
  const RecipeRequest q = request(GetParam(), 0.2);
  const WallDropResult sliding = drop(q, 0.5, 1.0);
  std::printf("simbody flat wall, mu 0.2, h = T/%g: v_t+ %.6f (Coulomb %.6f)\n", GetParam(),
              sliding.tangential_after, sliding.tangential_expected);
  EXPECT_NEAR(sliding.tangential_after, sliding.tangential_expected, 1e-3);
  EXPECT_LT(sliding.tangential_after, 0.9);  // friction acted (1 - 0.2 * 1.74 * 0.5 = 0.83)
}

INSTANTIATE_TEST_SUITE_P(Steps, SimbodyRecipe, ::testing::Values(20.0, 50.0), [](const auto& tp) {
  return "h_T_over_" + std::to_string(static_cast<int>(tp.param));
});

}  // namespace
}  // namespace whirlbench::engines::simbody
