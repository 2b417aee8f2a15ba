// The engines from Python: the plugins found (engines/registry.hpp), one run of an engine through
// the interface with the engine-neutral observer (engines/run.hpp), and the shared impact scenario
// (engines/scenarios.hpp). Native engine types never appear here.
#include <pybind11/stl.h>

#include <mutex>
#include <optional>

#include "common.hpp"

#ifdef WHIRLBENCH_PYTHON_HAVE_ENGINES
#include "whirlbench/engines/registry.hpp"
#include "whirlbench/engines/run.hpp"
#include "whirlbench/engines/scenarios.hpp"
#endif

namespace whirlbench::python {

#ifdef WHIRLBENCH_PYTHON_HAVE_ENGINES
namespace {

using namespace whirlbench::engines;

std::mutex registry_mutex;
std::optional<Registry> registry_instance;
// Engines that are not thread safe (EngineInfo::thread_safe) never step two worlds at once.
std::mutex unsafe_engine_mutex;

const Registry& registry(bool rescan) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  if (rescan || !registry_instance) registry_instance = Registry::discover();
  return *registry_instance;
}

py::dict info_dict(const EngineInfo& i) {
  py::list variants;
  for (const VariantInfo& v : i.variants) {
    const Capabilities& c = v.capabilities;
    variants.append(py::dict(
        "name"_a = v.name, "description"_a = v.description,
        "contact_law"_a = to_string(c.contact_law), "coulomb_friction"_a = c.coulomb_friction,
        "exact_between_steps"_a = c.exact_between_steps, "engine_defaults"_a = c.engine_defaults,
        "in_default_suite"_a = c.in_default_suite));
  }
  return py::dict("name"_a = i.name, "version"_a = i.version, "precision"_a = i.precision,
                  "variants"_a = variants, "limitations"_a = i.limitations,
                  "thread_safe"_a = i.thread_safe);
}

py::list plugins(bool rescan) {
  py::list out;
  for (const PluginRecord& r : registry(rescan).plugins()) {
    py::dict d;
    d["name"] = r.name;
    d["path"] = r.path;
    d["loaded"] = r.loaded;
    d["error"] = r.error;
    d["info"] = r.loaded ? py::object(info_dict(r.info)) : py::object(py::none());
    out.append(d);
  }
  return out;
}

EngineSettings make_settings(double time_step, const std::string& mapping, const std::string& bore,
                             int facets, int solver_iterations, const std::string& variant,
                             double reference_rtol) {
  EngineSettings s;
  s.time_step = time_step;
  s.mapping = parse_contact_mapping(mapping);
  s.bore = parse_bore_kind(bore);
  s.facets = facets;
  s.solver_iterations = solver_iterations;
  s.variant = variant;
  s.reference_rtol = reference_rtol;
  return s;
}

py::array contacts_array(const std::vector<ObservedContact>& contacts) {
  py::array_t<ObservedContact> a(static_cast<py::ssize_t>(contacts.size()));
  ObservedContact* d = a.mutable_data();
  for (std::size_t i = 0; i < contacts.size(); ++i) d[i] = contacts[i];
  return a;
}

py::dict summary_dict(const RunSummary& r) {
  py::dict health("issue"_a = to_string(r.health.issue), "reason"_a = r.health.reason,
                  "time"_a = r.health.time);
  return py::dict("outcome"_a = std::string(to_string(r.outcome)), "reason"_a = r.reason,
                  "health"_a = health, "contacts"_a = contacts_array(r.contacts),
                  "time_step"_a = r.time_step, "time_end"_a = r.time_end, "steps"_a = r.steps,
                  "sample_hash"_a = r.sample_hash, "in_contact"_a = r.in_contact,
                  "rolling"_a = r.rolling, "time_rolling"_a = r.time_rolling,
                  "Omega_bar"_a = float_or_none(r.Omega_bar), "info"_a = info_dict(r.info),
                  "settings_used"_a = r.settings_used);
}

template <typename Fn>
auto with_engine(const std::string& name, Fn&& fn) {
  EnginePtr engine = registry(false).create(name);
  const bool safe = engine->info().thread_safe;
  py::gil_scoped_release release;
  std::unique_lock<std::mutex> lock(unsafe_engine_mutex, std::defer_lock);
  if (!safe) lock.lock();
  return fn(*engine);
}

py::dict run_engine_py(const std::string& name, const Scene& scene, double duration, double hold,
                       double flight_limit, bool stop_on_outcome, double time_step,
                       const std::string& mapping, const std::string& bore, int facets,
                       int solver_iterations, const std::string& variant, double reference_rtol) {
  validate(scene);
  const EngineSettings s =
      make_settings(time_step, mapping, bore, facets, solver_iterations, variant, reference_rtol);
  require_positive("duration", duration);
  RunOptions o;
  o.duration = duration;
  o.hold = hold;
  o.flight_limit = flight_limit;
  o.stop_on_outcome = stop_on_outcome;
  const RunSummary r = with_engine(name, [&](Engine& e) { return run_engine(e, scene, s, o); });
  return summary_dict(r);
}

py::dict run_impact_py(const std::string& name, const Scene& scene, double u0, double v0,
                       double phase, int steps_before, double time_step, const std::string& mapping,
                       const std::string& bore, int facets, int solver_iterations,
                       const std::string& variant, double reference_rtol) {
  validate(scene);
  const EngineSettings s =
      make_settings(time_step, mapping, bore, facets, solver_iterations, variant, reference_rtol);
  const ImpactObservation obs = with_engine(
      name, [&](Engine& e) { return run_impact(e, scene, s, u0, v0, phase, steps_before); });
  py::dict d;
  d["observed"] = obs.observed;
  d["contact"] = contacts_array({obs.contact});
  d["contacts"] = obs.contacts;
  d["restitution"] = obs.restitution;
  d["arrival_time"] = obs.arrival_time;
  d["run"] = summary_dict(obs.run);
  return d;
}

}  // namespace
#endif

void bind_engines(py::module_& m) {
#ifdef WHIRLBENCH_PYTHON_HAVE_ENGINES
  PYBIND11_NUMPY_DTYPE(ObservedContact, onset_time, exit_time, u_minus, v_minus, u_plus, v_plus,
                       peak_penetration, peak_normal_force, time_sticking, ended, onset_observed,
                       samples);
  m.attr("HAVE_ENGINES") = true;
  m.def("_plugins", &plugins, py::arg("rescan") = false);
  m.def("_search_path", [] { return Registry::default_search_path(); });
  const EngineSettings es;
  const RunOptions ro;
  m.def("_run_engine", &run_engine_py, py::arg("engine"), py::arg("scene"), py::kw_only(),
        py::arg("duration") = ro.duration, py::arg("hold") = ro.hold,
        py::arg("flight_limit") = ro.flight_limit, py::arg("stop_on_outcome") = ro.stop_on_outcome,
        py::arg("time_step") = es.time_step, py::arg("mapping") = to_string(es.mapping),
        py::arg("bore") = to_string(es.bore), py::arg("facets") = es.facets,
        py::arg("solver_iterations") = es.solver_iterations, py::arg("variant") = es.variant,
        py::arg("reference_rtol") = es.reference_rtol);
  m.def("_run_impact", &run_impact_py, py::arg("engine"), py::arg("scene"), py::kw_only(),
        py::arg("u0"), py::arg("v0"), py::arg("phase") = 0.5, py::arg("steps_before") = 3,
        py::arg("time_step") = es.time_step, py::arg("mapping") = to_string(es.mapping),
        py::arg("bore") = to_string(es.bore), py::arg("facets") = es.facets,
        py::arg("solver_iterations") = es.solver_iterations, py::arg("variant") = es.variant,
        py::arg("reference_rtol") = es.reference_rtol);
  m.def(
      "state_arriving_at_wall",
      [](const Scene& scene, double u0, double v0, double arrival_time) {
        return state_arriving_at_wall(scene, u0, v0, arrival_time);
      },
      py::arg("scene"), py::arg("u0"), py::arg("v0"), py::arg("arrival_time"),
      "The InitialState (SI) whose exact free flight reaches the wall (rho = R - r, theta = 0) "
      "arrival_time s later with outward normal speed u0 r|omega| and tangential velocity "
      "v0 r|omega|.");
#else
  m.attr("HAVE_ENGINES") = false;
#endif
}

}  // namespace whirlbench::python
