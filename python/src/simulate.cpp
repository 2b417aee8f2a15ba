// The exact event-driven integrator (core/full_model.hpp) from Python: one run with its contact
// events as a structured array and, when asked, the trajectory; a batch of starts on all cores
// with the GIL released.
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "common.hpp"
#include "whirlbench/core/full_model.hpp"
#include "whirlbench/core/impact_map.hpp"
#include "whirlbench/core/outcome.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/scaling.hpp"

namespace whirlbench::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One row of the trajectory array (TrajectorySample flattened; phase as FLIGHT/SLIP/STICK code).
struct TrajectoryRow {
  double tau, x, y, vx, vy;
  std::int8_t phase;
  double normal_force, friction_force, slip;
};

struct Params {
  ScaledParameters model;
  std::optional<Scene> scene;
};

Params resolve_params(const py::object& obj) {
  Params p;
  if (py::isinstance<Scene>(obj)) {
    p.scene = obj.cast<Scene>();
    validate(*p.scene);
    p.model = p.scene->scaled();
  } else if (py::isinstance<ScaledParameters>(obj)) {
    p.model = obj.cast<ScaledParameters>();
  } else if (py::isinstance<py::dict>(obj)) {
    py::module_ core = py::module_::import("whirlbench._core");
    p.model = core.attr("Parameters")(**obj.cast<py::dict>()).cast<ScaledParameters>();
  } else {
    throw py::type_error(
        "simulate: params must be a Scene, a Parameters or a dict of mu, eta, "
        "xi, omega_bar, kappa");
  }
  validate(p.model);
  return p;
}

IntegratorOptions make_options(double rtol, double atol, double tau_max, int max_contacts,
                               double rolling_hold, double trajectory_interval) {
  IntegratorOptions o{.rtol = rtol,
                      .atol = atol,
                      .tau_max = tau_max,
                      .max_contacts = max_contacts,
                      .trajectory_interval = trajectory_interval,
                      .rolling_hold = rolling_hold};
  validate(o);
  return o;
}

// The start, as the command line's `reference simulate` chooses it.
std::pair<ModelState, std::string> initial_state(const Params& p, std::optional<double> u0,
                                                 std::optional<double> v0,
                                                 std::optional<double> Omega0, bool rolling) {
  const int starts = int(u0 || v0) + int(Omega0.has_value()) + int(rolling);
  if (starts > 1) {
    throw std::invalid_argument("simulate: give one start: u0 and v0, Omega0, or rolling=True");
  }
  if ((u0 || v0) && !(u0 && v0)) {
    throw std::invalid_argument(
        "simulate: u0 and v0 go together (the state just before a first "
        "impact)");
  }
  if (u0) return {state_before_impact(p.model, *u0, *v0), "before_impact"};
  if (Omega0) return {state_in_contact(p.model, *Omega0), "sliding_contact"};
  if (rolling) return {state_in_contact(p.model, p.model.omega_bar), "rolling"};
  if (p.scene) return {p.scene->scaled_initial_state(), "scene_initial"};
  throw std::invalid_argument(
      "simulate: give a start (u0 and v0, Omega0, rolling=True) or a Scene "
      "whose initial state is used");
}

py::dict state_dict(const ModelState& s) {
  py::dict d;
  d["x"] = s.x;
  d["y"] = s.y;
  d["vx"] = s.vx;
  d["vy"] = s.vy;
  return d;
}

py::array contacts_array(const std::vector<ContactEvent>& contacts) {
  py::array_t<ContactEvent> a(static_cast<py::ssize_t>(contacts.size()));
  ContactEvent* d = a.mutable_data();
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    d[i] = contacts[i];
    if (!d[i].ended) d[i].tau_exit = d[i].u_plus = d[i].v_plus = kNaN;  // still going on
  }
  return a;
}

py::array trajectory_array(const std::vector<TrajectorySample>& samples) {
  py::array_t<TrajectoryRow> a(static_cast<py::ssize_t>(samples.size()));
  TrajectoryRow* d = a.mutable_data();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const TrajectorySample& s = samples[i];
    d[i] = {s.tau,          s.state.x,        s.state.y,
            s.state.vx,     s.state.vy,       static_cast<std::int8_t>(s.phase),
            s.normal_force, s.friction_force, s.slip};
  }
  return a;
}

py::dict simulate_py(const py::object& params, std::optional<double> u0, std::optional<double> v0,
                     std::optional<double> Omega0, bool rolling, double rtol, double atol,
                     double tau_max, int max_contacts, double rolling_hold,
                     double trajectory_interval) {
  const Params p = resolve_params(params);
  const IntegratorOptions o =
      make_options(rtol, atol, tau_max, max_contacts, rolling_hold, trajectory_interval);
  const auto [initial, start] = initial_state(p, u0, v0, Omega0, rolling);
  ModelResult r;
  {
    py::gil_scoped_release release;
    r = simulate(p.model, initial, o);
  }
  py::dict d;
  d["outcome"] = std::string(to_string(r.outcome));
  d["reason"] = r.reason;
  d["tau_end"] = r.tau_end;
  d["start"] = start;
  d["initial_state"] = state_dict(initial);
  d["final_state"] = state_dict(r.final_state);
  d["final_phase"] = to_string(r.final_phase);
  d["contacts"] = contacts_array(r.contacts);
  d["trajectory"] = trajectory_interval > 0.0 ? py::object(trajectory_array(r.trajectory))
                                              : py::object(py::none());
  d["rhs_evaluations"] = r.rhs_evaluations;
  d["steps"] = r.steps;
  d["touches"] = r.touches;
  return d;
}

py::dict simulate_batch_py(const py::object& params, const py::object& u0, const py::object& v0,
                           const py::object& Omega0, double rtol, double atol, double tau_max,
                           int max_contacts, double rolling_hold, int threads) {
  const Params p = resolve_params(params);
  const IntegratorOptions o = make_options(rtol, atol, tau_max, max_contacts, rolling_hold, 0.0);
  if (threads < 0) throw InvalidParameter("threads", double(threads), "0 (all cores) or >= 1");
  const bool impacts = !u0.is_none() || !v0.is_none();
  if (impacts == !Omega0.is_none()) {
    throw std::invalid_argument(
        "simulate_batch: give u0 and v0 (starts before a first impact) "
        "or Omega0 (sliding contact starts), not both");
  }
  std::vector<ModelState> starts;
  std::vector<py::ssize_t> shape;
  if (impacts) {
    if (u0.is_none() || v0.is_none()) throw std::invalid_argument("simulate_batch: u0 needs v0");
    Broadcast<2> b({as_array(u0), as_array(v0)});
    shape = b.shape();
    starts.resize(static_cast<std::size_t>(b.size()));
    b.for_each([&](py::ssize_t i, const std::array<double, 2>& x) {
      starts[static_cast<std::size_t>(i)] = state_before_impact(p.model, x[0], x[1]);
    });
  } else {
    Broadcast<1> b({as_array(Omega0)});
    shape = b.shape();
    starts.resize(static_cast<std::size_t>(b.size()));
    b.for_each([&](py::ssize_t i, const std::array<double, 1>& x) {
      starts[static_cast<std::size_t>(i)] = state_in_contact(p.model, x[0]);
    });
  }
  py::array_t<std::int8_t> outcome(shape);
  py::array_t<double> tau_end(shape);
  py::array_t<std::int64_t> n_contacts(shape), rhs(shape);
  std::int8_t* po = outcome.mutable_data();
  double* pt = tau_end.mutable_data();
  std::int64_t* pc = n_contacts.mutable_data();
  std::int64_t* pr = rhs.mutable_data();
  const std::size_t n = starts.size();
  unsigned workers =
      threads > 0 ? unsigned(threads) : std::max(1u, std::thread::hardware_concurrency());
  workers = static_cast<unsigned>(std::min<std::size_t>(workers, std::max<std::size_t>(n, 1)));
  {
    py::gil_scoped_release release;
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto work = [&] {
      for (std::size_t i; (i = next.fetch_add(1)) < n;) {
        try {
          const ModelResult r = simulate(p.model, starts[i], o);
          po[i] = static_cast<std::int8_t>(r.outcome);
          pt[i] = r.tau_end;
          pc[i] = static_cast<std::int64_t>(r.contacts.size());
          pr[i] = r.rhs_evaluations;
        } catch (...) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure) failure = std::current_exception();
          next = n;
        }
      }
    };
    std::vector<std::thread> pool;
    for (unsigned k = 1; k < workers; ++k) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
  }
  py::dict d;
  d["outcome_code"] = finish(outcome);
  d["tau_end"] = finish(tau_end);
  d["contacts"] = finish(n_contacts);
  d["rhs_evaluations"] = finish(rhs);
  d["threads"] = workers;
  return d;
}

// One row of impact_sequence's "first" array (ImpactRecord, regime as its int8 code).
struct ImpactRow {
  double u_minus, v_minus, u_plus, v_plus, tau, theta;
  std::int8_t regime;
};

py::dict impact_sequence_py(double mu, double eta, double xi, double omega_bar, double u0,
                            double v0, int max_impacts, double u_min, int keep_first,
                            const std::string& method) {
  SequenceOptions o;
  o.max_impacts = max_impacts;
  o.u_min = u_min;
  o.keep_first = keep_first;
  if (method == "exact") {
    o.flight = FlightMethod::exact;
  } else if (method == "appendix-b" || method == "appendix_b") {
    o.flight = FlightMethod::appendix_b;
  } else if (method == "appendix-b-printed" || method == "appendix_b_printed") {
    o.flight = FlightMethod::appendix_b_printed;
  } else {
    throw InvalidParameter("method", "'" + method + "'", "exact | appendix-b | appendix-b-printed");
  }
  SequenceResult r;
  {
    py::gil_scoped_release release;
    r = impact_sequence(mu, eta, xi, omega_bar, u0, v0, o);
  }
  py::array_t<ImpactRow> first(static_cast<py::ssize_t>(r.first.size()));
  ImpactRow* f = first.mutable_data();
  for (std::size_t i = 0; i < r.first.size(); ++i) {
    const ImpactRecord& x = r.first[i];
    f[i] = {x.u_minus,
            x.v_minus,
            x.u_plus,
            x.v_plus,
            x.tau,
            x.theta,
            static_cast<std::int8_t>(x.regime)};
  }
  const py::object precession_case =
      r.precession ? py::object(py::str(to_string(r.precession->precession_case))) : py::none();
  return py::dict("outcome"_a = std::string(to_string(r.outcome)), "reason"_a = r.reason,
                  "contact_reached"_a = r.contact_reached, "impacts"_a = r.impacts, "tau"_a = r.tau,
                  "theta"_a = r.theta, "u"_a = r.u, "v"_a = r.v, "first"_a = first,
                  "Omega_bar_0"_a = float_or_none(r.Omega_bar_0),
                  "v_inf"_a = float_or_none(r.v_inf), "precession_case"_a = precession_case);
}

}  // namespace

void bind_simulate(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(ImpactRow, u_minus, v_minus, u_plus, v_plus, tau, theta, regime);
  {
    const SequenceOptions so;
    m.def("impact_sequence", &impact_sequence_py, py::arg("mu"), py::arg("eta"), py::arg("xi"),
          py::arg("omega_bar"), py::arg("u0"), py::arg("v0"), py::kw_only(),
          py::arg("max_impacts") = so.max_impacts, py::arg("u_min") = so.u_min,
          py::arg("keep_first") = so.keep_first, py::arg("method") = "exact",
          R"doc(The impact map of Section 3 (Figs 5-6): the rigid impact law (eqs 7-10) alternating
with the flight map (eq 11 at xi = 0, the exact damped flight or Appendix B) from (u0, v0) before
the first impact (u0 > 0, v0 finite, / (r |omega|)); handed over to continuous contact (Section 4)
when u+ falls below u_min. mu >= 0, eta and xi in [0, 1), omega_bar > 0.
Returns a dict: outcome, reason, contact_reached, impacts, tau (scaled time of the last impact),
theta (rad), u, v (after the last impact), first (structured array of the first keep_first
impacts: u_minus, v_minus, u_plus, v_plus, tau, theta, regime code as in impact_law),
Omega_bar_0 (at the hand-over, or None), v_inf (xi = 0 limit, or None), precession_case.)doc");
  }
  PYBIND11_NUMPY_DTYPE(ContactEvent, tau_onset, tau_exit, u_minus, v_minus, u_plus, v_plus,
                       peak_penetration, peak_normal_force, time_sticking, tau_first_stick,
                       stick_slip_transitions, ended);
  PYBIND11_NUMPY_DTYPE(TrajectoryRow, tau, x, y, vx, vy, phase, normal_force, friction_force, slip);

  py::class_<ScaledParameters>(m, "Parameters",
                               "The scaled model of the exact integrator (core/full_model.hpp): mu "
                               "(>= 0), eta and xi (in [0, 1)), omega_bar (> 0), kappa = "
                               "K/(M omegaB^2) (> 0). Validated on construction.")
      .def(py::init([](double mu, double eta, double xi, double omega_bar, double kappa) {
             ScaledParameters p{mu, eta, xi, omega_bar, kappa};
             validate(p);
             return p;
           }),
           py::kw_only(), py::arg("mu") = 0.2, py::arg("eta") = 0.1, py::arg("xi") = 0.1,
           py::arg("omega_bar") = 2.0, py::arg("kappa") = 1.0e4)
      .def_readwrite("mu", &ScaledParameters::mu)
      .def_readwrite("eta", &ScaledParameters::eta)
      .def_readwrite("xi", &ScaledParameters::xi)
      .def_readwrite("omega_bar", &ScaledParameters::omega_bar)
      .def_readwrite("kappa", &ScaledParameters::kappa)
      .def("__repr__", [](const ScaledParameters& p) {
        return py::str("Parameters(mu={!r}, eta={!r}, xi={!r}, omega_bar={!r}, kappa={!r})")
            .format(p.mu, p.eta, p.xi, p.omega_bar, p.kappa);
      });

  const IntegratorOptions d;
  m.def("_simulate", &simulate_py, py::arg("params"), py::kw_only(), py::arg("u0") = py::none(),
        py::arg("v0") = py::none(), py::arg("Omega0") = py::none(), py::arg("rolling") = false,
        py::arg("rtol") = d.rtol, py::arg("atol") = d.atol, py::arg("tau_max") = d.tau_max,
        py::arg("max_contacts") = d.max_contacts, py::arg("rolling_hold") = d.rolling_hold,
        py::arg("trajectory_interval") = 0.0);
  m.def("_simulate_batch", &simulate_batch_py, py::arg("params"), py::kw_only(),
        py::arg("u0") = py::none(), py::arg("v0") = py::none(), py::arg("Omega0") = py::none(),
        py::arg("rtol") = d.rtol, py::arg("atol") = d.atol, py::arg("tau_max") = d.tau_max,
        py::arg("max_contacts") = d.max_contacts, py::arg("rolling_hold") = d.rolling_hold,
        py::arg("threads") = 0);
  m.attr("OUTCOMES") =
      py::make_tuple(to_string(Outcome::rolling_precession), to_string(Outcome::loss_of_contact),
                     to_string(Outcome::grazing_orbit), to_string(Outcome::persistent_impacts),
                     to_string(Outcome::undecided), to_string(Outcome::unhealthy));
  m.attr("PHASES") = py::make_tuple(to_string(ContactPhase::flight), to_string(ContactPhase::slip),
                                    to_string(ContactPhase::stick));
}

}  // namespace whirlbench::python
