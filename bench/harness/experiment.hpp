// The experiment registry and the case model.
//
// A Case is a value: experiment, engine (and its variant), scene (SI), EngineSettings and the
// experiment's own parameters. Its identity is a hash of its canonical JSON, so it names the case
// in results, lets --resume skip finished work and --shard K/N split work deterministically.
// An experiment turns its parameters into cases, runs one case in isolation (in a worker process)
// and summarises a set of results; all three are deterministic, and no timing enters a compared
// field (wall time lives in each result's "timing" object).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "harness/json_util.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/engine.hpp"
#include "whirlbench/engines/observer.hpp"
#include "whirlbench/engines/registry.hpp"

namespace whirlbench::harness {

// An engine as selected on the command line: "name" (default variant) or "name:variant".
struct SceneSweep;

struct EngineChoice {
  std::string name;
  std::string variant;  // "" = the engine's default
  // The variant's capabilities (resolve_variant fills them from the registry). Not part of a
  // case's identity: experiments plan and score by them, never by the engine's name.
  engines::Capabilities capabilities{};
  std::string label() const { return variant.empty() ? name : name + ":" + variant; }
};

// The choice with its variant made explicit: "" becomes the engine's default variant (the first
// of EngineInfo::variants; "" stays for an engine without variants), and its capabilities filled
// in. Cases are made from resolved choices, so the case identity hashes the variant actually run
// and results of two variants never share an id.
EngineChoice resolve_variant(const engines::Registry& registry, EngineChoice choice);

// Which yardstick an engine's numbers are measured against, from its capabilities:
//   exact_between_steps (the reference integrator itself): "reference integrator (itself)";
//   contact_law rigid: "rigid closed forms" (eq 7 as corrected, eqs 8-10, the impact map of
//   Section 3, eq 20); compliant: "reference integrator" (the finite-kappa event-driven
//   integrator at the scene's kappa).
enum class Yardstick { self, rigid_closed_forms, reference_integrator };
Yardstick yardstick(const engines::Capabilities& caps);
std::string to_string(Yardstick y);  // the phrases above, as written into results and reports

// One engine setting of an experiment's grid (for_each_setting): the engine, a scene sweep, the
// contact mapping and bore, and the label suffix naming them.
struct Setting {
  const EngineChoice& engine;
  const SceneSweep& sweep;
  std::string mapping;  // "textbook" | "matched" (rigid and exact engines: "matched", unused)
  std::string bore;     // "exact" | "faceted"
  // " matched/exact" for a compliant engine, " rigid/exact" for a rigid one, "" for an engine
  // exact between steps; then the sweep's label.
  std::string label;
};

// The engine x scene sweep x mapping x bore expansion every experiment shares, by capabilities:
//   - exact between steps (the reference integrator): no contact mapping, no solver iterations
//     (solver_iterations sweeps are not planned), an analytic bore only: one setting per sweep;
//   - rigid contact: the engine is handed X(eta) and mu, so the textbook and matched mappings
//     do not apply: one setting per bore (mapping left at its default, labelled "rigid");
//   - compliant: every mapping x bore.
// Cases not planned for these reasons are stated by settings_not_planned (for summaries).
void for_each_setting(const std::vector<EngineChoice>& engines,
                      const std::vector<SceneSweep>& sweeps,
                      const std::vector<std::string>& mappings,
                      const std::vector<std::string>& bores,
                      const std::function<void(const Setting&)>& fn);
// The reasons for_each_setting leaves settings out, one line per rule that applied to these
// engines and mappings (empty when none did).
std::vector<std::string> settings_not_planned(const std::vector<EngineChoice>& engines,
                                              const std::vector<std::string>& mappings);

struct Case {
  std::string experiment;
  EngineChoice engine;
  Scene scene;  // SI
  // time_step resolved (h_over_T * T > 0, make_settings): the one place a case's step is
  // resolved; settings_from_json refuses a record without one, the engine wrapper requires it.
  engines::EngineSettings settings;
  json params = json::object();  // the experiment's own parameters for this case
  std::string label;             // short description for progress lines and tables
  int order = 0;                 // position in the experiment's case list (not in the id)

  // The case's contact damping eta (eq 3) and step over contact duration h/T, read from the
  // scene and the settings, the one source (params holds neither): every label, report column,
  // CSV column and summary reads them here (or through case_eta / case_h_over_T on a record).
  double eta() const;       // scene.contact_damping (1)
  double h_over_T() const;  // grid_h_over_T(settings.time_step, scene.contact_time_scale()) (1)

  json canonical_json() const;           // {experiment, engine, variant, scene, settings, params}
  std::string id() const;                // stable_id(canonical_json())
  static Case from_json(const json& j);  // inverse of canonical_json (+ label, order if present)
};

// h / T (1) from a step h (s) and a contact duration T (s), rounded to 9 significant digits: the
// grid value the case was made with (h = h_over_T T) comes back bit for bit (the quotient's own
// rounding is ~1e-16 relative), so equal grid values group together.
double grid_h_over_T(double time_step, double contact_duration);
// The same two numbers from a record's "case" (Case::canonical_json): its scene's contact_damping
// and grid_h_over_T of its settings' time_step over its scene's contact duration.
double case_eta(const json& case_json);
double case_h_over_T(const json& case_json);

// A pass/fail check: |value| <= tolerance, with the tolerance's reason. Gating checks decide the
// case's status; informational ones are shown beside it (measurements over deliberately coarse
// settings, where missing the target is the finding).
struct Check {
  std::string name;
  double value = 0.0;
  double tolerance = 0.0;
  std::string unit;
  std::string reason;
  bool gating = true;
  bool passed() const;  // finite value with |value| <= tolerance
  json to_json() const;
};

// A case's status, one vocabulary for results, summaries, reports and exit codes:
//   passed     every gating check within its tolerance;
//   failed     a gating check outside its tolerance, or the measurement the case asks for was
//              not observed (CaseResult::not_observed, e.g. no impact within the run): a result
//              about the engine's output, not about its numerical health;
//   unhealthy  a numerical failure of the engine's run: a health issue (HealthIssue below), or a
//              run that did not finish within --case-timeout (its health not checked);
//   skipped    the engine cannot do what the case asks (UnsupportedFeature), a declared limit;
//   error      a fault of the harness or of the engine's code, not a verdict on the engine's
//              numbers: an exception, a worker process that died twice, an unreadable reply
//              (exit 4; --resume runs it again).
enum class CaseStatus { passed, failed, unhealthy, skipped, error };
std::string to_string(CaseStatus s);
// Throws InvalidParameter naming "status" for anything but the five words above.
CaseStatus parse_case_status(const std::string& s);
const std::vector<CaseStatus>& case_statuses();  // in the order above

// The health vocabulary of a record ("health.issue"): engines::HealthIssue's numerical failures
// (not_finite, energy_gain, friction_positive_work, tunnelling, spin_drift, non_planar,
// bending_unstable) and none. The observer's engine_failure (the engine threw) is not one: the
// harness records it as status error (guarded()).
const std::vector<engines::HealthIssue>& record_health_issues();
// Throws InvalidParameter naming "health.issue" for a word outside record_health_issues().
engines::HealthIssue parse_health_issue(const std::string& s);
// The health of a run that did not finish (status error, or unhealthy at --case-timeout): no
// issue found, nothing checked.
json not_checked_health_json();

struct CaseResult {
  CaseStatus status = CaseStatus::passed;
  std::string reason;
  // What the case could not measure in a healthy run ("no impact observed ..."): finalise() makes
  // the case failed with this as its reason. Not written to the record but through the reason.
  std::string not_observed;
  json measured = json::object();   // what the engine produced
  json reference = json::object();  // the yardsticks: reference integrator, closed forms
  json errors = json::object();     // measured against reference; "primary" is the headline
  std::vector<Check> checks;
  json health = json::object();  // {"issue", "reason", "time_s"}
  json settings_used = json::object();
  json series = json::object();  // curves for plots (decimated)
  json timing = json::object();  // wall times: excluded from every comparison

  // Sets status from health, not_observed and the gating checks (unless skipped, unhealthy or
  // error already).
  void finalise();
  json to_json() const;
};

// A suite selects one value of every declared parameter: the default suite (`whirlbench run`,
// under 5 minutes on 2 cores), the quick suite (`--quick` or `--suite quick`: shrunken grids,
// well under a minute) and the extended suite (`--suite extended`: the sweeps an engine user
// tunes — solver iterations, shipped settings, the largest usable step, contact stiffness,
// facet counts, a dense start grid — far longer than the default suite).
enum class Suite { standard, quick, extended };
// "default", "quick", "extended"; anything else throws InvalidParameter naming "suite".
Suite parse_suite(const std::string& name);
std::string to_string(Suite suite);  // "default", "quick", "extended"

// Declared parameters of an experiment, with the value of each suite. An extended_value left
// null means the extended suite takes the default value.
struct ParamSpec {
  std::string name;
  json default_value;
  json quick_value;
  std::string unit;  // "1" for dimensionless
  std::string description;
  json extended_value = nullptr;

  const json& value_in(Suite suite) const;
};

struct ToleranceSpec {
  std::string name;
  double value = 0.0;
  std::string unit;
  std::string reason;
  bool gating = true;
};

struct RunContext;
class ReportBuilder;

class Experiment {
 public:
  virtual ~Experiment() = default;
  virtual std::string name() const = 0;
  virtual std::string description() const = 0;
  virtual std::vector<ParamSpec> parameters() const = 0;
  virtual std::vector<ToleranceSpec> tolerances() const = 0;
  // The cases for these parameter values (validated: throws InvalidParameter) and engines.
  virtual std::vector<Case> cases(const json& params, const json& scene_params,
                                  const std::vector<EngineChoice>& engines) const = 0;
  // Runs one case in isolation. Never throws for an engine's failure: that is a result.
  virtual CaseResult run(const Case& c, RunContext& ctx) const = 0;
  // Summary computed from the results (each the JSON of one case record); no timing used.
  virtual json summarise(const json& params, const std::vector<json>& records) const = 0;
  // The experiment's section of the report: tables and figures from the records and the summary
  // (experiment_doc holds "params", "tolerances" and "summary").
  virtual void report(ReportBuilder& out, const json& experiment_doc,
                      const std::vector<json>& records) const = 0;
};

// What a case may use while it runs: the engines found, caches of yardstick computations
// (deterministic values: a cache changes time, never a result).
struct RunContext {
  const engines::Registry* registry = nullptr;
  std::map<std::string, json> cache;
};

// The capabilities of a case's engine variant, from the registry of the run (workers rebuild
// cases from JSON, which does not carry them).
engines::Capabilities case_capabilities(const RunContext& ctx, const Case& c);

// The registry of experiments, in the order they are listed, run and reported.
const std::vector<std::unique_ptr<Experiment>>& experiments();
const Experiment* find_experiment(const std::string& name);  // nullptr if unknown

// Common scene parameters ("scene" table of a config file): the SI reference scene and the
// scaled stiffness and radius ratio shared by every experiment.
std::vector<ParamSpec> scene_parameters();

// Parameter resolution: the suite's values overridden by a config object; unknown keys and
// wrongly typed values throw InvalidParameter naming "<table>.<key>".
json resolve_parameters(const std::string& table, const std::vector<ParamSpec>& specs,
                        const json& overrides, Suite suite);
// The same with quick = true for the quick suite, false for the default one.
json resolve_parameters(const std::string& table, const std::vector<ParamSpec>& specs,
                        const json& overrides, bool quick);

// Sweeps of the common scene parameters inside an experiment (the extended suite's stiffness,
// solver-iteration and facet sweeps). An experiment declares any of "kappa",
// "solver_iterations" and "facets" as an array parameter (sweep_parameter below); an empty array
// keeps the scene's value. scene_sweep returns the base (the scene's values) and one set per
// swept value, one parameter at a time (the others at the scene's values), each with "swept":
// the swept value ({} for the base), merged into the case's params (so that the default suite's
// case ids do not change).
struct SceneSweep {
  json scene_params;            // the scene table with the swept values in place
  json swept = json::object();  // {"kappa": ...}, {"solver_iterations": ...} or {"facets": ...}
  std::string label;            // " kappa=1e+05", " iter=10", " facets=256"; "" for the base
};
std::vector<SceneSweep> scene_sweep(const std::string& experiment, const json& scene_params,
                                    const json& params);
// The base alone (the scene's values, no sweep): for experiments that sweep no scene parameter.
std::vector<SceneSweep> base_sweep(const json& scene_params);
// " kappa=1e+05", " iter=10", " facets=256" from a case's params ("" for the base).
std::string sweep_suffix(const json& params);
// The ParamSpec of a sweep: empty in the default and quick suites, `extended` in the extended one.
ParamSpec sweep_parameter(const std::string& name, const json& extended);
// A ParamSpec with one value in every suite.
ParamSpec fixed_parameter(std::string name, json value, std::string unit, std::string description);

// One factory per experiments/<name>.cpp (explicit, so a static library keeps them all).
std::unique_ptr<Experiment> make_restitution_experiment();
std::unique_ptr<Experiment> make_sticking_experiment();
std::unique_ptr<Experiment> make_onset_experiment();
std::unique_ptr<Experiment> make_transients_experiment();
std::unique_ptr<Experiment> make_evolution_experiment();
std::unique_ptr<Experiment> make_convergence_experiment();
std::unique_ptr<Experiment> make_impact_sequence_experiment();

}  // namespace whirlbench::harness
