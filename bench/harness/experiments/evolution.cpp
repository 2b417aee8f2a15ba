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
#include <set>
#include <tuple>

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

Combo combo_of(const json& params) {
  return {params.at("mu").get<double>(), params.at("eta").get<double>(),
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
    for (const auto& [cb, u0, v0, orbit] : starts) {
      require_positive("evolution u0", u0);
      for (const auto& e : engines) {
        Case c;
        c.experiment = name();
        c.engine = e;
        // omega_bar = r |omega| / ((R - r) omegaB) = (r / (R - r)) / (omegaB / |omega|).
        c.scene = make_scene(sp, cb.mu, cb.eta, cb.xi, radius_ratio / cb.wr);
        c.settings = make_settings(sp, c.scene, pr.at("h_over_T").get<double>(),
                                   pr.at("mapping").get<std::string>(),
                                   pr.at("bore").get<std::string>(), e.variant);
        c.params = json{{"mu", cb.mu},
                        {"eta", cb.eta},
                        {"omegaB_over_omega", cb.wr},
                        {"xi", cb.xi},
                        {"u0", u0},
                        {"v0", v0},
                        {"orbit", orbit},
                        {"tau_max", pr.at("tau_max")},
                        {"hold", pr.at("hold")},
                        {"orbit_sample_tau", pr.at("orbit_sample_tau")}};
        c.label = "mu=" + fmt_g(cb.mu) + " eta=" + fmt_g(cb.eta) + " wB/w=" + fmt_g(cb.wr) +
                  " xi=" + fmt_g(cb.xi) + " u0=" + fmt_g(u0) + " v0=" + fmt_g(v0) +
                  (orbit ? " orbit" : "");
        out.push_back(std::move(c));
      }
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
      s.initial = engines::state_arriving_at_wall(s, u0, v0, 2.5 * h);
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
      r.settings_used = settings_used_json(run.settings_used);
      r.health = run.health.ok() ? healthy_json() : health_json(run.health);
      const Outcome out = run.health.ok() ? run.outcome : Outcome::unhealthy;
      const double tau_end = run.time_end * wB;
      const std::size_t contacts = run.contacts.size();

      IntegratorOptions o;
      o.tau_max = tau_max;
      o.rolling_hold = hold;
      o.trajectory_interval = orbit ? dtau : 0.0;
      const ModelResult ref = simulate(p, z0, o);
      SequenceOptions so;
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
      r.errors = json{{"primary", eo == ro ? 0.0 : 1.0},
                      {"outcome_agrees_with_reference", eo == ro},
                      {"outcome_agrees_with_impact_map", eo == mo},
                      {"reference_agrees_with_impact_map", ro == mo}};
      r.checks.push_back({"outcome_vs_reference", eo == ro ? 0.0 : 1.0, 0.0, "1",
                          tolerances().front().reason, decided});
      if (orbit) {
        json rx = json::array(), ry = json::array();
        for (const auto& t : ref.trajectory) {
          rx.push_back(t.state.x);
          ry.push_back(t.state.y);
        }
        r.series = json{{"x", ox}, {"y", oy}, {"x_reference", rx}, {"y_reference", ry}};
      }
      r.finalise();
      return r;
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
    const std::string yard_engine =
        std::find(engines.begin(), engines.end(), "reference") != engines.end()
            ? "reference"
            : (engines.empty() ? "" : engines.front());
    json trends = json::array();
    for (const auto& k : kParams) {
      const auto values = pr.at("vary_" + k).get<std::vector<double>>();
      std::vector<double> sorted = values;
      std::sort(sorted.begin(), sorted.end());
      sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
      auto member = [&](const json& p, double value) {
        const Combo c = combo_of(p);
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
            if (engine_label(r) != engine || !member(r.at("case").at("params"), v)) continue;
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
        const Combo c = combo_of(p);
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
      auto on_dense = [&](const json& p, double eta) {
        if (p.at("orbit").get<bool>()) return false;
        const Combo c = combo_of(p);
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
            if (engine_label(r) != engine || !on_dense(r.at("case").at("params"), eta)) continue;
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
            if (engine_label(r) != yard_engine || !on_dense(r.at("case").at("params"), eta))
              continue;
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
      if (same(combo_of(r.at("case").at("params")).wr, base.wr)) {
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
    // Orbits, Fig 6 style: one figure per source, four panels (one per varied parameter).
    std::vector<std::string> sources;
    for (const auto& r : records) {
      const auto e = engine_label(r);
      if (std::find(sources.begin(), sources.end(), e) == sources.end()) sources.push_back(e);
    }
    std::vector<std::string> figures = {"reference integrator"};
    figures.insert(figures.end(), sources.begin(), sources.end());
    for (std::size_t f = 0; f < figures.size(); ++f) {
      const std::string& src = figures[f];
      const bool yard = f == 0;
      Plot p;
      p.name = "evolution_orbits_" + std::to_string(f);
      p.width = 900;
      p.height = 860;
      p.caption = "Orbits in the bore (x, y in units of R - r; circle: contact radius), " + src +
                  ". Panels vary one parameter of Fig 6's base (mu = " + fmt_g(base.mu) +
                  ", eta = " + fmt_g(base.eta) + ", omegaB/omega = " + fmt_g(base.wr) +
                  ", xi = " + fmt_g(base.xi) + ", r/(R - r) = " + fmt_g(rr) +
                  "), from (u0, v0) = (" + fmt_g(pr.at("orbit_u0").get<double>()) + ", " +
                  fmt_g(pr.at("orbit_v0").get<double>()) + ").";
      std::string script =
          "set multiplot layout 2,2\nset size ratio -1\nset xrange [-1.25:1.25]\n"
          "set yrange [-1.25:1.25]\nset parametric\nset trange [0:2*pi]\nset key bottom right font "
          "',8'\n";
      int blk = 0;
      bool any = false;
      for (const auto& k : kParams) {
        std::string cmd = "set title " + gp_quote("Fig 6: vary " + k) +
                          "\nplot cos(t), sin(t) w l lc rgb 'gray50' notitle";
        for (const auto& r : records) {
          const auto& prm = r.at("case").at("params");
          if (!prm.at("orbit").get<bool>()) continue;
          if (!yard && engine_label(r) != src) continue;
          if (yard && engine_label(r) != sources.front()) continue;
          const Combo c = combo_of(prm);
          bool on_line = true;
          for (const auto& o : kParams) {
            if (o != k && !same(c.get(o), base.get(o))) on_line = false;
          }
          if (!on_line) continue;
          const auto& s = r.at("series");
          const char* fx = yard ? "x_reference" : "x";
          const char* fy = yard ? "y_reference" : "y";
          if (!s.contains(fx)) continue;
          std::string rows;
          for (std::size_t i = 0; i < s.at(fx).size() && i < s.at(fy).size(); ++i) {
            rows += data_row({s.at(fx)[i].get<double>(), s.at(fy)[i].get<double>()});
          }
          const std::string name = std::string("o") + std::to_string(blk++);
          p.data.push_back({name, rows});
          const std::string outcome =
              yard ? r.at("reference").value("outcome_reference_integrator", std::string())
                   : r.at("measured").value("outcome", std::string());
          cmd += ", $" + name + " u 1:2 w l lw 1 t " +
                 gp_quote(k + "=" + fmt_g(c.get(k)) + ": " + outcome);
          any = true;
        }
        script += cmd + "\n";
      }
      script += "unset multiplot\n";
      p.script = script;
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
      p.width = static_cast<int>(300 * cols);
      p.height = static_cast<int>(300 * rows_n + 60);
      p.caption =
          "Outcome over initial impact states (u0, v0) at Fig 6's base parameters: the rigid "
          "impact map, the reference integrator at kappa = " +
          fmt_g(records.empty() ? kNaN : number_at(records.front().at("reference"), "kappa")) +
          ", and each engine; a cross marks an engine cell that disagrees with the reference "
          "integrator.";
      std::string script = "set multiplot layout " + std::to_string(rows_n) + "," +
                           std::to_string(cols) + "\nset xlabel 'v0'\nset ylabel 'u0'\n" +
                           "set xtics " + tics(vs) + "\nset ytics " + tics(us) + "\n" +
                           "set xrange [-0.6:" + fmt_g(static_cast<double>(vs.size()) - 0.4) +
                           "]\nset yrange [-0.6:" + fmt_g(static_cast<double>(us.size()) - 0.4) +
                           "]\nset style fill solid 1.0 noborder\n" + "set key off\n";
      bool first_panel = true;
      auto panel = [&](const std::string& title, const std::string& field, const json& cells,
                       bool crosses) {
        std::string cmd = "set title " + gp_quote(title) + "\n";
        if (first_panel) cmd += "set key below font ',8' maxrows 3\n";
        cmd += "plot ";
        bool first = true;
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
          cmd += std::string(first ? "" : ", ") + "$" + name + " w boxxyerror lc rgb '" +
                 colours[o] + "' t " + (first_panel ? gp_quote(outcomes[o]) : std::string("''"));
          first = false;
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
          cmd += ", $" + name + " w p pt 2 ps 2.5 lw 2 lc rgb 'black' notitle";
        }
        if (first_panel) cmd += "\nset key off";
        first_panel = false;
        script += cmd + "\n";
      };
      panel("impact map (rigid)", "impact_map", maps.front().at("cells"), false);
      panel("reference integrator", "reference", maps.front().at("cells"), false);
      for (const auto& m : maps)
        panel(m.at("engine").get<std::string>(), "engine", m.at("cells"), true);
      script += "unset multiplot\n";
      p.script = script;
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
    tp.width = 900;
    tp.height = 700;
    tp.caption =
        "The paper's trends one at a time: fraction of the trend grid's initial states that end in "
        "rolling precession, against each parameter (the others at Fig 6's base).";
    std::string script =
        "set multiplot layout 2,2\nset yrange [-0.05:1.05]\nset grid\nset key font ',8'\n";
    std::vector<std::vector<std::string>> t;
    for (const auto& tr : doc.at("summary").at("trends")) {
      const std::string k = tr.at("parameter").get<std::string>();
      std::string cmd = "set xlabel " + gp_quote(k) + "\nset ylabel 'precession fraction'\nplot ";
      bool first = true;
      for (const auto& s : tr.at("sources")) {
        std::string rows;
        for (std::size_t i = 0; i < tr.at("values").size(); ++i) {
          const auto& f = s.at("precession_fraction")[i];
          rows +=
              data_row({tr.at("values")[i].get<double>(), f.is_number() ? f.get<double>() : kNaN});
        }
        const std::string name = std::string("t") + std::to_string(tp.data.size());
        tp.data.push_back({name, rows});
        cmd += std::string(first ? "" : ", ") + "$" + name + " w lp t " +
               gp_quote(s.at("source").get<std::string>());
        first = false;
        std::string fr;
        for (const auto& f : s.at("precession_fraction"))
          fr += (fr.empty() ? "" : ", ") + fmt_g(f.is_number() ? f.get<double>() : kNaN, 3);
        t.push_back(
            {k, s.at("source").get<std::string>(), fr, s.at("direction").get<std::string>()});
      }
      script += cmd + "\n";
    }
    script += "unset multiplot\n";
    tp.script = script;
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
