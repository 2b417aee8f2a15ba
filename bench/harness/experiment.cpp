#include "harness/experiment.hpp"

#include <cmath>
#include <utility>

#include "whirlbench/core/errors.hpp"

namespace whirlbench::harness {

EngineChoice resolve_variant(const engines::Registry& registry, EngineChoice choice) {
  const engines::EngineInfo info = registry.info(choice.name);
  if (choice.variant.empty()) choice.variant = info.variant().name;
  choice.capabilities = info.capabilities(choice.variant);
  return choice;
}

Yardstick yardstick(const engines::Capabilities& caps) {
  if (caps.exact_between_steps) return Yardstick::self;
  return caps.contact_law == engines::ContactLaw::rigid ? Yardstick::rigid_closed_forms
                                                        : Yardstick::reference_integrator;
}

std::string to_string(Yardstick y) {
  switch (y) {
    case Yardstick::self:
      return "reference integrator (itself)";
    case Yardstick::rigid_closed_forms:
      return "rigid closed forms";
    case Yardstick::reference_integrator:
      return "reference integrator";
  }
  return "reference integrator";
}

void for_each_setting(const std::vector<EngineChoice>& engines,
                      const std::vector<SceneSweep>& sweeps,
                      const std::vector<std::string>& mappings,
                      const std::vector<std::string>& bores,
                      const std::function<void(const Setting&)>& fn) {
  const std::vector<std::string> one_mapping{"matched"}, exact_bore{"exact"};
  for (const auto& e : engines) {
    const Yardstick y = yardstick(e.capabilities);
    const auto& ms = y == Yardstick::reference_integrator ? mappings : one_mapping;
    const auto& bs = y == Yardstick::self ? exact_bore : bores;
    for (const auto& sw : sweeps) {
      if (y == Yardstick::self && sw.swept.contains("solver_iterations")) continue;
      for (const auto& m : ms) {
        for (const auto& b : bs) {
          std::string label = y == Yardstick::self                 ? std::string()
                              : y == Yardstick::rigid_closed_forms ? " rigid/" + b
                                                                   : " " + m + "/" + b;
          fn(Setting{e, sw, m, b, label + sw.label});
        }
      }
    }
  }
}

std::vector<std::string> settings_not_planned(const std::vector<EngineChoice>& engines,
                                              const std::vector<std::string>& mappings) {
  std::vector<std::string> out;
  bool rigid = false;
  for (const auto& e : engines) rigid |= yardstick(e.capabilities) == Yardstick::rigid_closed_forms;
  if (rigid && mappings.size() > 1) {
    out.push_back(
        "rigid engines: the textbook and matched contact mappings do not apply (the engine is "
        "handed X(eta) and mu): one setting per bore, labelled rigid");
  }
  return out;
}

engines::Capabilities case_capabilities(const RunContext& ctx, const Case& c) {
  if (ctx.registry == nullptr) return c.engine.capabilities;
  return ctx.registry->info(c.engine.name).capabilities(c.engine.variant);
}

double grid_h_over_T(double time_step, double contact_duration) {
  const double x = time_step / contact_duration;
  if (!(x > 0.0) || !std::isfinite(x)) return x;
  const double scale = std::pow(10.0, 8 - std::floor(std::log10(x)));
  return std::round(x * scale) / scale;
}

double Case::eta() const {
  return scene.contact_damping;
}

double Case::h_over_T() const {
  return grid_h_over_T(settings.time_step, scene.contact_time_scale());
}

double case_eta(const json& case_json) {
  return case_json.at("scene").at("contact_damping").get<double>();
}

double case_h_over_T(const json& case_json) {
  // T from the two fields it depends on (Scene::contact_time_scale), so that a record is read
  // without the rest of its scene.
  const json& sc = case_json.at("scene");
  Scene s;
  s.mass = sc.at("mass").get<double>();
  s.contact_stiffness = sc.at("contact_stiffness").get<double>();
  return grid_h_over_T(case_json.at("settings").at("time_step").get<double>(),
                       s.contact_time_scale());
}

json Case::canonical_json() const {
  return json{{"experiment", experiment},      {"engine", engine.name},
              {"variant", engine.variant},     {"scene", to_json(scene)},
              {"settings", to_json(settings)}, {"params", params}};
}

std::string Case::id() const {
  return stable_id(canonical_json());
}

Case Case::from_json(const json& j) {
  Case c;
  c.experiment = j.at("experiment").get<std::string>();
  c.engine.name = j.at("engine").get<std::string>();
  c.engine.variant = j.at("variant").get<std::string>();
  c.scene = scene_from_json(j.at("scene"));
  c.settings = settings_from_json(j.at("settings"));
  c.params = j.at("params");
  if (j.contains("label")) c.label = j.at("label").get<std::string>();
  if (j.contains("order")) c.order = j.at("order").get<int>();
  return c;
}

bool Check::passed() const {
  return std::isfinite(value) && std::abs(value) <= tolerance;
}

json Check::to_json() const {
  return json{{"name", name},      {"value", number(value)}, {"tolerance", tolerance},
              {"unit", unit},      {"reason", reason},       {"gating", gating},
              {"passed", passed()}};
}

std::string to_string(CaseStatus s) {
  switch (s) {
    case CaseStatus::passed:
      return "passed";
    case CaseStatus::failed:
      return "failed";
    case CaseStatus::unhealthy:
      return "unhealthy";
    case CaseStatus::skipped:
      return "skipped";
    case CaseStatus::error:
      return "error";
  }
  return "error";
}

const std::vector<CaseStatus>& case_statuses() {
  static const std::vector<CaseStatus> all = {CaseStatus::passed, CaseStatus::failed,
                                              CaseStatus::unhealthy, CaseStatus::skipped,
                                              CaseStatus::error};
  return all;
}

CaseStatus parse_case_status(const std::string& s) {
  std::string words;
  for (CaseStatus c : case_statuses()) {
    if (s == to_string(c)) return c;
    words += (words.empty() ? "" : ", ") + to_string(c);
  }
  throw InvalidParameter("status", "'" + s + "'", "one of " + words);
}

const std::vector<engines::HealthIssue>& record_health_issues() {
  using H = engines::HealthIssue;
  static const std::vector<H> all = {
      H::none,       H::not_finite, H::energy_gain, H::friction_positive_work,
      H::tunnelling, H::spin_drift, H::non_planar,  H::bending_unstable};
  return all;
}

engines::HealthIssue parse_health_issue(const std::string& s) {
  std::string words;
  for (engines::HealthIssue h : record_health_issues()) {
    if (s == engines::to_string(h)) return h;
    words += (words.empty() ? "" : ", ") + engines::to_string(h);
  }
  throw InvalidParameter("health.issue", "'" + s + "'", "one of " + words);
}

json not_checked_health_json() {
  return json{
      {"issue", "none"}, {"reason", "not checked: the run did not finish"}, {"time_s", nullptr}};
}

void CaseResult::finalise() {
  if (status == CaseStatus::skipped || status == CaseStatus::unhealthy ||
      status == CaseStatus::error)
    return;
  if (health.is_object() && health.value("issue", std::string("none")) != "none") {
    status = CaseStatus::unhealthy;
    if (reason.empty()) reason = health.value("reason", std::string());
    return;
  }
  if (!not_observed.empty()) {
    status = CaseStatus::failed;
    reason = "not observed: " + not_observed;
    return;
  }
  status = CaseStatus::passed;
  std::string failed;
  for (const auto& c : checks) {
    if (c.gating && !c.passed()) failed += (failed.empty() ? "" : ", ") + c.name;
  }
  if (!failed.empty()) {
    status = CaseStatus::failed;
    reason = "outside tolerance: " + failed;
  }
}

json CaseResult::to_json() const {
  json checks_json = json::array();
  for (const auto& c : checks) checks_json.push_back(c.to_json());
  return json{{"status", to_string(status)},
              {"reason", reason},
              {"measured", measured},
              {"reference", reference},
              {"errors", errors},
              {"checks", checks_json},
              {"health", health},
              {"settings_used", settings_used},
              {"series", series},
              {"timing", timing}};
}

const std::vector<std::unique_ptr<Experiment>>& experiments() {
  static const std::vector<std::unique_ptr<Experiment>> all = [] {
    std::vector<std::unique_ptr<Experiment>> v;
    v.push_back(make_restitution_experiment());
    v.push_back(make_sticking_experiment());
    v.push_back(make_onset_experiment());
    v.push_back(make_transients_experiment());
    v.push_back(make_evolution_experiment());
    v.push_back(make_convergence_experiment());
    v.push_back(make_impact_sequence_experiment());
    return v;
  }();
  return all;
}

const Experiment* find_experiment(const std::string& name) {
  for (const auto& e : experiments()) {
    if (e->name() == name) return e.get();
  }
  return nullptr;
}

std::vector<ParamSpec> scene_parameters() {
  // The project's documented SI scene, the defaults of core/scene.hpp (SiReference,
  // ScaledParameters) and of EngineSettings: M = 1 kg, R - r = 0.1 m, omegaB = 10 rad/s,
  // r/(R - r) = 5 (r = 0.5 m, R = 0.6 m), kappa = 1e4 (K = 1e6 N/m, T = pi sqrt(M/K) = 3.14 ms).
  const SiReference si;
  const ScaledParameters scaled;
  const engines::EngineSettings settings;
  return {
      fixed_parameter("mass", si.mass, "kg", "disk mass M"),
      fixed_parameter("gap", si.gap, "m", "radial gap R - r"),
      fixed_parameter("bending_frequency", si.bending_frequency, "rad/s",
                      "bending-mode frequency omegaB"),
      fixed_parameter("radius_ratio", scaled.radius_ratio, "1",
                      "r / (R - r) (the paper gives none; chosen and stated)"),
      fixed_parameter("kappa", scaled.kappa, "1", "scaled contact stiffness K / (M omegaB^2)"),
      fixed_parameter("solver_iterations", settings.solver_iterations, "1",
                      "constraint-solver iterations, where an engine has them"),
      fixed_parameter("facets", settings.facets, "1", "facets of a faceted bore"),
  };
}

namespace {

std::string kind(const json& j) {
  if (j.is_number()) return "number";
  if (j.is_string()) return "string";
  if (j.is_boolean()) return "boolean";
  if (j.is_array()) return "array";
  if (j.is_object()) return "table";
  return "null";
}

std::string names(const std::vector<ParamSpec>& specs) {
  std::string s;
  for (const auto& p : specs) s += (s.empty() ? "" : ", ") + p.name;
  return s;
}

}  // namespace

Suite parse_suite(const std::string& name) {
  if (name == "default") return Suite::standard;
  if (name == "quick") return Suite::quick;
  if (name == "extended") return Suite::extended;
  throw InvalidParameter("suite", name, "one of: default, quick, extended");
}

std::string to_string(Suite suite) {
  switch (suite) {
    case Suite::standard:
      return "default";
    case Suite::quick:
      return "quick";
    case Suite::extended:
      return "extended";
  }
  return "default";
}

const json& ParamSpec::value_in(Suite suite) const {
  switch (suite) {
    case Suite::quick:
      return quick_value;
    case Suite::extended:
      return extended_value.is_null() ? default_value : extended_value;
    case Suite::standard:
      break;
  }
  return default_value;
}

json resolve_parameters(const std::string& table, const std::vector<ParamSpec>& specs,
                        const json& overrides, bool quick) {
  return resolve_parameters(table, specs, overrides, quick ? Suite::quick : Suite::standard);
}

json resolve_parameters(const std::string& table, const std::vector<ParamSpec>& specs,
                        const json& overrides, Suite suite) {
  json out = json::object();
  for (const auto& p : specs) out[p.name] = p.value_in(suite);
  if (overrides.is_null()) return out;
  if (!overrides.is_object()) {
    throw InvalidParameter(table, overrides.dump(), "a table of parameters");
  }
  for (const auto& [key, value] : overrides.items()) {
    const std::string where = table + "." + key;
    const ParamSpec* spec = nullptr;
    for (const auto& p : specs) {
      if (p.name == key) spec = &p;
    }
    if (!spec) throw InvalidParameter(where, value.dump(), "a known parameter: " + names(specs));
    const json& def = spec->default_value;
    json v = value;
    if (def.is_array() && !v.is_array()) v = json::array({v});
    if (kind(v) != kind(def)) {
      throw InvalidParameter(where, value.dump(), "a " + kind(def) + " like " + def.dump());
    }
    if (def.is_array()) {
      if (v.empty()) throw InvalidParameter(where, value.dump(), "a non-empty array");
      const std::string element = def.empty() ? "number" : kind(def.front());
      for (const auto& e : v) {
        if (kind(e) != element) {
          throw InvalidParameter(where, value.dump(), "an array of " + element + "s");
        }
        if (e.is_number() && !std::isfinite(e.get<double>())) {
          throw InvalidParameter(where, value.dump(), "finite numbers");
        }
      }
    }
    if (def.is_number_integer() && !(v.is_number_integer() || v.is_number_unsigned())) {
      const double d = v.get<double>();
      if (d != std::floor(d)) throw InvalidParameter(where, d, "an integer");
      // Beyond long long (or infinite) the conversion is undefined: refused (found by fuzzing).
      if (!(std::fabs(d) < 9.2e18)) throw InvalidParameter(where, d, "an integer, |n| < 9.2e18");
      v = static_cast<long long>(d);
    }
    out[key] = v;
  }
  return out;
}

ParamSpec fixed_parameter(std::string name, json value, std::string unit, std::string description) {
  return ParamSpec{std::move(name), value, value, std::move(unit), std::move(description)};
}

ParamSpec sweep_parameter(const std::string& name, const json& extended) {
  const std::string what = name == "kappa"               ? "contact stiffness kappa"
                           : name == "solver_iterations" ? "constraint-solver iterations"
                                                         : "facets of the faceted bore";
  ParamSpec p{name, json::array(), json::array(), "1",
              "sweep of the scene's " + what + " (empty: the scene's value)"};
  p.extended_value = extended;
  return p;
}

std::vector<SceneSweep> scene_sweep(const std::string& experiment, const json& scene_params,
                                    const json& params) {
  // One parameter at a time, the others at the scene's value: the base, then each swept value
  // (a value equal to the scene's is the base itself and is not repeated).
  std::vector<SceneSweep> out{SceneSweep{scene_params, json::object(), ""}};
  for (const char* key : {"kappa", "solver_iterations", "facets"}) {
    if (!params.contains(key)) continue;
    const json& values = params.at(key);
    if (!values.is_array()) continue;
    const std::string k = key, where = experiment + "." + k;
    for (const auto& v : values) {
      SceneSweep s{scene_params, json::object(), ""};
      const double d = v.get<double>();
      if (k == "kappa") {
        require_positive(where.c_str(), d);
        if (d == scene_params.at(k).get<double>()) continue;
        s.scene_params[k] = d;
        s.label = " kappa=" + fmt_g(d);
      } else {
        const double lo = k == "facets" ? 3.0 : 1.0;
        if (d != std::floor(d) || d < lo || d > 1e6) {
          throw InvalidParameter(where, d, "integers in [" + fmt_g(lo) + ", 1e6]");
        }
        if (static_cast<int>(d) == scene_params.at(k).get<int>()) continue;
        s.scene_params[k] = static_cast<int>(d);
        s.label = (k == "facets" ? " facets=" : " iter=") + std::to_string(static_cast<int>(d));
      }
      s.swept[k] = s.scene_params[k];
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::vector<SceneSweep> base_sweep(const json& scene_params) {
  return {SceneSweep{scene_params, json::object(), ""}};
}

std::string sweep_suffix(const json& params) {
  std::string out;
  if (params.contains("kappa")) out += " kappa=" + fmt_g(params.at("kappa").get<double>());
  if (params.contains("solver_iterations"))
    out += " iter=" + std::to_string(params.at("solver_iterations").get<int>());
  if (params.contains("facets")) out += " facets=" + std::to_string(params.at("facets").get<int>());
  return out;
}

}  // namespace whirlbench::harness
