// `reference simulate`: the exact event-driven integrator of the full model (eqs 1-5) at finite
// contact stiffness (core/full_model.hpp), from a first impact, a sliding contact or rolling, to
// its outcome. `--trajectory FILE` writes the samples as CSV, atomically.
#include <fmt/format.h>

#include <cmath>

#include "common/atomic_file.hpp"
#include "common/bad_input.hpp"
#include "common/scene_io.hpp"
#include "reference/runner.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/full_model.hpp"

namespace whirlbench::cli::reference {
namespace {

constexpr const char* kTrajectoryColumns = "tau,x,y,vx,vy,phase,normal_force,friction_force";

Json state_json(const ModelState& s) {
  const double rho = std::hypot(s.x, s.y);
  Json j = Json::object();
  j["x"] = s.x;
  j["y"] = s.y;
  j["vx"] = s.vx;
  j["vy"] = s.vy;
  j["rho"] = rho;
  j["theta"] = std::atan2(s.y, s.x);
  if (rho > 0.0) {
    j["rho_dot"] = (s.x * s.vx + s.y * s.vy) / rho;
    j["theta_dot"] = (s.x * s.vy - s.y * s.vx) / (rho * rho);  // Omega_bar
  }
  return j;
}

Json contact_json(const ContactEvent& c) {
  Json j = Json::object();
  j["tau_onset"] = c.tau_onset;
  j["tau_exit"] = c.ended ? Json(c.tau_exit) : Json(nullptr);
  j["u_minus"] = c.u_minus;
  j["v_minus"] = c.v_minus;
  j["u_plus"] = c.ended ? Json(c.u_plus) : Json(nullptr);
  j["v_plus"] = c.ended ? Json(c.v_plus) : Json(nullptr);
  j["peak_penetration"] = c.peak_penetration;
  j["peak_normal_force"] = c.peak_normal_force;
  j["time_sticking"] = c.time_sticking;
  j["stick_slip_transitions"] = c.stick_slip_transitions;
  j["ended"] = c.ended;
  if (!c.ended) j["ended_note"] = "the contact is still going on at tau_end: no exit values";
  return j;
}

std::string csv_row(const TrajectorySample& s) {
  return fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{},{:.17g},{:.17g}\n", s.tau,
                     s.state.x, s.state.y, s.state.vx, s.state.vy, to_string(s.phase),
                     s.normal_force, s.friction_force);
}

CommandSpec simulate_command() {
  const IntegratorOptions defaults;
  CommandSpec c;
  c.name = "simulate";
  c.summary = "the exact integrator of the full model (eqs 1-5) at finite stiffness, to an outcome";
  Param u0 = optional_real_option(
      "u0", "start at the wall moving outward with this normal speed, / (r |omega|)", above(0.0));
  Param v0 = optional_real_option("v0", "with --u0: the tangential velocity, / (r |omega|)");
  Param Omega0 = optional_real_option(
      "Omega0", "start in sliding contact at the static penetration, orbital rate Omega_bar_0");
  c.params = {
      mu_param(),
      eta_param(),
      xi_param(),
      omega_bar_param(),
      kappa_param(),
      u0,
      v0,
      Omega0,
      flag_option("rolling", "start rolling: sliding contact with Omega0 = omega_bar"),
      real_option("rtol", "relative tolerance of the contact phases", Range{0.0, 1.0, false, false},
                  defaults.rtol),
      real_option("atol", "absolute tolerance (scaled units)", above(0.0), defaults.atol),
      real_option("tau-max", "time limit (reaching it: outcome undecided)", above(0.0),
                  defaults.tau_max),
      integer_option("max-contacts", "contact limit (reaching it: outcome undecided)",
                     at_least(1.0), defaults.max_contacts),
      real_option("rolling-hold", "sticking this long with a friction margin: rolling precession",
                  above(0.0), defaults.rolling_hold),
      text_option("trajectory",
                  "write the trajectory to this CSV file (" + std::string(kTrajectoryColumns) + ")",
                  {}, ""),
      real_option("trajectory-interval", "scaled time between trajectory samples", above(0.0),
                  0.01),
      integer_option("events", "how many contact events to list (the count is always given)",
                     at_least(0.0), 1000),
  };
  c.params[14].required = false;
  c.params[14].output_file = true;
  c.check = [](Point& p) {
    const bool before_impact = p.has("u0") || p.has("v0");
    const int starts = int(before_impact) + int(p.has("Omega0")) + int(p.flag("rolling"));
    if (starts > 1) {
      throw BadInput("simulate: give one start: --u0 U --v0 V, --Omega0 O or --rolling");
    }
    if (before_impact && !(p.has("u0") && p.has("v0"))) {
      throw BadInput(std::string("simulate: ") +
                     (p.has("u0") ? "--u0 needs --v0" : "--v0 needs --u0") +
                     " (the state just before a first impact)");
    }
    if (starts == 0 && !p.scene()) {
      throw BadInput(
          "simulate: give one start: --u0 U --v0 V, --Omega0 O, --rolling, or a --scene whose "
          "[initial] state is used");
    }
    // Continuous contact needs the centrifugal force to beat the bending spring: |Omega| > 1
    // (eq 16; core/precession.hpp static_contact_radius).
    if (p.has("Omega0") && !(std::abs(p.real("Omega0")) > 1.0)) {
      throw InvalidParameter("--Omega0", p.real("Omega0"),
                             "|Omega0| > 1 (contact needs Omega_bar^2 > 1, eq 16), finite");
    }
    if (p.flag("rolling") && !(p.real("omega_bar") > 1.0)) {
      throw InvalidParameter("--omega-bar", p.real("omega_bar"),
                             "(1, inf) with --rolling (contact needs omega_bar^2 > 1, eq 16)");
    }
  };
  c.compute = [](const Point& p) {
    ScaledParameters mp;
    mp.mu = p.real("mu");
    mp.eta = p.real("eta");
    mp.xi = p.real("xi");
    mp.omega_bar = p.real("omega_bar");
    mp.kappa = p.real("kappa");
    IntegratorOptions o;
    o.rtol = p.real("rtol");
    o.atol = p.real("atol");
    o.tau_max = p.real("tau_max");
    o.max_contacts = static_cast<int>(std::min<long long>(p.integer("max_contacts"), 2147483647));
    o.rolling_hold = p.real("rolling_hold");
    const bool want_trajectory = p.has("trajectory");
    o.trajectory_interval = want_trajectory ? p.real("trajectory_interval") : 0.0;

    ModelState initial;
    std::string start;
    if (p.has("u0")) {
      initial = state_before_impact(mp, p.real("u0"), p.real("v0"));
      start = "before_impact";
    } else if (p.has("Omega0")) {
      initial = state_in_contact(mp, p.real("Omega0"));
      start = "sliding_contact";
    } else if (p.flag("rolling")) {
      initial = state_in_contact(mp, mp.omega_bar);
      start = "rolling";
    } else {
      initial = p.scene()->scaled_initial_state();
      start = "scene_initial";
    }

    // The file is opened before the run (a bad path is bad input, found before the work) and
    // appears only once complete.
    std::optional<AtomicFileWriter> file;
    if (want_trajectory) file.emplace(p.text("trajectory"));
    const ModelResult r = simulate(mp, initial, o);
    if (file) {
      *file << kTrajectoryColumns << "\n";
      for (const TrajectorySample& s : r.trajectory) file->write(csv_row(s));
      file->commit();
    }

    Json j = Json::object();
    j["outcome"] = std::string(to_string(r.outcome));
    j["reason"] = r.reason;
    j["contacts"] = r.contacts.size();
    j["tau_end"] = r.tau_end;
    j["start"] = start;
    j["initial_state"] = state_json(initial);
    j["final_state"] = state_json(r.final_state);
    j["final_phase"] = to_string(r.final_phase);
    j["rhs_evaluations"] = r.rhs_evaluations;
    const auto shown = static_cast<std::size_t>(
        std::min<long long>(p.integer("events"), static_cast<long long>(r.contacts.size())));
    Json events = Json::array();
    for (std::size_t i = 0; i < shown; ++i) events.push_back(contact_json(r.contacts[i]));
    j["contact_events"] = events;
    if (shown < r.contacts.size()) {
      j["contact_events_note"] =
          fmt::format("the first {} of {} contacts (--events)", shown, r.contacts.size());
      j["last_contact"] = contact_json(r.contacts.back());
    }
    if (want_trajectory) {
      j["trajectory"] = {{"file", p.text("trajectory")},
                         {"samples", r.trajectory.size()},
                         {"columns", kTrajectoryColumns}};
    }
    j["units"] = {{"tau", "1 / omegaB"},
                  {"x, y, rho, peak_penetration", "R - r"},
                  {"vx, vy, rho_dot", "(R - r) omegaB"},
                  {"theta_dot", "omegaB (Omega_bar)"},
                  {"u, v", "r |omega|"},
                  {"forces", "M omegaB^2 (R - r)"}};
    return j;
  };
  return c;
}

}  // namespace

void add_simulate_command(CLI::App& reference, Action& action) {
  add_command(reference, action, simulate_command());
}

}  // namespace whirlbench::cli::reference
