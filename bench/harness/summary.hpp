// The summary an engine developer reads first, computed from a run document's case records:
// per engine and experiment, the cheapest setting (variant, mapping, bore, h, solver iterations)
// that meets the experiment's tolerance, with its measured cost; pass counts with recommended and
// stress settings apart; every unhealthy case and every case in error with its reason and the
// command that reproduces it.
//
// "Meets the tolerance": every case of that setting in that experiment that ran (not skipped)
// passed, and at least one ran. "Cheapest" is deterministic and uses no timing: the largest step
// h first (fewest steps per simulated second), then the fewest solver iterations, then recommended
// before stress, then the setting's name. The cost, engine CPU seconds per simulated second
// (timing.engine_cpu_s / timing.simulated_s summed over the setting's cases), is a timing shown
// beside it and stays outside the bit-identity of results.
//
// A stress setting is one run to find where an engine breaks, not one a user should pick: the
// textbook contact mapping (a backward-Euler spring-damper whose restitution error grows with h),
// a faceted bore (the collider's mesh pipeline), or a step above T/20 (fewer than 20 steps per
// contact duration T = pi sqrt(M/K): T/10 and coarser, the end of the step grids run to find the
// largest usable step). Every other setting is recommended.
//
// Informational experiments (every tolerance non-gating: convergence) are measurements, not
// verdicts: their cases are counted as "informational", never as passed.
#pragma once

#include <string>

#include "harness/json_util.hpp"

namespace whirlbench::harness {

// Steps above T/20 are stress settings (see above).
inline constexpr double kStressStepOverT = 1.0 / 20.0;

// The setting of one case record: {"variant", "mapping", "bore", "facets", "h_over_T",
// "iterations", "exact_integrator", "label", "stress", "stress_reason"}; exact_integrator: the
// record was scored against itself (an engine exact between steps: no mapping, no iterations).
json case_setting(const json& record);

// {"informational": [experiment names], "cheapest": [{engine, experiment, settings_tried,
// settings_passing, best: setting + {cases, engine_cpu_s_per_simulated_s} or null}],
// "counts": [{engine, experiment, recommended: {status: n}, stress: {status: n}, informational}],
// "unhealthy": [{id, engine, experiment, label, reason, command}] (status unhealthy),
// "error": [the same, status error]}.
json settings_summary(const json& doc);

}  // namespace whirlbench::harness
