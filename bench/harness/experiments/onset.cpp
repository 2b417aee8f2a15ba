// Experiment "onset": the precession threshold (eq 20) found by bisection for each engine.
//   rolling start: the threshold on omega_bar, from rolling contact at Omega_bar_0 = omega_bar;
//   sliding start: the threshold on Omega_bar_0 at a fixed omega_bar above eq 20 (Fig 7, cases
//   c and d: below omega_bar_lim the orbit decays to loss of contact, above it rises to rolling).
// Against eq 20 (rigid limit), the finite-stiffness rolling threshold (core), and the reference
// integrator's own bisection at the same kappa. Each trial holds long enough for the slow escape
// near the threshold: the distance d from the threshold grows like exp(2 mu beta tau), so a
// trial at relative distance d needs tau ~ ln(1/d) / (2 mu beta) to decide.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "harness/case_support.hpp"
#include "harness/experiment.hpp"
#include "harness/report_builder.hpp"
#include "harness/scenarios.hpp"
#include "harness/stats.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/precession.hpp"

namespace whirlbench::harness {
namespace {

// 1 % of omega_bar_lim between the engine's and the reference's final brackets (0 when they
// overlap): a user placing the onset needs it to about 1 %; the bisection's own resolution is
// carried by the brackets.
constexpr double kThresholdTolerance = 0.01;
constexpr double kKeepTau = 5.0;  // rolling this long (scaled time) decides "contact kept"

struct Trial {
  double value = kNaN;
  bool kept = false;
  std::string decided_by;
  double tau = 0.0;  // scaled time the trial ran
  // Engine trials: the wall contacts the run saw, and the first contact's share of its samples
  // in stick (|slip| below the observer's stick threshold) and its largest slip inside the
  // friction cone / (r |omega|): what a trial that never rolls shows of its contact.
  int contacts = 0;
  double stick_fraction = kNaN, slip_in_cone_max = kNaN;
};

struct Bisection {
  bool bracketed = false;
  double lo = kNaN, hi = kNaN;  // lo: contact lost, hi: contact kept
  std::vector<Trial> trials;
  json health = healthy_json();
  json settings_used = json::object();
  bool unhealthy() const { return health.value("issue", std::string("none")) != "none"; }
};

json trials_json(const std::vector<Trial>& ts) {
  json a = json::array();
  for (const auto& t : ts) {
    json j{{"value", t.value}, {"kept", t.kept}, {"decided_by", t.decided_by}, {"tau", t.tau}};
    if (t.contacts > 0) {
      j["contacts"] = t.contacts;
      j["stick_fraction"] = number(t.stick_fraction);
      j["slip_in_cone_max"] = number(t.slip_in_cone_max);
    }
    a.push_back(j);
  }
  return a;
}

// The bisection on `value` (omega_bar for a rolling start, Omega_bar_0 for a sliding start).
template <class TrialFn>
Bisection bisect(double lim, double bracket, int iterations, double upper_limit, TrialFn trial) {
  Bisection b;
  const double floor_value = 0.5 * (1.0 + lim);  // contact needs Omega_bar > 1 (eq 16)
  double lo = std::max(lim * (1.0 - bracket), floor_value);
  double hi = std::min(lim * (1.0 + bracket), upper_limit);
  auto run = [&](double v) {
    Trial t = trial(v, b);
    t.value = v;
    b.trials.push_back(t);
    return t.kept;
  };
  // Grow the bracket until its ends disagree: a kept lower end becomes the upper end and the
  // lower end moves down; a lost upper end becomes the lower end and the upper end moves up
  // (each move twice the current width).
  bool lo_ok = false, hi_ok = false;
  for (int k = 0; k < 6 && !(lo_ok && hi_ok) && !b.unhealthy(); ++k) {
    const double w = hi - lo;
    if (!lo_ok) {
      if (run(lo)) {
        hi = lo;
        hi_ok = true;
        if (lo <= floor_value) break;
        lo = std::max(floor_value, lo - 2.0 * w);
      } else {
        lo_ok = true;
      }
    }
    if (b.unhealthy()) break;
    if (!hi_ok) {
      if (run(hi)) {
        hi_ok = true;
      } else {
        lo = hi;
        lo_ok = true;
        if (hi >= upper_limit) break;
        hi = std::min(upper_limit, hi + 2.0 * w);
      }
    }
  }
  if (!(lo_ok && hi_ok) || b.unhealthy()) return b;
  b.bracketed = true;
  for (int i = 0; i < iterations && !b.unhealthy(); ++i) {
    const double mid = 0.5 * (lo + hi);
    (run(mid) ? hi : lo) = mid;
  }
  b.lo = lo;
  b.hi = hi;
  return b;
}

struct OnsetSetup {
  std::string start;  // rolling | sliding
  double mu, xi, eta;
  double omega_bar;  // sliding start: fixed; rolling start: set per trial
  double hold_tau;
};

class Onset final : public Experiment {
 public:
  std::string name() const override { return "onset"; }
  std::string description() const override {
    return "Precession threshold by bisection: on omega_bar from a rolling start, and on "
           "Omega_bar_0 from a sliding start at fixed omega_bar; against eq 20, the "
           "finite-stiffness rolling threshold and the reference integrator's bisection at the "
           "same kappa, over a grid of (mu, xi).";
  }
  std::vector<ParamSpec> parameters() const override {
    return {
        {"mu", json::array({0.1, 0.2, 0.4}), json::array({0.2}), "1", "friction coefficients"},
        {"xi", json::array({0.05, 0.1, 0.2}), json::array({0.1}), "1", "bending damping ratios"},
        {"eta", 0.1, 0.1, "1", "contact damping ratio"},
        {"starts", json::array({"rolling", "sliding"}), json::array({"rolling", "sliding"}), "",
         "rolling: threshold on omega_bar; sliding: threshold on Omega_bar_0"},
        {"sliding_spin_factor", 1.5, 1.5, "1", "sliding start: omega_bar = factor x eq 20"},
        {"bracket", 0.02, 0.05, "1",
         "initial bracket eq 20 x (1 -/+ bracket), widened until it brackets the threshold"},
        {"iterations", 10, 4, "1", "bisection steps for each engine"},
        {"reference_iterations", 12, 6, "1", "bisection steps for the reference integrator"},
        {"tau_cap", 200.0, 100.0, "1/omegaB", "longest hold of one trial"},
        {"h_over_T", json::array({0.02}), json::array({0.02}), "1", "time steps / T"},
        {"rigid_h_over_T", json::array({0.2}), json::array({0.2}), "1",
         "time steps / T for rigid engines: no contact duration to resolve, the step samples the "
         "flight and the continuous contact only (omegaB h = 6e-3 at T/5, kappa 1e4); ten times "
         "cheaper than T/50 (extended: both)",
         json::array({0.02, 0.2})},
        {"mappings", json::array({"matched"}), json::array({"matched"}), "", "contact mappings"},
        {"bores", json::array({"exact"}), json::array({"exact"}), "", "bore representations"},
        sweep_parameter("kappa", json::array({1e3, 1e4, 1e5, 1e6})),
        sweep_parameter("solver_iterations", json::array({5, 10, 20, 50, 100})),
        // The faceted-bore check: a rolling start kept at 1.05 and lost at 0.95 of eq 20's
        // omega_bar_lim, for each facet count (on every mapping and h of the grid).
        sweep_parameter("facets", json::array({64, 256, 1024})),
        {"facet_check_mu", 0.2, 0.2, "1", "faceted-bore check: friction"},
        {"facet_check_xi", 0.1, 0.1, "1", "faceted-bore check: bending damping"},
    };
  }
  std::vector<ToleranceSpec> tolerances() const override {
    return {{"threshold_vs_reference", kThresholdTolerance, "omega_bar_lim (relative)",
             "1 % of eq 20's value between the engine's and the reference's final brackets (0 "
             "when they overlap): the bisection resolution is carried by the brackets",
             true}};
  }

  std::vector<Case> cases(const json& pr, const json& sp,
                          const std::vector<EngineChoice>& engines) const override {
    const auto mus = pr.at("mu").get<std::vector<double>>();
    const auto xis = pr.at("xi").get<std::vector<double>>();
    for (double mu : mus) require_positive("onset.mu", mu);
    for (double xi : xis) require_in_range("onset.xi", xi, 0.0, 1.0, true, false);
    const int it = pr.at("iterations").get<int>(), rit = pr.at("reference_iterations").get<int>();
    if (it < 1 || it > 30) throw InvalidParameter("onset.iterations", it, "[1, 30]");
    if (rit < 1 || rit > 40) throw InvalidParameter("onset.reference_iterations", rit, "[1, 40]");
    const double bracket = pr.at("bracket").get<double>();
    require_in_range("onset.bracket", bracket, 0.0, 0.9, false, false);
    const double factor = pr.at("sliding_spin_factor").get<double>();
    require_in_range("onset.sliding_spin_factor", factor, 1.0 + bracket, 100.0, false, true);
    std::vector<Case> out;
    json bisection_params = pr;
    bisection_params.erase("facets");  // facet counts go to the faceted-bore check below
    const auto sweeps = scene_sweep(name(), sp, bisection_params);
    for (const auto& start : pr.at("starts").get<std::vector<std::string>>()) {
      if (start != "rolling" && start != "sliding") {
        throw InvalidParameter("onset.starts", start, "rolling, sliding");
      }
      for (double mu : mus) {
        for (double xi : xis) {
          const double lim = *precession_limit(mu, xi);
          // The engine's bisection resolves the threshold to d = 2 bracket / 2^iterations; the
          // hold lets a trial at that distance escape: (ln(1/d) + 3) / (2 mu beta).
          const double beta = std::sqrt(1.0 + (xi / mu) * (xi / mu));
          const double d = 2.0 * bracket / std::pow(2.0, rit);
          const double hold =
              std::min(pr.at("tau_cap").get<double>(),
                       std::max(2.0 * kKeepTau, (std::log(1.0 / d) + 3.0) / (2.0 * mu * beta)));
          const double omega_bar = start == "rolling" ? lim : factor * lim;
          for_each_setting(engines, sweeps, pr.at("mappings").get<std::vector<std::string>>(),
                           pr.at("bores").get<std::vector<std::string>>(), [&](const Setting& st) {
                             const bool rigid_engine =
                                 yardstick(st.engine.capabilities) == Yardstick::rigid_closed_forms;
                             for (double h : pr.at(rigid_engine ? "rigid_h_over_T" : "h_over_T")
                                                 .get<std::vector<double>>()) {
                               out.push_back(setting_case(
                                   name(), st, {mu, pr.at("eta").get<double>(), xi, omega_bar}, h,
                                   json{{"start", start},
                                        {"mu", mu},
                                        {"xi", xi},
                                        {"omega_bar_lim_eq20", lim},
                                        {"bracket", bracket},
                                        {"iterations", it},
                                        {"reference_iterations", rit},
                                        {"hold_tau", hold}},
                                   ""));
                               out.back().label = start + " mu=" + fmt_g(mu) + " xi=" + fmt_g(xi) +
                                                  " h=" + step_label(out.back().h_over_T()) +
                                                  st.label;
                             }
                           });
        }
      }
    }
    // The faceted-bore check (extended suite): two trials per facet count.
    const double fmu = pr.at("facet_check_mu").get<double>();
    const double fxi = pr.at("facet_check_xi").get<double>();
    require_positive("onset.facet_check_mu", fmu);
    require_in_range("onset.facet_check_xi", fxi, 0.0, 1.0, true, false);
    const double flim = *precession_limit(fmu, fxi);
    const double fbeta = std::sqrt(1.0 + (fxi / fmu) * (fxi / fmu));
    // A trial 5 % from the threshold escapes in about (ln(1/0.05) + 3) / (2 mu beta).
    const double fhold =
        std::min(pr.at("tau_cap").get<double>(),
                 std::max(2.0 * kKeepTau, (std::log(20.0) + 3.0) / (2.0 * fmu * fbeta)));
    json facet_only = json::object();
    facet_only["facets"] = pr.at("facets");
    // An engine exact between steps (the reference integrator) has no faceted bore.
    std::vector<EngineChoice> stepped;
    for (const auto& e : engines) {
      if (!e.capabilities.exact_between_steps) stepped.push_back(e);
    }
    for (const auto& sw : scene_sweep(name(), sp, facet_only)) {
      if (!sw.swept.contains("facets")) continue;
      for_each_setting(stepped, {sw}, pr.at("mappings").get<std::vector<std::string>>(),
                       {"faceted"}, [&](const Setting& st) {
                         for (double h : pr.at("h_over_T").get<std::vector<double>>()) {
                           out.push_back(setting_case(
                               name(), st, {fmu, pr.at("eta").get<double>(), fxi, flim}, h,
                               json{{"check", "faceted_onset"},
                                    {"start", "rolling"},
                                    {"mu", fmu},
                                    {"xi", fxi},
                                    {"omega_bar_lim_eq20", flim},
                                    {"factors", json::array({0.95, 1.05})},
                                    {"hold_tau", fhold}},
                               ""));
                           out.back().label = "faceted check mu=" + fmt_g(fmu) +
                                              " xi=" + fmt_g(fxi) +
                                              " h=" + step_label(out.back().h_over_T()) + " " +
                                              st.mapping + "/" + st.bore + sw.label;
                         }
                       });
    }
    return out;
  }

  // Spin for a scaled omega_bar on the scene's geometry (omega < 0).
  static Scene with_omega_bar(Scene s, double omega_bar) {
    s.spin = -omega_bar * s.gap() * s.bending_frequency / s.disk_radius;
    return s;
  }

  static Trial engine_trial(const Case& c, RunContext& ctx, double omega_bar, double Omega0,
                            double hold_tau, Bisection& b) {
    Trial t;
    const Scene s = with_omega_bar(c.scene, omega_bar);
    const double wB = s.bending_frequency;
    auto engine = make_engine(ctx, c);
    engines::RunOptions o;
    o.duration = hold_tau / wB;
    o.hold = kKeepTau / wB;  // rolling this long: kept
    o.stop_on_outcome = true;
    o.stop_when = [](const engines::Observer& ob) {
      const auto& cs = ob.contacts();
      return !cs.empty() && cs.front().ended;  // the disk left the wall
    };
    Scene start = s;
    start.initial = engines::state_in_contact_si(s, Omega0, c.settings);
    const auto run = engines::run_engine(*engine, start, c.settings, o);
    if (b.settings_used.empty()) b.settings_used = settings_used_json(run.settings_used);
    t.tau = run.time_end * wB;
    t.contacts = static_cast<int>(run.contacts.size());
    if (!run.contacts.empty() && run.contacts.front().samples > 0) {
      t.stick_fraction = run.contacts.front().time_sticking /
                         (run.contacts.front().samples * c.settings.time_step);
    }
    t.slip_in_cone_max = run.deviations.slip_in_cone_max;
    if (!run.health.ok()) {
      b.health = health_json(run.health);
      t.decided_by = "unhealthy";
      return t;
    }
    if (!run.contacts.empty() && run.contacts.front().ended) {
      t.decided_by = "left the wall";
      return t;
    }
    if (run.outcome == Outcome::rolling_precession) {
      t.kept = true;
      t.decided_by = "rolled for 5 tau";
      return t;
    }
    // Undecided within the hold: Omega_bar's drift decides (the sliding dynamics is monotone:
    // above the equilibrium omega_bar_lim it rises to rolling, below it falls to loss).
    t.kept = run.rolling || Omega_bar_of(s, run.last) > Omega0;
    t.decided_by = "drift after the hold";
    return t;
  }

  static Trial reference_trial(const Case& c, double omega_bar, double Omega0, double hold_tau) {
    Trial t;
    const Scene s = with_omega_bar(c.scene, omega_bar);
    const ScaledParameters p = s.scaled();
    IntegratorOptions o;
    o.tau_max = hold_tau + 1.0;
    FullModel m(p, state_in_contact(p, Omega0), o);
    double rolling_since = -1.0;
    const double dt = 0.05;
    while (m.tau() < hold_tau) {
      m.advance_to(m.tau() + dt);
      const auto& cs = m.contacts();
      if (!cs.empty() && cs.front().ended) {
        t.decided_by = "left the wall";
        t.tau = m.tau();
        return t;
      }
      if (m.phase() == ContactPhase::stick) {
        if (rolling_since < 0.0) rolling_since = m.tau();
        if (m.tau() - rolling_since >= kKeepTau) {
          t.kept = true;
          t.decided_by = "rolled for 5 tau";
          t.tau = m.tau();
          return t;
        }
      } else {
        rolling_since = -1.0;
      }
    }
    t.kept = m.phase() == ContactPhase::stick || orbital_rate(m.state()) > Omega0;
    t.decided_by = "drift after the hold";
    t.tau = m.tau();
    return t;
  }

  // The faceted-bore check: rolling starts at 0.95 and 1.05 of eq 20's limit, engine and
  // reference integrator (exact wall); expected: lost at 0.95, kept at 1.05.
  CaseResult run_facet_check(const Case& c, RunContext& ctx) const {
    CaseResult r;
    const auto& pr = c.params;
    const double lim = pr.at("omega_bar_lim_eq20").get<double>();
    const double hold = pr.at("hold_tau").get<double>();
    Bisection b;  // carries health and settings_used
    json measured = json::object(), reference = json::object();
    int wrong = 0, wrong_ref = 0;
    for (const auto& f : pr.at("factors")) {
      const double factor = f.get<double>(), w = factor * lim;
      const Trial t = engine_trial(c, ctx, w, w, hold, b);
      const Trial rt = reference_trial(c, w, w, hold);
      const bool expected = factor > 1.0;
      const std::string k = "kept_at_" + fmt_g(factor);
      measured[k] = t.kept;
      measured[k + "_decided_by"] = t.decided_by;
      reference[k] = rt.kept;
      if (!b.unhealthy()) wrong += t.kept != expected;
      wrong_ref += rt.kept != expected;
      if (b.unhealthy()) break;
    }
    r.health = b.health;
    r.settings_used = b.settings_used;
    measured["facets"] = c.settings.facets;
    r.measured = measured;
    reference["threshold_eq20"] = lim;
    reference["kappa"] = c.scene.kappa();
    r.reference = reference;
    r.errors = json{{"primary", wrong}, {"wrong_outcomes", wrong}, {"reference_wrong", wrong_ref}};
    r.checks.push_back({"faceted_onset", static_cast<double>(wrong), 0.0, "trials",
                        "a rolling start is kept at 1.05 and lost at 0.95 of eq 20's limit on the "
                        "faceted bore (the reference integrator, exact wall, does both)",
                        true});
    r.finalise();
    return r;
  }

  // Why the engine's trials did not bracket a threshold, from what they measured: a start whose
  // contact never held (no trial rolled for 5 tau, every one lost or drifting down) is named with
  // its measured stick share and slip, never left as a bare non-result.
  static std::string no_bracket_reason(const Bisection& b, bool rolling_start) {
    int kept = 0, rolled = 0, left = 0, contacts_max = 0;
    double stick_max = 0.0, slip_max = 0.0;
    for (const auto& t : b.trials) {
      kept += t.kept;
      rolled += t.decided_by == "rolled for 5 tau";
      left += t.decided_by == "left the wall";
      contacts_max = std::max(contacts_max, t.contacts);
      if (std::isfinite(t.stick_fraction)) stick_max = std::max(stick_max, t.stick_fraction);
      if (std::isfinite(t.slip_in_cone_max)) slip_max = std::max(slip_max, t.slip_in_cone_max);
    }
    const std::string n = std::to_string(b.trials.size());
    if (b.unhealthy()) return "no bracket: a trial was unhealthy";
    if (rolling_start && rolled == 0 && kept == 0) {
      return "no bracket: rolling contact not held (none of " + n +
             " trials rolled for 5 tau; the first contact stuck in at most " +
             fmt_g(100.0 * stick_max, 3) + " % of its samples, slip inside the friction cone up " +
             "to " + fmt_g(slip_max, 3) + " r|omega|; " + std::to_string(left) +
             " left the wall, up to " + std::to_string(contacts_max) + " contacts a trial)";
    }
    if (kept == 0) return "no bracket: every one of " + n + " trials lost contact";
    if (kept == static_cast<int>(b.trials.size()))
      return "no bracket: every one of " + n + " trials kept contact";
    return "no bracket within the widened bracket (" + n + " trials)";
  }

  CaseResult run(const Case& c, RunContext& ctx) const override {
    if (c.params.value("check", std::string()) == "faceted_onset") {
      return guarded([&] { return run_facet_check(c, ctx); });
    }
    return guarded([&] {
      CaseResult r;
      const auto& pr = c.params;
      const std::string start = pr.at("start").get<std::string>();
      const double mu = pr.at("mu").get<double>(), xi = pr.at("xi").get<double>();
      const double lim = pr.at("omega_bar_lim_eq20").get<double>();
      const double bracket = pr.at("bracket").get<double>(), hold = pr.at("hold_tau").get<double>();
      const double omega_fixed = c.scene.omega_bar();
      const bool rolling = start == "rolling";
      const double upper = rolling ? 100.0 * lim : 0.98 * omega_fixed;

      const Bisection eng =
          bisect(lim, bracket, pr.at("iterations").get<int>(), upper, [&](double v, Bisection& b) {
            return rolling ? engine_trial(c, ctx, v, v, hold, b)
                           : engine_trial(c, ctx, omega_fixed, v, hold, b);
          });
      // The reference integrator's bisection at the same kappa (cached: engines share it). A
      // rigid engine is scored against eq 20 (the rigid limit) alone: no bisection of the
      // finite-kappa integrator is run for it.
      const engines::Capabilities caps = case_capabilities(ctx, c);
      const bool rigid_engine = yardstick(caps) == Yardstick::rigid_closed_forms;
      // The key holds the scene and the params, not the step (params no longer hold h/T): a
      // rigid engine's case reads its own entry whatever compliant cases ran before it in this
      // process.
      const std::string key = "onset/" + canonical(json{{"s", to_json(c.scene)}, {"p", pr}});
      if (rigid_engine) {
        if (!ctx.cache.count(key + "/rigid"))
          ctx.cache[key + "/rigid"] = json{
              {"bracketed", false}, {"lo", nullptr}, {"hi", nullptr}, {"trials", json::array()}};
      } else if (!ctx.cache.count(key)) {
        const Bisection ref = bisect(lim, bracket, pr.at("reference_iterations").get<int>(), upper,
                                     [&](double v, Bisection&) {
                                       return rolling ? reference_trial(c, v, v, hold)
                                                      : reference_trial(c, omega_fixed, v, hold);
                                     });
        ctx.cache[key] = json{{"bracketed", ref.bracketed},
                              {"lo", number(ref.lo)},
                              {"hi", number(ref.hi)},
                              {"trials", trials_json(ref.trials)}};
      }
      const json& ref = rigid_engine ? ctx.cache[key + "/rigid"] : ctx.cache[key];
      r.health = eng.health;
      r.settings_used = eng.settings_used;
      const double mid = 0.5 * (eng.lo + eng.hi);
      const double rlo = number_at(ref, "lo"), rhi = number_at(ref, "hi");
      const double rmid = 0.5 * (rlo + rhi);
      const auto finite_k = rolling_threshold_finite_stiffness(mu, xi, c.scene.kappa());
      r.measured = json{{"bracketed", eng.bracketed},
                        {"threshold_lo", number(eng.lo)},
                        {"threshold_hi", number(eng.hi)},
                        {"threshold", number(mid)},
                        {"trials", eng.trials.size()}};
      r.reference =
          json{{"threshold_eq20", lim},
               {"threshold_finite_kappa_rolling", number(rolling && finite_k ? *finite_k : kNaN)},
               {"reference_lo", number(rlo)},
               {"reference_hi", number(rhi)},
               {"reference_threshold", number(rmid)},
               {"reference_bracketed", ref.at("bracketed")},
               {"omega_bar_fixed", rolling ? json(nullptr) : json(omega_fixed)},
               {"kappa", c.scene.kappa()}};
      const double gap = std::max({0.0, eng.lo - rhi, rlo - eng.hi}) / lim;
      // Against eq 20 (rigid engines): the distance from eq 20's value to the engine's final
      // bracket (0 when the bracket holds it).
      const double gap_eq20 = std::max({0.0, eng.lo - lim, lim - eng.hi}) / lim;
      r.errors = json{
          {"primary", number(rigid_engine ? mid / lim - 1.0 : (mid - rmid) / lim)},
          {"relative_vs_reference", number(rigid_engine ? mid / lim - 1.0 : (mid - rmid) / lim)},
          {"relative_vs_reference_integrator", number((mid - rmid) / lim)},
          {"bracket_gap_vs_reference", number(eng.bracketed ? gap : kNaN)},
          {"bracket_gap_vs_eq20", number(eng.bracketed ? gap_eq20 : kNaN)},
          {"relative_vs_eq20", number(mid / lim - 1.0)},
          {"reference_vs_eq20", number(rmid / lim - 1.0)}};
      r.series = json{{"trials", trials_json(eng.trials)}, {"reference_trials", ref.at("trials")}};
      if (rigid_engine) {
        r.checks.push_back({"threshold_vs_eq20", eng.bracketed ? gap_eq20 : kNaN,
                            kThresholdTolerance, "omega_bar_lim",
                            "1 % of eq 20's value between eq 20 and the engine's final bracket "
                            "(0 when the bracket holds it): a rigid engine is the limit eq 20 "
                            "describes",
                            true});
      } else {
        r.checks.push_back({"threshold_vs_reference", eng.bracketed ? gap : kNaN,
                            kThresholdTolerance, "omega_bar_lim", tolerances().front().reason,
                            true});
      }
      mark_yardstick(r, caps);
      const std::string no_bracket = no_bracket_reason(eng, rolling);
      if (!eng.bracketed) r.measured["no_bracket"] = no_bracket;
      if (!eng.bracketed && r.reason.empty()) r.reason = no_bracket;
      r.finalise();
      if (!eng.bracketed && r.status == CaseStatus::failed) r.reason = no_bracket;
      return r;
    });
  }

  json summarise(const json&, const std::vector<json>& records) const override {
    json rows = json::array(), faceted = json::array();
    for (const auto& r : records) {
      const auto& pr = r.at("case").at("params");
      if (pr.value("check", std::string()) == "faceted_onset") {
        faceted.push_back(
            json{{"engine", engine_label(r)},
                 {"setting", setting_label(r)},
                 {"facets", pr.at("facets")},
                 {"h_over_T", case_h_over_T(r.at("case"))},
                 {"status", r.at("status")},
                 {"kept_at_1.05", r.at("measured").value("kept_at_1.05", json(nullptr))},
                 {"kept_at_0.95", r.at("measured").value("kept_at_0.95", json(nullptr))},
                 {"reason", r.value("reason", std::string())}});
        continue;
      }
      rows.push_back(
          json{{"engine", engine_label(r)},
               {"setting", setting_label(r) + sweep_suffix(pr)},
               {"start", pr.at("start")},
               {"mu", pr.at("mu")},
               {"xi", pr.at("xi")},
               {"h_over_T", case_h_over_T(r.at("case"))},
               {"status", r.at("status")},
               {"lo", r.at("measured").value("threshold_lo", json(nullptr))},
               {"hi", r.at("measured").value("threshold_hi", json(nullptr))},
               {"threshold", r.at("measured").value("threshold", json(nullptr))},
               {"reference_lo", r.at("reference").value("reference_lo", json(nullptr))},
               {"reference_hi", r.at("reference").value("reference_hi", json(nullptr))},
               {"reference", r.at("reference").value("reference_threshold", json(nullptr))},
               {"eq20", pr.at("omega_bar_lim_eq20")},
               {"finite_kappa",
                r.at("reference").value("threshold_finite_kappa_rolling", json(nullptr))},
               {"scored_against", to_string(record_yardstick(r))}});
    }
    return json{{"thresholds", rows}, {"faceted_onset", faceted}};
  }

  void report(ReportBuilder& out, const json& doc,
              const std::vector<json>& records) const override {
    const auto& rows = doc.at("summary").at("thresholds");
    for (const std::string start : {"rolling", "sliding"}) {
      // One series per sweep (engine, mapping/bore, h and any scene sweep), over the (mu, xi)
      // grid: points with their final brackets, never joined by a line.
      struct Series {
        std::string engine, mapping, bore, rel, abs;
        std::set<std::string> sweeps;
      };
      std::map<std::string, Series> series;
      std::map<double, std::vector<double>> ref;  // xi/mu -> (ref, lo, hi) / eq 20
      double amin = kNaN, amax = kNaN;
      for (const auto& r : records) {
        const auto& pr = r.at("case").at("params");
        if (pr.value("check", std::string()) == "faceted_onset" || pr.at("start") != start)
          continue;
        const double a = pr.at("xi").get<double>() / pr.at("mu").get<double>();
        amin = std::isnan(amin) ? a : std::min(amin, a);
        amax = std::isnan(amax) ? a : std::max(amax, a);
        const double lim = pr.at("omega_bar_lim_eq20").get<double>();
        const auto& m = r.at("measured");
        const auto& rf = r.at("reference");
        // The integrator's bracket is the yardstick of compliant engines only (a rigid engine's is
        // eq 20 itself: no bisection is run for it).
        if (record_yardstick(r) != Yardstick::rigid_closed_forms) {
          ref[a] = {number_at(rf, "reference_threshold") / lim, number_at(rf, "reference_lo") / lim,
                    number_at(rf, "reference_hi") / lim};
        }
        const bool is_ref = record_yardstick(r) == Yardstick::self;
        const std::string label =
            engine_label(r) + (is_ref ? std::string() : " " + setting_label(r)) +
            " h=" + step_label(case_h_over_T(r.at("case"))) + sweep_suffix(pr);
        auto& s = series[label];
        s.engine = engine_label(r);
        s.mapping = r.at("case").at("settings").at("mapping").get<std::string>();
        s.bore = r.at("case").at("settings").at("bore").get<std::string>();
        s.rel += data_row({a, number_at(m, "threshold") / lim, number_at(m, "threshold_lo") / lim,
                           number_at(m, "threshold_hi") / lim});
        s.abs += data_row({a, number_at(m, "threshold")});
        s.sweeps.insert(sweep_of(r, {"mu", "xi", "omega_bar_lim_eq20", "hold_tau"}));
      }
      if (series.empty()) continue;
      Plot p;
      p.name = "onset_" + start;
      p.width = 900;
      p.caption =
          std::string(start == "rolling" ? "Threshold on omega_bar from a rolling start"
                                         : "Threshold on Omega_bar_0 from a sliding start") +
          ", divided by eq 20's value, against xi/mu: 1 is eq 20 (rigid limit); circles: "
          "the reference integrator's bisection at the same kappa; bars: final brackets. One "
          "colour per engine, one marker per mapping/bore; each series is moved right by 2 % "
          "more than the previous one so that brackets at the same xi/mu do not hide each other.";
      std::string refd;
      for (const auto& [x, v] : ref) refd += data_row({x, v[0], v[1], v[2]});
      p.data = {{"eq20", data_row({amin, 1.0}) + data_row({amax, 1.0})}, {"ref", refd}};
      p.series.push_back({"eq20", 1, 2, "eq 20", "", "rgb 'black'", "l lw 2", {"closed form"}});
      p.series.push_back({"ref",
                          1,
                          2,
                          "reference integrator",
                          "",
                          "rgb 'black'",
                          "yerrorbars pt 6 ps 1.8",
                          {"reference integrator"},
                          {3, 4}});
      Plot q;
      q.name = "onset_" + start + "_absolute";
      q.width = 900;
      q.caption =
          "The same thresholds unscaled: eq 20, omega_bar_lim = xi/mu + sqrt(1 + (xi/mu)^2), "
          "against xi/mu (line) with each engine's bisection midpoints.";
      std::string curve;
      for (int k = 0; k <= 200; ++k) {
        const double x = amin * std::pow(amax / amin, k / 200.0);  // the grid's range
        curve += data_row({x, x + std::sqrt(1.0 + x * x)});
      }
      q.data = {{"eq20", curve}};
      q.series.push_back({"eq20", 1, 2, "eq 20", "", "rgb 'black'", "l lw 2", {"closed form"}});
      int i = 0;
      std::map<std::string, int> in_group;  // series so far per engine and mapping/bore
      for (const auto& [label, s] : series) {
        ++i;
        std::string dodged;
        {
          std::istringstream in(s.rel);
          std::string line;
          while (std::getline(in, line)) {
            std::istringstream ls(line);
            double x = 0.0;
            ls >> x;
            dodged += line + " " + data_row({x * (1.0 + 0.02 * i)});
          }
        }
        const std::string blk = std::string("e") + std::to_string(i);
        p.data.push_back({blk, dodged});
        // Further sweeps of one engine and mapping/bore (h, kappa, iterations): larger markers.
        const int k = in_group[s.engine + " " + s.mapping + "/" + s.bore]++;
        const std::string pt = " pt " + std::to_string(setting_point_type(s.mapping, s.bore)) +
                               " ps " + fmt_g(1.0 + 0.4 * k);
        const std::vector<std::string> sw(s.sweeps.begin(), s.sweeps.end());
        p.series.push_back({blk, 5, 2, label, s.engine, "", "yerrorbars" + pt, sw, {3, 4}});
        const std::string ablk = std::string("a") + std::to_string(i);
        q.data.push_back({ablk, s.abs});
        q.series.push_back({ablk, 1, 2, label, s.engine, "", "p" + pt, sw});
      }
      p.xlabel = "xi / mu (1)";
      p.ylabel = (start == "rolling" ? std::string("omega_bar threshold / eq 20 (1)")
                                     : std::string("Omega_bar_0 threshold / eq 20 (1)"));
      p.script = "set logscale x\n";
      out.plot(p);
      q.xlabel = "xi / mu (1)";
      q.ylabel = (start == "rolling" ? std::string("omega_bar threshold (1)")
                                     : std::string("Omega_bar_0 threshold (1)"));
      q.script = "set logscale x\n";
      out.plot(q);
    }
    std::vector<std::vector<std::string>> table;
    for (const auto& r : rows) {
      auto br = [&](const char* lo, const char* hi) {
        return "[" + fmt_g(number_at(r, lo), 5) + ", " + fmt_g(number_at(r, hi), 5) + "]";
      };
      table.push_back({r.at("engine").get<std::string>(), r.at("setting").get<std::string>(),
                       r.at("start").get<std::string>(), fmt_g(r.at("mu").get<double>()),
                       fmt_g(r.at("xi").get<double>()), fmt_g(r.at("eq20").get<double>(), 5),
                       fmt_g(number_at(r, "finite_kappa"), 5), br("reference_lo", "reference_hi"),
                       br("lo", "hi"), r.value("scored_against", std::string()),
                       r.at("status").get<std::string>()});
    }
    out.text(
        "Each engine's bracket is measured against the yardstick of its class: the reference "
        "integrator's bracket at the same kappa (compliant engines) or eq 20 itself (rigid "
        "engines, the limit eq 20 describes; no integrator bisection is run for them).");
    out.table({"engine", "mapping/bore", "start", "mu", "xi", "eq 20", "finite kappa (rolling)",
               "reference bracket", "engine bracket", "measured against", "status"},
              table);
    const auto& summary = doc.at("summary");
    if (summary.contains("faceted_onset") && !summary.at("faceted_onset").empty()) {
      std::vector<std::vector<std::string>> ft;
      auto yn = [](const json& v) {
        return v.is_boolean() ? std::string(v.get<bool>() ? "kept" : "lost") : std::string("-");
      };
      for (const auto& r : summary.at("faceted_onset")) {
        ft.push_back({r.at("engine").get<std::string>(), r.at("setting").get<std::string>(),
                      std::to_string(r.at("facets").get<int>()),
                      step_label(r.at("h_over_T").get<double>()), yn(r.at("kept_at_0.95")),
                      yn(r.at("kept_at_1.05")), r.at("status").get<std::string>()});
      }
      out.text(
          "Onset on the faceted bore: a rolling start at 0.95 and at 1.05 of eq 20's limit "
          "(expected: lost, kept).");
      out.table({"engine", "mapping/bore", "facets", "h", "at 0.95", "at 1.05", "status"}, ft);
    }
  }
};

}  // namespace

std::unique_ptr<Experiment> make_onset_experiment() {
  return std::make_unique<Onset>();
}

}  // namespace whirlbench::harness
