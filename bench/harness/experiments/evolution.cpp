// Experiment "evolution": Fig 6 done properly. Orbits in the bore for the paper's parameter
// variations (base mu = 0.2, eta = 0.005, omegaB/omega = 1.15, xi = 0.1; the paper gives neither
// r/(R - r) nor the initial conditions: the scene's radius ratio and the orbit start are stated
// parameters), the outcome from a grid of initial impact states for each engine against the
// reference integrator at the same kappa and the rigid impact map (core impact_sequence), and the
// paper's trends (mu, eta, omegaB/omega, xi) tested one at a time as the fraction of initial
// states that end in rolling precession.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include "harness/case_support.hpp"
#include "harness/experiment.hpp"
#include "harness/report_builder.hpp"
#include "harness/scenarios.hpp"
#include "harness/stats.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_map.hpp"

namespace whirlbench::harness {
namespace {

const std::vector<std::string> kParams = {"mu", "eta", "omegaB_over_omega", "xi"};

struct Combo {
  double mu, eta, wr, xi;
  bool operator<(const Combo& o) const {
    return std::tie(mu, eta, wr, xi) < std::tie(o.mu, o.eta, o.wr, o.xi);
  }
  double get(const std::string& k) const {
    return k == "mu" ? mu : k == "eta" ? eta : k == "xi" ? xi : wr;
  }
};

// A record's combination: eta from its scene (case_eta, the one source), the others from its
// params.
Combo combo_of(const json& case_json) {
  const json& params = case_json.at("params");
  return {params.at("mu").get<double>(), case_eta(case_json),
          params.at("omegaB_over_omega").get<double>(), params.at("xi").get<double>()};
}

bool same(double a, double b) {
  return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a));
}

std::string direction(const std::vector<double>& f) {
  bool up = true, down = true, flat = true;
  for (std::size_t i = 1; i < f.size(); ++i) {
    if (f[i] < f[i - 1]) up = false;
    if (f[i] > f[i - 1]) down = false;
    if (f[i] != f[i - 1]) flat = false;
  }
  if (f.size() < 2) return "no data";
  if (flat) return "flat";
  if (up) return "increasing";
  if (down) return "decreasing";
  return "mixed";
}

// -1.5 to 2.1 in steps of 0.15: 25 values.
json dense_v0_values() {
  json v = json::array();
  for (int i = 0; i < 25; ++i) v.push_back(-1.5 + 0.15 * i);
  return v;
}

bool contains(const std::vector<double>& axis, double x) {
  return std::any_of(axis.begin(), axis.end(), [&](double a) { return same(a, x); });
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The rigid impact map's orbit from the engine's start (the yardstick a rigid engine's orbit is
// drawn over), x and y in units of R - r every dtau and at every impact: the closed-form free
// flight from the start z0 to the first impact at (1, 0) tau_arrival later, each impact's flight
// from the wall at its azimuth (eqs 7-10 give (u+, v+); core propagate_free_flight the flight),
// and after the hand-over to continuous contact the wall |z| = 1 swept at Section 4's rate
// (precession_evolution: Omega_bar(tau) from the hand-over, omega_bar once rolling), until
// tau_max, the loss of contact or `hold` of rolling (the reference integrator's rolling hold).
// `map` must keep every impact (SequenceOptions::keep_first at least its impacts).
std::pair<json, json> impact_map_orbit(const ScaledParameters& p, const ModelState& z0,
                                       double tau_arrival, const SequenceResult& map, double dtau,
                                       double tau_max, double hold) {
  json ox = json::array(), oy = json::array();
  auto add = [&](double x, double y) {
    ox.push_back(x);
    oy.push_back(y);
  };
  double next = 0.0;  // the next sample's time
  // A free flight from f at time t0 to time t1 (the next impact), sampled every dtau.
  auto flight = [&](const FreeFlightState& f, double t0, double t1) {
    for (const double end = std::min(t1, tau_max); next < end; next += dtau) {
      const FreeFlightState g = propagate_free_flight(p.xi, f, next - t0);
      add(g.x, g.y);
    }
  };
  const std::size_t n = map.first.size();
  flight(FreeFlightState{z0.x, z0.y, z0.vx, z0.vy}, 0.0, tau_arrival);
  for (std::size_t k = 0; k < n; ++k) {
    const ImpactRecord& m = map.first[k];
    const double t = tau_arrival + m.tau, c = std::cos(m.theta), sn = std::sin(m.theta);
    if (t > tau_max) break;
    add(c, sn);  // the impact point on the wall
    if (k + 1 < n) {
      // After the impact: inward normal speed u+ omega_bar, tangential v+ omega_bar (+theta).
      const double un = m.u_plus * p.omega_bar, vt = m.v_plus * p.omega_bar;
      flight(FreeFlightState{c, sn, -un * c - vt * sn, -un * sn + vt * c}, t,
             tau_arrival + map.first[k + 1].tau);
    }
  }
  if (!map.contact_reached || !map.precession || n != static_cast<std::size_t>(map.impacts))
    return {ox, oy};
  // Continuous contact on the wall from the hand-over (the last impact).
  const PrecessionEvolution& pe = *map.precession;
  const double t0 = tau_arrival + map.tau;
  const double end =
      std::min(tau_max, pe.end == PrecessionEnd::none
                            ? tau_max
                            : t0 + pe.tau_end + (pe.end == PrecessionEnd::rolling ? hold : 0.0));
  // theta' = Omega_bar by the trapezoid rule on steps of dtau / 20 (Omega_bar is smooth between
  // the phase changes; the orbit is a drawing, sampled every dtau).
  const double ds = dtau / 20.0;
  double theta = map.theta;
  for (double s = 0.0; t0 + s < end;) {
    const double step = std::min(ds, end - t0 - s);
    const auto w0 = pe.Omega_bar_at(s), w1 = pe.Omega_bar_at(s + step);
    if (!w0 || !w1) break;  // the contact is lost
    theta += 0.5 * (*w0 + *w1) * step;
    s += step;
    if (t0 + s >= next) {
      add(std::cos(theta), std::sin(theta));
      while (next <= t0 + s) next += dtau;
    }
  }
  return {ox, oy};
}

class Evolution final : public Experiment {
 public:
  std::string name() const override { return "evolution"; }
  std::string description() const override {
    return "Fig 6 done properly: orbits for the paper's parameter variations, outcome maps over "
           "initial impact states for each engine against the reference integrator (same kappa) "
           "and the rigid impact map, and the paper's trends (mu, eta, omegaB/omega, xi) tested "
           "one at a time.";
  }
  std::vector<ParamSpec> parameters() const override {
    return {
        {"mu", 0.2, 0.2, "1", "base friction (Fig 6)"},
        {"eta", 0.005, 0.005, "1", "base contact damping (Fig 6)"},
        {"omegaB_over_omega", 1.15, 1.15, "1", "base omegaB / |omega| (Fig 6)"},
        {"xi", 0.1, 0.1, "1", "base bending damping (Fig 6)"},
        {"vary_mu", json::array({0.05, 0.2, 0.5}), json::array({0.05, 0.5}), "1", "Fig 6a"},
        {"vary_eta", json::array({0.005, 0.05, 0.2}), json::array({0.005, 0.2}), "1", "Fig 6b"},
        {"vary_omegaB_over_omega", json::array({1.15, 2.5, 4.0}), json::array({1.15, 4.0}), "1",
         "Fig 6c"},
        {"vary_xi", json::array({0.02, 0.1, 0.3}), json::array({0.02, 0.3}), "1", "Fig 6d"},
        {"orbit_u0", 0.5, 0.5, "1", "orbit start: normal speed at the first impact, r |omega|"},
        {"orbit_v0", 0.0, 0.0, "1", "orbit start: tangential velocity at the first impact"},
        {"map_u0", json::array({0.25, 0.5, 1.0, 2.0}), json::array({0.5, 1.0}), "1",
         "outcome map: u0"},
        {"map_v0", json::array({-1.0, -0.5, 0.0, 0.5, 1.0, 1.5}), json::array({0.0, 1.0}), "1",
         "outcome map: v0"},
        {"trend_u0", json::array({0.3, 1.0}), json::array({0.5}), "1", "trend grid: u0"},
        {"trend_v0", json::array({-1.0, -0.5, 0.0, 0.5, 1.0, 1.5}), json::array({0.0}), "1",
         "trend grid: v0"},
        // The dense start grid for the contact-damping trend (the fraction of starts ending in
        // rolling against eta): off in the default and quick suites (empty eta list), 12 x 25 =
        // 300 starts per (eta, xi) in the extended suite, at Fig 6's base mu and omegaB/omega.
        {"dense_eta", json::array(), json::array(), "1",
         "dense trend: eta values (empty: no dense grid)",
         json::array({0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 0.6})},
        {"dense_xi", json::array({0.1}), json::array({0.1}), "1", "dense trend: xi values",
         json::array({0.1, 0.3})},
        {"dense_u0", json::array({0.5}), json::array({0.5}), "1", "dense trend: u0 values",
         json::array({0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.25, 1.5, 1.75, 2.0})},
        {"dense_v0", json::array({0.0}), json::array({0.0}), "1", "dense trend: v0 values",
         dense_v0_values()},
        {"tau_max", 150.0, 80.0, "1/omegaB", "longest run (undecided beyond)"},
        {"hold", 20.0, 20.0, "1/omegaB", "rolling this long decides rolling precession"},
        {"orbit_sample_tau", 0.1, 0.1, "1/omegaB", "orbit sampling interval"},
        {"h_over_T", 0.05, 0.05, "1", "time step / T"},
        {"mapping", "matched", "matched", "", "contact mapping"},
        {"bore", "exact", "exact", "", "bore representation"},
    };
  }
  std::vector<ToleranceSpec> tolerances() const override {
    return {{"outcome_vs_reference", 0.0, "1",
             "the same outcome as the reference integrator at the same kappa (gating when both "
             "decided within tau_max)",
             true}};
  }

  std::vector<Case> cases(const json& pr, const json& sp,
                          const std::vector<EngineChoice>& engines) const override {
    const Combo base{pr.at("mu").get<double>(), pr.at("eta").get<double>(),
                     pr.at("omegaB_over_omega").get<double>(), pr.at("xi").get<double>()};
    std::set<Combo> combos{base};
    for (const auto& k : kParams) {
      for (double v : pr.at("vary_" + k).get<std::vector<double>>()) {
        Combo c = base;
        (k == "mu" ? c.mu : k == "eta" ? c.eta : k == "xi" ? c.xi : c.wr) = v;
        combos.insert(c);
      }
    }
    for (const auto& c : combos) {
      require_positive("evolution.omegaB_over_omega", c.wr);
      require_in_range("evolution.eta", c.eta, 0.0, 1.0, false, false);
    }
    const double radius_ratio = sp.at("radius_ratio").get<double>();
    std::vector<std::tuple<Combo, double, double, bool>> starts;
    for (const auto& c : combos) {
      starts.emplace_back(c, pr.at("orbit_u0").get<double>(), pr.at("orbit_v0").get<double>(),
                          true);
      for (double u : pr.at("trend_u0").get<std::vector<double>>()) {
        for (double v : pr.at("trend_v0").get<std::vector<double>>())
          starts.emplace_back(c, u, v, false);
      }
    }
    for (double u : pr.at("map_u0").get<std::vector<double>>()) {
      for (double v : pr.at("map_v0").get<std::vector<double>>())
        starts.emplace_back(base, u, v, false);
    }
    // The dense grid (a start that is also on another grid is the same case: run once).
    for (double xi : pr.at("dense_xi").get<std::vector<double>>()) {
      require_in_range("evolution.dense_xi", xi, 0.0, 1.0, true, false);
      for (double eta : pr.at("dense_eta").get<std::vector<double>>()) {
        require_in_range("evolution.dense_eta", eta, 0.0, 1.0, false, false);
        Combo c = base;
        c.eta = eta;
        c.xi = xi;
        for (double u : pr.at("dense_u0").get<std::vector<double>>()) {
          for (double v : pr.at("dense_v0").get<std::vector<double>>())
            starts.emplace_back(c, u, v, false);
        }
      }
    }
    std::vector<Case> out;
    for (const auto& start : starts) {
      // Named, not a structured binding: the lambda below uses them, and clang 14 (the fuzz
      // build's compiler) refuses to capture structured bindings.
      const Combo& cb = std::get<0>(start);
      const double u0 = std::get<1>(start), v0 = std::get<2>(start);
      const bool orbit = std::get<3>(start);
      require_positive("evolution u0", u0);
      for_each_setting(
          engines, base_sweep(sp), {pr.at("mapping").get<std::string>()},
          {pr.at("bore").get<std::string>()}, [&](const Setting& st) {
            // omega_bar = r |omega| / ((R - r) omegaB) = (r / (R - r)) / (omegaB /
            // |omega|).
            out.push_back(setting_case(name(), st, {cb.mu, cb.eta, cb.xi, radius_ratio / cb.wr},
                                       pr.at("h_over_T").get<double>(),
                                       json{{"mu", cb.mu},
                                            {"omegaB_over_omega", cb.wr},
                                            {"xi", cb.xi},
                                            {"u0", u0},
                                            {"v0", v0},
                                            {"orbit", orbit},
                                            {"tau_max", pr.at("tau_max")},
                                            {"hold", pr.at("hold")},
                                            {"orbit_sample_tau", pr.at("orbit_sample_tau")}},
                                       ""));
            out.back().label = "mu=" + fmt_g(cb.mu) + " eta=" + fmt_g(out.back().eta()) +
                               " wB/w=" + fmt_g(cb.wr) + " xi=" + fmt_g(cb.xi) +
                               " u0=" + fmt_g(u0) + " v0=" + fmt_g(v0) + (orbit ? " orbit" : "");
          });
    }
    return out;
  }

  CaseResult run(const Case& c, RunContext& ctx) const override {
    return guarded([&] {
      CaseResult r;
      const auto& pr = c.params;
      const double u0 = pr.at("u0").get<double>(), v0 = pr.at("v0").get<double>();
      const double tau_max = pr.at("tau_max").get<double>(), hold = pr.at("hold").get<double>();
      const bool orbit = pr.at("orbit").get<bool>();
      const double dtau = pr.at("orbit_sample_tau").get<double>();
      const ScaledParameters p = c.scene.scaled();
      const double wB = c.scene.bending_frequency, h = c.settings.time_step;
      // Start 2.5 steps before the first impact, in free flight (exact closed form backwards).
      Scene s = c.scene;
      const double arrival = 2.5 * h;  // s
      s.initial = engines::state_arriving_at_wall(s, u0, v0, arrival);
      const ModelState z0 = s.scaled_initial_state();
      json ox = json::array(), oy = json::array();
      double next = 0.0;
      engines::RunOptions opts;
      opts.duration = tau_max / wB;
      opts.hold = hold / wB;
      // Loss of contact: in flight, and the closed-form free flight never returns.
      opts.flight_limit = 0.0;
      opts.stop_on_outcome = true;
      if (orbit) {
        opts.on_sample = [&](const engines::Sample& x) {
          if (x.time * wB + 1e-12 < next) return;
          double X = 0.0, Y = 0.0;
          scaled_position(s, x, X, Y);
          ox.push_back(X);
          oy.push_back(Y);
          next += dtau;
        };
      }
      auto engine = make_engine(ctx, c);
      const auto run = engines::run_engine(*engine, s, c.settings, opts);
      record_run(r, run);
      const Outcome out = run.health.ok() ? run.outcome : Outcome::unhealthy;
      const double tau_end = run.time_end * wB;
      const std::size_t contacts = run.contacts.size();

      IntegratorOptions o;
      o.tau_max = tau_max;
      o.rolling_hold = hold;
      o.trajectory_interval = orbit ? dtau : 0.0;
      const ModelResult ref = simulate(p, z0, o);
      // A rigid engine is scored against the rigid impact map (Section 3 and the hand-over to
      // Section 4); a compliant one against the reference integrator at the same kappa.
      const bool rigid_engine = case_yardstick(ctx, c) == Yardstick::rigid_closed_forms;
      SequenceOptions so;
      if (orbit && rigid_engine) so.keep_first = so.max_impacts;  // every impact, for its orbit
      const SequenceResult rigid = impact_sequence(p.mu, p.eta, p.xi, p.omega_bar, u0, v0, so);

      const std::string eo(to_string(out)), ro(to_string(ref.outcome)),
          mo(to_string(rigid.outcome));
      r.measured = json{{"outcome", eo}, {"tau_end", tau_end}, {"contacts", contacts}};
      r.reference = json{{"outcome_reference_integrator", ro},
                         {"tau_end_reference_integrator", ref.tau_end},
                         {"contacts_reference_integrator", ref.contacts.size()},
                         {"reason_reference_integrator", ref.reason},
                         {"outcome_impact_map", mo},
                         {"impacts_impact_map", rigid.impacts},
                         {"impact_map_handed_over", rigid.Omega_bar_0.has_value()},
                         {"omega_bar", p.omega_bar},
                         {"kappa", p.kappa}};
      const bool decided = out != Outcome::undecided && ref.outcome != Outcome::undecided;
      if (p.xi == 0.0) {
        // The closed form of the rigid map at xi = 0 (impact_map.hpp undamped_evolution).
        const UndampedEvolution cf = undamped_evolution(p.mu, p.eta, p.omega_bar, u0, v0);
        r.reference["outcome_closed_form_xi0"] = to_string(cf.outcome);
        r.reference["friction_sum_closed_form_xi0"] = number(cf.friction_sum);
      }
      const bool agrees = rigid_engine ? eo == mo : eo == ro;
      r.errors = json{{"primary", agrees ? 0.0 : 1.0},
                      {"outcome_agrees_with_reference", agrees},
                      {"outcome_agrees_with_reference_integrator", eo == ro},
                      {"outcome_agrees_with_impact_map", eo == mo},
                      {"reference_agrees_with_impact_map", ro == mo}};
      if (rigid_engine) {
        r.checks.push_back({"outcome_vs_impact_map", agrees ? 0.0 : 1.0, 0.0, "1",
                            "the same outcome as the rigid impact map from the same start (a "
                            "rigid engine is the limit the map describes)",
                            out != Outcome::undecided && rigid.outcome != Outcome::undecided});
      } else {
        r.checks.push_back({"outcome_vs_reference", eo == ro ? 0.0 : 1.0, 0.0, "1",
                            tolerances().front().reason, decided});
      }
      if (orbit) {
        json rx = json::array(), ry = json::array();
        for (const auto& t : ref.trajectory) {
          rx.push_back(t.state.x);
          ry.push_back(t.state.y);
        }
        r.series = json{{"x", ox}, {"y", oy}, {"x_reference", rx}, {"y_reference", ry}};
        if (rigid_engine) {
          // The rigid engine's own yardstick: the impact map's orbit from the same start.
          const auto [mx, my] = impact_map_orbit(p, z0, arrival * wB, rigid, dtau, tau_max, hold);
          r.series["x_impact_map"] = mx;
          r.series["y_impact_map"] = my;
        }
      }
      return closed(std::move(r), ctx, c);
    });
  }

  json summarise(const json& pr, const std::vector<json>& records) const override {
    const Combo base{pr.at("mu").get<double>(), pr.at("eta").get<double>(),
                     pr.at("omegaB_over_omega").get<double>(), pr.at("xi").get<double>()};
    const auto tu = pr.at("trend_u0").get<std::vector<double>>();
    const auto tv = pr.at("trend_v0").get<std::vector<double>>();
    auto on_trend_grid = [&](const json& p) {
      if (p.at("orbit").get<bool>()) return false;
      const double u = p.at("u0").get<double>(), v = p.at("v0").get<double>();
      return std::any_of(tu.begin(), tu.end(), [&](double x) { return same(x, u); }) &&
             std::any_of(tv.begin(), tv.end(), [&](double x) { return same(x, v); });
    };
    // Sources: each engine, the reference integrator and the rigid impact map (taken once).
    std::vector<std::string> engines;
    for (const auto& r : records) {
      const auto e = engine_label(r);
      if (std::find(engines.begin(), engines.end(), e) == engines.end()) engines.push_back(e);
    }
    // The yardsticks' outcomes are read from the records of one engine: one exact between
    // steps (the reference integrator) when the run has one, else the first.
    std::string yard_engine = engines.empty() ? "" : engines.front();
    for (const auto& r : records) {
      if (record_yardstick(r) == Yardstick::self) {
        yard_engine = engine_label(r);
        break;
      }
    }
    json trends = json::array();
    for (const auto& k : kParams) {
      const auto values = pr.at("vary_" + k).get<std::vector<double>>();
      std::vector<double> sorted = values;
      std::sort(sorted.begin(), sorted.end());
      sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
      auto member = [&](const json& cj, double value) {
        const json& p = cj.at("params");
        const Combo c = combo_of(cj);
        for (const auto& other : kParams) {
          if (other == k) {
            if (!same(c.get(other), value)) return false;
          } else if (!same(c.get(other), base.get(other))) {
            return false;
          }
        }
        return on_trend_grid(p);
      };
      auto fractions = [&](const std::string& engine, const char* where, const char* field) {
        json f = json::array();
        std::vector<double> fv;
        for (double v : sorted) {
          int n = 0, prec = 0;
          for (const auto& r : records) {
            if (engine_label(r) != engine || !member(r.at("case"), v)) continue;
            ++n;
            prec += r.at(where).value(field, std::string()) == "rolling_precession";
          }
          const double x = n ? static_cast<double>(prec) / n : kNaN;
          f.push_back(number(x));
          fv.push_back(x);
        }
        return std::make_pair(f, direction(fv));
      };
      json sources = json::array();
      for (const auto& e : engines) {
        const auto [f, dir] = fractions(e, "measured", "outcome");
        sources.push_back(json{{"source", e}, {"precession_fraction", f}, {"direction", dir}});
      }
      if (!yard_engine.empty()) {
        const auto [f, dir] = fractions(yard_engine, "reference", "outcome_reference_integrator");
        sources.push_back(json{
            {"source", "reference integrator"}, {"precession_fraction", f}, {"direction", dir}});
        const auto [g, gdir] = fractions(yard_engine, "reference", "outcome_impact_map");
        sources.push_back(json{
            {"source", "impact map (rigid)"}, {"precession_fraction", g}, {"direction", gdir}});
      }
      trends.push_back(json{{"parameter", k},
                            {"values", sorted},
                            {"sources", sources},
                            {"grid_states", tu.size() * tv.size()}});
    }
    // Outcome maps at the base parameters.
    const auto mu0 = pr.at("map_u0").get<std::vector<double>>();
    const auto mv0 = pr.at("map_v0").get<std::vector<double>>();
    json maps = json::array();
    for (const auto& e : engines) {
      json cells = json::array();
      int agree = 0, n = 0, agree_map = 0;
      for (const auto& r : records) {
        const auto& p = r.at("case").at("params");
        if (engine_label(r) != e || p.at("orbit").get<bool>()) continue;
        const Combo c = combo_of(r.at("case"));
        if (!(same(c.mu, base.mu) && same(c.eta, base.eta) && same(c.wr, base.wr) &&
              same(c.xi, base.xi)))
          continue;
        const double u = p.at("u0").get<double>(), v = p.at("v0").get<double>();
        if (std::none_of(mu0.begin(), mu0.end(), [&](double x) { return same(x, u); }) ||
            std::none_of(mv0.begin(), mv0.end(), [&](double x) { return same(x, v); }))
          continue;
        ++n;
        agree += r.at("errors").value("outcome_agrees_with_reference", false);
        agree_map += r.at("errors").value("reference_agrees_with_impact_map", false);
        cells.push_back(json{
            {"u0", u},
            {"v0", v},
            {"engine", r.at("measured").value("outcome", std::string())},
            {"reference", r.at("reference").value("outcome_reference_integrator", std::string())},
            {"impact_map", r.at("reference").value("outcome_impact_map", std::string())}});
      }
      maps.push_back(json{{"engine", e},
                          {"cells", cells},
                          {"states", n},
                          {"agree_with_reference", agree},
                          {"reference_agrees_with_impact_map", agree_map}});
    }
    // The dense trend: fraction of the dense grid's starts ending in rolling, against eta, for
    // each xi of dense_xi (mu and omegaB/omega at the base), and the median number of impacts
    // before contact (rigid map: impacts until u+ < u_min; reference integrator: contacts of the
    // starts that end in rolling).
    const auto de = pr.at("dense_eta").get<std::vector<double>>();
    const auto dx = pr.at("dense_xi").get<std::vector<double>>();
    const auto du = pr.at("dense_u0").get<std::vector<double>>();
    const auto dv = pr.at("dense_v0").get<std::vector<double>>();
    std::vector<double> etas = de;
    std::sort(etas.begin(), etas.end());
    etas.erase(std::unique(etas.begin(), etas.end()), etas.end());
    json dense = json::array();
    for (double xi : dx) {
      auto on_dense = [&](const json& cj, double eta) {
        const json& p = cj.at("params");
        if (p.at("orbit").get<bool>()) return false;
        const Combo c = combo_of(cj);
        return same(c.mu, base.mu) && same(c.wr, base.wr) && same(c.xi, xi) && same(c.eta, eta) &&
               contains(du, p.at("u0").get<double>()) && contains(dv, p.at("v0").get<double>());
      };
      auto source = [&](const std::string& engine, const char* where, const char* field,
                        const std::string& label) {
        json f = json::array(), n_json = json::array();
        std::vector<double> fv;
        for (double eta : etas) {
          int n = 0, prec = 0;
          for (const auto& r : records) {
            if (engine_label(r) != engine || !on_dense(r.at("case"), eta)) continue;
            if (!r.at(where).contains(field)) continue;
            ++n;
            prec += r.at(where).value(field, std::string()) == "rolling_precession";
          }
          const double x = n ? static_cast<double>(prec) / n : kNaN;
          f.push_back(number(x));
          n_json.push_back(n);
          fv.push_back(x);
        }
        return json{{"source", label},
                    {"precession_fraction", f},
                    {"starts", n_json},
                    {"direction", direction(fv)}};
      };
      json sources = json::array();
      for (const auto& e : engines) sources.push_back(source(e, "measured", "outcome", e));
      json impacts_map = json::array(), contacts_ref = json::array();
      if (!yard_engine.empty()) {
        sources.push_back(source(yard_engine, "reference", "outcome_reference_integrator",
                                 "reference integrator"));
        sources.push_back(
            source(yard_engine, "reference", "outcome_impact_map", "impact map (rigid)"));
        if (xi == 0.0) {
          sources.push_back(source(yard_engine, "reference", "outcome_closed_form_xi0",
                                   "closed form (xi = 0, rigid)"));
        }
        for (double eta : etas) {
          std::vector<double> im, cr;
          for (const auto& r : records) {
            if (engine_label(r) != yard_engine || !on_dense(r.at("case"), eta)) continue;
            const auto& ref = r.at("reference");
            if (ref.value("impact_map_handed_over", false))
              im.push_back(number_at(ref, "impacts_impact_map"));
            if (ref.value("outcome_reference_integrator", std::string()) == "rolling_precession")
              cr.push_back(number_at(ref, "contacts_reference_integrator"));
          }
          impacts_map.push_back(number(median(im)));
          contacts_ref.push_back(number(median(cr)));
        }
      }
      if (etas.empty()) continue;
      dense.push_back(json{{"xi", xi},
                           {"mu", base.mu},
                           {"omegaB_over_omega", base.wr},
                           {"eta", etas},
                           {"grid_states", du.size() * dv.size()},
                           {"sources", sources},
                           {"median_impacts_to_contact_impact_map", impacts_map},
                           {"median_contacts_to_rolling_reference_integrator", contacts_ref}});
    }
    // The same dense grid at xi = 0 in closed form (impact_map.hpp undamped_evolution: rolling
    // iff omega_bar > 1 and v0 + mu (1 + X) u0 / (1 - X) > 1 / omega_bar), with the impacts
    // before contact (undamped_impacts_to_contact at the impact map's u_min), without runs.
    json closed = json::object();
    double omega_bar = kNaN;
    for (const auto& r : records) {
      if (same(combo_of(r.at("case")).wr, base.wr)) {
        omega_bar = number_at(r.at("reference"), "omega_bar");
        break;
      }
    }
    if (!etas.empty() && std::isfinite(omega_bar)) {
      json f = json::array(), im = json::array();
      std::vector<double> fv;
      for (double eta : etas) {
        int n = 0, prec = 0;
        std::vector<double> impacts;
        for (double u : du) {
          for (double v : dv) {
            ++n;
            prec += undamped_evolution(base.mu, eta, omega_bar, u, v).outcome ==
                    Outcome::rolling_precession;
            impacts.push_back(
                static_cast<double>(undamped_impacts_to_contact(eta, u, SequenceOptions{}.u_min)));
          }
        }
        fv.push_back(static_cast<double>(prec) / n);
        f.push_back(fv.back());
        im.push_back(median(impacts));
      }
      closed = json{{"xi", 0.0},
                    {"mu", base.mu},
                    {"omega_bar", omega_bar},
                    {"eta", etas},
                    {"grid_states", du.size() * dv.size()},
                    {"precession_fraction", f},
                    {"direction", direction(fv)},
                    {"median_impacts_to_contact", im}};
    }
    return json{{"trends", trends},
                {"maps", maps},
                {"dense_trends", dense},
                {"dense_closed_form_xi0", closed}};
  }

  void report(ReportBuilder& out, const json& doc,
              const std::vector<json>& records) const override {
    const auto& pr = doc.at("params");
    const Combo base{pr.at("mu").get<double>(), pr.at("eta").get<double>(),
                     pr.at("omegaB_over_omega").get<double>(), pr.at("xi").get<double>()};
    const double rr = doc.at("scene_params").at("radius_ratio").get<double>();
    // Orbits, Fig 6: one figure per varied parameter, one panel per value; in each panel every
    // engine's orbit (its colour, a dash per mapping/bore) over its yardstick's orbit from the
    // same start, inside the contact circle: the reference integrator's (black) for compliant
    // engines and the exact one, the rigid impact map's (dark grey, dashed) for rigid engines.
    std::string circle;
    for (int i = 0; i <= 200; ++i) {
      const double t = 2.0 * std::numbers::pi * i / 200.0;
      circle += data_row({std::cos(t), std::sin(t)});
    }
    for (const auto& k : kParams) {
      const auto values = pr.at("vary_" + k).get<std::vector<double>>();
      Plot p;
      p.name = "evolution_orbits_" + k;
      p.columns =
          static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(values.size(), 3)));
      p.width = 400 * p.columns;
      p.height = 560 * ((static_cast<int>(values.size()) + p.columns - 1) / p.columns);
      p.key = "outside below maxrows 4";
      p.caption = "Fig 6, varying " + k +
                  ": orbits in the bore (x, y in units of R - r; grey circle: contact radius). "
                  "In each panel each engine's orbit from the same start over its yardstick's "
                  "(one colour per engine, a dash per mapping/bore; the legend names each "
                  "yardstick): compliant engines over the reference integrator's orbit at the "
                  "same kappa (black), rigid engines over the rigid impact map's (dark grey, "
                  "dashed: the impacts of eqs 7-10 with their closed-form flights, then the "
                  "continuous contact of Section 4 on the wall). Fig 6's base: mu = " +
                  fmt_g(base.mu) + ", eta = " + fmt_g(base.eta) +
                  ", omegaB/omega = " + fmt_g(base.wr) + ", xi = " + fmt_g(base.xi) +
                  ", r/(R - r) = " + fmt_g(rr) + "; start (u0, v0) = (" +
                  fmt_g(pr.at("orbit_u0").get<double>()) + ", " +
                  fmt_g(pr.at("orbit_v0").get<double>()) + ").";
      p.data = {{"circle", circle}};
      p.script = "set size ratio -1\n";
      bool any = false;
      for (double value : values) {
        PlotPanel panel;
        panel.title = k + " = " + fmt_g(value);
        panel.xlabel = "x (R - r)";
        panel.ylabel = "y (R - r)";
        panel.series.push_back(
            {"circle", 1, 2, "contact radius", "", "rgb 'gray60'", "l lw 1", {"contact radius"}});
        std::vector<const json*> here;
        for (const auto& r : records) {
          const auto& prm = r.at("case").at("params");
          if (!prm.at("orbit").get<bool>()) continue;
          const Combo c = combo_of(r.at("case"));
          bool in = same(c.get(k), value);
          for (const auto& o : kParams) {
            if (o != k && !same(c.get(o), base.get(o))) in = false;
          }
          if (in) here.push_back(&r);
        }
        auto rows_of = [&](const json& sr, const char* fx, const char* fy) {
          std::string rows;
          if (!sr.contains(fx) || !sr.contains(fy)) return rows;
          for (std::size_t i = 0; i < sr.at(fx).size() && i < sr.at(fy).size(); ++i) {
            const auto& x = sr.at(fx)[i];
            const auto& y = sr.at(fy)[i];
            rows += data_row(
                {x.is_number() ? x.get<double>() : kNaN, y.is_number() ? y.get<double>() : kNaN});
          }
          return rows;
        };
        // A fresh datablock name ("o" then a number; appended: GCC 12 warns, -Wrestrict, on the
        // literal + string form here).
        auto next_block = [&p] {
          std::string b = "o";
          b.append(std::to_string(p.data.size()));
          return b;
        };
        auto over_map = [](const json& r) {
          return record_yardstick(r) == Yardstick::rigid_closed_forms;
        };
        // The yardsticks first (each once: every record carries the same from this start), so
        // that the engines are drawn over them.
        bool integrator_done = false, map_done = false;
        for (const json* r : here) {
          bool& done = over_map(*r) ? map_done : integrator_done;
          if (done) continue;
          done = true;
          const std::string name = next_block();
          const bool map = over_map(*r);
          const std::string what = map ? "rigid impact map" : "reference integrator";
          const auto& sr = r->at("series");
          p.data.push_back({name, map ? rows_of(sr, "x_impact_map", "y_impact_map")
                                      : rows_of(sr, "x_reference", "y_reference")});
          panel.series.push_back(
              {name,
               1,
               2,
               what + (map ? " (rigid engines): " : " (compliant engines): ") +
                   r->at("reference")
                       .value(map ? "outcome_impact_map" : "outcome_reference_integrator",
                              std::string()),
               "",
               map ? "rgb '#505050'" : "rgb 'black'",
               map ? "l lw 2.5 dt 2" : "l lw 2.5",
               {what + " " + panel.title}});
        }
        for (const json* rp : here) {
          const json& r = *rp;
          const std::string name = next_block();
          p.data.push_back({name, rows_of(r.at("series"), "x", "y")});
          const auto& st = r.at("case").at("settings");
          const bool is_ref = record_yardstick(r) == Yardstick::self;
          const int pt = setting_point_type(st.at("mapping").get<std::string>(),
                                            st.at("bore").get<std::string>());
          const int dash = is_ref || pt == 7 ? 1 : pt == 9 ? 2 : pt == 5 ? 3 : 4;
          panel.series.push_back({name,
                                  1,
                                  2,
                                  engine_label(r) +
                                      (is_ref ? std::string() : " " + setting_label(r)) + ": " +
                                      r.at("measured").value("outcome", std::string()),
                                  engine_label(r),
                                  "",
                                  "l lw 1 dt " + std::to_string(dash),
                                  {sweep_of(r, {})}});
          any = true;
        }
        p.panels.push_back(std::move(panel));
      }
      if (any) out.plot(p);
    }

    // Outcome maps.
    const auto& maps = doc.at("summary").at("maps");
    if (!maps.empty()) {
      const std::vector<std::string> outcomes = {"rolling_precession", "loss_of_contact",
                                                 "grazing_orbit",      "persistent_impacts",
                                                 "undecided",          "unhealthy"};
      const std::vector<std::string> colours = {"#1b9e77", "#d95f02", "#7570b3",
                                                "#e7298a", "#999999", "#000000"};
      const std::size_t panels = maps.size() + 2;
      const std::size_t cols = std::min<std::size_t>(panels, 4),
                        rows_n = (panels + cols - 1) / cols;
      // Cells on an index grid (one column per v0, one row per u0), labelled with the values.
      auto sorted_unique = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
        return v;
      };
      const auto vs = sorted_unique(pr.at("map_v0").get<std::vector<double>>());
      const auto us = sorted_unique(pr.at("map_u0").get<std::vector<double>>());
      auto index_of = [](const std::vector<double>& axis, double x) {
        for (std::size_t i = 0; i < axis.size(); ++i) {
          if (same(axis[i], x)) return static_cast<double>(i);
        }
        return kNaN;
      };
      auto tics = [](const std::vector<double>& axis) {
        std::string t = "(";
        for (std::size_t i = 0; i < axis.size(); ++i) {
          t += (i ? ", " : "") + gp_quote(fmt_g(axis[i], 3)) + " " + std::to_string(i);
        }
        return t + ")";
      };
      Plot p;
      p.name = "evolution_outcome_map";
      p.columns = static_cast<int>(cols);
      p.width = static_cast<int>(330 * cols);
      p.height = static_cast<int>(400 * rows_n);
      p.key = "outside below maxrows 3";
      p.caption =
          "Outcome over initial impact states (u0, v0) at Fig 6's base parameters: the rigid "
          "impact map, the reference integrator at kappa = " +
          fmt_g(records.empty() ? kNaN : number_at(records.front().at("reference"), "kappa")) +
          ", and each engine (one panel each; the colour of a cell is its outcome); a cross "
          "marks an engine cell that disagrees with the reference integrator.";
      // Cells on an index grid, the ranges the grid's cells.
      p.script = "set xtics " + tics(vs) + "\nset ytics " + tics(us) +
                 "\nset xrange [-0.6:" + fmt_g(static_cast<double>(vs.size()) - 0.4) +
                 "]\nset yrange [-0.6:" + fmt_g(static_cast<double>(us.size()) - 0.4) +
                 "]\nset style fill solid 1.0 noborder\nunset grid\n";
      auto panel = [&](const std::string& title, const std::string& field, const json& cells,
                       bool crosses) {
        PlotPanel q;
        q.title = title;
        q.xlabel = "v0 (r |omega|)";
        q.ylabel = "u0 (r |omega|)";
        for (std::size_t o = 0; o < outcomes.size(); ++o) {
          std::string rows;
          for (const auto& cell : cells) {
            if (cell.at(field) == outcomes[o]) {
              rows += data_row({index_of(vs, cell.at("v0").get<double>()),
                                index_of(us, cell.at("u0").get<double>()), 0.45, 0.45});
            }
          }
          const std::string name = std::string("m") + std::to_string(p.data.size());
          p.data.push_back({name, rows});
          // Boxes, one per start of this source's grid (never a line).
          q.series.push_back({name,
                              1,
                              2,
                              outcomes[o],
                              "",
                              "rgb '" + colours[o] + "'",
                              "boxxyerror",
                              {"outcome map " + title},
                              {3, 4}});
        }
        if (crosses) {
          std::string rows;
          for (const auto& cell : cells) {
            if (cell.at("engine") != cell.at("reference")) {
              rows += data_row({index_of(vs, cell.at("v0").get<double>()),
                                index_of(us, cell.at("u0").get<double>())});
            }
          }
          const std::string name = std::string("m") + std::to_string(p.data.size());
          p.data.push_back({name, rows});
          q.series.push_back({name,
                              1,
                              2,
                              "disagrees with the reference integrator",
                              "",
                              "rgb 'black'",
                              "p pt 2 ps 2.5 lw 2",
                              {"outcome map " + title}});
        }
        p.panels.push_back(std::move(q));
      };
      panel("impact map (rigid)", "impact_map", maps.front().at("cells"), false);
      panel("reference integrator", "reference", maps.front().at("cells"), false);
      for (const auto& m : maps)
        panel(m.at("engine").get<std::string>(), "engine", m.at("cells"), true);
      out.plot(p);
      std::string legend = "Colours: ";
      for (std::size_t o = 0; o < outcomes.size(); ++o)
        legend += (o ? ", " : "") + outcomes[o] + " " + colours[o];
      out.text(legend + ".");
      std::vector<std::vector<std::string>> t;
      for (const auto& m : maps) {
        t.push_back({m.at("engine").get<std::string>(),
                     std::to_string(m.at("agree_with_reference").get<int>()) + "/" +
                         std::to_string(m.at("states").get<int>()),
                     std::to_string(m.at("reference_agrees_with_impact_map").get<int>()) + "/" +
                         std::to_string(m.at("states").get<int>())});
      }
      out.table({"engine", "outcome agrees with reference integrator",
                 "reference integrator agrees with rigid impact map"},
                t);
    }

    // Trends.
    Plot tp;
    tp.name = "evolution_trends";
    tp.width = 1000;
    tp.height = 820;
    tp.key = "outside below maxrows 3";
    tp.caption =
        "The paper's trends one at a time: fraction of the trend grid's initial states that end in "
        "rolling precession, against each parameter (the others at Fig 6's base). One colour per "
        "engine; black: the reference integrator, grey: the rigid impact map.";
    tp.script = "set yrange [-0.05:1.05]\n";
    std::vector<std::vector<std::string>> t;
    for (const auto& tr : doc.at("summary").at("trends")) {
      const std::string k = tr.at("parameter").get<std::string>();
      PlotPanel q;
      q.title = "vary " + k;
      q.xlabel = (k == "omegaB_over_omega" ? std::string("omegaB / |omega|") : k) + " (1)";
      q.ylabel = "precession fraction (1)";
      // The yardsticks first, so that the engines are drawn over them.
      std::vector<json> sources;
      for (const auto& s : tr.at("sources")) {
        const std::string src = s.at("source").get<std::string>();
        if (src == "reference integrator" || src == "impact map (rigid)") sources.push_back(s);
      }
      for (const auto& s : tr.at("sources")) {
        const std::string src = s.at("source").get<std::string>();
        if (src != "reference integrator" && src != "impact map (rigid)") sources.push_back(s);
      }
      for (const auto& s : sources) {
        std::string rows;
        for (std::size_t i = 0; i < tr.at("values").size(); ++i) {
          const auto& f = s.at("precession_fraction")[i];
          rows +=
              data_row({tr.at("values")[i].get<double>(), f.is_number() ? f.get<double>() : kNaN});
        }
        const std::string name = std::string("t") + std::to_string(tp.data.size());
        tp.data.push_back({name, rows});
        const std::string src = s.at("source").get<std::string>();
        const bool integrator = src == "reference integrator", map = src == "impact map (rigid)";
        q.series.push_back({name,
                            1,
                            2,
                            src,
                            integrator || map ? std::string() : src,
                            integrator ? "rgb 'black'"
                            : map      ? "rgb 'gray50'"
                                       : "",
                            integrator || map ? "lp pt 6 ps 1.2 lw 2" : "lp pt 7 ps 0.8",
                            {"trend " + k + " " + src}});
        std::string fr;
        for (const auto& f : s.at("precession_fraction"))
          fr += (fr.empty() ? "" : ", ") + fmt_g(f.is_number() ? f.get<double>() : kNaN, 3);
        t.push_back({k, src, fr, s.at("direction").get<std::string>()});
      }
      tp.panels.push_back(std::move(q));
    }
    out.plot(tp);
    out.table({"parameter", "source", "precession fraction over the values", "trend"}, t);

    // The dense trend against eta (extended suite).
    const auto& summary = doc.at("summary");
    if (summary.contains("dense_trends") && !summary.at("dense_trends").empty()) {
      std::vector<std::vector<std::string>> dt;
      for (const auto& d : summary.at("dense_trends")) {
        std::string etas;
        for (const auto& e : d.at("eta"))
          etas += (etas.empty() ? "" : ", ") + fmt_g(e.get<double>());
        auto list = [](const json& a) {
          std::string x;
          for (const auto& f : a)
            x += (x.empty() ? "" : ", ") + fmt_g(f.is_number() ? f.get<double>() : kNaN, 3);
          return x;
        };
        for (const auto& src : d.at("sources")) {
          dt.push_back({fmt_g(d.at("xi").get<double>()), etas, src.at("source").get<std::string>(),
                        list(src.at("precession_fraction")),
                        src.at("direction").get<std::string>()});
        }
        dt.push_back({fmt_g(d.at("xi").get<double>()), etas,
                      "median impacts to contact (rigid map)",
                      list(d.at("median_impacts_to_contact_impact_map")), ""});
        dt.push_back({fmt_g(d.at("xi").get<double>()), etas,
                      "median contacts to rolling (reference integrator)",
                      list(d.at("median_contacts_to_rolling_reference_integrator")), ""});
      }
      out.text(
          "Dense start grid (" +
          std::to_string(summary.at("dense_trends").front().at("grid_states").get<int>()) +
          " starts (u0, v0) per eta and xi, mu and omegaB/omega at Fig 6's base): the fraction "
          "of starts that end in rolling precession against the contact damping eta.");
      const auto& cf = summary.value("dense_closed_form_xi0", json::object());
      if (cf.contains("precession_fraction")) {
        std::string etas, fr, im;
        for (const auto& e : cf.at("eta"))
          etas += (etas.empty() ? "" : ", ") + fmt_g(e.get<double>());
        for (const auto& x : cf.at("precession_fraction"))
          fr += (fr.empty() ? "" : ", ") + fmt_g(x.get<double>(), 3);
        for (const auto& x : cf.at("median_impacts_to_contact"))
          im += (im.empty() ? "" : ", ") + fmt_g(x.get<double>(), 5);
        dt.push_back(
            {"0", etas, "closed form (rigid, no run)", fr, cf.at("direction").get<std::string>()});
        dt.push_back({"0", etas, "median impacts to contact (closed form)", im, ""});
      }
      out.table({"xi", "eta", "source", "precession fraction over eta", "trend"}, dt);
    }
  }
};

}  // namespace

std::unique_ptr<Experiment> make_evolution_experiment() {
  return std::make_unique<Evolution>();
}

}  // namespace whirlbench::harness
