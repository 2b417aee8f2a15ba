// Purpose: the verdicts of the report's "paper claims" section and of its summary, computed from
// synthetic run documents whose answer is known: each claim's supports / contradicts / mixed /
// no data verdicts, "not evidence" for an engine that fails the claim's precondition (Coulomb
// friction), eq 20's 2 % band at both sides of its edge; and the summary's cheapest passing
// setting (largest h, then fewest iterations), stress settings counted apart, informational
// experiments never counted as passed, every unhealthy case listed with its command.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "harness/report.hpp"
#include "harness/summary.hpp"

using whirlbench::harness::json;
using whirlbench::harness::paper_claims;
using whirlbench::harness::settings_summary;

namespace {

// An onset threshold row as the onset experiment's summary writes it ("reference" stands for an
// engine exact between steps: scored against itself).
json onset_row(const std::string& engine, double mu, double xi, double threshold, double eq20,
               double reference) {
  const bool exact = engine == "reference";
  return json{{"engine", engine},
              {"setting", exact ? "exact integrator" : "matched/exact"},
              {"scored_against", exact ? "reference integrator (itself)" : "reference integrator"},
              {"start", "rolling"},
              {"mu", mu},
              {"xi", xi},
              {"threshold", threshold},
              {"reference", reference},
              {"eq20", eq20}};
}

json source(const std::string& name, const json& fractions, const std::string& direction) {
  return json{{"source", name}, {"precession_fraction", fractions}, {"direction", direction}};
}

json trend(const std::string& parameter, const json& values, const json& sources) {
  return json{
      {"parameter", parameter}, {"values", values}, {"sources", sources}, {"grid_states", 4}};
}

json provenance() {
  // The capabilities the claims read (engine-level flags, as documents before per-variant
  // capabilities wrote them): the reference engine is exact between steps.
  return json{{"engines", json::array({json{{"name", "reference"},
                                            {"coulomb_friction", true},
                                            {"exact_between_steps", true}},
                                       json{{"name", "ode"}, {"coulomb_friction", true}},
                                       json{{"name", "mujoco"}, {"coulomb_friction", false}}})}};
}

// Findings of the claim whose title starts with `claim`, by source.
std::map<std::string, json> findings(const json& claims, const std::string& claim) {
  std::map<std::string, json> out;
  for (const auto& c : claims) {
    if (c.at("claim").get<std::string>().rfind(claim, 0) != 0) continue;
    for (const auto& f : c.at("findings")) out[f.at("source").get<std::string>()] = f;
  }
  return out;
}

std::string verdict(const std::map<std::string, json>& f, const std::string& source) {
  const auto it = f.find(source);
  return it == f.end() ? std::string("<absent>") : it->second.at("verdict").get<std::string>();
}

json document(const json& onset_rows, const json& trends) {
  return json{{"provenance", provenance()},
              {"experiments",
               json::array({json{{"name", "onset"}, {"summary", {{"thresholds", onset_rows}}}},
                            json{{"name", "evolution"}, {"summary", {{"trends", trends}}}}})}};
}

}  // namespace

TEST(Claims, TrendVerdictsFollowTheDirectionAndThePrecondition) {
  const json values = json::array({0.05, 0.2, 0.5});
  const json trends = json::array(
      {trend("mu", values,
             json::array({source("ode:step", {0.1, 0.4, 0.9}, "increasing"),
                          source("reference", {0.9, 0.4, 0.1}, "decreasing"),
                          source("mujoco:native", {0.1, 0.4, 0.9}, "increasing"),
                          source("reference integrator", {0.1, 0.6, 0.3}, "mixed"),
                          source("impact map (rigid)", {nullptr, nullptr, nullptr}, "no data")})),
       trend("eta", values,
             json::array({source("ode:step", {0.5, 0.5, 0.5}, "flat"),
                          source("mujoco:native", {0.1, 0.4, 0.9}, "increasing")})),
       trend("xi", values, json::array({source("mujoco:native", {0.9, 0.4, 0.1}, "decreasing")}))});
  const json claims = paper_claims(document(json::array(), trends));

  const auto friction = findings(claims, "Friction favours");
  EXPECT_EQ(verdict(friction, "ode:step (evolution)"), "supports");
  EXPECT_EQ(verdict(friction, "reference engine (evolution)"), "contradicts");
  EXPECT_EQ(verdict(friction, "reference integrator (evolution)"), "mixed");
  EXPECT_EQ(verdict(friction, "impact map (rigid) (evolution)"), "no data");
  // MuJoCo's rising fraction would "support": its friction is not Coulomb, so it is no evidence,
  // with the reason and what it would have been.
  const json& mj = friction.at("mujoco:native (evolution)");
  EXPECT_EQ(mj.at("verdict"), "not evidence");
  EXPECT_NE(mj.at("reason").get<std::string>().find("not Coulomb"), std::string::npos);
  EXPECT_NE(mj.at("evidence").get<std::string>().find("would be 'supports'"), std::string::npos);

  const auto damping = findings(claims, "Contact damping");
  EXPECT_EQ(verdict(damping, "ode:step (evolution)"), "no effect seen");
  EXPECT_EQ(verdict(damping, "mujoco:native (evolution)"), "not evidence");
  // Bending damping's evolution trend has no friction precondition: MuJoCo's counts.
  EXPECT_EQ(verdict(findings(claims, "Bending damping"), "mujoco:native (evolution)"), "supports");
}

TEST(Claims, OnsetTrendsAndTheEq20BandOfTwoPercent) {
  // Eq 20 for xi = 0.1: mu = 0.2 -> 1.618, mu = 0.4 -> 1.281 (falls with mu: friction favours).
  const double lim_a = 1.618033988749895, lim_b = 1.2807764064044151;
  json rows = json::array({
      // ode inside the band at both points: 1.99 % and -1.99 %.
      onset_row("ode:step", 0.2, 0.1, lim_a * 1.0199, lim_a, lim_a),
      onset_row("ode:step", 0.4, 0.1, lim_b * 0.9801, lim_b, lim_b),
      // bullet just outside at one point: 2.01 %.
      onset_row("bullet:si", 0.2, 0.1, lim_a * 1.0201, lim_a, lim_a),
      onset_row("bullet:si", 0.4, 0.1, lim_b, lim_b, lim_b),
      // mujoco inside the band, but not Coulomb.
      onset_row("mujoco:native", 0.2, 0.1, lim_a, lim_a, lim_a),
      onset_row("mujoco:native", 0.4, 0.1, lim_b, lim_b, lim_b),
      // the reference engine's threshold rises with mu: contradicts eq 20's trend.
      onset_row("reference", 0.2, 0.1, 1.2, lim_a, lim_a),
      onset_row("reference", 0.4, 0.1, 1.3, lim_b, lim_b),
  });
  const json claims = paper_claims(document(rows, json::array()));
  const auto band = findings(claims, "Eq 20");
  EXPECT_EQ(verdict(band, "ode:step matched/exact (rolling start)"), "supports");
  EXPECT_EQ(verdict(band, "bullet:si matched/exact (rolling start)"), "deviates");
  EXPECT_EQ(verdict(band, "reference integrator (rolling start)"), "supports");
  EXPECT_EQ(verdict(band, "mujoco:native matched/exact (rolling start)"), "not evidence");

  const auto friction = findings(claims, "Friction favours");
  EXPECT_EQ(verdict(friction, "ode:step matched/exact (onset)"), "supports");
  EXPECT_EQ(verdict(friction, "reference engine (onset)"), "contradicts");
  EXPECT_EQ(verdict(friction, "eq 20 (rigid limit) (onset)"), "supports");
  EXPECT_EQ(verdict(friction, "mujoco:native matched/exact (onset)"), "not evidence");
  // One value of xi only: no trend in xi.
  EXPECT_EQ(verdict(findings(claims, "Bending damping"), "ode:step matched/exact (onset)"),
            "no data");
}

namespace {

// A case record as the runner writes it (only the fields the summary reads).
json record(const std::string& experiment, const std::string& engine, const std::string& variant,
            const std::string& mapping, double h_over_T, int iterations, const std::string& status,
            double cpu_s = 0.01, double simulated_s = 0.1) {
  const double T = 3.141592653589793 * std::sqrt(1.0 / 1.0e6);
  static int n = 0;
  const std::string id = "id" + std::to_string(++n);
  return json{{"id", id},
              {"experiment", experiment},
              {"engine", variant.empty() ? engine : engine + ":" + variant},
              {"label", "case " + id},
              {"status", status},
              {"reason", status == "unhealthy" ? "energy gain" : ""},
              {"command", "whirlbench run --case " + id},
              {"timing", {{"engine_cpu_s", cpu_s}, {"simulated_s", simulated_s}}},
              {"case",
               {{"engine", engine},
                {"variant", variant},
                {"scene", {{"mass", 1.0}, {"contact_stiffness", 1.0e6}}},
                {"settings",
                 {{"time_step", h_over_T * T},
                  {"mapping", mapping},
                  {"bore", "exact"},
                  {"facets", 360},
                  {"solver_iterations", iterations}}}}}};
}

json experiment_doc(const std::string& name, bool gating) {
  return json{{"name", name},
              {"tolerances", json::array({json{{"name", "x"}, {"gating", gating}}})}};
}

}  // namespace

TEST(Summary, CheapestIsTheLargestPassingStepThenTheFewestIterations) {
  json cases = json::array({
      // T/10 fails once: not passing. T/20 with 20 and 50 iterations both pass: 20 wins.
      record("restitution", "ode", "step", "matched", 0.1, 50, "passed"),
      record("restitution", "ode", "step", "matched", 0.1, 50, "failed"),
      record("restitution", "ode", "step", "matched", 0.05, 50, "passed", 0.02, 0.1),
      record("restitution", "ode", "quickstep", "matched", 0.05, 20, "passed", 0.03, 0.1),
      record("restitution", "ode", "quickstep", "matched", 0.05, 20, "skipped"),
      record("restitution", "ode", "step", "matched", 0.02, 50, "passed"),
      // textbook at T/10 passes: a stress setting, and the cheapest of mujoco.
      record("restitution", "mujoco", "native", "textbook", 0.1, 50, "passed", 0.01, 0.2),
      record("restitution", "mujoco", "native", "matched", 0.02, 50, "unhealthy"),
      record("convergence", "ode", "step", "matched", 0.02, 50, "passed"),
  });
  const json doc = json{{"experiments", json::array({experiment_doc("restitution", true),
                                                     experiment_doc("convergence", false)})},
                        {"cases", cases}};
  const json s = settings_summary(doc);

  std::map<std::string, json> best;
  for (const auto& c : s.at("cheapest")) {
    EXPECT_NE(c.at("experiment"), "convergence") << "an informational experiment has no verdict";
    best[c.at("engine").get<std::string>()] = c;
  }
  const json& ode = best.at("ode").at("best");
  ASSERT_TRUE(ode.is_object());
  EXPECT_EQ(ode.at("variant"), "quickstep");
  EXPECT_EQ(ode.at("iterations"), 20);
  EXPECT_DOUBLE_EQ(ode.at("h_over_T").get<double>(), 0.05);
  EXPECT_EQ(ode.at("stress"), false);
  EXPECT_EQ(ode.at("cases"), 1);  // the skipped case did not run
  EXPECT_DOUBLE_EQ(ode.at("engine_cpu_s_per_simulated_s").get<double>(), 0.03 / 0.1);
  EXPECT_EQ(best.at("ode").at("settings_passing"), 3);
  EXPECT_EQ(best.at("ode").at("settings_tried"), 4);

  const json& mj = best.at("mujoco").at("best");
  ASSERT_TRUE(mj.is_object());
  EXPECT_EQ(mj.at("stress"), true);
  EXPECT_NE(mj.at("stress_reason").get<std::string>().find("textbook"), std::string::npos);
  EXPECT_NE(mj.at("stress_reason").get<std::string>().find("h above T/20"), std::string::npos);

  // Counts: recommended and stress apart; convergence as measured, never passed.
  for (const auto& c : s.at("counts")) {
    if (c.at("engine") == "ode:step" && c.at("experiment") == "restitution") {
      EXPECT_EQ(c.at("recommended").value("passed", 0), 2);  // T/20, T/50
      EXPECT_EQ(c.at("stress").value("passed", 0), 1);       // T/10
      EXPECT_EQ(c.at("stress").value("failed", 0), 1);
    }
    if (c.at("experiment") == "convergence") {
      EXPECT_TRUE(c.at("informational").get<bool>());
      EXPECT_EQ(c.at("recommended").value("passed", 0), 0);
      EXPECT_EQ(c.at("measured").value("measured", 0), 1);
    }
  }
  ASSERT_EQ(s.at("unhealthy").size(), 1u);
  EXPECT_EQ(s.at("unhealthy")[0].at("engine"), "mujoco:native");
  EXPECT_EQ(s.at("unhealthy")[0].at("reason"), "energy gain");
  EXPECT_EQ(
      s.at("unhealthy")[0].at("command").get<std::string>().rfind("whirlbench run --case ", 0), 0u);
}

// The setting is named from the record's yardstick, never from the engine's name: a rigid engine
// has no contact mapping, the exact integrator none either.
TEST(Summary, SettingLabelFollowsTheYardstick) {
  json rigid = record("sticking", "box2d", "", "matched", 0.05, 50, "passed");
  rigid["reference"] = {{"scored_against", "rigid closed forms"}};
  const json r = whirlbench::harness::case_setting(rigid);
  EXPECT_EQ(r.at("mapping"), "rigid");
  EXPECT_EQ(r.at("label").get<std::string>().rfind("rigid/exact, h = T/20", 0), 0u)
      << r.at("label");
  json self = record("sticking", "anything", "", "matched", 0.05, 0, "passed");
  self["reference"] = {{"scored_against", "reference integrator (itself)"}};
  EXPECT_EQ(whirlbench::harness::case_setting(self).at("label"),
            "exact integrator, samples every T/20");
  // Without a yardstick the record is a compliant engine's: its mapping is shown.
  EXPECT_EQ(whirlbench::harness::case_setting(
                record("sticking", "reference", "", "matched", 0.05, 50, "passed"))
                .at("mapping"),
            "matched");
}

TEST(Summary, StressRuleEdges) {
  // T/20 itself is recommended; anything coarser is stress.
  EXPECT_FALSE(whirlbench::harness::case_setting(
                   record("sticking", "ode", "step", "matched", 0.05, 50, "passed"))
                   .at("stress")
                   .get<bool>());
  EXPECT_TRUE(whirlbench::harness::case_setting(
                  record("sticking", "ode", "step", "matched", 0.0501, 50, "passed"))
                  .at("stress")
                  .get<bool>());
}
