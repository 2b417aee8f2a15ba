#include "harness/case_support.hpp"

#include <utility>

namespace whirlbench::harness {

Case setting_case(const std::string& experiment, const Setting& st, const ScaledGroups& g,
                  double h_over_T, json params, std::string label) {
  Case c;
  c.experiment = experiment;
  c.engine = st.engine;
  c.scene = make_scene(st.sweep.scene_params, g.mu, g.eta, g.xi, g.omega_bar);
  c.settings = make_settings(st.sweep.scene_params, c.scene, h_over_T, st.mapping, st.bore,
                             st.engine.variant);
  c.params = std::move(params);
  c.params.update(st.sweep.swept);
  c.label = std::move(label);
  return c;
}

void record_run(CaseResult& r, const engines::RunSummary& run) {
  r.settings_used = settings_used_json(run.settings_used);
  r.health = run.health.ok() ? healthy_json() : health_json(run.health);
}

engines::ImpactStatistics measure_case_impact(CaseResult& r, RunContext& ctx, const Case& c,
                                              double u0, double v0, int phases) {
  auto engine = make_engine(ctx, c);
  const auto st = engines::measure_impact(*engine, c.scene, c.settings, u0, v0, phases);
  r.health = st.health.ok() ? healthy_json() : health_json(st.health);
  if (is_healthy(r.health) && !st.all_observed) {
    r.not_observed = "an impact did not begin and end within the run";
  }
  if (!st.per_phase.empty())
    r.settings_used = settings_used_json(st.per_phase.front().run.settings_used);
  return st;
}

Yardstick case_yardstick(const RunContext& ctx, const Case& c) {
  return yardstick(case_capabilities(ctx, c));
}

CaseResult closed(CaseResult r, const RunContext& ctx, const Case& c) {
  mark_yardstick(r, case_capabilities(ctx, c));
  r.finalise();
  return r;
}

}  // namespace whirlbench::harness
