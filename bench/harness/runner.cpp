#include "harness/runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <thread>
#include <utility>

#include "common/bad_input.hpp"
#include "common/scene_io.hpp"
#include "harness/limits.hpp"
#include "harness/report.hpp"
#include "harness/worker_pool.hpp"
#include "whirlbench/core/errors.hpp"

namespace whirlbench::harness {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

json toml_to_json(const toml::node& n) {
  if (const auto* t = n.as_table()) {
    json o = json::object();
    for (const auto& [k, v] : *t) o[std::string(k.str())] = toml_to_json(v);
    return o;
  }
  if (const auto* a = n.as_array()) {
    json arr = json::array();
    for (const auto& v : *a) arr.push_back(toml_to_json(v));
    return arr;
  }
  if (const auto* i = n.as_integer()) return json(static_cast<long long>(i->get()));
  if (const auto* f = n.as_floating_point()) return json(f->get() == 0.0 ? 0.0 : f->get());
  if (const auto* s = n.as_string()) return json(s->get());
  if (const auto* b = n.as_boolean()) return json(b->get());
  throw InvalidParameter("config", "a date or time value", "numbers, strings, booleans, arrays");
}

json parse_set_value(const std::string& text) {
  // A value outside ASCII is never handed to the TOML library (first_non_ascii, scene_io.hpp): it
  // is read as a bare word below.
  if (cli::first_non_ascii(text).empty()) {
    try {
      const auto t = toml::parse("v = " + text);
      return toml_to_json(*t.get("v"));
    } catch (const toml::parse_error&) {
    }
  }
  // Bare words and comma-separated lists: mappings=matched, engines=a,b, eta=0.1,0.2.
  json arr = json::array();
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    try {
      std::size_t used = 0;
      const double d = std::stod(item, &used);
      if (used == item.size()) {
        arr.push_back(d == 0.0 ? 0.0 : d);  // -0 is 0
      } else {
        arr.push_back(item);
      }
    } catch (const std::exception&) {
      arr.push_back(item);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return arr.size() == 1 ? arr.front() : arr;
}

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./:=,+@%") == std::string::npos) {
    return s;
  }
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

// Comma lists ("a,b") of the values given; an empty item ("", "a,,b", ",") is refused.
std::vector<std::string> split_commas(const std::vector<std::string>& in,
                                      const std::string& parameter) {
  std::vector<std::string> out;
  for (const auto& s : in) {
    std::size_t start = 0;
    while (true) {
      const auto c = s.find(',', start);
      const std::string item =
          s.substr(start, c == std::string::npos ? std::string::npos : c - start);
      if (item.empty()) {
        throw InvalidParameter(parameter, "'" + s + "'",
                               "a name or a comma list of names, without empty items");
      }
      out.push_back(item);
      if (c == std::string::npos) break;
      start = c + 1;
    }
  }
  return out;
}

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) {
  g_interrupted = true;
}

std::string self_executable() {
  std::vector<char> buf(4096);
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) throw std::runtime_error("cannot find the whirlbench executable (/proc/self/exe)");
  return std::string(buf.data(), static_cast<std::size_t>(n));
}

// --- progress --------------------------------------------------------------------------------

// "<1 s", "42 s", "3 min 07 s".
std::string duration(double s) {
  char buf[48];
  if (s < 1.0) return "<1 s";
  if (s < 120.0) {
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  } else {
    const long t = std::lround(s);
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", t / 60, t % 60);
  }
  return buf;
}

class Progress {
 public:
  Progress(std::size_t total, bool quiet) : total_(total), tty_(::isatty(2) == 1), quiet_(quiet) {}
  void done(const std::string& what, const std::string& status, double wall_s) {
    ++done_;
    if (quiet_) return;
    if (tty_) {
      if (status != "passed" && status != "skipped") {
        std::fprintf(stderr, "\r\033[K  %s: %s\n", status.c_str(), what.c_str());
      }
      draw(what);
    } else {
      std::fprintf(stderr, "[%zu/%zu] %-9s %s (%.2f s)\n", done_, total_, status.c_str(),
                   what.c_str(), wall_s);
    }
  }
  void tick() {
    if (!quiet_ && tty_ && Clock::now() - last_draw_ > std::chrono::milliseconds(500)) draw(last_);
  }
  void finish() {
    if (!quiet_ && tty_ && total_ > 0) std::fprintf(stderr, "\n");
  }

 private:
  void draw(const std::string& what) {
    last_ = what;
    last_draw_ = Clock::now();
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const int width = 30;
    const int fill = total_ ? static_cast<int>(width * done_ / total_) : width;
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar.resize(width, '.');
    std::string eta = "--";
    if (done_ > 0 && done_ < total_) {
      eta = duration(elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_));
    } else if (done_ == total_) {
      eta = "0 s";
    }
    std::fprintf(stderr, "\r\033[K[%s] %zu/%zu  %s elapsed, ~%s left  %.40s", bar.c_str(), done_,
                 total_, duration(elapsed).c_str(), eta.c_str(), what.c_str());
    std::fflush(stderr);
  }
  std::size_t total_, done_ = 0;
  bool tty_, quiet_;
  Clock::time_point start_ = Clock::now(), last_draw_{};
  std::string last_;
};

}  // namespace

void parse_shard(const std::string& text, int& k, int& n) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t a = 0, b = 0;
    k = std::stoi(text.substr(0, slash), &a);
    n = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw InvalidParameter("--shard", text, "K/N with integers 1 <= K <= N");
  }
  if (n < 1 || k < 1 || k > n) throw InvalidParameter("--shard", text, "K/N with 1 <= K <= N");
}

json parse_config_toml(const std::string& text, const std::string& file) {
  if (const std::string at = cli::first_non_ascii(text); !at.empty()) {
    throw InvalidParameter("--config", file,
                           "an ASCII TOML file (a byte outside printable ASCII at " + at + ")");
  }
  toml::table table;
  try {
    table = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InvalidParameter("--config", file,
                           std::string("valid TOML (line ") +
                               std::to_string(e.source().begin.line) + ": " +
                               std::string(e.description()) + ")");
  }
  // A scene file (core/scene.hpp's SI fields at the top level) where a run configuration is
  // meant: say exactly what to write instead.
  if (table.contains("mass") || table.contains("disk_radius") || table.contains("bore_radius")) {
    std::string hint;
    try {
      const Scene s = cli::parse_scene_toml(text, file);
      hint = "; for this scene write [scene] mass = " + fmt_g(s.mass, 12) +
             ", gap = " + fmt_g(s.gap(), 12) +
             ", bending_frequency = " + fmt_g(s.bending_frequency, 12) +
             ", radius_ratio = " + fmt_g(s.radius_ratio(), 12) +
             ", kappa = " + fmt_g(s.kappa(), 12) +
             " (friction, damping and spin are each experiment's parameters: --set "
             "restitution.eta=..., see `whirlbench list`), or give the file to `whirlbench "
             "reference ... --scene`";
    } catch (const std::exception& e) {
      hint = " (and as a scene file: " + cli::one_line(e.what()) + ")";
    }
    throw InvalidParameter("--config", file,
                           "a run configuration: tables [scene] and [EXPERIMENT] (`whirlbench run "
                           "--help`), not a scene file" +
                               hint);
  }
  for (const auto& [k, v] : table) {
    if (!v.is_table()) {
      throw InvalidParameter("--config", file + ": top-level key '" + std::string(k.str()) + "'",
                             "tables only: [scene] and one per experiment (`whirlbench run "
                             "--help`)");
    }
  }
  return toml_to_json(table);
}

json load_config(const std::string& file, const std::vector<std::string>& sets) {
  json cfg = json::object();
  if (!file.empty()) {
    if (!fs::exists(file)) throw InvalidParameter("--config", file, "an existing TOML file");
    cfg = parse_config_toml(cli::read_input_file(file, "--config file", cli::kMaxSceneFileBytes),
                            file);
  }
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    const auto dot = s.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
        dot + 1 == eq) {
      throw InvalidParameter("--set", s, "TABLE.KEY=VALUE (e.g. restitution.eta=0.1,0.2)");
    }
    if (s.find_first_not_of(" \t", eq + 1) == std::string::npos) {
      throw InvalidParameter("--set", s, "TABLE.KEY=VALUE with a non-empty VALUE");
    }
    cfg[s.substr(0, dot)][s.substr(dot + 1, eq - dot - 1)] = parse_set_value(s.substr(eq + 1));
  }
  for (const auto& [table, v] : cfg.items()) {
    if (table != "scene" && !find_experiment(table)) {
      std::string known = "scene";
      for (const auto& e : experiments()) known += ", " + e->name();
      throw InvalidParameter("config table", table, "one of: " + known);
    }
    if (!v.is_object()) throw InvalidParameter("config table", table, "a table of parameters");
  }
  return cfg;
}

std::vector<EngineChoice> resolve_engines(
    const engines::Registry& registry, const std::vector<std::string>& specs_in, Suite suite,
    std::vector<std::pair<std::string, std::string>>* left_out) {
  auto specs = split_commas(specs_in, "--engines");
  std::vector<EngineChoice> out;
  const auto names = registry.engine_names();
  auto known = [&] {
    std::string k;
    for (const auto& n : names) k += (k.empty() ? "" : ", ") + n;
    return k;
  };
  if (specs.empty() || (specs.size() == 1 && specs[0] == "all")) {
    // Every engine found with its default variant, then the variants it declares for the default
    // suite (Capabilities::in_default_suite).
    for (const auto& n : names) {
      const std::string& excluded = registry.info(n).suite_exclusion;
      if (!excluded.empty() && suite != Suite::extended) {
        if (left_out) left_out->push_back({n, excluded});
        continue;
      }
      const EngineChoice def = resolve_variant(registry, {n, ""});
      out.push_back(def);
      for (const auto& v : registry.info(n).variants) {
        if (v.capabilities.in_default_suite && v.name != def.variant)
          out.push_back(resolve_variant(registry, {n, v.name}));
      }
    }
    return out;
  }
  for (const auto& s : specs) {
    const auto colon = s.find(':');
    const std::string name = s.substr(0, colon);
    if (!registry.has(name)) throw InvalidParameter("--engines", s, "an engine found: " + known());
    if (colon == std::string::npos) {
      out.push_back(resolve_variant(registry, {name, ""}));
      continue;
    }
    const std::string variant = s.substr(colon + 1);
    const auto variants = registry.info(name).variant_names();
    if (variant == "*") {
      if (variants.empty()) out.push_back(resolve_variant(registry, {name, ""}));
      for (const auto& v : variants) out.push_back(resolve_variant(registry, {name, v}));
      continue;
    }
    if (std::find(variants.begin(), variants.end(), variant) == variants.end()) {
      std::string vs;
      for (const auto& v : variants) vs += (vs.empty() ? "" : ", ") + v;
      throw InvalidParameter("--engines", s,
                             "a variant of " + name + ": " + (vs.empty() ? "none" : vs));
    }
    out.push_back(resolve_variant(registry, {name, variant}));
  }
  // Duplicates would be the same cases twice.
  std::vector<EngineChoice> unique;
  for (const auto& e : out) {
    if (std::none_of(unique.begin(), unique.end(),
                     [&](const EngineChoice& u) { return u.label() == e.label(); })) {
      unique.push_back(e);
    }
  }
  return unique;
}

Suite run_suite(const RunOptions& o) {
  const Suite suite = parse_suite(o.suite);
  if (o.quick && suite != Suite::quick && o.suite != "default") {
    throw InvalidParameter("suite", o.suite, "quick (or no --suite) together with --quick");
  }
  return o.quick ? Suite::quick : suite;
}

namespace {

// Engine settings of the [scene] table, checked before any case runs (an engine would otherwise
// fail, or run for days, case after case): harness/limits.hpp.
void check_scene_settings(const json& sp) {
  for (const char* key : {"solver_iterations", "facets", "kappa"}) {
    if (sp.contains(key)) check_scene_setting(key, sp.at(key), std::string("scene.") + key);
  }
}

}  // namespace

// Plan::engines_left_out as results.json's run.engines_left_out: [{engine, reason}].
static json left_out_json(const std::vector<std::pair<std::string, std::string>>& left_out) {
  json out = json::array();
  for (const auto& [name, why] : left_out) out.push_back(json{{"engine", name}, {"reason", why}});
  return out;
}

std::string case_name(const Case& c) {
  return c.experiment + " " + c.engine.label() + " " + c.label;
}

Plan make_plan(const engines::Registry& registry, const RunOptions& o) {
  Plan plan;
  const Suite suite = run_suite(o);
  plan.engines = resolve_engines(registry, o.engines, suite, &plan.engines_left_out);
  const json cfg = load_config(o.config_file, o.sets);
  const json scene_params =
      resolve_parameters("scene", scene_parameters(), cfg.value("scene", json()), suite);
  check_scene_settings(scene_params);

  std::vector<const Experiment*> selected;
  for (const auto& name : split_commas(o.experiments, "experiment")) {
    const Experiment* e = find_experiment(name);
    if (!e) {
      std::string known;
      for (const auto& x : experiments()) known += (known.empty() ? "" : ", ") + x->name();
      throw InvalidParameter("experiment", name, "one of: " + known);
    }
    selected.push_back(e);
  }
  std::vector<const Experiment*> ordered;
  for (const auto& e : experiments()) {
    if (selected.empty() ||
        std::find(selected.begin(), selected.end(), e.get()) != selected.end()) {
      ordered.push_back(e.get());
    }
  }

  std::string config_abs;
  if (!o.config_file.empty()) config_abs = fs::absolute(o.config_file).lexically_normal().string();
  std::set<std::string> seen;
  std::vector<Case> all;
  std::vector<std::string> commands;
  for (const Experiment* e : ordered) {
    ExperimentPlan ep{
        e, resolve_parameters(e->name(), e->parameters(), cfg.value(e->name(), json()), suite),
        scene_params};
    check_parameter_limits(e->name(), ep.params);
    std::vector<Case> cs;
    if (case_count_bound(ep.params, plan.engines.size()) <= double(kMaxPlannedCases)) {
      cs = e->cases(ep.params, scene_params, plan.engines);
    } else {
      // Possibly too large to hold: planned within a bounded address space.
      try {
        with_planning_memory_limit([&] { cs = e->cases(ep.params, scene_params, plan.engines); });
      } catch (const std::bad_alloc&) {
        throw InvalidParameter("plan", "more cases of " + e->name() + " than 1 GB holds",
                               "at most " + std::to_string(kMaxPlannedCases) +
                                   " cases (fewer experiments, engines or grid values)");
      }
    }
    check_case_count(all.size() + cs.size());
    int order = 0;
    for (auto& c : cs) {
      validate(c.scene);
      c.order = order++;
      const std::string id = c.id();
      if (!seen.insert(id).second) continue;  // the same case twice (e.g. a repeated value)
      std::string cmd =
          "whirlbench run " + e->name() + " --engines " + shell_quote(c.engine.label());
      if (suite == Suite::quick) cmd += " --quick";
      if (suite == Suite::extended) cmd += " --suite extended";
      if (!config_abs.empty()) cmd += " --config " + shell_quote(config_abs);
      for (const auto& s : o.sets) cmd += " --set " + shell_quote(s);
      cmd += " --case " + id + " --out whirlbench-case-" + id;
      all.push_back(std::move(c));
      commands.push_back(std::move(cmd));
    }
    plan.experiments.push_back(std::move(ep));
  }
  plan.total_before_filter = all.size();

  std::set<std::string> wanted(o.only_cases.begin(), o.only_cases.end());
  std::set<std::string> found;
  for (const auto& k : o.name_patterns) {
    if (k.empty()) throw InvalidParameter("-k", "''", "a non-empty part of a case name");
  }
  std::size_t name_matches = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::string id = all[i].id();
    const std::string name = case_name(all[i]);
    if (!std::all_of(o.name_patterns.begin(), o.name_patterns.end(),
                     [&](const std::string& k) { return name.find(k) != std::string::npos; })) {
      continue;
    }
    ++name_matches;
    if (!wanted.empty()) {
      if (!wanted.count(id)) continue;
      found.insert(id);
    }
    // Deterministic slice: the case's id (a hash) modulo N.
    if (o.shard_n > 1 &&
        static_cast<int>(std::stoull(id, nullptr, 16) %
                         static_cast<unsigned long long>(o.shard_n)) != o.shard_k - 1) {
      continue;
    }
    plan.cases.push_back(all[i]);
    plan.commands.push_back(commands[i]);
  }
  if (!o.name_patterns.empty() && name_matches == 0) {
    std::string ks;
    for (const auto& k : o.name_patterns) ks += (ks.empty() ? "'" : " and '") + k + "'";
    throw InvalidParameter("-k", ks,
                           "a part of some planned case's name (EXPERIMENT ENGINE LABEL, as "
                           "--list-cases prints); none of the " +
                               std::to_string(all.size()) + " cases matches");
  }
  for (const auto& w : wanted) {
    if (!found.count(w)) {
      throw InvalidParameter("--case", w,
                             "the id of a case of the selected experiments and engines");
    }
  }
  return plan;
}

namespace {

json engine_labels(const std::vector<EngineChoice>& engines) {
  json a = json::array();
  for (const auto& e : engines) a.push_back(e.label());
  return a;
}

std::string one_line_text(const std::string& s) {
  return cli::one_line(s);
}

const char* type_name(const json& j) {
  return j.type_name();
}

std::string field_problem(const json& obj, const std::string& key, json::value_t type,
                          bool nullable = false) {
  const auto it = obj.find(key);
  if (it == obj.end()) return "key '" + key + "' missing";
  if (nullable && it->is_null()) return "";
  const bool ok = type == json::value_t::number_float ? it->is_number()
                  : type == json::value_t::number_integer
                      ? (it->is_number_integer() || it->is_number_unsigned())
                      : it->type() == type;
  if (!ok) {
    const char* want = type == json::value_t::object           ? "an object"
                       : type == json::value_t::array          ? "an array"
                       : type == json::value_t::string         ? "a string"
                       : type == json::value_t::boolean        ? "a boolean"
                       : type == json::value_t::number_integer ? "an integer"
                                                               : "a number";
    return "'" + key + "' is " + type_name(*it) + ", not " + want + (nullable ? " or null" : "");
  }
  return "";
}

}  // namespace

std::string record_problem(const json& rec) {
  using vt = json::value_t;
  if (!rec.is_object()) return std::string("the record is ") + type_name(rec) + ", not an object";
  for (const char* k : {"id", "experiment", "engine", "label", "command", "status", "reason"}) {
    if (auto p = field_problem(rec, k, vt::string); !p.empty()) return p;
  }
  if (auto p = field_problem(rec, "order", vt::number_integer); !p.empty()) return p;
  for (const char* k :
       {"case", "measured", "reference", "errors", "health", "settings_used", "series", "timing"}) {
    if (auto p = field_problem(rec, k, vt::object); !p.empty()) return p;
  }
  if (auto p = field_problem(rec, "checks", vt::array); !p.empty()) return p;
  const std::string status = rec.at("status").get<std::string>();
  try {
    parse_case_status(status);
  } catch (const InvalidParameter&) {
    std::string words;
    for (CaseStatus c : case_statuses()) words += (words.empty() ? "" : ", ") + to_string(c);
    return "'status' is '" + status + "', not one of " + words;
  }
  if (rec.at("errors").contains("primary")) {
    if (auto p = field_problem(rec.at("errors"), "primary", vt::number_float, true); !p.empty())
      return "errors: " + p;
  }
  for (const auto& c : rec.at("checks")) {
    if (!c.is_object()) return "a check is not an object";
    for (const char* k : {"name", "unit", "reason"}) {
      if (auto p = field_problem(c, k, vt::string); !p.empty()) return "checks: " + p;
    }
    for (const char* k : {"gating", "passed"}) {
      if (auto p = field_problem(c, k, vt::boolean); !p.empty()) return "checks: " + p;
    }
    if (auto p = field_problem(c, "value", vt::number_float, true); !p.empty())
      return "checks: " + p;
    if (auto p = field_problem(c, "tolerance", vt::number_float); !p.empty()) return "checks: " + p;
  }
  const json& h = rec.at("health");
  for (const char* k : {"issue", "reason"}) {
    if (auto p = field_problem(h, k, vt::string); !p.empty()) return "health: " + p;
  }
  if (auto p = field_problem(h, "time_s", vt::number_float, true); !p.empty())
    return "health: " + p;
  const std::string issue = h.at("issue").get<std::string>();
  try {
    parse_health_issue(issue);
  } catch (const InvalidParameter&) {
    std::string words;
    for (engines::HealthIssue x : record_health_issues())
      words += (words.empty() ? "" : ", ") + engines::to_string(x);
    return "'health.issue' is '" + issue + "', not one of " + words + " (numerical failures only)";
  }
  if (rec.at("timing").contains("wall_s")) {
    if (auto p = field_problem(rec.at("timing"), "wall_s", vt::number_float); !p.empty())
      return "timing: " + p;
  }
  std::string id;
  try {
    const Case c = Case::from_json(rec.at("case"));
    if (!find_experiment(c.experiment)) return "case: unknown experiment '" + c.experiment + "'";
    if (c.experiment != rec.at("experiment").get<std::string>())
      return "case: experiment '" + c.experiment + "' differs from the record's";
    id = c.id();
  } catch (const std::exception& e) {
    return std::string("case: ") + e.what();
  }
  if (id != rec.at("id").get<std::string>()) {
    return "'id' " + rec.at("id").get<std::string>() + " is not the hash of its case (" + id + ")";
  }
  return "";
}

namespace {
// Fault injection for the tests of worker deaths: WHIRLBENCH_FAULT_KILL_WORKER=ID kills the
// worker (SIGKILL) whenever it receives case ID; ID@FILE only while FILE does not exist (it is
// created first, so the retry succeeds).
void inject_worker_fault(const std::string& id) {
  const char* spec = std::getenv("WHIRLBENCH_FAULT_KILL_WORKER");
  if (!spec) return;
  const std::string text = spec;
  const auto at = text.find('@');
  if (text.substr(0, at) != id) return;
  if (at != std::string::npos) {
    const std::string marker = text.substr(at + 1);
    if (fs::exists(marker)) return;
    std::ofstream(marker) << "killed once\n";
  }
  ::kill(::getpid(), SIGKILL);
}
}  // namespace

OutputLock::OutputLock(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path file = dir / ".whirlbench.lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("cannot create the lock file " + file.string() + ": " +
                             std::strerror(errno));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[64] = {0};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "unknown";
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("the output folder " + dir.string() +
                             " is in use by another whirlbench run or merge (pid " + holder +
                             "); wait for it to finish or choose another --out");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The pid is only for the message above; the lock itself is held.
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

int exit_status(const json& records, cli::FailOn fail_on) {
  bool failed = false, unhealthy = false, error = false;
  for (const auto& r : records) {
    const CaseStatus s = parse_case_status(r.at("status").get<std::string>());
    failed |= s == CaseStatus::failed;
    unhealthy |= s == CaseStatus::unhealthy;
    error |= s == CaseStatus::error;
  }
  return cli::findings_exit_status(failed, unhealthy, error, fail_on);
}

namespace {
// The plugins a run has probed and loaded, as its workers' greeting carries them.
json accepted_json(const std::vector<engines::AcceptedPlugin>& plugins) {
  json a = json::array();
  for (const auto& p : plugins)
    a.push_back({{"name", p.name}, {"path", p.path}, {"stamp", p.stamp}});
  return a;
}

std::vector<engines::AcceptedPlugin> accepted_plugins(const json& a) {
  std::vector<engines::AcceptedPlugin> out;
  for (const auto& p : a) {
    out.push_back({p.at("name").get<std::string>(), p.at("path").get<std::string>(),
                   p.at("stamp").get<std::string>()});
  }
  return out;
}
}  // namespace

int worker_main() {
  // The protocol owns the original stdout; anything an engine prints goes to stderr.
  const int proto = ::dup(1);
  ::dup2(2, 1);
  FILE* out = ::fdopen(proto, "w");
  if (!out) return 2;
  // The first line is the run's greeting with the plugins it has probed; a worker started by
  // hand, without one, discovers (and probes) them itself.
  std::string line;
  std::string first;
  engines::Registry registry;
  if (std::getline(std::cin, line)) {
    const json greeting = json::parse(line, nullptr, false);
    if (greeting.is_object() && greeting.contains("plugins")) {
      registry = engines::Registry::from_accepted(accepted_plugins(greeting.at("plugins")));
    } else {
      registry = engines::Registry::discover();
      first = line;
    }
  }
  RunContext ctx;
  ctx.registry = &registry;
  while (!first.empty() || std::getline(std::cin, line)) {
    if (!first.empty()) line = std::exchange(first, std::string());
    if (line.empty()) continue;
    json reply;
    const auto t0 = Clock::now();
    std::string id;
    try {
      const json msg = json::parse(line);
      id = msg.at("id").get<std::string>();
      const Case c = Case::from_json(msg.at("case"));
      const Experiment* e = find_experiment(c.experiment);
      if (!e) throw std::runtime_error("unknown experiment " + c.experiment);
      if (c.id() != id) throw std::runtime_error("case id mismatch in the worker");
      inject_worker_fault(id);
      CaseResult r = e->run(c, ctx);
      r.timing["wall_s"] = std::chrono::duration<double>(Clock::now() - t0).count();
      reply = json{{"id", id}, {"result", r.to_json()}};
    } catch (const std::exception& ex) {
      CaseResult r;
      r.status = CaseStatus::error;
      r.reason = std::string("the worker could not run the case: ") + ex.what();
      r.health = not_checked_health_json();
      reply = json{{"id", id}, {"result", r.to_json()}};
    }
    const std::string text = reply.dump() + "\n";
    std::fwrite(text.data(), 1, text.size(), out);
    std::fflush(out);
  }
  std::fclose(out);
  return 0;
}

// --- the steps of `whirlbench run` -----------------------------------------------------------

namespace {

// The options that need no plan (bad input, exit 2).
void check_run_options(const RunOptions& o) {
  if (o.jobs < 0) throw InvalidParameter("--jobs", o.jobs, "[0, inf) (0: the number of cores)");
  if (!(o.case_timeout_s > 0.0))
    throw InvalidParameter("--case-timeout", o.case_timeout_s, "(0, inf) s");
  if (o.out.empty()) throw InvalidParameter("--out", "''", "a directory path");
  if (fs::exists(o.out) && !fs::is_directory(o.out)) {
    throw InvalidParameter("--out", o.out.string(), "a directory (it exists as a file)");
  }
}

// --list-cases: the plan on stdout, one case per line, and the count per engine on stderr.
int list_cases(const RunOptions& o, const Plan& plan) {
  std::map<std::string, int> per;
  for (std::size_t i = 0; i < plan.cases.size(); ++i) {
    const Case& c = plan.cases[i];
    std::printf("%s  %-12s %-16s %s\n", c.id().c_str(), c.experiment.c_str(),
                c.engine.label().c_str(), c.label.c_str());
    per[c.experiment + " " + c.engine.label()]++;
  }
  if (!o.quiet) {
    for (const auto& [k, n] : per) std::fprintf(stderr, "%5d  %s\n", n, k.c_str());
    std::fprintf(stderr, "%zu cases (of %zu in the full plan)\n", plan.cases.size(),
                 plan.total_before_filter);
  }
  return 0;
}

void warn_unloaded_plugins(const engines::Registry& registry) {
  for (const auto& p : registry.plugins()) {
    if (!p.loaded)
      std::fprintf(stderr, "whirlbench: plugin %s not loaded: %s\n", p.path.c_str(),
                   p.error.c_str());
  }
}

// The run document and its report are written only when every planned case has finished: old
// ones would otherwise describe this directory after an interruption. The CSV files and plots
// are derived from the run document: an older run's (other experiments) must not stay.
void clear_derived_outputs(const fs::path& out) {
  fs::create_directories(out / "cases");
  for (const char* f : {"results.json", "report.html", "summary.md"}) fs::remove(out / f);
  for (const char* f : {"csv", "plots"}) fs::remove_all(out / f);
}

// The records of a run: one per planned case, those still to run listed in `pending`.
struct RunRecords {
  std::vector<json> records;         // one per plan.cases entry (null until it has run)
  std::vector<std::size_t> pending;  // indices of the cases to run
  std::size_t resumed = 0, rerun_invalid = 0;
};

// The cases to run: all of them, or with --resume those without a valid record in OUT/cases
// (each record is checked before it is trusted; a bad one is run again, naming the file).
RunRecords resume_records(const RunOptions& o, const Plan& plan) {
  RunRecords r;
  r.records.resize(plan.cases.size());
  for (std::size_t i = 0; i < plan.cases.size(); ++i) {
    const auto file = o.out / "cases" / (plan.cases[i].id() + ".json");
    if (o.resume && fs::exists(file)) {
      std::string problem;
      json rec;
      try {
        rec = json::parse(read_text_file(file));
        // A record of the version 2 vocabulary is read mapped (results.hpp).
        upgrade_record_vocabulary(rec);
        problem = record_problem(rec);
        if (problem.empty() && rec.at("case") != plan.cases[i].canonical_json())
          problem = "its case is not the planned one";
      } catch (const std::exception& e) {
        problem = std::string("not readable JSON (") + e.what() + ")";
      }
      if (problem.empty() && rec.at("status") == "error") {
        std::fprintf(stderr, "whirlbench: %s: status error (%s); running it again\n",
                     file.string().c_str(),
                     one_line_text(rec.at("reason").get<std::string>()).c_str());
      } else if (problem.empty()) {
        rec["order"] = plan.cases[i].order;
        rec["command"] = plan.commands[i];
        rec["label"] = plan.cases[i].label;
        r.records[i] = std::move(rec);
        ++r.resumed;
        continue;
      } else {
        std::fprintf(stderr, "whirlbench: %s is not a valid case record (%s); running it again\n",
                     file.string().c_str(), one_line_text(problem).c_str());
        ++r.rerun_invalid;
      }
    }
    r.pending.push_back(i);
  }
  return r;
}

// SIGINT and SIGTERM set g_interrupted while the cases run (the pool then stops its workers).
class InterruptHandlers {
 public:
  InterruptHandlers() {
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptHandlers() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptHandlers(const InterruptHandlers&) = delete;
  InterruptHandlers& operator=(const InterruptHandlers&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// A case whose worker ended without an answer. Two workers died running it, or one wrote an
// unreadable answer: status error, a fault of the harness or of the engine's code, not a verdict
// on its numbers (exit 4), which --resume runs again. It ran past --case-timeout: unhealthy, the
// engine's run did not finish in the time allowed (a solver that does not converge in time is
// the usual cause), with its health not checked.
json no_verdict_result(CaseStatus status, const std::string& reason) {
  CaseResult r;
  r.status = status;
  r.reason = reason;
  r.health = not_checked_health_json();
  return r.to_json();
}

json case_result(const TaskOutcome& outcome, double case_timeout_s) {
  switch (outcome.end) {
    case TaskEnd::timed_out:
      return no_verdict_result(CaseStatus::unhealthy,
                               "the worker process was stopped after --case-timeout " +
                                   fmt_g(case_timeout_s) + " s while running the case");
    case TaskEnd::died_twice:
      return no_verdict_result(CaseStatus::error,
                               "the worker process died twice while running the case (" +
                                   outcome.why +
                                   "): a harness fault, not an engine verdict; --resume "
                                   "runs it again");
    case TaskEnd::answered:
      break;
  }
  try {
    return json::parse(outcome.answer).at("result");
  } catch (const std::exception&) {
    return no_verdict_result(CaseStatus::error,
                             "the worker process wrote an unreadable reply while running the case");
  }
}

// Runs the pending cases in `jobs` worker processes (harness/worker_pool.hpp), writing each
// record to OUT/cases as it finishes; returns how many finished (fewer when interrupted). The
// workers are greeted with the plugins `registry` has probed and loaded.
std::size_t run_cases(const RunOptions& o, const engines::Registry& registry, const Plan& plan,
                      RunRecords& run, int jobs) {
  std::vector<std::string> requests;
  for (const std::size_t i : run.pending) {
    requests.push_back(
        json{{"id", plan.cases[i].id()}, {"case", plan.cases[i].canonical_json()}}.dump());
  }
  PoolOptions pool;
  if (jobs > 0) pool.command = {self_executable(), "worker"};
  // The workers load the plugins this process has probed, without probing them again.
  pool.greeting = json{{"plugins", accepted_json(registry.accepted())}}.dump();
  pool.jobs = jobs;
  pool.timeout_s = o.case_timeout_s;

  Progress progress(run.pending.size(), o.quiet);
  PoolEvents events;
  events.finished = [&](std::size_t k, const TaskOutcome& outcome) {
    const std::size_t i = run.pending[k];
    const Case& c = plan.cases[i];
    CaseResult dummy;
    json rec = make_record(c, dummy, plan.commands[i]);
    const json result = case_result(outcome, o.case_timeout_s);
    for (const auto& [key, v] : result.items()) rec[key] = v;
    write_file_atomic(o.out / "cases" / (c.id() + ".json"), rec.dump(1) + "\n");
    progress.done(case_name(c), rec.at("status").get<std::string>(),
                  rec.at("timing").value("wall_s", 0.0));
    run.records[i] = std::move(rec);
  };
  events.retrying = [&](std::size_t k, const std::string& why) {
    std::fprintf(stderr, "whirlbench: the worker running case %s %s; running it again\n",
                 plan.cases[run.pending[k]].id().c_str(), why.c_str());
  };
  events.tick = [&] { progress.tick(); };

  const InterruptHandlers interrupts;
  const std::size_t finished = run_worker_pool(requests, pool, events, g_interrupted);
  progress.finish();
  return finished;
}

json run_info(const RunOptions& o, const Plan& plan, const RunRecords& run, int jobs,
              Clock::time_point t_start) {
  return json{
      {"date", iso_date_utc()},
      {"command", o.command_line},
      {"jobs", jobs},
      {"shard", std::to_string(o.shard_k) + "/" + std::to_string(o.shard_n)},
      {"quick", run_suite(o) == Suite::quick},
      {"suite", to_string(run_suite(o))},
      {"engines", engine_labels(plan.engines)},
      {"engines_left_out", left_out_json(plan.engines_left_out)},
      {"config_file", o.config_file},
      {"sets", o.sets},
      {"cases_planned", plan.cases.size()},
      {"cases_in_full_plan", plan.total_before_filter},
      {"cases_resumed", run.resumed},
      {"invalid_records_rerun", run.rerun_invalid},
      {"wall_time_s", std::chrono::duration<double>(Clock::now() - t_start).count()},
  };
}

// Case records of other plans (an earlier run into this folder) are not this run's results.
void remove_unplanned_records(const fs::path& out, const Plan& plan) {
  std::set<std::string> planned_ids;
  for (const auto& c : plan.cases) planned_ids.insert(c.id() + ".json");
  for (const auto& entry : fs::directory_iterator(out / "cases")) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && entry.path().extension() == ".json" &&
        !planned_ids.count(name)) {
      fs::remove(entry.path());
    }
  }
}

void print_summary(const RunOptions& o, const json& doc, Clock::time_point t_start) {
  int counts[5] = {0, 0, 0, 0, 0};  // in the order of case_statuses()
  for (const auto& r : doc.at("cases"))
    counts[static_cast<int>(parse_case_status(r.at("status").get<std::string>()))]++;
  std::fprintf(
      stderr,
      "whirlbench: %d passed, %d failed, %d unhealthy, %d skipped, %d error; results in %s "
      "(%.1f s)\n",
      counts[0], counts[1], counts[2], counts[3], counts[4], o.out.string().c_str(),
      std::chrono::duration<double>(Clock::now() - t_start).count());
}

// Everything after the plan: what fails here is an internal error (exit 4), never bad input.
int execute_plan(const RunOptions& o, const engines::Registry& registry, const Plan& plan,
                 Clock::time_point t_start) {
  warn_unloaded_plugins(registry);
  const OutputLock lock(o.out);  // one run per folder (exit 4 if another holds it)
  clear_derived_outputs(o.out);
  RunRecords run = resume_records(o, plan);

  int jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(jobs), run.pending.size()));
  if (!o.quiet) {
    std::fprintf(stderr, "whirlbench: %zu cases (%zu already done), %d worker process%s, out %s\n",
                 plan.cases.size(), run.resumed, jobs, jobs == 1 ? "" : "es",
                 o.out.string().c_str());
  }
  const std::size_t finished = run_cases(o, registry, plan, run, jobs);
  if (g_interrupted) {
    std::fprintf(stderr,
                 "whirlbench: interrupted; %zu of %zu cases are in %s; rerun with --resume\n",
                 finished + run.resumed, plan.cases.size(), (o.out / "cases").string().c_str());
    return 130;
  }

  const json doc =
      build_document(provenance(registry, plan.engines), run_info(o, plan, run, jobs, t_start),
                     plan.experiments, run.records);
  write_document(o.out, doc);
  remove_unplanned_records(o.out, plan);
  const int status = exit_status(doc.at("cases"), o.fail_on);
  if (o.report) {
    try {
      write_report(o.out, doc);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "whirlbench: the report could not be written: %s\n", e.what());
    }
  }
  if (!o.quiet) print_summary(o, doc, t_start);
  return status;
}

}  // namespace

int run_command(const RunOptions& o) {
  const auto t_start = Clock::now();
  check_run_options(o);
  auto registry = engines::Registry::discover();
  const Plan plan = make_plan(registry, o);  // every bad input is found before any output
  if (o.list_cases) return list_cases(o, plan);
  // Every input has been checked: what fails from here on (an unwritable or full output folder,
  // a worker that cannot be started) is an internal error (exit 4), never bad input.
  try {
    return execute_plan(o, registry, plan, t_start);
  } catch (const cli::BadInput& e) {
    throw std::runtime_error(e.what());
  } catch (const InvalidParameter& e) {
    throw std::runtime_error(e.what());
  }
}

}  // namespace whirlbench::harness
