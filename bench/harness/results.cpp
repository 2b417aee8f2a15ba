#include "harness/results.hpp"

#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/version.hpp"

namespace whirlbench::harness {

json units_table() {
  return json{
      {"case.scene.mass", "kg"},
      {"case.scene.disk_radius", "m"},
      {"case.scene.bore_radius", "m"},
      {"case.scene.contact_stiffness", "N/m"},
      {"case.scene.contact_damping", "1 (eta: c = 2 eta sqrt(M K))"},
      {"case.scene.friction", "1 (Coulomb mu)"},
      {"case.scene.spin", "rad/s (negative: clockwise)"},
      {"case.scene.bending_frequency", "rad/s"},
      {"case.scene.bending_damping", "1 (xi)"},
      {"case.scene.initial.rho", "m"},
      {"case.scene.initial.theta", "rad"},
      {"case.scene.initial.rho_dot", "m/s"},
      {"case.scene.initial.theta_dot", "rad/s"},
      {"case.settings.time_step", "s"},
      {"case.settings.reference_rtol", "1"},
      {"health.time_s", "s"},
      {"timing.wall_s", "s"},
      {"timing.wall_s_per_simulated_s", "s of wall time per s of simulated time"},
      {"timing.engine_cpu_s", "s (thread CPU time in the engines' steps and observations)"},
      {"timing.simulated_s", "s of simulated time stepped"},
      {"timing.engine_cpu_s_per_simulated_s", "s of CPU time per s of simulated time"},
      {"u, v (u0, v0, u_minus, v_plus, ...)", "r |omega| (paper eq 6)"},
      {"tau, *_tau", "1 / omegaB (scaled time)"},
      {"Omega_bar, omega_bar", "omegaB; omega_bar = r |omega| / ((R - r) omegaB)"},
      {"x, y (orbits)", "R - r"},
      {"h_over_T", "T = pi sqrt(M / K)"},
      {"kappa", "1 (K / (M omegaB^2))"},
      {"relative_* errors", "1 (ratio - 1)"},
  };
}

json make_record(const Case& c, const CaseResult& r, const std::string& command) {
  json rec = r.to_json();
  rec["id"] = c.id();
  rec["order"] = c.order;
  rec["experiment"] = c.experiment;
  rec["engine"] = c.engine.label();
  rec["label"] = c.label;
  rec["command"] = command;
  rec["case"] = c.canonical_json();
  return rec;
}

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto p = line.find(':');
      if (p != std::string::npos) return line.substr(p + 2);
    }
  }
  return "unknown";
}

}  // namespace

std::string iso_date_utc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Every variant with its capabilities (engine.hpp, VariantInfo): the first is the default.
json variants_json(const engines::EngineInfo& info) {
  json out = json::array();
  for (const auto& v : info.variants) {
    const auto& c = v.capabilities;
    out.push_back(json{{"name", v.name},
                       {"description", v.description},
                       {"contact_law", engines::to_string(c.contact_law)},
                       {"coulomb_friction", c.coulomb_friction},
                       {"exact_between_steps", c.exact_between_steps},
                       {"engine_defaults", c.engine_defaults},
                       {"in_default_suite", c.in_default_suite}});
  }
  return out;
}

json provenance(const engines::Registry& registry, const std::vector<EngineChoice>& engines) {
  utsname u{};
  uname(&u);
  json eng = json::array();
  std::vector<std::string> seen;
  for (const auto& e : engines) {
    if (std::find(seen.begin(), seen.end(), e.name) != seen.end()) continue;
    seen.push_back(e.name);
    const auto info = registry.info(e.name);
    std::string path;
    for (const auto& p : registry.plugins()) {
      if (p.loaded && p.name == e.name) path = p.path;
    }
    eng.push_back(json{{"name", info.name},
                       {"version", info.version},
                       {"precision", info.precision},
                       {"variants", variants_json(info)},
                       {"limitations", info.limitations},
                       {"thread_safe", info.thread_safe},
                       {"plugin", path}});
  }
  return json{
      {"whirlbench_version", kVersion},
      {"whirlbench_commit", kGitCommit},
      {"compiler", std::string("GCC ") + __VERSION__ + ", C++ " + std::to_string(__cplusplus)},
      {"machine",
       {{"sysname", u.sysname},
        {"release", u.release},
        {"version", u.version},
        {"machine", u.machine},
        {"nodename", u.nodename},
        {"cpu", cpu_model()}}},
      {"date", iso_date_utc()},
      {"engines", eng}};
}

json count_statuses(const std::vector<json>& records) {
  json counts = json::object();
  for (CaseStatus s : case_statuses()) counts[to_string(s)] = 0;
  for (const auto& r : records) {
    const std::string s = to_string(parse_case_status(r.at("status").get<std::string>()));
    counts[s] = counts.at(s).get<int>() + 1;
  }
  return counts;
}

bool upgrade_record_vocabulary(json& rec) {
  if (!rec.is_object() || !rec.contains("health") || !rec.at("health").is_object()) return false;
  json& h = rec["health"];
  const std::string issue = h.value("issue", std::string());
  const std::string why = h.contains("reason") && h.at("reason").is_string()
                              ? h.at("reason").get<std::string>()
                              : std::string();
  const bool timed_out =
      issue == "worker_died" && rec.value("status", std::string()) == "unhealthy" &&
      rec.value("reason", std::string()).find("--case-timeout") != std::string::npos;
  if (timed_out) {  // still unhealthy (CaseStatus), its health not checked
    h = not_checked_health_json();
    return true;
  }
  if (issue == "exception" || issue == "worker_died" || issue == "engine_failure") {
    rec["status"] = to_string(CaseStatus::error);
    if (!rec.contains("reason") || !rec.at("reason").is_string() ||
        rec.at("reason").get<std::string>().empty())
      rec["reason"] = why;
    h = not_checked_health_json();
    return true;
  }
  if (issue == "no_impact") {
    rec["status"] = to_string(CaseStatus::failed);
    rec["reason"] = "not observed: " + why;
    h = json{{"issue", "none"}, {"reason", ""}, {"time_s", 0.0}};
    return true;
  }
  return false;
}

json build_document(const json& prov, const json& run_info,
                    const std::vector<ExperimentPlan>& plans, std::vector<json> records) {
  std::map<std::string, int> rank;
  for (std::size_t i = 0; i < experiments().size(); ++i) {
    rank[experiments()[i]->name()] = static_cast<int>(i);
  }
  std::sort(records.begin(), records.end(), [&](const json& a, const json& b) {
    const int ra = rank[a.at("experiment").get<std::string>()];
    const int rb = rank[b.at("experiment").get<std::string>()];
    if (ra != rb) return ra < rb;
    const int oa = a.at("order").get<int>(), ob = b.at("order").get<int>();
    if (oa != ob) return oa < ob;
    return a.at("id").get<std::string>() < b.at("id").get<std::string>();
  });
  json exps = json::array();
  for (const auto& plan : plans) {
    std::vector<json> mine;
    for (const auto& r : records) {
      if (r.at("experiment") == plan.experiment->name()) mine.push_back(r);
    }
    json tol = json::array();
    for (const auto& t : plan.experiment->tolerances()) {
      tol.push_back(json{{"name", t.name},
                         {"value", t.value},
                         {"unit", t.unit},
                         {"reason", t.reason},
                         {"gating", t.gating}});
    }
    const json counts = count_statuses(mine);
    exps.push_back(json{{"name", plan.experiment->name()},
                        {"description", plan.experiment->description()},
                        {"params", plan.params},
                        {"scene_params", plan.scene_params},
                        {"tolerances", tol},
                        {"counts", counts},
                        {"summary", plan.experiment->summarise(plan.params, mine)}});
  }
  return json{{"schema", kSchemaName},  {"schema_version", kSchemaVersion},
              {"units", units_table()}, {"provenance", prov},
              {"run", run_info},        {"experiments", exps},
              {"cases", records}};
}

namespace {

void flatten(const json& j, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  } else if (j.is_number()) {
    out[prefix] = j.dump();
  } else if (j.is_string()) {
    out[prefix] = j.get<std::string>();
  } else if (j.is_boolean()) {
    out[prefix] = j.get<bool>() ? "true" : "false";
  } else if (j.is_null()) {
    out[prefix] = "";
  }
  // Arrays (series, per-phase values) are left to the JSON document.
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

// The unit of a CSV column, from the units table's conventions (results.hpp units_table); "" when
// the column is text or its unit is not stated by its name.
std::string csv_unit(const std::string& column) {
  const std::string leaf = column.substr(column.rfind('.') + 1);
  auto ends = [&](const std::string& s) {
    return leaf.size() >= s.size() && leaf.compare(leaf.size() - s.size(), s.size(), s) == 0;
  };
  auto starts = [&](const std::string& s) { return leaf.rfind(s, 0) == 0; };
  if (column == "settings.time_step" || column == "health.time_s") return "s";
  if (column == "settings.reference_rtol" || column == "settings.facets" ||
      column == "settings.solver_iterations")
    return "1";
  if (ends("_over_q")) return "q";
  if (leaf == "h_over_T") return "T";
  if (ends("_tau")) return "1/omegaB";
  if (leaf == "q" || leaf == "u0" || leaf == "v0" || starts("u_plus") || starts("u_minus") ||
      starts("v_plus") || starts("v_minus") || starts("q_"))
    return "r |omega|";
  return "";
}

}  // namespace

std::string csv_for_experiment(const json& doc, const std::string& experiment) {
  std::vector<std::map<std::string, std::string>> rows;
  std::vector<std::string> columns = {"id", "engine", "label", "status", "reason"};
  std::vector<std::string> extra;
  for (const auto& rec : doc.at("cases")) {
    if (rec.at("experiment") != experiment) continue;
    std::map<std::string, std::string> row;
    row["id"] = rec.at("id").get<std::string>();
    row["engine"] = rec.at("engine").get<std::string>();
    row["label"] = rec.at("label").get<std::string>();
    row["status"] = rec.at("status").get<std::string>();
    row["reason"] = rec.at("reason").get<std::string>();
    std::map<std::string, std::string> f;
    // eta and h/T from the case's scene and settings (Case::eta, Case::h_over_T): params holds
    // neither.
    flatten(json{{"eta", case_eta(rec.at("case"))}, {"h_over_T", case_h_over_T(rec.at("case"))}},
            "case", f);
    flatten(rec.at("case").at("params"), "params", f);
    flatten(rec.at("case").at("settings"), "settings", f);
    flatten(rec.at("measured"), "measured", f);
    flatten(rec.at("reference"), "reference", f);
    flatten(rec.at("errors"), "errors", f);
    flatten(rec.at("health"), "health", f);
    for (auto& [k, v] : f) {
      if (std::find(extra.begin(), extra.end(), k) == extra.end()) extra.push_back(k);
      row[k] = v;
    }
    rows.push_back(std::move(row));
  }
  columns.insert(columns.end(), extra.begin(), extra.end());
  std::ostringstream os;
  // Header: each column with its unit in brackets where its name states one ("settings.time_step
  // [s]", "errors.v_plus_friction_over_q [q]").
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const std::string u = csv_unit(columns[i]);
    os << (i ? "," : "") << csv_field(u.empty() ? columns[i] : columns[i] + " [" + u + "]");
  }
  os << "\n";
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const auto it = row.find(columns[i]);
      os << (i ? "," : "") << (it == row.end() ? "" : csv_field(it->second));
    }
    os << "\n";
  }
  return os.str();
}

void write_document(const std::filesystem::path& dir, const json& doc) {
  for (const auto& e : doc.at("experiments")) {
    const std::string name = e.at("name").get<std::string>();
    write_file_atomic(dir / "csv" / (name + ".csv"), csv_for_experiment(doc, name));
  }
  write_file_atomic(dir / "results.json", doc.dump(1) + "\n");
}

json load_document(const std::filesystem::path& p) {
  const auto file = std::filesystem::is_directory(p) ? p / "results.json" : p;
  if (!std::filesystem::exists(file)) {
    throw InvalidParameter("results", file.string(),
                           "an existing results.json (whirlbench run --out)");
  }
  json doc = read_json_file(file);
  if (!doc.is_object() || doc.value("schema", std::string()) != kSchemaName) {
    throw InvalidParameter("results", file.string(), std::string("a ") + kSchemaName + " document");
  }
  const int version = doc.value("schema_version", 0);
  if (version == 2 && doc.contains("cases") && doc.at("cases").is_array() &&
      doc.contains("experiments") && doc.at("experiments").is_array()) {
    // The version 2 vocabulary, mapped (upgrade_record_vocabulary); nothing else changed.
    std::size_t changed = 0;
    std::map<std::string, std::vector<json>> by_experiment;
    for (auto& r : doc["cases"]) {
      changed += upgrade_record_vocabulary(r) ? 1 : 0;
      if (r.is_object() && r.contains("experiment") && r.at("experiment").is_string())
        by_experiment[r.at("experiment").get<std::string>()].push_back(r);
    }
    for (auto& e : doc["experiments"]) {
      if (e.is_object() && e.contains("name") && e.at("name").is_string())
        e["counts"] = count_statuses(by_experiment[e.at("name").get<std::string>()]);
    }
    doc["schema_version"] = kSchemaVersion;
    std::fprintf(stderr,
                 "whirlbench: %s: schema version 2, read with its status vocabulary mapped to "
                 "version %d (%zu case records changed)\n",
                 file.string().c_str(), kSchemaVersion, changed);
    return doc;
  }
  if (version != kSchemaVersion) {
    throw InvalidParameter(
        "results.schema_version", version,
        "2 (read with its vocabulary mapped) or " + std::to_string(kSchemaVersion));
  }
  return doc;
}

namespace {
void strip_timing(json& j) {
  if (j.is_object()) {
    j.erase("timing");
    for (auto& [k, v] : j.items()) strip_timing(v);
  } else if (j.is_array()) {
    for (auto& v : j) strip_timing(v);
  }
}
}  // namespace

json comparable(const json& doc) {
  json d = doc;
  d.erase("run");
  if (d.contains("provenance")) d["provenance"].erase("date");
  strip_timing(d);
  return d;
}

namespace {

// A measured time inside a "timing" object: every key naming wall or CPU time (wall_s,
// engine_cpu_s, wall_s_per_simulated_s, ...); counts such as engine_steps and simulated_s stay.
bool is_timing_path(const std::string& parent, const std::string& key) {
  return parent.size() >= 7 && parent.compare(parent.size() - 7, 7, "/timing") == 0 &&
         (key.find("wall") != std::string::npos || key.find("cpu") != std::string::npos);
}

bool is_where_and_when(const std::string& path, const std::string& key, const json& value) {
  static const std::set<std::string> paths = {"/run/wall_time_s", "/run/date", "/run/command",
                                              "/provenance/date", "/provenance/whirlbench_commit"};
  if (paths.count(path) != 0) return true;
  if (path.rfind("/provenance/engines/", 0) == 0) {
    if (key == "plugin") return true;
    // An engine built with whirlbench (the reference) reports whirlbench's version and commit.
    if (key == "version" && value.is_string() &&
        value.get<std::string>().rfind("whirlbench ", 0) == 0)
      return true;
  }
  return false;
}

std::string first_difference(const json& a, const json& b, const std::string& path) {
  if (a.type() != b.type() && !(a.is_number() && b.is_number())) {
    return path + ": " + a.dump() + " -> " + b.dump();
  }
  if (a.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const auto& k : keys) {
      const std::string p = path + "/" + k;
      const json& probe = a.contains(k) ? a.at(k) : b.at(k);
      if (is_timing_path(path, k) || is_where_and_when(p, k, probe)) continue;
      if (!a.contains(k)) return p + ": absent -> " + b.at(k).dump();
      if (!b.contains(k)) return p + ": " + a.at(k).dump() + " -> absent";
      std::string d = first_difference(a.at(k), b.at(k), p);
      if (!d.empty()) return d;
    }
    return {};
  }
  if (a.is_array()) {
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
      std::string label = std::to_string(i);
      if (a[i].is_object() && a[i].contains("id") && a[i].at("id").is_string()) {
        label += "(" + a[i].at("id").get<std::string>() + ")";
      }
      std::string d = first_difference(a[i], b[i], path + "/" + label);
      if (!d.empty()) return d;
    }
    if (a.size() != b.size()) {
      return path + ": " + std::to_string(a.size()) + " -> " + std::to_string(b.size()) +
             " elements";
    }
    return {};
  }
  if (a.is_number() && b.is_number()) {
    // Bit for bit, whether stored as an integer or a double.
    if (a.get<double>() == b.get<double>() &&
        std::signbit(a.get<double>()) == std::signbit(b.get<double>()))
      return {};
    return path + ": " + a.dump() + " -> " + b.dump();
  }
  return a == b ? std::string() : path + ": " + a.dump() + " -> " + b.dump();
}

}  // namespace

std::string first_exact_difference(const json& a, const json& b) {
  return first_difference(a, b, "");
}

}  // namespace whirlbench::harness
