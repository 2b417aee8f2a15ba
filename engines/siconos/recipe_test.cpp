// Purpose: Siconos' contact recipe works outside the disk-in-bore scene. A point mass (x, y; no
// rotation) meets the flat wall y = 0 in a Siconos model of its own, written as the BouncingBall
// example writes it: LagrangianDS, a LagrangianLinearTIR giving the gap and the tangential
// position, NewtonImpactFrictionNSL(en, et, mu, 2) with the en, et, mu SiconosEngine::recipe
// returns, MoreauJeanOSI(theta), TimeDiscretisation(0, h), FrictionContact 2D by Lemke, and the
// restitution and the tangential result are measured (recipe_check.hpp) against the flat wall's
// exact answers: X(eta) (eq 7 corrected; the contact is rigid, so its Newton restitution
// coefficient is the whole answer) and Coulomb's v_t+ = max(0, v_t- - mu (1 + X) v_n-).
#include "whirlbench/engines/recipe.hpp"

#include <gtest/gtest.h>

#include <SiconosKernel.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "engine_impl.hpp"
#include "whirlbench/engines/recipe_check.hpp"

namespace whirlbench::engines::siconos {
namespace {

// The body's centre at (x, y) with a radius 0.1 m: gap y - 0.1 (normal row), tangent x.
class WallScene : public FlatWallScene {
 public:
  using FlatWallScene::FlatWallScene;

  void reset(double gap0, double vn, double vt) {
    auto q0 = std::make_shared<SiconosVector>(2);
    q0->setValue(0, 0.0);
    q0->setValue(1, kRadius + gap0);
    auto v0 = std::make_shared<SiconosVector>(2);
    v0->setValue(0, vt);
    v0->setValue(1, -vn);
    auto mass = std::make_shared<SimpleMatrix>(2, 2);
    mass->zero();
    mass->setValue(0, 0, q_.effective_mass);
    mass->setValue(1, 1, q_.effective_mass);
    body_ = std::make_shared<LagrangianDS>(q0, v0, mass);
    // y = C q + e: row 0 the gap y - r, row 1 the tangential position x.
    auto C = std::make_shared<SimpleMatrix>(2, 2);
    C->zero();
    C->setValue(0, 1, 1.0);
    C->setValue(1, 0, 1.0);
    auto e = std::make_shared<SiconosVector>(2);
    e->setValue(0, -kRadius);
    e->setValue(1, 0.0);
    auto relation = std::make_shared<LagrangianLinearTIR>(C, e);
    // The recipe, as its "where" says.
    auto law = std::make_shared<NewtonImpactFrictionNSL>(recipe_parameter(recipe_, "en"),
                                                         recipe_parameter(recipe_, "et"),
                                                         recipe_parameter(recipe_, "mu"), 2);
    wall_ = std::make_shared<Interaction>(law, relation);
    auto system = std::make_shared<NonSmoothDynamicalSystem>(0.0, 1.0e12);
    system->insertDynamicalSystem(body_);
    system->link(wall_, body_);
    auto integrator = std::make_shared<MoreauJeanOSI>(recipe_parameter(recipe_, "theta"));
    auto discretisation = std::make_shared<TimeDiscretisation>(0.0, recipe_parameter(recipe_, "h"));
    auto problem = std::make_shared<FrictionContact>(2, SICONOS_FRICTION_2D_LEMKE);
    simulation_ = std::make_shared<TimeStepping>(system, discretisation, integrator, problem);
    simulation_->initialize();
  }

  WallState step() {
    simulation_->computeOneStep();
    WallState s;
    const SP::InteractionsGraph active = simulation_->indexSet(1);
    s.in_contact = active && active->size() > 0 && wall_->lambda(1)->getValue(0) > 0.0;
    simulation_->nextStep();
    const SiconosVector& v = *body_->velocity();
    s.normal_velocity = v.getValue(1);
    s.tangential_velocity = v.getValue(0);
    return s;
  }

 private:
  SP::LagrangianDS body_;
  SP::Interaction wall_;
  SP::TimeStepping simulation_;
};

// K (flat_wall_request's) does not enter a rigid contact: it sets h through T.
WallDropResult drop(const RecipeRequest& q, double vn, double vt) {
  return drop_on_flat_wall<SiconosEngine, WallScene>(q, vn, vt);
}

struct Case {
  double steps_per_T, eta;
};
class SiconosRecipe : public ::testing::TestWithParam<Case> {};

// The Newton impact law with the recipe's en gives X(eta) (eq 7 corrected), the Kelvin-Voigt
// wall's own answer on a flat wall, at any h. 1e-9: Lemke's pivoting solves the one-contact
// problem exactly up to rounding (measured |error| at most 2.2e-16 over these cases); the classic
// restitution is 2 % off at eta 0.1 and 30 % at eta 0.4.
TEST_P(SiconosRecipe, NewtonRestitutionIsX) {
  const Case c = GetParam();
  const RecipeRequest q = flat_wall_request(c.steps_per_T, c.eta, 0.0);
  const WallDropResult wall = drop(q, 0.5, 0.0);
  std::printf(
      "siconos flat wall, eta %g, h = T/%g: restitution %.9f (X %.9f), error %+.2e, "
      "contact %.1f steps\n",
      c.eta, c.steps_per_T, wall.restitution, restitution_coefficient(c.eta),
      wall.restitution_error, wall.contact_steps);
  EXPECT_NEAR(wall.restitution_error, 0.0, 1e-9);
  EXPECT_GE(wall.contact_steps, 1.0);  // an impulse, observed
  EXPECT_LE(wall.contact_steps, 2.0);
}

INSTANTIATE_TEST_SUITE_P(Steps, SiconosRecipe,
                         ::testing::Values(Case{20.0, 0.1}, Case{50.0, 0.1}, Case{20.0, 0.4}));

// Friction: a sliding impact loses mu (1 + X) v_n- of its tangential speed; a slow one sticks
// (et = 0). 1e-9 m/s: Lemke's exact solve, as above.
TEST(SiconosRecipeFriction, FrictionIsCoulombs) {
  const FrictionCheck f = check_coulomb_friction(flat_wall_request(20.0, 0.1, 0.2), drop);
  std::printf("siconos flat wall, mu 0.2: %s\n", f.text().c_str());
  EXPECT_TRUE(f.is_coulombs(1e-9)) << f.text();
}

}  // namespace
}  // namespace whirlbench::engines::siconos
