// Purpose: the onset experiment's faceted-bore check, end to end through the whirlbench
// executable: a rolling start at 1.05 of eq 20's omega_bar_lim is kept and one at 0.95 is lost,
// on a faceted bore that the engine really collides with. Run with the reference plus ODE (the
// engine whose trimesh collider passes the check at some facet count), two facet counts, only
// the check's cases (--case), so that it takes a few seconds.
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>

#include "cli_support.hpp"
#include "harness/json_util.hpp"

using namespace wbtest;

namespace {

const std::string kPlan =
    wb_command() + " run onset --quick --engines reference,ode --set onset.facets=64,256";

class FacetedOnset : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_path("faceted");
    const fs::path list = dir_.string() + "_list.txt";
    if (sh(kPlan + " --list-cases > '" + list.string() + "' 2>&1") != 0) return;
    ode_ = slurp(list).find("ode:step") != std::string::npos;
    // The faceted check's cases: their ids from the plan (ids change with the case identity).
    std::string cases;
    std::istringstream in(slurp(list));
    std::string line;
    while (std::getline(in, line)) {
      if (line.find("faceted check") != std::string::npos) cases += " --case " + line.substr(0, 16);
    }
    status_ = sh(kPlan + cases + " --no-report --out '" + dir_.string() + "' > '" + dir_.string() +
                 ".log' 2>&1");
    if (!fs::exists(dir_ / "results.json")) return;
    const json doc = whirlbench::harness::read_json_file(dir_ / "results.json");
    for (const auto& r : doc.at("cases")) {
      if (r.at("case").at("params").value("check", std::string()) == "faceted_onset")
        by_facets_[r.at("case").at("params").at("facets").get<int>()] = r;
    }
  }
  static fs::path dir_;
  static int status_;
  static bool ode_;
  static std::map<int, json> by_facets_;
};
fs::path FacetedOnset::dir_;
int FacetedOnset::status_ = -1;
bool FacetedOnset::ode_ = false;
std::map<int, json> FacetedOnset::by_facets_;

}  // namespace

// 256 facets (radial error R (1 - cos(pi/256)) = 4.5e-5 m): ODE keeps the rolling start at 1.05
// and loses it at 0.95, as the reference integrator on the exact wall does; the engine reports
// the faceted bore it built and its cylinder-trimesh collider reports several points per step
// (12 at most, measured with `whirlbench run onset --quick --engines ode --set onset.facets=256`),
// where its exact-bore collider reports one.
TEST_F(FacetedOnset, KeptAboveAndLostBelowTheLimitOnTheFacetedBore) {
  if (!ode_) GTEST_SKIP() << "the ODE plugin is not built: the faceted onset check was NOT run";
  ASSERT_TRUE(status_ == 0) << slurp(dir_.string() + ".log");
  ASSERT_EQ(by_facets_.size(), 2u) << slurp(dir_.string() + ".log");
  const json& r = by_facets_.at(256);
  const auto& m = r.at("measured");
  EXPECT_EQ(r.at("status"), "passed") << r.at("reason");
  EXPECT_EQ(m.at("kept_at_1.05"), true) << m.dump();
  EXPECT_EQ(m.at("kept_at_0.95"), false) << m.dump();
  EXPECT_EQ(r.at("reference").at("kept_at_1.05"), true);
  EXPECT_EQ(r.at("reference").at("kept_at_0.95"), false);
  EXPECT_EQ(r.at("errors").at("wrong_outcomes"), 0);
  // The bore the engine built and collided with.
  EXPECT_EQ(r.at("settings_used").at("bore"), "faceted");
  EXPECT_EQ(r.at("settings_used").at("facets"), "256");
  EXPECT_GT(m.at("contact_points_max").get<int>(), 1) << m.dump();
}

// The check can fail: at 64 facets (radial error 7.2e-4 m, 38 times the static penetration of
// 1.9e-5 m) ODE's disk leaves the wall at 1.05 as well (measured with the same command and
// --set onset.facets=64), so the case fails with one wrong outcome, while on the exact bore its
// bisection puts the threshold at 1.003 of eq 20 at the same mu = 0.2, xi = 0.1 (`whirlbench run
// onset --quick --engines ode`), well below 1.05. Should a change to ODE's faceted contact make it
// hold at 64 facets, this expectation is to be measured again, not widened.
TEST_F(FacetedOnset, TheCheckFailsAnEngineThatLosesContactOnTheFacets) {
  if (!ode_) GTEST_SKIP() << "the ODE plugin is not built: the faceted onset check was NOT run";
  ASSERT_EQ(by_facets_.count(64), 1u) << slurp(dir_.string() + ".log");
  const json& r = by_facets_.at(64);
  EXPECT_EQ(r.at("status"), "failed");
  EXPECT_EQ(r.at("measured").at("kept_at_1.05"), false) << r.at("measured").dump();
  EXPECT_EQ(r.at("measured").at("kept_at_1.05_decided_by"), "left the wall");
  EXPECT_EQ(r.at("errors").at("wrong_outcomes"), 1);
  EXPECT_EQ(r.at("reference").at("kept_at_1.05"), true);  // the exact wall keeps it
  EXPECT_EQ(r.at("settings_used").at("facets"), "64");
}
