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

// Sizes the user controls, bounded so that one command's output stays under about 1 GB and its
// work under about an hour. Measured with `reference simulate --mu 0 --eta 0 --xi 0 --omega-bar 2
// --kappa 1e4 --Omega0 1.5 --tau-max 2000 --trajectory t.csv --trajectory-interval 0.01`: 2000
// units of scaled time in 0.4 s without a trajectory (1e7 units: about 35 min), 200,001 rows of
// 122 bytes (24 MB) and about 200 bytes of memory per sample (2e6 samples: 244 MB of CSV,
// about 400 MB of memory).
constexpr double kMaxTauMax = 1.0e7;
constexpr double kMaxTrajectorySamples = 2.0e6;
constexpr double kMaxContacts = 1.0e6;  // a contact event is about 100 bytes in memory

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

}  // namespace

CommandSpec simulate_command() {
  const IntegratorOptions defaults;
  CommandSpec c;
  c.name = "simulate";
  c.summary = "the exact integrator of the full model (eqs 1-5) at finite stiffness, to an outcome";
  // Speeds in units of r |omega| (rolling is v = 1): at most 1e3 in size, beyond which the
  // contact forces (speed squared times kappa) leave the range of a double.
  Param u0 = optional_real_option(
      "u0", "start at the wall moving outward with this normal speed, / (r |omega|)",
      Range{0.0, 1.0e3, false, true});
  Param v0 = optional_real_option("v0", "with --u0: the tangential velocity, / (r |omega|)",
                                  Range{-1.0e3, 1.0e3, true, true});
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
      real_option("rtol", "relative tolerance of the contact phases",
                  Range{1.0e-14, 1.0, true, false}, defaults.rtol),
      real_option("atol", "absolute tolerance (scaled units)", above(0.0), defaults.atol),
      real_option("tau-max",
                  "time limit (reaching it: outcome undecided); at most 1e7 (about 35 min of work)",
                  Range{0.0, kMaxTauMax, false, true}, defaults.tau_max),
      integer_option("max-contacts", "contact limit (reaching it: outcome undecided)",
                     Range{1.0, kMaxContacts, true, true}, defaults.max_contacts),
      real_option("rolling-hold", "sticking this long with a friction margin: rolling precession",
                  above(0.0), defaults.rolling_hold),
      text_option("trajectory",
                  "write the trajectory to this CSV file (" + std::string(kTrajectoryColumns) + ")",
                  {}, ""),
      real_option("trajectory-interval",
                  "scaled time between trajectory samples; at least tau-max / 2e6 (at most 2e6 "
                  "samples: 244 MB of CSV)",
                  above(0.0), 0.01),
      integer_option("events", "how many contact events to list (the count is always given)",
                     Range{0.0, kMaxContacts, true, true}, 1000),
  };
  c.units = {{"tau", "1 / omegaB"},
             {"x, y, rho, peak_penetration", "R - r"},
             {"vx, vy, rho_dot", "(R - r) omegaB"},
             {"theta_dot", "omegaB (Omega_bar)"},
             {"u, v", "r |omega|"},
             {"forces", "M omegaB^2 (R - r)"}};
  c.params[14].required = false;
  c.params[14].output_file = true;
  c.work = [](const Point& p) { return p.real("tau_max"); };
  c.work_limit = kMaxTauMax;
  c.work_name = "--tau-max summed over the points (scaled time simulated)";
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
    // The static penetration delta solves (1 + kappa) delta^2 + (2 + kappa) delta = Omega0^2 - 1
    // (core's state_in_contact); at most the gap R - r (delta <= 1): Omega0^2 <= 4 + 2 kappa.
    if (p.has("Omega0")) {
      const double W = std::abs(p.real("Omega0"));
      const double hi = std::sqrt(4.0 + 2.0 * p.real("kappa"));
      if (!(W > 1.0 && W <= hi)) {
        throw InvalidParameter(
            "--Omega0", fmt::format("{}", p.real("Omega0")),
            fmt::format("1 < |Omega0| <= sqrt(4 + 2 kappa) = {:.6g} (contact needs Omega_bar^2 > "
                        "1, eq 16; the static penetration at most the gap R - r), finite",
                        hi));
      }
    }
    // At most kMaxTrajectorySamples samples (checked before the run, like every bound).
    if (p.has("trajectory")) {
      const double lo = p.real("tau_max") / kMaxTrajectorySamples;
      if (!(p.real("trajectory_interval") >= lo)) {
        throw InvalidParameter(
            "--trajectory-interval", fmt::format("{}", p.real("trajectory_interval")),
            fmt::format("[{:g}, inf) with --tau-max {:g} (at most 2e6 samples, 244 MB of CSV)", lo,
                        p.real("tau_max")));
      }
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
    return j;
  };
  return c;
}

}  // namespace whirlbench::cli::reference
