#include "harness/scenarios.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

#include "harness/report_builder.hpp"
#include "whirlbench/core/errors.hpp"

namespace whirlbench::harness {

Scene make_scene(const json& sp, double mu, double eta, double xi, double omega_bar) {
  ScaledParameters p;
  p.mu = mu;
  p.eta = eta;
  p.xi = xi;
  p.omega_bar = omega_bar;
  p.kappa = sp.at("kappa").get<double>();
  p.radius_ratio = sp.at("radius_ratio").get<double>();
  SiReference si;
  si.mass = sp.at("mass").get<double>();
  si.gap = sp.at("gap").get<double>();
  si.bending_frequency = sp.at("bending_frequency").get<double>();
  return Scene::from_scaled(p, si);
}

engines::EngineSettings make_settings(const json& sp, const Scene& s, double h_over_T,
                                      const std::string& mapping, const std::string& bore,
                                      const std::string& variant) {
  require_in_range("h_over_T", h_over_T, 0.0, 1.0, false, true);
  engines::EngineSettings e;
  e.time_step = h_over_T * s.contact_time_scale();
  e.mapping = engines::parse_contact_mapping(mapping);
  e.bore = engines::parse_bore_kind(bore);
  e.facets = sp.at("facets").get<int>();
  e.solver_iterations = sp.at("solver_iterations").get<int>();
  e.variant = variant;
  return e;
}

double Omega_bar_of(const Scene& s, const engines::Sample& x) {
  const auto p = polar(x.x, x.y, x.vx, x.vy);
  return p.rho > 0.0 ? p.tangential_velocity / p.rho / s.bending_frequency : 0.0;
}

double orbital_rate(const ModelState& z) {
  const double r2 = z.x * z.x + z.y * z.y;
  return r2 > 0.0 ? (z.x * z.vy - z.y * z.vx) / r2 : 0.0;
}

void scaled_position(const Scene& s, const engines::Sample& sample, double& x, double& y) {
  x = sample.x / s.gap();
  y = sample.y / s.gap();
}

namespace {

// The engine cost of the case running on this thread (a worker runs one case at a time per
// thread), booked by CostedEngine below.
struct EngineCost {
  double cpu_s = 0.0;        // thread CPU time (s)
  double simulated_s = 0.0;  // simulated time stepped (s)
  long long steps = 0;
};
thread_local EngineCost t_cost;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Forwards every call to the engine and books its cost: the thread CPU time from the end of
// reset() (or of the previous step) to the end of each step, i.e. the engine's step and the
// observation of its sample, and the simulated time stepped. The bench's yardstick computations
// happen outside these intervals (before a reset or after the last step) and are not counted.
// One clock read per step: its own cost (a system call, well under a microsecond) is included.
class CostedEngine final : public engines::Engine {
 public:
  explicit CostedEngine(engines::EnginePtr inner) : inner_(std::move(inner)) {}
  engines::EngineInfo info() const override { return inner_->info(); }
  void reset(const Scene& scene, const engines::EngineSettings& settings) override {
    // The step arrives resolved (Case::settings, run_engine): required, never re-resolved.
    if (!(settings.time_step > 0.0) || !std::isfinite(settings.time_step)) {
      throw InvalidParameter("time_step", settings.time_step,
                             "(0, inf) s, resolved where the case is made (make_settings)");
    }
    inner_->reset(scene, settings);
    h_ = settings.time_step;
    last_ = thread_cpu_s();
  }
  void step() override {
    inner_->step();
    const double now = thread_cpu_s();
    t_cost.cpu_s += now - last_;
    t_cost.simulated_s += h_;
    ++t_cost.steps;
    last_ = now;
  }
  engines::Sample observe() const override { return inner_->observe(); }
  std::map<std::string, std::string> settings_used() const override {
    return inner_->settings_used();
  }

 private:
  engines::EnginePtr inner_;
  double h_ = 0.0;     // s
  double last_ = 0.0;  // thread CPU time (s)
};

}  // namespace

engines::EnginePtr make_engine(const RunContext& ctx, const Case& c) {
  return engines::EnginePtr(new CostedEngine(ctx.registry->create(c.engine.name)),
                            [](engines::Engine* e) { delete e; });
}

json health_json(const engines::Health& h) {
  return json{
      {"issue", engines::to_string(h.issue)}, {"reason", h.reason}, {"time_s", number(h.time)}};
}

json healthy_json() {
  return json{{"issue", "none"}, {"reason", ""}, {"time_s", 0.0}};
}

bool is_healthy(const json& h) {
  return h.value("issue", std::string("none")) == "none";
}

ImpactRegime classify_regime(double v_minus, double v_plus, bool stuck) {
  if (stuck) return ImpactRegime::stick;
  return v_plus > v_minus ? ImpactRegime::reverse_slip : ImpactRegime::forward_slip;
}

void record_run_measures(CaseResult& r, const engines::RunCollector& runs) {
  const engines::ContactPointStats& cp = runs.contact_points();
  r.measured["contact_points_max"] = cp.points_max;
  r.measured["contact_points_mean"] = number(cp.mean());
  const engines::ModelDeviations& d = runs.deviations();
  r.errors["friction_power_ratio_max"] = number(d.friction_power_ratio_max);
  r.errors["slip_in_cone_max"] = number(d.slip_in_cone_max);
  r.errors["normal_force_error"] = number(d.normal_force_error());
  r.errors["restitution_excess_max"] = number(d.restitution_excess_max);
}

namespace {

CaseResult run_guarded(const std::function<CaseResult()>& body) {
  // Every engine run of the case reports to this collector (engines/run.hpp).
  const engines::RunCollector runs;
  CaseResult r;
  try {
    r = body();
  } catch (const engines::UnsupportedFeature& e) {
    r = CaseResult{};
    r.status = CaseStatus::skipped;
    r.reason = std::string("unsupported by the engine: ") + e.what();
    r.health = healthy_json();
  } catch (const std::exception& e) {
    // A fault of the code (the engine's or the harness's), not a verdict on the numbers.
    r = CaseResult{};
    r.status = CaseStatus::error;
    r.reason = std::string("the run threw: ") + e.what();
    r.health = not_checked_health_json();
  }
  // The engine threw while stepping or observing (run_engine records it as the observer's
  // engine_failure): not a numerical failure, so status error.
  if (r.health.is_object() && r.health.value("issue", std::string()) ==
                                  engines::to_string(engines::HealthIssue::engine_failure)) {
    r.status = CaseStatus::error;
    r.reason = r.health.value("reason", std::string());
    r.health = not_checked_health_json();
  }
  record_run_measures(r, runs);
  return r;
}

}  // namespace

CaseResult guarded(const std::function<CaseResult()>& body) {
  t_cost = EngineCost{};
  CaseResult r = run_guarded(body);
  // Timings: outside every comparison (results.hpp comparable()).
  r.timing["engine_cpu_s"] = t_cost.cpu_s;
  r.timing["simulated_s"] = t_cost.simulated_s;
  r.timing["engine_steps"] = t_cost.steps;
  if (t_cost.simulated_s > 0.0)
    r.timing["engine_cpu_s_per_simulated_s"] = t_cost.cpu_s / t_cost.simulated_s;
  return r;
}

std::string engine_label(const json& rec) {
  const std::string v = rec.at("case").value("variant", std::string());
  const std::string n = rec.at("case").at("engine").get<std::string>();
  return v.empty() ? n : n + ":" + v;
}

void mark_yardstick(CaseResult& r, const engines::Capabilities& caps) {
  r.reference["scored_against"] = to_string(yardstick(caps));
}

Yardstick record_yardstick(const json& rec) {
  const json ref = rec.value("reference", json::object());
  const std::string s = ref.is_object() ? ref.value("scored_against", std::string()) : "";
  for (Yardstick y :
       {Yardstick::self, Yardstick::rigid_closed_forms, Yardstick::reference_integrator}) {
    if (s == to_string(y)) return y;
  }
  return Yardstick::reference_integrator;
}

json not_planned_notes(const json& params, const std::vector<json>& records) {
  json out = json::array();
  const bool many_mappings = params.is_object() && params.contains("mappings") &&
                             params.at("mappings").is_array() && params.at("mappings").size() > 1;
  const bool rigid = std::any_of(records.begin(), records.end(), [](const json& r) {
    return record_yardstick(r) == Yardstick::rigid_closed_forms;
  });
  if (rigid && many_mappings) {
    out.push_back(
        "rigid engines: the textbook and matched contact mappings do not apply (the engine is "
        "handed X(eta) and mu): one setting per bore, labelled rigid, scored against the rigid "
        "closed forms");
  }
  return out;
}

void write_not_planned(ReportBuilder& out, const json& summary) {
  if (!summary.is_object() || !summary.contains("not_planned")) return;
  for (const auto& line : summary.at("not_planned"))
    out.text("Not planned: " + line.get<std::string>());
}

std::string setting_label(const json& rec) {
  const auto& s = rec.at("case").at("settings");
  switch (record_yardstick(rec)) {
    case Yardstick::self:  // integrates exactly: contact mapping and bore kind do not apply
      return "exact integrator";
    case Yardstick::rigid_closed_forms:  // handed X(eta): no contact mapping
      return "rigid/" + s.at("bore").get<std::string>();
    case Yardstick::reference_integrator:
      break;
  }
  return s.at("mapping").get<std::string>() + "/" + s.at("bore").get<std::string>();
}

json settings_used_json(const std::map<std::string, std::string>& used) {
  json j = json::object();
  for (const auto& [k, v] : used) j[k] = v;
  return j;
}

}  // namespace whirlbench::harness
