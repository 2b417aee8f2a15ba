// Purpose: check the command line's shared pieces on their own: scene files (TOML, SI) and scene
// JSON read back what was written and refuse unknown or missing keys and bad values by name; the
// atomic file writer leaves either the whole file or nothing; non-finite numbers never reach the
// JSON text as numbers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/bad_input.hpp"
#include "common/json_output.hpp"
#include "common/scene_io.hpp"
#include "support/near.hpp"
#include "whirlbench/core/errors.hpp"

namespace whirlbench::cli {
namespace {

namespace fs = std::filesystem;

// A scene with no two fields alike, so that a swapped field cannot go unnoticed.
Scene distinct_scene() {
  return Scene{.mass = 2.5,
               .disk_radius = 0.31,
               .bore_radius = 0.37,
               .contact_stiffness = 3.3e5,
               .contact_damping = 0.15,
               .friction = 0.27,
               .spin = -11.0,
               .bending_frequency = 7.0,
               .bending_damping = 0.05,
               .initial = InitialState{0.06, 0.4, -0.2, 1.7}};
}

void expect_same_scene(const Scene& a, const Scene& b) {
  // Written with 17 significant digits: doubles round-trip exactly.
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.disk_radius, b.disk_radius);
  EXPECT_EQ(a.bore_radius, b.bore_radius);
  EXPECT_EQ(a.contact_stiffness, b.contact_stiffness);
  EXPECT_EQ(a.contact_damping, b.contact_damping);
  EXPECT_EQ(a.friction, b.friction);
  EXPECT_EQ(a.spin, b.spin);
  EXPECT_EQ(a.bending_frequency, b.bending_frequency);
  EXPECT_EQ(a.bending_damping, b.bending_damping);
  EXPECT_EQ(a.initial.rho, b.initial.rho);
  EXPECT_EQ(a.initial.theta, b.initial.theta);
  EXPECT_EQ(a.initial.rho_dot, b.initial.rho_dot);
  EXPECT_EQ(a.initial.theta_dot, b.initial.theta_dot);
}

const char* kSceneText = R"(
mass = 1
disk_radius = 0.5
bore_radius = 0.6
contact_stiffness = 1.0e6
contact_damping = 0.1
friction = 0.2
spin = -4.0
bending_frequency = 10
bending_damping = 0.1
)";

std::string bad_input_message(const std::string& text) {
  try {
    (void)parse_scene_toml(text, "test.toml");
  } catch (const BadInput& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(SceneToml, RoundTripsEveryField) {
  const Scene s = distinct_scene();
  expect_same_scene(s, parse_scene_toml(scene_to_toml(s), "written.toml"));
}

TEST(SceneToml, AcceptsIntegersAndDefaultsTheInitialStateToRestAtTheCentre) {
  const Scene s = parse_scene_toml(kSceneText);
  EXPECT_EQ(s.mass, 1.0);
  EXPECT_EQ(s.bending_frequency, 10.0);
  EXPECT_EQ(s.initial.rho, 0.0);
  EXPECT_EQ(s.initial.theta_dot, 0.0);
}

TEST(SceneToml, RefusesUnknownMissingAndMistypedKeysByName) {
  const std::string unknown = bad_input_message(std::string(kSceneText) + "stiffness = 3\n");
  EXPECT_NE(unknown.find("unknown key 'stiffness'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("test.toml"), std::string::npos) << unknown;

  std::string text = kSceneText;
  text.erase(text.find("friction = 0.2\n"), std::string("friction = 0.2\n").size());
  const std::string missing = bad_input_message(text);
  EXPECT_NE(missing.find("missing key 'friction'"), std::string::npos) << missing;

  const std::string typed = bad_input_message(std::string(kSceneText) + "[initial]\nrho = 'a'\n");
  EXPECT_NE(typed.find("initial.rho"), std::string::npos) << typed;

  const std::string partial =
      bad_input_message(std::string(kSceneText) + "[initial]\nrho = 0.05\ntheta = 0\n");
  EXPECT_NE(partial.find("missing key 'initial.rho_dot'"), std::string::npos) << partial;

  const std::string syntax = bad_input_message("mass = = 1\n");
  EXPECT_NE(syntax.find("not valid TOML"), std::string::npos) << syntax;
  EXPECT_EQ(syntax.find('\n'), std::string::npos) << "messages are one line";
}

TEST(SceneToml, ValuesAreValidatedByTheSceneValidation) {
  std::string text = kSceneText;
  text.replace(text.find("spin = -4.0"), std::string("spin = -4.0").size(), "spin = 4.0");
  try {
    (void)parse_scene_toml(text);
    FAIL() << "a positive spin was accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "spin");
  }
}

TEST(SceneToml, UnreadableFileIsBadInput) {
  EXPECT_THROW((void)read_scene_file("no/such/scene.toml"), BadInput);
}

TEST(SceneJson, RoundTripsAndStatesUnitsAndScaledGroups) {
  const Scene s = distinct_scene();
  const Json j = scene_to_json(s);
  expect_same_scene(s, scene_from_json(Json::parse(j.dump())));
  EXPECT_EQ(j.at("units").at("contact_stiffness"), "N/m");
  EXPECT_EQ(j.at("units").at("initial.theta_dot"), "rad/s");
  // The scaled groups, computed here by hand from the SI fields (conventions.hpp).
  const double L = s.bore_radius - s.disk_radius;
  const auto& scaled = j.at("scaled");
  // Same arithmetic in another order: a few ulps.
  const double tol = 1e-14;
  EXPECT_NEAR(scaled.at("omega_bar").get<double>(), 0.31 * 11.0 / (L * 7.0), tol * 10);
  EXPECT_NEAR(scaled.at("kappa").get<double>() / (3.3e5 / (2.5 * 49.0)), 1.0, tol);
  EXPECT_NEAR(scaled.at("alpha").get<double>(), 0.05 / 0.27, tol);
  EXPECT_NEAR(scaled.at("beta").get<double>(), std::sqrt(1.0 + std::pow(0.05 / 0.27, 2)), tol);
  EXPECT_NEAR(scaled.at("radius_ratio").get<double>(), 0.31 / L, tol * 10);
}

TEST(SceneJson, FrictionlessSceneHasNoAlphaButSaysWhy) {
  Scene s = distinct_scene();
  s.friction = 0.0;
  const Json j = Json::parse(to_json_text(scene_to_json(s), false));
  EXPECT_TRUE(j.at("scaled").at("alpha").is_null());
  EXPECT_TRUE(j.at("scaled").contains("alpha_note"));
}

TEST(SceneJson, RefusesUnknownKeys) {
  Json j = scene_to_json(distinct_scene());
  j["colour"] = "red";
  EXPECT_THROW((void)scene_from_json(j), BadInput);
}

TEST(ScaledInitialState, PolarToCartesianInGapUnits) {
  Scene s = distinct_scene();
  const double L = s.bore_radius - s.disk_radius;
  s.initial = InitialState{L, kPi / 2, 0.0, 2.0};  // at the wall on +y, moving in -x at rho theta'
  const ModelState m = s.scaled_initial_state();
  // cos(pi/2) is 6e-17, not 0.
  EXPECT_CLOSE(m, (ModelState{0.0, 1.0, -L * 2.0 / (L * s.bending_frequency), 0.0}), 1e-15);
}

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("whirlbench_atomic_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {}));
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  fs::path dir_;
};

TEST_F(AtomicFileTest, CommitWritesTheWholeFile) {
  const fs::path p = dir_ / "out.csv";
  {
    AtomicFileWriter w(p);
    w << "a,b\n"
      << "1,2\n";
    EXPECT_FALSE(fs::exists(p)) << "visible before commit";
    w.commit();
  }
  EXPECT_EQ(read(p), "a,b\n1,2\n");
  EXPECT_EQ(entries(), 1u) << "a temporary file was left behind";
}

TEST_F(AtomicFileTest, NoCommitLeavesNothingAndKeepsTheOldFile) {
  const fs::path p = dir_ / "out.csv";
  write_file_atomically(p, "old\n");
  {
    AtomicFileWriter w(p);
    w << std::string(3 << 20, 'x');  // more than the writer's buffer: reaches the disk
  }
  EXPECT_EQ(read(p), "old\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFileTest, MissingDirectoryIsBadInputAndCreatesNothing) {
  EXPECT_THROW(AtomicFileWriter(dir_ / "missing" / "out.csv"), BadInput);
  EXPECT_EQ(entries(), 0u);
}

TEST(JsonOutput, NonFiniteNumbersBecomeNullWithANote) {
  Json j = Json::object();
  set_number(j, "tau_end", std::numeric_limits<double>::infinity(), "never ends");
  set_number(j, "x", 1.5);
  j["nested"] = {{"y", std::nan("")}};
  const Json back = Json::parse(to_json_text(j, true));
  EXPECT_TRUE(back.at("tau_end").is_null());
  EXPECT_EQ(back.at("tau_end_note"), "never ends");
  EXPECT_EQ(back.at("x"), 1.5);
  EXPECT_TRUE(back.at("nested").at("y").is_null());
  EXPECT_EQ(back.at("nested").at("y_note"), "value is nan");
  // Json::parse above would have refused a bare inf or nan token: the text is valid JSON.
}

TEST(BadInputMessages, AreOneLine) {
  EXPECT_EQ(std::string(BadInput("a\nb\r\n c").what()), "a b c");
}

}  // namespace
}  // namespace whirlbench::cli
