// `whirlbench list | engines | run | report | merge | compare` and the hidden `worker`.
#include "common/commands.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include "common/bad_input.hpp"
#include "harness/experiment.hpp"
#include "harness/limits.hpp"
#include "harness/report.hpp"
#include "harness/results.hpp"
#include "harness/runner.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/engines/registry.hpp"

namespace whirlbench::cli {
namespace {

using harness::json;
namespace fs = std::filesystem;

std::string invocation() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string out;
  bool first = true;
  std::size_t start = 0;
  while (start < all.size()) {
    auto end = all.find('\0', start);
    if (end == std::string::npos) end = all.size();
    std::string arg = all.substr(start, end - start);
    if (first) {
      arg = fs::path(arg).filename().string();
      first = false;
    }
    out += (out.empty() ? "" : " ") + arg;
    start = end + 1;
  }
  return out;
}

json list_json() {
  auto params_json = [](const std::vector<harness::ParamSpec>& ps) {
    json a = json::array();
    for (const auto& p : ps) {
      a.push_back({{"name", p.name},
                   {"default", p.default_value},
                   {"quick", p.quick_value},
                   {"extended", p.extended_value.is_null() ? p.default_value : p.extended_value},
                   {"unit", p.unit},
                   {"description", p.description}});
    }
    return a;
  };
  json exps = json::array();
  for (const auto& e : harness::experiments()) {
    json tols = json::array();
    for (const auto& t : e->tolerances()) {
      tols.push_back({{"name", t.name},
                      {"value", t.value},
                      {"unit", t.unit},
                      {"gating", t.gating},
                      {"reason", t.reason}});
    }
    exps.push_back({{"name", e->name()},
                    {"description", e->description()},
                    {"parameters", params_json(e->parameters())},
                    {"tolerances", tols}});
  }
  return {{"experiments", exps}, {"scene", params_json(harness::scene_parameters())}};
}

void check_format(const std::string& format) {
  if (format != "text" && format != "json") {
    throw InvalidParameter("--format", "'" + format + "'", "text | json");
  }
}

int list_command(const std::string& format) {
  check_format(format);
  if (format == "json") {
    std::printf("%s\n", list_json().dump(1).c_str());
    return kExitOk;
  }
  std::printf(
      "Experiments (run with `whirlbench run NAME ...`; parameters take --set NAME.KEY=VALUE "
      "or a [NAME] table in --config FILE):\n\n");
  for (const auto& e : harness::experiments()) {
    std::printf("%s\n  %s\n", e->name().c_str(), e->description().c_str());
    for (const auto& p : e->parameters()) {
      const std::string extended =
          p.extended_value.is_null() ? "" : ", extended " + p.extended_value.dump();
      std::printf("    %-18s default %s, quick %s%s%s%s  %s\n", p.name.c_str(),
                  p.default_value.dump().c_str(), p.quick_value.dump().c_str(), extended.c_str(),
                  p.unit.empty() || p.unit == "1" ? "" : " ", p.unit == "1" ? "" : p.unit.c_str(),
                  p.description.c_str());
    }
    for (const auto& t : e->tolerances()) {
      std::printf("    tolerance %s = %s %s%s: %s\n", t.name.c_str(),
                  harness::fmt_g(t.value).c_str(), t.unit.c_str(),
                  t.gating ? "" : " (informational)", t.reason.c_str());
    }
    std::printf("\n");
  }
  std::printf("scene (common to every experiment, table [scene]):\n");
  for (const auto& p : harness::scene_parameters()) {
    std::printf("    %-18s default %s %s  %s\n", p.name.c_str(), p.default_value.dump().c_str(),
                p.unit == "1" ? "" : p.unit.c_str(), p.description.c_str());
  }
  return kExitOk;
}

json engines_json(const engines::Registry& reg) {
  json plugins = json::array();
  for (const auto& p : reg.plugins()) {
    json j = {{"name", p.name}, {"path", p.path}, {"loaded", p.loaded}};
    if (!p.loaded) {
      j["error"] = p.error;
    } else {
      j["version"] = p.info.version;
      j["precision"] = p.info.precision;
      j["variants"] = harness::variants_json(p.info);
      j["thread_safe"] = p.info.thread_safe;
      if (!p.info.suite_exclusion.empty()) j["suite_exclusion"] = p.info.suite_exclusion;
      j["limitations"] = p.info.limitations;
    }
    plugins.push_back(j);
  }
  return {{"search_path", reg.search_path()}, {"plugins", plugins}};
}

int engines_command(const std::string& format) {
  check_format(format);
  const auto reg = engines::Registry::discover();
  if (format == "json") {
    std::printf("%s\n", engines_json(reg).dump(1).c_str());
    return kExitOk;
  }
  std::printf("Search path (WHIRLBENCH_ENGINE_PATH, build tree, install tree):\n");
  for (const auto& d : reg.search_path()) std::printf("  %s\n", d.c_str());
  std::printf("\n");
  if (reg.plugins().empty()) std::printf("No plugin found.\n");
  for (const auto& p : reg.plugins()) {
    if (!p.loaded) {
      std::printf("%-12s NOT LOADED  %s\n             why: %s\n",
                  p.name.empty() ? "?" : p.name.c_str(), p.path.c_str(), p.error.c_str());
      continue;
    }
    std::string variants;
    for (const auto& v : p.info.variant_names()) variants += (variants.empty() ? "" : ", ") + v;
    std::printf("%-12s version %s, precision %s, variants: %s%s\n             %s\n",
                p.info.name.c_str(), p.info.version.c_str(), p.info.precision.c_str(),
                variants.empty() ? "(none)" : variants.c_str(),
                p.info.thread_safe ? "" : " (not thread safe: run in worker processes)",
                p.path.c_str());
    for (const auto& v : p.info.variants) {
      const auto& c = v.capabilities;
      std::printf("             %s%s: %s contact, %s friction%s%s%s; %s\n",
                  v.name.empty() ? "(the engine)" : v.name.c_str(),
                  &v == &p.info.variants.front() && !v.name.empty() ? " (default)" : "",
                  engines::to_string(c.contact_law).c_str(),
                  c.coulomb_friction ? "Coulomb" : "non-Coulomb",
                  c.exact_between_steps ? ", exact between steps" : "",
                  c.engine_defaults ? ", the engine's own contact defaults" : "",
                  c.in_default_suite ? ", in the default suite" : "", v.description.c_str());
    }
    for (const auto& l : p.info.limitations) std::printf("             cannot: %s\n", l.c_str());
  }
  return kExitOk;
}

json load_checked(const std::string& dir);

int report_command(const std::string& dir) {
  const json doc = load_checked(dir);
  harness::write_report(dir, doc);
  std::fprintf(stderr, "whirlbench: wrote %s and %s\n", (fs::path(dir) / "report.html").c_str(),
               (fs::path(dir) / "summary.md").c_str());
  return kExitOk;
}

// A results set given to merge, compare or report: every record checked (bad input names the
// directory and the case).
json load_checked(const std::string& dir) {
  json doc = harness::load_document(dir);
  if (!doc.contains("cases") || !doc.at("cases").is_array() || !doc.contains("experiments") ||
      !doc.at("experiments").is_array()) {
    throw InvalidParameter("results", dir, "a results document with experiments and cases");
  }
  for (const auto& r : doc.at("cases")) {
    const std::string problem = harness::record_problem(r);
    if (!problem.empty()) {
      const std::string id = r.is_object() && r.contains("id") && r.at("id").is_string()
                                 ? r.at("id").get<std::string>()
                                 : std::string("?");
      throw InvalidParameter("results", dir,
                             "valid case records (case " + id + ": " + problem + ")");
    }
  }
  for (const auto& e : doc.at("experiments")) {
    if (!e.is_object() || !e.contains("name") || !e.at("name").is_string() ||
        !harness::find_experiment(e.at("name").get<std::string>()) || !e.contains("params") ||
        !e.contains("scene_params")) {
      throw InvalidParameter("results", dir, "experiments with a known name, params, scene_params");
    }
  }
  return doc;
}

std::string describe_case(const json& r) {
  return r.at("id").get<std::string>() + " (" + r.at("experiment").get<std::string>() + " " +
         r.at("engine").get<std::string>() + " " + r.at("label").get<std::string>() + ")";
}

// The engines a result set was planned with: run.engines (labels), else the cases' engines.
std::vector<std::string> planned_engines(const json& doc) {
  std::set<std::string> labels;
  const json run = doc.value("run", json::object());
  if (run.contains("engines") && run.at("engines").is_array()) {
    for (const auto& e : run.at("engines")) labels.insert(e.get<std::string>());
  } else {
    for (const auto& r : doc.at("cases")) labels.insert(r.at("engine").get<std::string>());
  }
  return {labels.begin(), labels.end()};
}

int merge_command(const std::string& out, const std::vector<std::string>& dirs_in, FailOn fail_on,
                  bool partial) {
  if (dirs_in.empty())
    throw InvalidParameter("merge", "no input", "at least one results directory");
  // The result does not depend on the order of the arguments.
  std::vector<std::string> dirs = dirs_in;
  std::sort(dirs.begin(), dirs.end());
  std::vector<json> docs;
  for (const auto& d : dirs) docs.push_back(load_checked(d));
  if (fs::exists(out) && !fs::is_directory(out)) {
    throw InvalidParameter("merge OUT", out, "a directory (it exists as a file)");
  }
  // Every slice must come from the same plan: same experiments, parameters, engines, suite.
  std::map<std::string, json> exps;
  // The suite of a result set (documents from before --suite record only "quick").
  auto suite_of = [](const json& doc) {
    const json run = doc.value("run", json::object());
    return run.value("suite", std::string(run.value("quick", false) ? "quick" : "default"));
  };
  const std::string suite = suite_of(docs.front());
  const bool quick = suite == "quick";
  const auto engines = planned_engines(docs.front());
  for (std::size_t k = 0; k < docs.size(); ++k) {
    if (suite_of(docs[k]) != suite) {
      auto flag = [](const std::string& name) {
        return name == "quick" ? std::string("--quick") : "--suite " + name;
      };
      throw InvalidParameter("merge", dirs[k],
                             "results of the same suite (" + dirs[k] + " is " +
                                 flag(suite_of(docs[k])) + ", " + dirs[0] + " " + flag(suite) +
                                 ")");
    }
    if (planned_engines(docs[k]) != engines) {
      throw InvalidParameter("merge", dirs[k],
                             "results of the same plan (other engines than " + dirs[0] + ")");
    }
    for (const auto& e : docs[k].at("experiments")) {
      const std::string name = e.at("name").get<std::string>();
      const json key = {{"params", e.at("params")}, {"scene_params", e.at("scene_params")}};
      if (!exps.count(name)) {
        exps[name] = key;
      } else if (exps[name] != key) {
        throw InvalidParameter("merge", dirs[k],
                               "results of the same plan (experiment " + name +
                                   " has other parameters than in " + dirs[0] + ")");
      }
    }
  }
  // The suite's case list, planned again from the recorded parameters and engines.
  std::vector<harness::EngineChoice> choices;
  const auto registry = engines::Registry::discover();
  for (const auto& label : engines) {
    const auto colon = label.find(':');
    harness::EngineChoice choice{label.substr(0, colon), colon == std::string::npos
                                                             ? std::string()
                                                             : label.substr(colon + 1)};
    // The plan depends on the engines' capabilities: take them from the plugins found (an engine
    // not found here plans as a compliant one).
    if (registry.has(choice.name)) choice = harness::resolve_variant(registry, choice);
    choices.push_back(choice);
  }
  std::vector<harness::ExperimentPlan> plans;
  std::map<std::string, json> planned;  // id -> {experiment, engine, label}
  for (const auto& e : harness::experiments()) {
    if (!exps.count(e->name())) continue;
    plans.push_back({e.get(), exps[e->name()].at("params"), exps[e->name()].at("scene_params")});
    for (const auto& c : e->cases(plans.back().params, plans.back().scene_params, choices)) {
      planned.emplace(c.id(), json{{"id", c.id()},
                                   {"experiment", c.experiment},
                                   {"engine", c.engine.label()},
                                   {"label", c.label}});
    }
  }
  // Records by id: identical duplicates (wall times aside) are one; different ones are refused.
  std::map<std::string, json> by_id;
  std::map<std::string, std::string> from;
  auto without_timing = [](json r) {
    r.erase("timing");
    r.erase("order");
    return r;
  };
  for (std::size_t k = 0; k < docs.size(); ++k) {
    for (const auto& r : docs[k].at("cases")) {
      const std::string id = r.at("id").get<std::string>();
      if (!planned.count(id)) {
        throw InvalidParameter("merge", dirs[k],
                               "results of one plan (case " + describe_case(r) +
                                   " is not in the plan of the recorded parameters and engines)");
      }
      const auto it = by_id.find(id);
      if (it == by_id.end()) {
        by_id[id] = r;
        from[id] = dirs[k];
      } else if (without_timing(it->second) != without_timing(r)) {
        throw InvalidParameter("merge", "case " + describe_case(r),
                               "the same result in every set holding it (" + from[id] + " and " +
                                   dirs[k] + " differ)");
      } else if (r.dump() < it->second.dump()) {
        it->second = r;  // of equal results, the same one whatever the argument order
      }
    }
  }
  json missing = json::array();
  for (const auto& [id, c] : planned) {
    if (!by_id.count(id)) missing.push_back(c);
  }
  if (!missing.empty() && !partial) {
    std::string shards;
    for (const auto& d : dirs) shards += (shards.empty() ? "" : ", ") + d;
    throw InvalidParameter("merge",
                           std::to_string(missing.size()) + " of " +
                               std::to_string(planned.size()) + " planned cases missing from " +
                               shards + " (first: " + describe_case(missing.front()) + ")",
                           "every case of the plan (run the missing shards, or merge --partial)");
  }
  // Everything is checked: a failure from here on is an internal (I/O) error.
  try {
    const harness::OutputLock lock(out);
    // OUT holds exactly the merged results (the inputs are read already, so OUT may be one).
    for (const char* f : {"results.json", "report.html", "summary.md"})
      fs::remove(fs::path(out) / f);
    for (const char* f : {"cases", "csv", "plots"}) fs::remove_all(fs::path(out) / f);
    std::vector<json> records;
    for (auto& [id, r] : by_id) {
      harness::write_file_atomic(fs::path(out) / "cases" / (id + ".json"), r.dump(1) + "\n");
      records.push_back(r);
    }
    json sources = json::array();
    for (std::size_t k = 0; k < docs.size(); ++k) {
      sources.push_back({{"dir", dirs[k]}, {"run", docs[k].value("run", json::object())}});
    }
    json run_info = {{"date", harness::iso_date_utc()},
                     {"command", invocation()},
                     {"merged_from", sources},
                     {"quick", quick},
                     {"suite", suite},
                     {"engines", engines},
                     {"cases_planned", planned.size()},
                     {"cases_missing", missing}};
    const json doc =
        harness::build_document(docs.front().at("provenance"), run_info, plans, records);
    harness::write_document(out, doc);
    try {
      harness::write_report(out, doc);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "whirlbench: the report could not be written: %s\n", e.what());
    }
    std::fprintf(stderr,
                 "whirlbench: merged %zu of %zu planned cases from %zu result sets into %s\n",
                 records.size(), planned.size(), docs.size(), out.c_str());
    if (!missing.empty()) {
      std::fprintf(stderr,
                   "whirlbench: --partial: %zu cases missing (listed in results.json "
                   "run.cases_missing)\n",
                   missing.size());
    }
    return harness::exit_status(doc.at("cases"), fail_on);
  } catch (const InvalidParameter& e) {
    throw std::runtime_error(e.what());
  } catch (const BadInput& e) {
    throw std::runtime_error(e.what());
  }
}

// The scale a change in a case's headline error is measured against: the tolerance of its first
// gating check, else the old error's magnitude.
double change_scale(const json& rec) {
  for (const auto& c : rec.at("checks")) {
    if (c.value("gating", true) && c.at("tolerance").is_number())
      return c.at("tolerance").get<double>();
  }
  const double e = harness::number_at(rec.at("errors"), "primary");
  return std::isfinite(e) && e != 0.0 ? std::abs(e) : 1.0;
}

// compare --exact: every field but the timings, bit for bit (harness::first_exact_difference).
// Exit 0 when identical, 1 at the first difference, which it names.
int compare_exact_command(const std::string& old_dir, const std::string& new_dir) {
  const json a = load_checked(old_dir), b = load_checked(new_dir);
  const std::string diff = harness::first_exact_difference(a, b);
  if (!diff.empty()) {
    std::printf("differ: first at %s\n", diff.c_str());
    return 1;
  }
  std::printf("identical: %zu cases, every field but the timings\n", a.at("cases").size());
  return kExitOk;
}

int compare_command(const std::string& old_dir, const std::string& new_dir, double threshold,
                    FailOn fail_on) {
  if (!(threshold >= 0.0)) throw InvalidParameter("--threshold", threshold, "[0, inf)");
  const json a = load_checked(old_dir), b = load_checked(new_dir);
  std::map<std::string, json> old_by_id, new_by_id;
  for (const auto& r : a.at("cases")) old_by_id[r.at("id").get<std::string>()] = r;
  for (const auto& r : b.at("cases")) new_by_id[r.at("id").get<std::string>()] = r;
  int changed = 0, same = 0;
  json moved_cases = json::array();  // the new side of every changed or added case
  auto describe = [](const json& r) {
    return r.at("experiment").get<std::string>() + " " + r.at("engine").get<std::string>() + " " +
           r.at("label").get<std::string>();
  };
  for (const auto& [id, o] : old_by_id) {
    const auto it = new_by_id.find(id);
    if (it == new_by_id.end()) {
      std::printf("removed  %s  %s (%s)\n", id.c_str(), describe(o).c_str(),
                  o.at("status").get<std::string>().c_str());
      ++changed;
      continue;
    }
    const json& n = it->second;
    std::string what;
    if (o.at("status") != n.at("status")) {
      what += "status " + o.at("status").get<std::string>() + " -> " +
              n.at("status").get<std::string>();
    }
    const double eo = harness::number_at(o.at("errors"), "primary");
    const double en = harness::number_at(n.at("errors"), "primary");
    const double scale = change_scale(o);
    const bool moved = (std::isfinite(eo) != std::isfinite(en)) ||
                       (std::isfinite(eo) && std::abs(en - eo) > threshold * scale);
    if (moved) {
      what += std::string(what.empty() ? "" : "; ") + "error " + harness::fmt_g(eo) + " -> " +
              harness::fmt_g(en) + " (scale " + harness::fmt_g(scale) + ")";
    }
    if (what.empty()) {
      ++same;
      continue;
    }
    std::printf("changed  %s  %s: %s\n", id.c_str(), describe(n).c_str(), what.c_str());
    moved_cases.push_back(n);
    ++changed;
  }
  for (const auto& [id, n] : new_by_id) {
    if (!old_by_id.count(id)) {
      std::printf("added    %s  %s (%s)\n", id.c_str(), describe(n).c_str(),
                  n.at("status").get<std::string>().c_str());
      moved_cases.push_back(n);
      ++changed;
    }
  }
  std::printf("%d case%s changed, %d unchanged (threshold %s of each case's tolerance)\n", changed,
              changed == 1 ? "" : "s", same, harness::fmt_g(threshold).c_str());
  // Changes are what compare reports (exit 0); --fail-on judges the changed and added cases.
  return harness::exit_status(moved_cases, fail_on);
}

const char* const kExitStatusHelp =
    "Exit status: 0 the work completed (failed tolerances and unhealthy runs are findings, "
    "written to the results); 1 some case failed its tolerance and 3 some run was unhealthy, "
    "only under --fail-on (3 wins when both apply); 2 bad input (nothing written); 4 an "
    "internal error (I/O, an output folder held by another run, a case in status error: an "
    "exception, a worker that died twice).";

const char* const kConfigHelp =
    "--config FILE: a run configuration, TOML whose top level holds only tables: [scene] (the "
    "bench's scene in scaled form: mass kg, gap m = R - r, bending_frequency rad/s, radius_ratio "
    "= r / (R - r), kappa = K / (M omegaB^2), solver_iterations, facets) and one table per "
    "experiment ([restitution], [onset], ...) whose keys are that experiment's parameters, as "
    "`whirlbench list` prints them (a number, a string, or an array for a grid). Example:\n"
    "  [scene]\n  kappa = 1e5\n  [onset]\n  mu = [0.1, 0.3]\n"
    "--set TABLE.KEY=VALUE overrides one key and wins over the file. A scene file (mass, "
    "disk_radius, ... at the top level, for `whirlbench reference --scene`) is refused with the "
    "[scene] table to write instead.";

void add_fail_on(CLI::App* app, const std::shared_ptr<std::vector<std::string>>& values) {
  app->add_option("--fail-on", *values,
                  "Exit non-zero for these findings: failed (1; 3 if a run was also unhealthy) "
                  "or unhealthy (3); default none")
      ->type_name("failed|unhealthy")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  app->footer(kExitStatusHelp);
}

}  // namespace

void register_harness_commands(CLI::App& app, Action& action) {
  auto list_format = std::make_shared<std::string>("text");
  auto* list = app.add_subcommand("list", "List the experiments, their parameters and tolerances");
  list->add_option("--format", *list_format, "text (default) or json")->type_name("text|json");
  list->callback([&action, list, list_format] {
    refuse_empty_values(*list);
    action = [list_format] { return list_command(*list_format); };
  });
  auto engines_format = std::make_shared<std::string>("text");
  auto* eng =
      app.add_subcommand("engines", "List the engine plugins found (and why any failed to load)");
  eng->add_option("--format", *engines_format, "text (default) or json")->type_name("text|json");
  eng->callback([&action, eng, engines_format] {
    refuse_empty_values(*eng);
    action = [engines_format] { return engines_command(*engines_format); };
  });

  auto opts = std::make_shared<harness::RunOptions>();
  auto fail_on = std::make_shared<std::vector<std::string>>();
  auto shard = std::make_shared<std::string>("1/1");
  auto no_report = std::make_shared<bool>(false);
  auto* run =
      app.add_subcommand("run", "Run experiments (default: all) on engines (default: all found)");
  run->add_option("experiments", opts->experiments, "Experiments to run (see `whirlbench list`)");
  // Each option takes one value per occurrence (repeat it, or give a comma list), so a following
  // experiment name or flag is never taken as its value; comma lists are split by the runner.
  run->add_option("--engines", opts->engines,
                  "Engines: name, name:variant, name:* (a comma list; repeatable)")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  run->add_option("--config", opts->config_file,
                  "Run configuration (TOML: [scene] and one table per experiment; see below)");
  run->add_option("--set", opts->sets,
                  "Override TABLE.KEY=VALUE (repeatable; VALUE a number, a comma list "
                  "0.1,0.4 or a TOML array [0.1,0.3])")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  run->add_option("--out", opts->out, "Output directory")->capture_default_str();
  run->add_option("--jobs,-j", opts->jobs, "Worker processes (default: number of cores)");
  run->add_flag("--quick", opts->quick, "The quick suite: shrunken grids (well under a minute)");
  run->add_option("--suite", opts->suite,
                  "Suite: default, quick (= --quick) or extended (the engine users' sweeps)")
      ->capture_default_str();
  run->add_flag("--resume", opts->resume, "Skip cases already finished in --out");
  run->add_option("--shard", *shard, "Run slice K of N (K/N), deterministic; join with merge");
  run->add_option("--case", opts->only_cases, "Run only the case with this id (repeatable)")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  run->add_option("-k", opts->name_patterns,
                  "Only the cases whose name (EXPERIMENT ENGINE LABEL, as --list-cases prints) "
                  "contains PATTERN (repeatable: every pattern)")
      ->type_name("PATTERN")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  run->add_flag("--quiet,-q", opts->quiet,
                "No progress or summary on stderr (warnings and errors still)");
  run->add_option("--case-timeout", opts->case_timeout_s, "Seconds before a case is stopped")
      ->capture_default_str();
  run->add_flag("--no-report", *no_report, "Do not write report.html and summary.md");
  add_fail_on(run, fail_on);
  run->footer(std::string(kConfigHelp) + "\n\n" + harness::kLimitsHelp + "\n\n" + kExitStatusHelp);
  run->add_flag("--list-cases", opts->list_cases,
                "Print the planned cases (id, experiment, engine, case) and stop");
  const CLI::App* run_app = run;
  run->callback([&action, run_app, opts, shard, no_report, fail_on] {
    refuse_empty_values(*run_app);
    action = [opts, shard, no_report, fail_on] {
      harness::RunOptions o = *opts;
      o.fail_on = parse_fail_on(*fail_on);
      harness::parse_shard(*shard, o.shard_k, o.shard_n);
      o.report = !*no_report;
      o.command_line = invocation();
      return harness::run_command(o);
    };
  });

  auto report_dir = std::make_shared<std::string>();
  auto* rep = app.add_subcommand("report",
                                 "Write DIR/report.html and DIR/summary.md from DIR/results.json");
  rep->add_option("dir", *report_dir, "Results directory")->required();
  rep->callback([&action, rep, report_dir] {
    refuse_empty_values(*rep);
    action = [report_dir] { return report_command(*report_dir); };
  });

  auto merge_out = std::make_shared<std::string>();
  auto merge_in = std::make_shared<std::vector<std::string>>();
  auto* mer = app.add_subcommand("merge", "Join result sets (shards) into OUT, with its report");
  mer->add_option("out", *merge_out, "Output directory")->required();
  mer->add_option("dirs", *merge_in, "Result directories")->required();
  auto merge_fail_on = std::make_shared<std::vector<std::string>>();
  auto merge_partial = std::make_shared<bool>(false);
  mer->add_flag("--partial", *merge_partial,
                "Merge even if planned cases are missing (listed in results.json "
                "run.cases_missing); without it, missing cases are an error");
  add_fail_on(mer, merge_fail_on);
  mer->callback([&action, mer, merge_out, merge_in, merge_fail_on, merge_partial] {
    refuse_empty_values(*mer);
    action = [merge_out, merge_in, merge_fail_on, merge_partial] {
      return merge_command(*merge_out, *merge_in, parse_fail_on(*merge_fail_on), *merge_partial);
    };
  });

  auto cmp_old = std::make_shared<std::string>(), cmp_new = std::make_shared<std::string>();
  auto threshold = std::make_shared<double>(0.1);
  auto* cmp = app.add_subcommand(
      "compare", "List cases whose status or error changed between two result sets");
  cmp->add_option("old", *cmp_old, "Old results directory")->required();
  cmp->add_option("new", *cmp_new, "New results directory")->required();
  cmp->add_option(
         "--threshold", *threshold,
         "A change counts when the error moves by more than this fraction of the case's tolerance")
      ->capture_default_str();
  auto cmp_fail_on = std::make_shared<std::vector<std::string>>();
  add_fail_on(cmp, cmp_fail_on);
  auto cmp_exact = std::make_shared<bool>(false);
  cmp->add_flag("--exact", *cmp_exact,
                "Compare every field but the timings bit for bit; exit 1 at the first "
                "difference, naming its path");
  cmp->callback([&action, cmp, cmp_old, cmp_new, threshold, cmp_fail_on, cmp_exact] {
    refuse_empty_values(*cmp);
    if (*cmp_exact && (!cmp_fail_on->empty() || cmp->count("--threshold") > 0)) {
      throw BadInput("compare --exact takes neither --fail-on nor --threshold");
    }
    action = [cmp_old, cmp_new, threshold, cmp_fail_on, cmp_exact] {
      if (*cmp_exact) return compare_exact_command(*cmp_old, *cmp_new);
      return compare_command(*cmp_old, *cmp_new, *threshold, parse_fail_on(*cmp_fail_on));
    };
  });

  auto* worker = app.add_subcommand("worker", "");
  worker->group("");  // hidden: the runner's worker processes
  worker->callback([&action] { action = harness::worker_main; });
}

}  // namespace whirlbench::cli
