// Experiment "convergence": error against the time step h for each engine and contact mapping,
// the observed order, and the work-precision curve (wall time per simulated second against
// error), so a user can pick the cheapest setting that meets a tolerance. Two measures:
//   impact: one oblique impact in reverse slip (u- = 0.5, v- = 0.5), the error of (u+, v+)
//           against the reference integrator at the same kappa, mean over onset phases;
//   precession: Omega_bar at tau = 1 from a sliding start in Fig 7's case (c), against the
//           reference integrator.
// The time per simulated second is measured on a steady rolling contact after a warm-up (it is
// written in "timing", never compared).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "harness/case_support.hpp"
#include "harness/experiment.hpp"
#include "harness/report_builder.hpp"
#include "harness/scenarios.hpp"
#include "harness/stats.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/precession.hpp"

namespace whirlbench::harness {
namespace {

// 0.5 %: the restitution experiment's target, used here to mark the cheapest setting that meets
// it; informational, since the grid deliberately reaches steps too coarse to meet it.
constexpr double kTarget = 0.005;

class Convergence final : public Experiment {
 public:
  std::string name() const override { return "convergence"; }
  std::string description() const override {
    return "Error against h for each engine and mapping (an oblique impact, and Omega_bar in a "
           "precession transient), the observed order, and work-precision (wall time per "
           "simulated second against error).";
  }
  std::vector<ParamSpec> parameters() const override {
    return {
        {"h_over_T", json::array({0.2, 0.1, 0.05, 0.02, 0.01, 0.005}), json::array({0.1, 0.02}),
         "1", "time steps / T"},
        {"mappings", json::array({"textbook", "matched"}), json::array({"textbook", "matched"}), "",
         "contact mappings"},
        {"measures", json::array({"impact", "precession"}), json::array({"impact", "precession"}),
         "", "what is measured"},
        {"mu", 0.2, 0.2, "1", "friction"},
        {"eta", 0.1, 0.1, "1", "contact damping"},
        {"xi", 0.1, 0.1, "1", "bending damping"},
        {"impact_u0", 0.5, 0.5, "1", "impact: u-"},
        {"impact_v0", 0.5, 0.5, "1", "impact: v- (reverse slip throughout)"},
        {"phases", 4, 2, "1", "impact: onset phases"},
        {"omega_bar", 2.5, 2.5, "1", "precession: scaled spin"},
        {"Omega_bar_0", 2.0, 2.0, "1", "precession: initial orbital rate (case c)"},
        {"precession_tau", 1.0, 1.0, "1/omegaB", "precession: when Omega_bar is compared"},
        {"timing_simulated_s", 0.2, 0.05, "s", "steady rolling run timed for work-precision"},
    };
  }
  std::vector<ToleranceSpec> tolerances() const override {
    return {{"error_vs_reference", kTarget, "1 (relative)",
             "0.5 % (the restitution target), marking the cheapest setting that meets it; "
             "informational: the grid reaches steps too coarse to meet it on purpose",
             false}};
  }

  std::vector<Case> cases(const json& pr, const json& sp,
                          const std::vector<EngineChoice>& engines) const override {
    const int phases = pr.at("phases").get<int>();
    if (phases < 1 || phases > 64) throw InvalidParameter("convergence.phases", phases, "[1, 64]");
    require_positive("convergence.timing_simulated_s", pr.at("timing_simulated_s").get<double>());
    std::vector<Case> out;
    const auto base = base_sweep(sp);
    for (const auto& measure : pr.at("measures").get<std::vector<std::string>>()) {
      if (measure != "impact" && measure != "precession") {
        throw InvalidParameter("convergence.measures", measure, "impact, precession");
      }
      // One setting for an engine exact between steps (no mapping) or a rigid one (handed
      // X(eta): no mapping either); every mapping for a compliant one; the exact bore only.
      for_each_setting(
          engines, base, pr.at("mappings").get<std::vector<std::string>>(), {"exact"},
          [&](const Setting& st) {
            // The setting in the label: none (exact), "rigid" or the mapping.
            const Yardstick y = yardstick(st.engine.capabilities);
            std::string setting;
            if (y == Yardstick::rigid_closed_forms) setting = " rigid";
            if (y == Yardstick::reference_integrator) setting = " " + st.mapping;
            const ScaledGroups g{pr.at("mu").get<double>(), pr.at("eta").get<double>(),
                                 pr.at("xi").get<double>(),
                                 measure == "impact" ? 2.0 : pr.at("omega_bar").get<double>()};
            for (double h : pr.at("h_over_T").get<std::vector<double>>()) {
              out.push_back(setting_case(name(), st, g, h,
                                         json{{"measure", measure},
                                              {"phases", phases},
                                              {"u0", pr.at("impact_u0")},
                                              {"v0", pr.at("impact_v0")},
                                              {"Omega_bar_0", pr.at("Omega_bar_0")},
                                              {"tau", pr.at("precession_tau")},
                                              {"timing_simulated_s", pr.at("timing_simulated_s")}},
                                         ""));
              out.back().label = measure + " h=" + step_label(out.back().h_over_T()) + setting;
            }
          });
    }
    return out;
  }

  CaseResult run(const Case& c, RunContext& ctx) const override {
    return guarded([&] {
      CaseResult r;
      const auto& pr = c.params;
      const ScaledParameters p = c.scene.scaled();
      const double wB = c.scene.bending_frequency;
      r.health = healthy_json();
      double err = kNaN;
      const bool rigid_engine = case_yardstick(ctx, c) == Yardstick::rigid_closed_forms;
      if (pr.at("measure") == "impact") {
        const double u0 = pr.at("u0").get<double>(), v0 = pr.at("v0").get<double>();
        const auto st = measure_case_impact(r, ctx, c, u0, v0, pr.at("phases").get<int>());
        std::vector<double> up, vp;
        for (const auto& obs : st.per_phase) {
          if (!obs.observed) continue;
          up.push_back(obs.contact.u_plus);
          vp.push_back(obs.contact.v_plus);
        }
        const std::string key =
            "convergence/impact/" + canonical(json{{"s", to_json(c.scene)}, {"u", u0}, {"v", v0}});
        if (!ctx.cache.count(key)) {
          const ContactEvent ref = engines::reference_impact(c.scene, u0, v0);
          ctx.cache[key] = json{{"u_plus", ref.u_plus}, {"v_plus", ref.v_plus}};
        }
        // A rigid engine's yardstick is the rigid impact law (eqs 7-10) itself.
        const auto law = apply_impact_law(c.scene.friction, c.scene.contact_damping, u0, v0);
        const double ur = rigid_engine ? law.u_plus : ctx.cache[key].at("u_plus").get<double>(),
                     vr = rigid_engine ? law.v_plus : ctx.cache[key].at("v_plus").get<double>();
        const double du = mean(up) - ur, dv = mean(vp) - vr;
        err = std::sqrt(du * du + dv * dv) / std::hypot(ur, vr);
        r.measured = json{{"u_plus", number(mean(up))}, {"v_plus", number(mean(vp))}};
        r.reference = json{{"u_plus_reference_integrator", ctx.cache[key].at("u_plus")},
                           {"v_plus_reference_integrator", ctx.cache[key].at("v_plus")},
                           {"u_plus_rigid_eqs7_10", law.u_plus},
                           {"v_plus_rigid_eqs7_10", law.v_plus}};
      } else {
        const double W0 = pr.at("Omega_bar_0").get<double>(), tau = pr.at("tau").get<double>();
        const ModelState z0 = state_in_contact(p, W0);
        Scene s = c.scene;
        s.initial = s.si_state(z0);
        // The step that brackets tau: Omega_bar interpolated linearly between its two samples.
        double prev_t = -1.0, prev_W = kNaN, W = kNaN;
        engines::RunOptions o;
        o.duration = 2.0 * tau / wB;
        o.stop_on_outcome = false;
        o.on_sample = [&](const engines::Sample& x) {
          const double t = x.time * wB, w = Omega_bar_of(s, x);
          if (std::isnan(W) && prev_t >= 0.0 && t >= tau)
            W = prev_W + (w - prev_W) * (tau - prev_t) / (t - prev_t);
          prev_t = t;
          prev_W = w;
        };
        o.stop_when = [&](const engines::Observer&) { return !std::isnan(W); };
        auto engine = make_engine(ctx, c);
        record_run(r, engines::run_engine(*engine, s, c.settings, o));
        IntegratorOptions io;
        FullModel m(p, z0, io);
        m.advance_to(tau);
        const double W_integrator = orbital_rate(m.state());
        // A rigid engine's yardstick: the corrected eqs 22-24 (continuous contact, rigid limit).
        const auto cf = precession_evolution(p.mu, p.xi, p.omega_bar, W0).Omega_bar_at(tau);
        const double Wr = rigid_engine ? (cf ? *cf : kNaN) : W_integrator;
        err = (W - Wr) / Wr;
        r.measured = json{{"Omega_bar", number(W)}};
        r.reference = json{{"Omega_bar_reference_integrator", W_integrator},
                           {"Omega_bar_closed_form", number(cf ? *cf : kNaN)}};
      }
      r.errors = json{{"primary", number(err)}, {"relative_vs_reference", number(err)}};
      r.checks.push_back(
          {"error_vs_reference", err, kTarget, "1", tolerances().front().reason, false});

      // Work: a steady rolling contact (it starts rolling), stepped through the interface and
      // the observer (engines::run_engine); the clock starts at the first sample, after reset.
      if (is_healthy(r.health) && r.not_observed.empty()) {
        Scene s = c.scene;
        s.initial = engines::state_in_contact_si(s, s.omega_bar());
        engines::RunOptions o;
        o.duration = pr.at("timing_simulated_s").get<double>();
        o.stop_on_outcome = false;
        std::chrono::steady_clock::time_point t0{};
        double first_time = 0.0;
        bool started = false;
        o.on_sample = [&](const engines::Sample& x) {
          if (started) return;
          started = true;
          first_time = x.time;
          t0 = std::chrono::steady_clock::now();
        };
        auto engine = make_engine(ctx, c);
        const auto run = engines::run_engine(*engine, s, c.settings, o);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double simulated = run.time_end - first_time;
        if (simulated > 0.0) r.timing["wall_s_per_simulated_s"] = wall / simulated;
        r.timing["timed_steps"] = run.steps;
      }
      return closed(std::move(r), ctx, c);
    });
  }

  json summarise(const json&, const std::vector<json>& records) const override {
    std::map<std::tuple<std::string, std::string, std::string>, std::vector<const json*>> groups;
    for (const auto& r : records) {
      groups[{engine_label(r),
              record_yardstick(r) == Yardstick::self ? std::string("exact integrator")
              : record_yardstick(r) == Yardstick::rigid_closed_forms
                  ? std::string("rigid")
                  : r.at("case").at("settings").at("mapping").get<std::string>(),
              r.at("case").at("params").at("measure").get<std::string>()}]
          .push_back(&r);
    }
    json rows = json::array();
    for (auto& [k, recs] : groups) {
      std::vector<double> hs, errs;
      double cheapest = kNaN;  // the largest h that meets the target
      for (const auto* r : recs) {
        const double h = case_h_over_T(r->at("case"));
        const double e = number_at(r->at("errors"), "relative_vs_reference");
        hs.push_back(h);
        errs.push_back(e);
        if (std::isfinite(e) && std::abs(e) <= kTarget && !(h <= cheapest)) cheapest = h;
      }
      json pts = json::array();
      for (std::size_t i = 0; i < hs.size(); ++i)
        pts.push_back(json{{"h_over_T", hs[i]}, {"error", number(errs[i])}});
      rows.push_back(json{{"engine", std::get<0>(k)},
                          {"mapping", std::get<1>(k)},
                          {"measure", std::get<2>(k)},
                          {"observed_order", number(loglog_slope(hs, errs))},
                          {"largest_h_meeting_target", number(cheapest)},
                          {"points", pts}});
    }
    return json{{"groups", rows}};
  }

  void report(ReportBuilder& out, const json& doc,
              const std::vector<json>& records) const override {
    for (const std::string measure : {"impact", "precession"}) {
      // One series per engine and mapping (its h sweep), points in order of h.
      struct Series {
        std::string engine, mapping;
        std::map<double, std::pair<double, double>> points;  // h -> (|error|, wall s per sim s)
        std::set<std::string> sweeps;
      };
      std::map<std::string, Series> series;
      for (const auto& r : records) {
        const auto& prm = r.at("case").at("params");
        if (prm.at("measure") != measure) continue;
        // The setting's name as the summary groups it: the exact integrator, a rigid engine, or
        // a compliant engine's mapping.
        const Yardstick y = record_yardstick(r);
        const std::string mapping =
            y == Yardstick::self ? std::string("exact integrator")
            : y == Yardstick::rigid_closed_forms
                ? std::string("rigid")
                : r.at("case").at("settings").at("mapping").get<std::string>();
        const std::string label =
            engine_label(r) + (y == Yardstick::self ? std::string() : std::string(" ") + mapping);
        auto& s = series[label];
        s.engine = engine_label(r);
        s.mapping = mapping;
        s.points[case_h_over_T(r.at("case"))] = {
            std::abs(number_at(r.at("errors"), "relative_vs_reference")),
            number_at(r.at("timing"), "wall_s_per_simulated_s")};
        s.sweeps.insert(sweep_of(r, {"h_over_T"}));
      }
      if (series.empty()) continue;
      auto order_of = [&](const Series& s) {
        for (const auto& g : doc.at("summary").at("groups")) {
          if (g.at("measure") == measure && g.at("engine") == s.engine &&
              g.at("mapping") == s.mapping)
            return number_at(g, "observed_order");
        }
        return kNaN;
      };
      Plot p;
      p.name = "convergence_" + measure;
      p.width = 900;
      p.caption = "Error against h/T (" + measure +
                  (measure == "impact" ? ": |(u+, v+) - reference| / |reference|"
                                       : ": |Omega_bar(tau = 1) / reference - 1|") +
                  ", log-log; one colour per engine, one marker and dash per mapping); dashed "
                  "red: the 0.5 % target.";
      Plot w;
      w.name = "work_precision_" + measure;
      w.width = 900;
      w.caption =
          "Work-precision (" + measure +
          "): wall time per simulated second of a steady rolling "
          "contact against the error, one point per h (smaller h: more work). Timings from this "
          "run's worker processes running concurrently: compare within one run only.";
      double hmin = kNaN, hmax = kNaN;
      int i = 0;
      for (const auto& [label, s] : series) {
        std::string rows, wrows;
        for (const auto& [h, ew] : s.points) {
          rows += data_row({h, ew.first});
          wrows += data_row({ew.first, ew.second});
          hmin = std::isnan(hmin) ? h : std::min(hmin, h);
          hmax = std::isnan(hmax) ? h : std::max(hmax, h);
        }
        const std::string g = std::string("g") + std::to_string(i), wb = "w" + std::to_string(i);
        ++i;
        p.data.push_back({g, rows});
        w.data.push_back({wb, wrows});
        const bool textbook = s.mapping == "textbook";
        const std::string style = "lp pt " +
                                  std::to_string(setting_point_type(s.mapping, "exact")) +
                                  " ps 0.9 dt " + (textbook ? "2" : "1");
        const std::vector<std::string> sw(s.sweeps.begin(), s.sweeps.end());
        p.series.push_back(
            {g, 1, 2, label + " (order " + fmt_g(order_of(s), 2) + ")", s.engine, "", style, sw});
        w.series.push_back({wb, 1, 2, label, s.engine, "", style, sw});
      }
      p.data.push_back({"target", data_row({hmin, kTarget}) + data_row({hmax, kTarget})});
      p.series.push_back({"target", 1, 2, "0.5 % target", "", "rgb 'red'", "l dt 2", {"target"}});
      p.xlabel = "h / T (1)";
      p.ylabel = "|relative error| (1)";
      p.script = "set logscale xy\nset format y '10^{%T}'\n";
      out.plot(p);
      w.xlabel = "|relative error| (1)";
      w.ylabel = "wall time per simulated time (s/s)";
      w.script = "set logscale xy\nset format x '10^{%T}'\nset arrow from " + fmt_g(kTarget) +
                 ", graph 0 to " + fmt_g(kTarget) + ", graph 1 nohead dt 2 lc rgb 'red'\n";
      out.plot(w);
    }
    std::vector<std::vector<std::string>> t;
    for (const auto& g : doc.at("summary").at("groups")) {
      const double hmax = number_at(g, "largest_h_meeting_target");
      t.push_back({g.at("engine").get<std::string>(), g.at("mapping").get<std::string>(),
                   g.at("measure").get<std::string>(), fmt_g(number_at(g, "observed_order"), 3),
                   std::isfinite(hmax) ? step_label(hmax) : "none in the grid"});
    }
    out.table({"engine", "mapping", "measure", "observed order in h", "largest h meeting 0.5 %"},
              t);
  }
};

}  // namespace

std::unique_ptr<Experiment> make_convergence_experiment() {
  return std::make_unique<Convergence>();
}

}  // namespace whirlbench::harness
