// Purpose: the results of a real run as a user's tools read them. The run document must conform
// to bench/harness/results.schema.json (checked by the harness's schema checker, which is itself
// shown to reject violations), carry provenance from this build (version and commit from
// whirlbench/version.hpp, compiler, machine, date, each engine's version and precision, the
// settings each case used), state units, give every check its tolerance and reason, and come
// with one CSV per experiment holding one row per case.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>

#include "harness/experiment.hpp"
#include "harness/json_schema.hpp"
#include "harness/results.hpp"
#include "whirlbench/core/conventions.hpp"
#include "whirlbench/version.hpp"

namespace fs = std::filesystem;
using whirlbench::harness::json;

namespace {

// Whether a reason states the level it justifies: some number in it, read as written or as a
// percentage ("0.5 %" for 0.005), equals the level to rounding.
bool states_level(const std::string& reason, double level) {
  static const std::regex number(R"(([0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?)\s*(%?))");
  for (auto it = std::sregex_iterator(reason.begin(), reason.end(), number);
       it != std::sregex_iterator(); ++it) {
    double x = std::stod((*it)[1].str());
    if ((*it)[4].matched && (*it)[4].length() > 0) x /= 100.0;
    if (std::abs(x - level) <= 1e-9 * std::abs(level)) return true;
  }
  return false;
}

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
  EXPECT_EQ(doc_.at("experiments").size(), 7u);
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
  d["schema_version"] = 1;  // a document written before capabilities were per variant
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
  // Every tolerance says where its level comes from: a non-zero level is stated in its reason
  // (as the number or a percentage) with what it is made of beyond the number; a level of 0
  // (exact agreement) says what must agree; no two tolerances share a reason (a copied reason
  // cannot justify two levels).
  std::map<std::string, std::map<std::string, double>> levels;  // experiment -> name -> level
  std::map<std::string, std::string> reason_owner;
  for (const auto& e : doc_.at("experiments")) {
    const std::string exp = e.at("name").get<std::string>();
    ASSERT_FALSE(e.at("tolerances").empty()) << exp;
    for (const auto& t : e.at("tolerances")) {
      const std::string name = t.at("name").get<std::string>();
      const std::string reason = t.at("reason").get<std::string>();
      const double level = t.at("value").get<double>();
      levels[exp][name] = level;
      SCOPED_TRACE(exp + "." + name + ": " + reason);
      EXPECT_NE(reason.find(' '), std::string::npos) << "a reason is a sentence";
      EXPECT_EQ(reason.find(name), std::string::npos) << "the reason restates the name";
      if (level != 0.0) {
        EXPECT_TRUE(states_level(reason, level)) << "the reason does not state the level " << level;
        // Beyond the level: what it is derived from (the text after the stated number).
        EXPECT_GE(std::count(reason.begin(), reason.end(), ' '), 4)
            << "the reason is only a number";
      }
      const auto [it, fresh] = reason_owner.emplace(reason, exp + "." + name);
      EXPECT_TRUE(fresh) << "the same reason as " << it->second;
    }
  }
  for (const auto& c : doc_.at("cases")) {
    ASSERT_FALSE(c.at("checks").empty()) << c.at("label");
    const auto& listed = levels[c.at("experiment").get<std::string>()];
    for (const auto& k : c.at("checks")) {
      EXPECT_FALSE(k.at("reason").get<std::string>().empty());
      // Each check applies a tolerance its experiment lists, at the listed level.
      const auto t = listed.find(k.at("name").get<std::string>());
      ASSERT_NE(t, listed.end()) << c.at("label") << ": check " << k.at("name")
                                 << " is not among its experiment's tolerances";
      EXPECT_EQ(k.at("tolerance").get<double>(), t->second) << k.at("name");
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
    if (per[name] == 0) continue;  // an experiment with no case for these engines (rigid only)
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

// A check passes exactly up to its tolerance, whatever the grids of a run happen to measure
// (a real run's values are mostly far inside or far outside): |value| <= tolerance, finite.
TEST(ResultsChecks, ACheckPassesExactlyUpToItsTolerance) {
  using whirlbench::harness::Check;
  auto check = [](double value, double tolerance, bool gating = true) {
    Check c;
    c.name = "error";
    c.value = value;
    c.tolerance = tolerance;
    c.gating = gating;
    return c;
  };
  const double tol = 0.005;
  EXPECT_TRUE(check(tol, tol).passed());
  EXPECT_TRUE(check(-tol, tol).passed());
  EXPECT_TRUE(check(0.0, 0.0).passed());
  EXPECT_FALSE(check(std::nextafter(tol, 1.0), tol).passed());
  EXPECT_FALSE(check(-1.5 * tol, tol).passed());
  EXPECT_FALSE(check(std::nextafter(0.0, 1.0), 0.0).passed());
  EXPECT_FALSE(check(std::nan(""), tol).passed());
  EXPECT_FALSE(check(std::numeric_limits<double>::infinity(), tol).passed());
  // The case fails on a gating check outside its tolerance, and names it; an informational
  // (non-gating) one does not fail it.
  whirlbench::harness::CaseResult r;
  r.checks = {check(0.5 * tol, tol), check(1.5 * tol, tol, /*gating=*/false)};
  r.finalise();
  EXPECT_EQ(r.status, whirlbench::harness::CaseStatus::passed) << r.reason;
  r.checks.push_back(check(1.5 * tol, tol));
  r.checks.back().name = "restitution_vs_reference";
  r.finalise();
  EXPECT_EQ(r.status, whirlbench::harness::CaseStatus::failed);
  EXPECT_NE(r.reason.find("restitution_vs_reference"), std::string::npos) << r.reason;
  EXPECT_EQ(r.reason.find("error"), std::string::npos) << r.reason;
}
