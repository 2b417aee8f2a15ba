// Purpose: `whirlbench recipe` end to end: every input validated (exit 2 naming the parameter,
// nothing on stdout), a mapping that does not exist refused with the largest usable h, the printed
// numbers those of the engines' mappings (engines/contact_mapping.hpp; MuJoCo's by the eigenvalue
// identity its matched form is built on), the rigid-engine restitution note with both numbers,
// and docs/recipes.md equal to what `whirlbench recipe --table-for-docs` prints now.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include "cli_support.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/contact_mapping.hpp"

namespace {

using wbtest::json;
using wbtest::run_wb;

const std::string kBase = "recipe --stiffness 1e6 --damping-ratio 0.1 --mass 1 --step 6.2832e-5";

class RecipeCli : public ::testing::Test {
 protected:
  std::filesystem::path dir = wbtest::fresh_dir("recipe");
};

json recipe_named(const json& out, const std::string& mapping) {
  for (const auto& r : out.at("recipes")) {
    if (r.at("mapping") == mapping) return r;
  }
  ADD_FAILURE() << "no " << mapping << " recipe";
  return json::object();
}

double parameter(const json& recipe, const std::string& name) {
  for (const auto& p : recipe.at("parameters")) {
    if (p.at("name") == name) return p.at("value").get<double>();
  }
  ADD_FAILURE() << "no parameter " << name;
  return NAN;
}

TEST_F(RecipeCli, BadInputNamesTheParameterAndExits2) {
  struct Bad {
    std::string args, names;
  };
  const Bad cases[] = {
      {"recipe --engine ode --stiffness -1 --damping-ratio 0.1 --mass 1 --step 1e-4",
       "--stiffness"},
      {"recipe --engine ode --stiffness 1e6 --damping-ratio 1 --mass 1 --step 1e-4",
       "--damping-ratio"},
      {"recipe --engine ode --stiffness 1e6 --damping-ratio 0.1 --mass 0 --step 1e-4", "--mass"},
      {"recipe --engine ode --stiffness 1e6 --damping-ratio 0.1 --mass 1", "--step"},
      {"recipe --engine ode --stiffness 1e6 --damping-ratio 0.1 --mass 1 --step nan", "--step"},
      {kBase + " --engine ode --friction -0.1", "--friction"},
      {kBase + " --engine ode --mapping exact", "--mapping"},
      {kBase + " --engine ode --set colour=1", "--set"},
      {kBase + " --engine nosuchengine", "nosuchengine"},
      {kBase + " --engine ode:nosuchvariant", "variant"},
      {kBase + " --engine ode --format xml", "--format"},
      {"recipe --engine ode --stiffness 1e6 --damping-ratio 0.1 --mass 1 --step abc", "--step"},
  };
  for (const Bad& b : cases) {
    const auto r = run_wb(b.args, dir);
    EXPECT_EQ(r.status, 2) << b.args << "\n" << r.err;
    EXPECT_NE(r.err.find(b.names), std::string::npos) << b.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << b.args << "\n" << r.out;
  }
}

TEST_F(RecipeCli, AStepTooLargeIsRefusedWithTheLargestUsableStep) {
  // The Kelvin-Voigt contact at K = 1e6 N/m, M = 1 kg, eta = 0.1 lasts tau_I sqrt(M/K) s.
  const double tc = whirlbench::contact_duration(0.1) * 1e-3;
  const auto r = run_wb("recipe --engine ode --stiffness 1e6 --damping-ratio 0.1 --mass 1 --step " +
                            std::to_string(1.5 * tc) + " --no-measure",
                        dir);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("time_step"), std::string::npos) << r.err;
  char largest[40];
  std::snprintf(largest, sizeof largest, "%.6g", tc);
  EXPECT_NE(r.err.find(largest), std::string::npos) << r.err;
  // The matched ERP/CFM at eta = 0 does not exist (CFM infinite): refused, naming the ratio.
  const auto z = run_wb(
      "recipe --engine ode --stiffness 1e6 --damping-ratio 0 --mass 1 --step 1e-4 --mapping "
      "matched --no-measure",
      dir);
  EXPECT_EQ(z.status, 2) << z.err;
  EXPECT_NE(z.err.find("damping_ratio"), std::string::npos) << z.err;
}

TEST_F(RecipeCli, OdeAndBulletPrintTheContactMapping) {
  for (const std::string engine : {"ode", "bullet"}) {
    const auto r = run_wb(kBase + " --engine " + engine + " --no-measure", dir);
    if (r.status == 2 && r.err.find("engine") != std::string::npos) {
      GTEST_SKIP() << engine << " is not built: " << r.err;
    }
    ASSERT_EQ(r.status, 0) << r.err;
    const json out = json::parse(r.out);
    for (const auto m : {whirlbench::engines::ContactMapping::textbook,
                         whirlbench::engines::ContactMapping::matched}) {
      const json rec = recipe_named(out, whirlbench::engines::to_string(m));
      const auto sd = whirlbench::engines::effective_spring_damper(m, 1e6, 0.1, 1.0, 6.2832e-5);
      const auto ec = whirlbench::engines::erp_cfm(sd, 6.2832e-5);
      const std::string erp = engine == "ode" ? "soft_erp" : "contact_erp";
      const std::string cfm = engine == "ode" ? "soft_cfm" : "contact_cfm";
      EXPECT_DOUBLE_EQ(parameter(rec, erp), ec.erp) << engine;
      EXPECT_DOUBLE_EQ(parameter(rec, cfm), ec.cfm) << engine;
      if (engine == "bullet") {
        EXPECT_DOUBLE_EQ(parameter(rec, "contact_stiffness"), sd.stiffness);
        EXPECT_DOUBLE_EQ(parameter(rec, "contact_damping"), sd.damping);
      }
    }
  }
}

TEST_F(RecipeCli, MujocoMatchedSolrefHasTheExactStepEigenvalues) {
  const double h = 6.2832e-5;
  const auto r = run_wb(kBase + " --engine mujoco --mapping matched --no-measure", dir);
  if (r.status == 2 && r.err.find("engine") != std::string::npos) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.status, 0) << r.err;
  const json rec = recipe_named(json::parse(r.out), "matched");
  const double k = -parameter(rec, "solref[0]"), b = -parameter(rec, "solref[1]");
  // MuJoCo's symplectic Euler step of x'' = -k x - b x' has det = 1 - h b and
  // trace = 2 - h b - h^2 k; the exact flow over h: det = q^2, trace = 2 q cos(wd h).
  const double w = 1e3, wd = w * std::sqrt(1.0 - 0.01), q = std::exp(-0.1 * w * h);
  EXPECT_NEAR(1.0 - h * b, q * q, 1e-12);
  EXPECT_NEAR(2.0 - h * b - h * h * k, 2.0 * q * std::cos(wd * h), 1e-12);
  EXPECT_DOUBLE_EQ(parameter(rec, "solimp[0]"), 0.9999);
}

TEST_F(RecipeCli, ShippedBulletGetsXOfEtaWithBothNumbersExplained) {
  const auto r = run_wb(kBase + " --engine bullet:shipped --no-measure", dir);
  if (r.status == 2 && r.err.find("engine") != std::string::npos) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.status, 0) << r.err;
  const json out = json::parse(r.out);
  ASSERT_EQ(out.at("recipes").size(), 1u);  // the mapping does not apply: one recipe
  const json& rec = out.at("recipes").at(0);
  EXPECT_DOUBLE_EQ(parameter(rec, "restitution"), whirlbench::restitution_coefficient(0.1));
  char classic[40];
  std::snprintf(classic, sizeof classic, "%.6g", whirlbench::restitution_at_zero_penetration(0.1));
  EXPECT_NE(rec.at("notes").dump().find(classic), std::string::npos) << rec.at("notes").dump();
}

TEST_F(RecipeCli, ReferenceIsTheKelvinVoigtLawItself) {
  const auto r = run_wb(kBase + " --engine reference", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const json rec = json::parse(r.out).at("recipes").at(0);
  EXPECT_DOUBLE_EQ(parameter(rec, "contact_stiffness"), 1e6);
  EXPECT_DOUBLE_EQ(parameter(rec, "contact_damping_coefficient"), 2.0 * 0.1 * 1e3);
  // The exact integrator measured like an engine: its restitution is the reference's up to the
  // observer's sampling (u+ read at the first sample after release, with the bending load acting
  // in between): measured 1.2e-6 at this h = T/50 (1.8e-5 at T/20, docs/recipes.md); 1e-5.
  EXPECT_LT(std::abs(rec.at("measured").at("restitution_error").get<double>()), 1e-5);
}

// A mapping one engine lacks (Simbody has no textbook form of its continuous law) is reported
// beside the other under --mapping both, and refused (exit 2) when asked for alone; a rigid
// engine's recipe is one recipe, measured (Box2D's reset accepts only the default mapping).
TEST_F(RecipeCli, AMappingAnEngineLacksIsListedNotFatal) {
  const auto both = run_wb(kBase + " --engine simbody", dir);
  if (both.status == 2 && both.err.find("'simbody'") != std::string::npos &&
      both.err.find("not") != std::string::npos && both.err.find("textbook") == std::string::npos) {
    GTEST_SKIP() << "simbody is not built: " << both.err;
  }
  ASSERT_EQ(both.status, 0) << both.err;
  const json out = json::parse(both.out);
  ASSERT_EQ(out.at("recipes").size(), 1u);
  EXPECT_EQ(out.at("recipes").at(0).at("mapping"), "matched");
  ASSERT_TRUE(out.contains("mappings_refused"));
  EXPECT_EQ(out.at("mappings_refused").at(0).at("mapping"), "textbook");
  const auto alone = run_wb(kBase + " --engine simbody --mapping textbook", dir);
  EXPECT_EQ(alone.status, 2);
  EXPECT_NE(alone.err.find("textbook"), std::string::npos) << alone.err;
  EXPECT_TRUE(alone.out.empty());

  const auto rigid = run_wb(kBase + " --engine box2d", dir);
  if (rigid.status == 2) GTEST_SKIP() << "box2d is not built: " << rigid.err;
  ASSERT_EQ(rigid.status, 0) << rigid.err;
  const json rj = json::parse(rigid.out);
  ASSERT_EQ(rj.at("recipes").size(), 1u);
  EXPECT_EQ(rj.at("recipes").at(0).at("mapping"), "does not apply");
  EXPECT_EQ(rj.at("recipes").at(0).at("contact_law"), "rigid");
  EXPECT_TRUE(rj.at("recipes").at(0).at("measured").at("measured").get<bool>());
}

TEST_F(RecipeCli, DocsTableIsCurrent) {
  const auto r = run_wb("recipe --table-for-docs", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string docs =
      wbtest::slurp(std::filesystem::path(WHIRLBENCH_SOURCE_DIR) / "docs" / "recipes.md");
  // The table has a section per engine plugin found: a build without some of the plugins the
  // committed table was generated with cannot reproduce it (and says which are missing).
  const auto sections = [](const std::string& text) {
    std::set<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("## ", 0) == 0) out.insert(line.substr(3));
    }
    return out;
  };
  const std::set<std::string> built = sections(r.out), committed = sections(docs);
  std::string missing;
  for (const std::string& s : committed) {
    if (built.count(s) == 0) missing += " " + s;
  }
  if (!missing.empty() &&
      std::includes(committed.begin(), committed.end(), built.begin(), built.end())) {
    GTEST_SKIP() << "docs/recipes.md has sections for engines this build lacks:" << missing;
  }
  EXPECT_EQ(r.out, docs) << "docs/recipes.md is stale: regenerate it with "
                            "`whirlbench recipe --table-for-docs > docs/recipes.md`";
}

}  // namespace
