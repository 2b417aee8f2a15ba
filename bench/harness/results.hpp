// Results: one JSON document per run (schema "whirlbench-results", version below; described by
// bench/harness/results.schema.json), per-case files written as cases finish, CSV per experiment
// and provenance.
//
// Layout of an output directory:
//   DIR/cases/<id>.json   one record per finished case (written atomically as it finishes)
//   DIR/results.json      the run document, assembled from the records at the end
//   DIR/csv/<experiment>.csv
//   DIR/report.html, DIR/summary.md, DIR/plots/  (harness/report.hpp)
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "harness/experiment.hpp"

namespace whirlbench::harness {

inline constexpr const char* kSchemaName = "whirlbench-results";
// 2: engine capabilities per variant; 3: one status vocabulary (CaseStatus: passed, failed,
// unhealthy, skipped, error) and health issues from the numerical HealthIssue only.
inline constexpr int kSchemaVersion = 3;

// The units of every quantity that is not dimensionless, by field name.
json units_table();

// One experiment as planned: its resolved parameters and the common scene parameters.
struct ExperimentPlan {
  const Experiment* experiment = nullptr;
  json params;
  json scene_params;
};

// The record of one case: what it is (id, canonical case, command) and its result.
json make_record(const Case& c, const CaseResult& r, const std::string& command);

// Provenance of this build and machine, and of the engines used.
// Every variant of an engine with its capabilities (engine.hpp VariantInfo), the first the
// default: the provenance's and `whirlbench engines --format json`'s "variants".
json variants_json(const engines::EngineInfo& info);
json provenance(const engines::Registry& registry, const std::vector<EngineChoice>& engines);

// The run document. Records are ordered by experiment (registry order) and case order, whatever
// order they finished in. Summaries are recomputed from the records.
json build_document(const json& provenance, const json& run_info,
                    const std::vector<ExperimentPlan>& plans, std::vector<json> records);

// Writes results.json and the CSV files.
void write_document(const std::filesystem::path& dir, const json& doc);
std::string csv_for_experiment(const json& doc, const std::string& experiment);

// Loads DIR/results.json (or a results file given directly); throws InvalidParameter for a
// missing file or a document of another schema or version. A version 2 document is read with
// its vocabulary mapped to version 3 (upgrade_record_vocabulary, counts recomputed), said on
// stderr.
json load_document(const std::filesystem::path& dir_or_file);

// Maps a case record written with the version 2 vocabulary to version 3, in place; true if it
// changed. Version 2 wrote the harness's faults and missing measurements as health issues:
//   "exception", "worker_died", "engine_failure" (status unhealthy or error): status error, health
//     not checked (not_checked_health_json), the old health reason kept as the reason if it had
//     none; but "worker_died" of a run stopped at --case-timeout stays unhealthy, not checked;
//   "no_impact" (status unhealthy): status failed, reason "not observed: <its reason>", health
//     none (a missing impact in a healthy run is a measurement result).
// Records already in the version 3 vocabulary are left as they are.
bool upgrade_record_vocabulary(json& record);
// The experiments' "counts" recomputed from the records (every status of CaseStatus present).
json count_statuses(const std::vector<json>& records);

// The document with everything that legitimately differs between equivalent runs removed:
// "run", provenance.date and every "timing" object (used by compare-style checks and tests).
json comparable(const json& doc);

// The first field in which two results documents differ, every field compared but the timings
// and the run's where and when: numbers bit for bit, arrays element by element (cases named by
// their id). Left out: the measured times (in each "timing" object, every key naming wall or CPU
// time; engine_steps and simulated_s are compared), run.wall_time_s,
// run.date, run.command (it names the output folder), provenance.date,
// provenance.whirlbench_commit, and each engine's plugin path and, for the engines built with
// whirlbench, the version that carries the commit. Empty when the documents agree; else "PATH: OLD
// -> NEW".
std::string first_exact_difference(const json& a, const json& b);

std::string iso_date_utc();

}  // namespace whirlbench::harness
