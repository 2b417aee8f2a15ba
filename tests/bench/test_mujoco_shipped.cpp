// Purpose: MuJoCo as shipped (variant "shipped"): the engine declares it among its
// Capabilities::engine_defaults, the run records that and the report's engine table says so, and
// the model the adapter builds keeps MuJoCo's own contact and solver defaults, read back from the
// mjModel MuJoCo loaded (solref (0.02, 1), solimp (0.9, 0.95, 0.001, 0.5, 2), pyramidal cone,
// Newton, 100 iterations, tolerance 1e-8), where the default variant carries the scene's matched
// contact.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "cli_support.hpp"
#include "harness/json_util.hpp"

using namespace wbtest;

namespace {

class MujocoShipped : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_path("shipped");
    found_ = engines_found(dir_).count("mujoco") == 1;
    if (!found_) return;
    status_ =
        sh(wb_command() +
           " run restitution --quick --engines mujoco,mujoco:shipped --set restitution.eta=0.1 "
           "--set restitution.h_over_T=0.02 --set restitution.mappings=matched --out '" +
           dir_.string() + "' > '" + dir_.string() + ".log' 2>&1");
    if (fs::exists(dir_ / "results.json"))
      doc_ = whirlbench::harness::read_json_file(dir_ / "results.json");
  }
  static fs::path dir_;
  static bool found_;
  static int status_;
  static json doc_;
};
fs::path MujocoShipped::dir_;
bool MujocoShipped::found_ = false;
int MujocoShipped::status_ = -1;
json MujocoShipped::doc_;

}  // namespace

TEST_F(MujocoShipped, IsDeclaredAndShownAsTheEnginesOwnDefaults) {
  if (!found_) GTEST_SKIP() << "the MuJoCo plugin is not built: NOT checked";
  ASSERT_EQ(status_, 0) << slurp(dir_.string() + ".log");
  bool declared = false;
  for (const auto& e : doc_.at("provenance").at("engines")) {
    if (e.at("name") != "mujoco") continue;
    for (const auto& v : e.at("variants")) {
      declared = declared || (v.at("name") == "shipped" && v.at("engine_defaults") == true);
    }
  }
  EXPECT_TRUE(declared);
  const std::string html = slurp(dir_ / "report.html");
  EXPECT_NE(html.find("shipped (compliant, the engine's own contact defaults"), std::string::npos);
}

TEST_F(MujocoShipped, KeepsMujocosContactAndSolverDefaults) {
  if (!found_) GTEST_SKIP() << "the MuJoCo plugin is not built: NOT checked";
  ASSERT_EQ(status_, 0) << slurp(dir_.string() + ".log");
  std::map<std::string, json> used;  // engine label -> settings_used
  for (const auto& r : doc_.at("cases"))
    used[r.at("engine").get<std::string>()] = r.at("settings_used");
  ASSERT_EQ(used.count("mujoco:shipped"), 1u);
  ASSERT_EQ(used.count("mujoco:native"), 1u);
  const json& s = used.at("mujoco:shipped");
  auto starts = [](const json& v, const std::string& p) {
    return v.get<std::string>().rfind(p, 0) == 0;
  };
  // MuJoCo 2.2's defaults (mjs default geom and option), as the loaded model holds them.
  EXPECT_TRUE(starts(s.at("solref"), "0.02 1 ")) << s.at("solref");
  EXPECT_TRUE(starts(s.at("solimp"), "0.90000000000000002 0.94999999999999996 0.001 0.5 2 "))
      << s.at("solimp");
  EXPECT_EQ(s.at("cone"), "pyramidal");
  EXPECT_EQ(s.at("solver"), "Newton");
  EXPECT_TRUE(starts(s.at("solver_iterations"), "100 ")) << s.at("solver_iterations");
  EXPECT_EQ(s.at("solver_tolerance"), "1e-08");
  EXPECT_EQ(s.at("variant"), "shipped");
  // The default variant carries the scene's matched contact instead (solref in MuJoCo's direct
  // form, -k -b; elliptic cone; the suite's 50 iterations).
  const json& n = used.at("mujoco:native");
  EXPECT_TRUE(starts(n.at("solref"), "-")) << n.at("solref");
  EXPECT_EQ(n.at("cone"), "elliptic");
  EXPECT_EQ(n.at("solver_iterations"), "50");
}
