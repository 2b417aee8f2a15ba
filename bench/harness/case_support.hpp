// What the experiments share around their own physics: the case made for one setting of the
// grid (for_each_setting), an engine run's health and settings written into a record, one
// impact measured over onset phases, and the record's yardstick and verdict. Each
// experiments/<name>.cpp keeps only what it measures and what it compares it with.
#pragma once

#include <string>

#include "harness/experiment.hpp"
#include "harness/scenarios.hpp"

namespace whirlbench::harness {

// The scaled groups of a case's scene beside the common scene parameters (make_scene): friction
// mu, contact damping eta, bending damping xi and spin omega_bar (all dimensionless).
struct ScaledGroups {
  double mu = 0.0, eta = 0.0, xi = 0.0, omega_bar = 0.0;
};

// A case of `experiment` for one setting: the scene from the setting's sweep and `groups`, the
// settings at h = h_over_T T with the setting's mapping, bore and engine variant, `params` with
// the sweep's swept value merged in (nothing for the base), and `label` as given.
Case setting_case(const std::string& experiment, const Setting& st, const ScaledGroups& groups,
                  double h_over_T, json params, std::string label);

// An engine run's health and the settings it used, into the record.
void record_run(CaseResult& r, const engines::RunSummary& run);

// One impact of the case's engine from (u0, v0) at `phases` onset phases within a step
// (engines::measure_impact): the first unhealthy phase's health (or, when healthy and an impact did
// not begin and end within the run, CaseResult::not_observed) and the engine's settings go into the
// record.
engines::ImpactStatistics measure_case_impact(CaseResult& r, RunContext& ctx, const Case& c,
                                              double u0, double v0, int phases);

// The yardstick of the case's engine variant (case_capabilities).
Yardstick case_yardstick(const RunContext& ctx, const Case& c);

// Closes a record: its yardstick (mark_yardstick) and its status from health and the gating
// checks (CaseResult::finalise).
CaseResult closed(CaseResult r, const RunContext& ctx, const Case& c);

}  // namespace whirlbench::harness
