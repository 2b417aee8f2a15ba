// Bounds on every size a user of `whirlbench run` controls (experiment parameters from --config
// and --set, the plan's case count), checked before any case runs or any file is written. Each
// bound keeps one command's work and output finite and stated: a value beyond it is refused with
// exit 2, naming the parameter, its value and the valid range (with the reason).
//
// The bounds (kLimitsHelp below is the text `whirlbench run --help` prints):
//   - an array parameter holds at most kMaxArrayValues values (grids are products of arrays);
//   - the plan holds at most kMaxPlannedCases cases (the extended suite plans 36,773);
//   - per-case sizes by parameter name: phases [1, 100], iterations and reference_iterations
//     [1, 60], the scaled durations tau_max, tau_cap, hold, tau_after, precession_tau (0, 1e4],
//     timing_simulated_s (0, 100] s, h_over_T [1e-4, 1];
//   - sampling intervals: at most kMaxSamplesPerCase samples per case (orbit_sample_tau and
//     sample_tau at least tau_max / 1e4);
//   - scene sweeps (kappa, solver_iterations, facets arrays) within the [scene] bounds.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "harness/json_util.hpp"

namespace whirlbench::harness {

inline constexpr std::size_t kMaxArrayValues = 64;
inline constexpr std::size_t kMaxPlannedCases = 100000;
inline constexpr double kMaxSamplesPerCase = 1.0e4;

extern const char* const kLimitsHelp;

// Throws InvalidParameter ("EXPERIMENT.KEY") for the first resolved parameter beyond its bound.
void check_parameter_limits(const std::string& experiment, const json& params);
// Throws InvalidParameter ("plan") when `cases` exceeds kMaxPlannedCases.
void check_case_count(std::size_t cases);

// An upper bound on the cases an experiment plans: the product of its array parameters' lengths
// (an empty array counts 1) times the engines. Exact for the grids that are cartesian products;
// an overestimate for experiments that join several grids (evolution).
double case_count_bound(const json& params, std::size_t engines);

// Calls `plan` with the process's address space held to its current size plus kPlanningMemory
// (a soft RLIMIT_AS, restored after): a plan too large to hold throws std::bad_alloc instead of
// exhausting the machine's memory. The runner uses it when case_count_bound exceeds
// kMaxPlannedCases, so that the plan's real size can be counted safely.
inline constexpr std::size_t kPlanningMemory = std::size_t{1} << 30;  // a case is about 3.5 kB
void with_planning_memory_limit(const std::function<void()>& plan);

// The [scene] engine settings (solver_iterations [1, 1e5], facets [16, 65536], kappa [1, 1e8]).
// `where` names the parameter in messages ("scene.facets", "onset.facets").
void check_scene_setting(const std::string& key, const json& value, const std::string& where);

}  // namespace whirlbench::harness
