// Purpose: MuJoCo's contact recipe works outside the disk-in-bore scene. A sphere (slide joints
// only: no rotation) meets a plane in a MuJoCo model of its own, written here as a MuJoCo user
// would write it with the solref / solimp the recipe of MujocoEngine returns (MuJoCo's own step,
// its own diagApprox: nothing edited), and the restitution is measured (recipe_check.hpp) against
// the flat wall's exact answer X(eta) (eq 7 corrected). MuJoCo 2.2's friction is not Coulomb's
// (Capabilities::coulomb_friction false): its tangential result is skipped, loudly.
#include "whirlbench/engines/recipe.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "engine_impl.hpp"
#include "whirlbench/engines/recipe_check.hpp"

namespace whirlbench::engines::mujoco {
namespace {

// A sphere of radius 0.1 m and the request's mass above the plane z = 0, sliding along x, z.
class WallScene {
 public:
  WallScene(const Recipe& r, const RecipeRequest& q) : q_(q) {
    std::ostringstream attrs;
    attrs << " solref=\"" << exact_text(recipe_parameter(r, "solref[0]")) << " "
          << exact_text(recipe_parameter(r, "solref[1]")) << "\" solimp=\""
          << exact_text(recipe_parameter(r, "solimp[0]")) << " "
          << exact_text(recipe_parameter(r, "solimp[1]")) << " 0.001 0.5 2\" friction=\""
          << exact_text(recipe_parameter(r, "friction"))
          << " 0 0\" condim=\"1\" margin=\"0\" gap=\"0\"";
    std::ostringstream xml;
    xml << "<mujoco><option timestep=\"" << exact_text(q.time_step)
        << "\" gravity=\"0 0 0\" integrator=\"Euler\" cone=\"elliptic\"/>"
        << "<worldbody><geom type=\"plane\" size=\"10 10 0.1\"" << attrs.str() << "/>"
        << "<body pos=\"0 0 0\"><inertial pos=\"0 0 0\" mass=\"" << exact_text(q.effective_mass)
        << "\" diaginertia=\"1 1 1\"/>"
        << "<joint name=\"x\" type=\"slide\" axis=\"1 0 0\"/>"
        << "<joint name=\"z\" type=\"slide\" axis=\"0 0 1\"/>"
        << "<geom type=\"sphere\" size=\"0.1\"" << attrs.str() << "/></body></worldbody></mujoco>";
    const std::string s = xml.str();
    mjVFS* vfs = new mjVFS;
    mj_defaultVFS(vfs);
    mj_makeEmptyFileVFS(vfs, "wall.xml", static_cast<int>(s.size()));
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs, "wall.xml")], s.data(), s.size());
    char error[1000] = "";
    model_ = mj_loadXML("wall.xml", vfs, error, sizeof error);
    mj_deleteVFS(vfs);
    delete vfs;
    if (model_ == nullptr) throw std::runtime_error(std::string("mj_loadXML: ") + error);
    data_ = mj_makeData(model_);
  }
  ~WallScene() {
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }
  WallScene(const WallScene&) = delete;
  WallScene& operator=(const WallScene&) = delete;

  void reset(double gap0, double vn, double vt) {
    mj_resetData(model_, data_);
    data_->qpos[1] = kRadius + gap0;
    data_->qvel[0] = vt;
    data_->qvel[1] = -vn;
  }

  WallState step() {
    mj_step(model_, data_);
    WallState s;
    s.normal_velocity = data_->qvel[1];
    s.tangential_velocity = data_->qvel[0];
    s.in_contact = data_->ncon > 0 && data_->efc_force[data_->contact[0].efc_address] > 0;
    return s;
  }

 private:
  static constexpr double kRadius = 0.1;  // m
  RecipeRequest q_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
};

RecipeRequest request(double steps_per_T, ContactMapping mapping) {
  RecipeRequest q = flat_wall_request(steps_per_T, 0.1, 0.0);
  q.mapping = mapping;
  return q;
}

WallDropResult drop(const RecipeRequest& q) {
  WallScene scene(MujocoEngine().recipe(q), q);
  return measure_wall_drop(scene, q, 0.5, 0.0);
}

class MujocoRecipe : public ::testing::TestWithParam<double> {};

// The matched recipe's flat-wall restitution error is within the error the bench reports for
// MuJoCo at that h (measure_recipe, the bore scenario) plus kSceneSpread.
// kSceneSpread = 5e-4: about 15 times the flat wall's own error, which onset phases and release on
// the step grid leave (measured with this suite at eta 0.1, M_eff 1 kg: |error| 3.3e-5 at T/20 and
// 9e-6 at T/50 for Bullet and ODE, 2.8e-5 and 4e-6 for MuJoCo), so that a recipe off by a tenth of
// a percent in K' or c' fails where the bench's own error is small.
constexpr double kSceneSpread = 5.0e-4;
TEST_P(MujocoRecipe, MatchedRestitutionWithinTheBenchError) {
  const double n = GetParam();
  MujocoEngine engine;
  const MatchedRecipeCheck c = check_matched_recipe(engine, request(n, ContactMapping::matched),
                                                    request(n, ContactMapping::textbook),
                                                    [](const RecipeRequest& q) { return drop(q); });
  ASSERT_TRUE(c.bench.measured);
  std::printf("mujoco flat wall, eta 0.1, h = T/%g: %s\n", n, c.text().c_str());
  EXPECT_TRUE(c.within_bench_error(kSceneSpread)) << c.text();
  EXPECT_TRUE(c.beats_textbook()) << c.text();
}

TEST_P(MujocoRecipe, Friction) {
  MujocoEngine engine;
  if (!engine.info().capabilities().coulomb_friction) {
    GTEST_SKIP() << "MuJoCo 2.2's friction is not Coulomb's (gradual sticking): no exact "
                    "tangential answer to compare the recipe with";
  }
}

INSTANTIATE_TEST_SUITE_P(Steps, MujocoRecipe, ::testing::Values(20.0, 50.0), [](const auto& tp) {
  return "h_T_over_" + std::to_string(static_cast<int>(tp.param));
});

}  // namespace
}  // namespace whirlbench::engines::mujoco
