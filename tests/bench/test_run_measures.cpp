// Purpose: every experiment's case records what its engine runs measured, through the common
// guarded() wrapper (harness/scenarios.hpp): measured.contact_points_max and
// measured.contact_points_mean (the engine's contact points per step in contact) and the
// contact-model deviations in errors. One quick case of each experiment on the reference engine
// (one point per contact step), and a faceted-bore restitution case on ODE when its plugin is
// built (many points per step).
#include <gtest/gtest.h>

#include <string>

#include "harness/experiment.hpp"
#include "harness/scenarios.hpp"
#include "whirlbench/engines/registry.hpp"

namespace {

using namespace whirlbench;
using namespace whirlbench::harness;

const engines::Registry& registry() {
  static const engines::Registry r = engines::Registry::discover({WHIRLBENCH_PLUGIN_DIR});
  return r;
}

void expect_measures(const CaseResult& r, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_TRUE(r.measured.contains("contact_points_max")) << r.measured.dump();
  ASSERT_TRUE(r.measured.contains("contact_points_mean")) << r.measured.dump();
  EXPECT_TRUE(r.measured.at("contact_points_max").is_number_integer());
  for (const char* k : {"friction_power_ratio_max", "slip_in_cone_max", "normal_force_error",
                        "restitution_excess_max"}) {
    EXPECT_TRUE(r.errors.contains(k)) << k << " missing: " << r.errors.dump();
  }
}

TEST(RunMeasures, EveryExperimentRecordsContactPointsAndDeviations) {
  RunContext ctx;
  ctx.registry = &registry();
  const json sp = resolve_parameters("scene", scene_parameters(), json(), true);
  for (const auto& e : experiments()) {
    const json params = resolve_parameters(e->name(), e->parameters(), json(), true);
    auto cases = e->cases(params, sp, {resolve_variant(registry(), {"reference", ""})});
    // An experiment for one class of engine only (impact_sequence: rigid) runs on the first
    // engine of this build it plans cases for.
    for (const auto& n : registry().engine_names()) {
      if (!cases.empty()) break;
      cases = e->cases(params, sp, {resolve_variant(registry(), {n, ""})});
    }
    if (cases.empty()) {
      std::cout << "[skipped] " << e->name() << ": no engine of this build it applies to\n";
      continue;
    }
    const CaseResult r = e->run(cases.front(), ctx);
    expect_measures(r, e->name() + " " + cases.front().label);
    // The reference reports one contact point whenever it is in contact; every first quick case
    // reaches the wall.
    EXPECT_EQ(r.measured.at("contact_points_max"), 1) << e->name() << " " << r.measured.dump();
    EXPECT_DOUBLE_EQ(r.measured.at("contact_points_mean").get<double>(), 1.0) << e->name();
  }
}

TEST(RunMeasures, FacetedBoreContactPointsAreTheEnginesOwn) {
  const auto names = registry().engine_names();
  if (std::find(names.begin(), names.end(), "ode") == names.end()) {
    GTEST_SKIP() << "no ode plugin built";
  }
  RunContext ctx;
  ctx.registry = &registry();
  const json sp = resolve_parameters("scene", scene_parameters(), json(), true);
  const Experiment* e = find_experiment("restitution");
  ASSERT_NE(e, nullptr);
  const json params = resolve_parameters(
      "restitution", e->parameters(),
      json{{"eta", {0.1}}, {"h_over_T", {0.02}}, {"mappings", {"matched"}}, {"bores", {"faceted"}}},
      true);
  const auto cases = e->cases(params, sp, {EngineChoice{"ode", ""}});
  ASSERT_EQ(cases.size(), 1u);
  const CaseResult r = e->run(cases.front(), ctx);
  expect_measures(r, "ode faceted restitution");
  // ODE's cylinder-trimesh collider: tens of points a step on 360 facets (measured up to 60,
  // mean 49 in the conformance suite's faceted test); more than one in any case.
  EXPECT_GT(r.measured.at("contact_points_max").get<int>(), 1) << r.measured.dump();
  EXPECT_GT(r.measured.at("contact_points_mean").get<double>(), 1.0) << r.measured.dump();
}

}  // namespace
