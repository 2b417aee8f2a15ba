// The runner: plans cases from experiments, engines and configuration, runs them in worker
// processes (the same executable, hidden `worker` subcommand: cases on stdin, result lines on
// stdout), writes each record as it finishes, and assembles the run document and report.
//
// Worker processes rather than threads: an engine that is not thread safe (ODE's Debian build,
// EngineInfo::thread_safe == false) never has two worlds stepping at once in one process, and a
// crashing engine takes down one worker, not the run (the case runs once more in a new worker; a
// second death records it in status "error"). The pool itself is harness/worker_pool.hpp. The
// run probes every plugin once (in child processes, engines/registry.hpp) and greets each worker
// with the plugins it accepted; a worker loads only those its cases use, without probing again.
// Results do not depend on --jobs: each case runs in isolation from its canonical description and
// the records are ordered by experiment and case order.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/commands.hpp"
#include "harness/results.hpp"

namespace whirlbench::harness {

struct RunOptions {
  std::vector<std::string> experiments;  // empty: all
  std::vector<std::string> engines;      // empty: every engine found, default variants
                                         // and Capabilities::in_default_suite
  std::string config_file;               // TOML scenario file (SI)
  std::vector<std::string> sets;         // "table.key=value" overrides
  std::filesystem::path out = "results";
  int jobs = 0;                   // 0: number of cores
  bool quick = false;             // --quick: the same as suite = "quick"
  std::string suite = "default";  // --suite: default, quick or extended (experiment.hpp Suite)
  bool resume = false;
  int shard_k = 1, shard_n = 1;
  std::vector<std::string> only_cases;     // --case ID: run only these cases
  std::vector<std::string> name_patterns;  // -k PATTERN: only cases whose name (EXPERIMENT
                                           // ENGINE LABEL) contains every pattern
  bool quiet = false;                      // --quiet: no progress or summary on stderr
  double case_timeout_s = 900.0;           // a case running longer is killed and unhealthy
  bool report = true;
  bool list_cases = false;   // print the plan (one case per line) and stop
  cli::FailOn fail_on;       // which findings make the exit status non-zero
  std::string command_line;  // as invoked, for the run document
};

// A planned run: every case with its experiment plan and reproduction command.
struct Plan {
  std::vector<ExperimentPlan> experiments;
  std::vector<Case> cases;            // after --shard and --case filtering
  std::vector<std::string> commands;  // one per case
  std::vector<EngineChoice> engines;
  // Engines found but left out of this suite (EngineInfo::suite_exclusion): name -> reason.
  std::vector<std::pair<std::string, std::string>> engines_left_out;
  std::size_t total_before_filter = 0;
};

// A --config file's text (`file` names it in messages): TOML whose top level holds only tables,
// "scene" and one per experiment, as JSON. A scene file (the SI fields of core/scene.hpp) is
// refused with the [scene] table to write instead. Throws InvalidParameter.
json parse_config_toml(const std::string& text, const std::string& file);
// The configuration: TOML file (tables "scene" and one per experiment) merged with --set.
json load_config(const std::string& file, const std::vector<std::string>& sets);

// Resolves engines ("name", "name:variant", "name:*", "all") against the registry. Empty or
// "all": every engine found with its default variant and its Capabilities::in_default_suite.
// The default and quick suites leave out engines with an EngineInfo::suite_exclusion (appended to
// left_out, when given, with the reason); the extended suite and explicit names run them.
std::vector<EngineChoice> resolve_engines(
    const engines::Registry& registry, const std::vector<std::string>& specs,
    Suite suite = Suite::standard,
    std::vector<std::pair<std::string, std::string>>* left_out = nullptr);

Plan make_plan(const engines::Registry& registry, const RunOptions& options);

// The suite of a run: --quick or --suite (both only if they agree); throws InvalidParameter.
Suite run_suite(const RunOptions& options);

// What is wrong with a case record (DIR/cases/<id>.json, or one of results.json's "cases"), as
// one line naming the first fault ("key 'status' missing", "'errors' is null, not an object");
// empty when the record has every field of the results schema with the right type and its "case"
// hashes to its "id". Used by --resume (an invalid record is run again) and merge (refused).
std::string record_problem(const json& record);

// The exit status of a set of records (common/commands.hpp's table): 4 if a case is in status
// "error" (its worker died twice), else 3 / 1 for unhealthy / failed cases as --fail-on asks.
int exit_status(const json& records, cli::FailOn fail_on);

// Holds an output folder for one run or merge: an exclusive flock on DIR/.whirlbench.lock, which
// the kernel releases when the holder exits however it ends (a lock file left by a killed run is
// therefore never mistaken for a held lock). Throws std::runtime_error (exit 4) naming the folder
// and the holder's pid when another process holds it.
class OutputLock {
 public:
  explicit OutputLock(const std::filesystem::path& dir);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_ = -1;
};

// `whirlbench run`: returns the exit status.
int run_command(const RunOptions& options);
// `whirlbench worker` (hidden): the worker loop.
int worker_main();
// Parses "K/N" (1 <= K <= N); throws InvalidParameter.
void parse_shard(const std::string& text, int& k, int& n);

}  // namespace whirlbench::harness
