// Purpose: the results of a real run as a user's tools read them. The run document must conform
// to bench/harness/results.schema.json (checked by the harness's schema checker, which is itself
// shown to reject violations), carry provenance from this build (version and commit from
// whirlbench/version.hpp, compiler, machine, date, each engine's version and precision, the
// settings each case used), state units, give every check its tolerance and reason, and come
// with one CSV per experiment holding one row per case.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "harness/json_schema.hpp"
#include "harness/results.hpp"
#include "whirlbench/core/conventions.hpp"
#include "whirlbench/version.hpp"

namespace fs = std::filesystem;
using whirlbench::harness::json;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Results : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::path(::testing::TempDir()) / ("whirlbench_results_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    // Every experiment, reference engine, tiny grids.
    const std::string cmd =
        std::string("WHIRLBENCH_ENGINE_PATH= '") + WHIRLBENCH_EXE +
        "' run --engines reference --quick --no-report "
        "--set restitution.eta=0.1 --set restitution.h_over_T=0.05 --set sticking.points=3 "
        "--set onset.starts=rolling --set onset.iterations=2 --set onset.reference_iterations=3 "
        "--set transients.Omega_bar_0=2.0 --set evolution.vary_mu=0.2 --set "
        "evolution.vary_eta=0.005 "
        "--set evolution.vary_omegaB_over_omega=1.15 --set evolution.vary_xi=0.1 "
        "--set evolution.map_u0=0.5 --set evolution.map_v0=0.0 --set evolution.tau_max=40 "
        "--set convergence.h_over_T=0.1 --set convergence.timing_simulated_s=0.01 --out '" +
        dir_.string() + "' 2> '" + (dir_.string() + ".log") + "'";
    const int rc = std::system(cmd.c_str());
    status_ = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    if (fs::exists(dir_ / "results.json")) doc_ = json::parse(slurp(dir_ / "results.json"));
  }
  static fs::path dir_;
  static int status_;
  static json doc_;
};
fs::path Results::dir_;
int Results::status_ = -1;
json Results::doc_;

json schema() {
  return json::parse(slurp(fs::path(WHIRLBENCH_SOURCE_DIR) / "bench/harness/results.schema.json"));
}

}  // namespace

TEST_F(Results, RunSucceeded) {
  ASSERT_EQ(status_, 0) << slurp(dir_.string() + ".log");
  ASSERT_TRUE(doc_.is_object());
  EXPECT_EQ(doc_.at("experiments").size(), 6u);
}

TEST_F(Results, DocumentConformsToTheSchema) {
  ASSERT_TRUE(doc_.is_object());
  const auto errors = whirlbench::harness::validate_against_schema(doc_, schema());
  std::string all;
  for (const auto& e : errors) all += e + "\n";
  EXPECT_TRUE(errors.empty()) << all;
  // Every per-case file is a record of the document.
  for (const auto& c : doc_.at("cases")) {
    const auto file = dir_ / "cases" / (c.at("id").get<std::string>() + ".json");
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_EQ(json::parse(slurp(file)).at("case"), c.at("case"));
  }
}

TEST_F(Results, SchemaCheckerRejectsViolations) {
  ASSERT_TRUE(doc_.is_object());
  const json s = schema();
  auto first_error = [&](json d) {
    const auto e = whirlbench::harness::validate_against_schema(d, s);
    return e.empty() ? std::string() : e.front();
  };
  json d = doc_;
  d["provenance"].erase("whirlbench_commit");
  EXPECT_NE(first_error(d).find("/provenance: missing required \"whirlbench_commit\""),
            std::string::npos);
  d = doc_;
  d["cases"][0]["status"] = "fine";
  EXPECT_NE(first_error(d).find("/cases/0/status"), std::string::npos);
  d = doc_;
  d["cases"][0]["case"]["scene"]["mass"] = "1 kg";
  EXPECT_NE(first_error(d).find("/cases/0/case/scene/mass: type string"), std::string::npos);
  d = doc_;
  d["cases"][0]["case"]["scene"]["spin"] = 4.0;  // the spin is negative by convention
  EXPECT_NE(first_error(d).find("/cases/0/case/scene/spin"), std::string::npos);
  d = doc_;
  d["cases"][0]["id"] = "not-a-hash";
  EXPECT_NE(first_error(d).find("/cases/0/id"), std::string::npos);
  d = doc_;
  d["schema_version"] = 2;
  EXPECT_NE(first_error(d).find("/schema_version"), std::string::npos);
  // A keyword the checker does not implement is refused, never skipped.
  json bad = s;
  bad["properties"]["schema"]["maxLength"] = 3;
  EXPECT_THROW(whirlbench::harness::validate_against_schema(doc_, bad), std::invalid_argument);
}

TEST_F(Results, ProvenanceComesFromThisBuild) {
  ASSERT_TRUE(doc_.is_object());
  const auto& p = doc_.at("provenance");
  EXPECT_EQ(p.at("whirlbench_version"), whirlbench::kVersion);
  EXPECT_EQ(p.at("whirlbench_commit"), whirlbench::kGitCommit);
  EXPECT_NE(p.at("compiler").get<std::string>().find("GCC"), std::string::npos);
  EXPECT_EQ(p.at("machine").at("sysname"), "Linux");
  EXPECT_FALSE(p.at("machine").at("cpu").get<std::string>().empty());
  ASSERT_EQ(p.at("engines").size(), 1u);
  EXPECT_EQ(p.at("engines")[0].at("name"), "reference");
  EXPECT_EQ(p.at("engines")[0].at("precision"), "float64");
  EXPECT_FALSE(p.at("engines")[0].at("version").get<std::string>().empty());
  EXPECT_TRUE(fs::exists(p.at("engines")[0].at("plugin").get<std::string>()));
  // Every case records the settings its engine used, and its time step in SI.
  for (const auto& c : doc_.at("cases")) {
    EXPECT_FALSE(c.at("settings_used").empty()) << c.at("label");
    const double h = c.at("case").at("settings").at("time_step").get<double>();
    const double T =
        whirlbench::kPi * std::sqrt(c.at("case").at("scene").at("mass").get<double>() /
                                    c.at("case").at("scene").at("contact_stiffness").get<double>());
    EXPECT_GT(h, 0.0);
    EXPECT_LE(h, T) << "every grid here uses h <= T";
  }
}

TEST_F(Results, UnitsTolerancesAndReasonsAreStated) {
  ASSERT_TRUE(doc_.is_object());
  const auto& u = doc_.at("units");
  EXPECT_EQ(u.at("case.scene.mass"), "kg");
  EXPECT_EQ(u.at("case.scene.contact_stiffness"), "N/m");
  EXPECT_EQ(u.at("case.settings.time_step"), "s");
  EXPECT_EQ(u.at("timing.wall_s"), "s");
  for (const auto& e : doc_.at("experiments")) {
    ASSERT_FALSE(e.at("tolerances").empty()) << e.at("name");
    for (const auto& t : e.at("tolerances"))
      EXPECT_GE(t.at("reason").get<std::string>().size(), 20u);
  }
  for (const auto& c : doc_.at("cases")) {
    ASSERT_FALSE(c.at("checks").empty()) << c.at("label");
    for (const auto& k : c.at("checks")) {
      EXPECT_FALSE(k.at("reason").get<std::string>().empty());
      // passed is what the numbers say: |value| <= tolerance.
      if (k.at("value").is_number()) {
        EXPECT_EQ(k.at("passed").get<bool>(),
                  std::abs(k.at("value").get<double>()) <= k.at("tolerance").get<double>());
      }
    }
    EXPECT_TRUE(c.at("timing").contains("wall_s"));
  }
}

TEST_F(Results, OneCsvPerExperimentWithOneRowPerCase) {
  ASSERT_TRUE(doc_.is_object());
  std::map<std::string, int> per;
  for (const auto& c : doc_.at("cases")) per[c.at("experiment").get<std::string>()]++;
  for (const auto& e : doc_.at("experiments")) {
    const std::string name = e.at("name").get<std::string>();
    std::ifstream in(dir_ / "csv" / (name + ".csv"));
    ASSERT_TRUE(in) << name;
    std::string header, line;
    std::getline(in, header);
    EXPECT_EQ(header.rfind("id,engine,label,status,reason,", 0), 0u) << header;
    EXPECT_NE(header.find("errors.primary"), std::string::npos) << header;
    int rows = 0;
    while (std::getline(in, line)) rows += !line.empty();
    EXPECT_EQ(rows, per[name]) << name;
  }
}
