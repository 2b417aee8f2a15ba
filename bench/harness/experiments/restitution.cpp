// Experiment "restitution": normal impacts (mu = 0) on the bore wall. The measured coefficient
// of restitution, as the mean over several contact-onset phases within one step, against the
// reference integrator at the same kappa (the yardstick) and against X(eta) (eq 7, the rigid
// limit), over eta x h/T x contact mapping x bore x engine.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "harness/case_support.hpp"
#include "harness/experiment.hpp"
#include "harness/report_builder.hpp"
#include "harness/scenarios.hpp"
#include "harness/stats.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"

namespace whirlbench::harness {
namespace {

// 0.5 %: the acceptance level of the matched mapping at h <= T/50 (engine plugins' suite); it is
// applied to every setting so the summary shows which settings reach it.
constexpr double kRestitutionTolerance = 0.005;
// The largest usable step (extended suite): the largest h of the grid up to which every case of
// an engine and setting is healthy and within 10 % of the reference integrator's restitution,
// the level at which a restitution error changes the impact sequence visibly (a 10 % error in X
// moves the number of impacts before contact, ln(u_min/u0)/ln X, by about 10 %/|ln X|).
constexpr double kUsableError = 0.10;

class Restitution final : public Experiment {
 public:
  std::string name() const override { return "restitution"; }
  std::string description() const override {
    return "Normal impacts (mu = 0): restitution X as the mean over contact-onset phases within "
           "a step, against the reference integrator at the same kappa and against X(eta) "
           "(eq 7); grid eta x h/T x contact mapping x bore x engine.";
  }
  std::vector<ParamSpec> parameters() const override {
    return {
        {"eta", json::array({0.01, 0.05, 0.1, 0.2, 0.4, 0.6}), json::array({0.1, 0.4}), "1",
         "contact damping ratios"},
        {"h_over_T", json::array({0.1, 0.05, 0.02, 0.01}), json::array({0.05, 0.02}), "1",
         "time steps as fractions of T = pi sqrt(M/K) (extended: above T/5 up to T, for the "
         "largest usable step)",
         json::array({0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0})},
        {"mappings", json::array({"textbook", "matched"}), json::array({"textbook", "matched"}), "",
         "contact mappings (ERP/CFM from K and c, or discretisation-matched)"},
        {"bores", json::array({"exact", "faceted"}), json::array({"exact"}), "",
         "bore representations"},
        {"phases", 8, 4, "1", "contact-onset phases per case, spread evenly over one step"},
        {"u0", 0.5, 0.5, "1", "normal speed before impact, units of r |omega|"},
        {"omega_bar", 2.0, 2.0, "1", "scaled spin (sets r |omega|, the speed unit)"},
        {"xi", 0.1, 0.1, "1", "bending damping ratio"},
        sweep_parameter("kappa", json::array({1e3, 1e4, 1e5, 1e6})),
        sweep_parameter("solver_iterations", json::array({5, 10, 20, 50, 100})),
    };
  }
  std::vector<ToleranceSpec> tolerances() const override {
    return {{"restitution_vs_reference", kRestitutionTolerance, "1 (relative)",
             "0.5 %: the acceptance level of the matched mapping at h <= T/50 (engine suite); "
             "applied to every setting so the table shows which settings reach it",
             true}};
  }

  std::vector<Case> cases(const json& pr, const json& sp,
                          const std::vector<EngineChoice>& engines) const override {
    const auto etas = pr.at("eta").get<std::vector<double>>();
    const auto hs = pr.at("h_over_T").get<std::vector<double>>();
    const auto mappings = pr.at("mappings").get<std::vector<std::string>>();
    const auto bores = pr.at("bores").get<std::vector<std::string>>();
    const int phases = pr.at("phases").get<int>();
    if (phases < 1 || phases > 64) throw InvalidParameter("restitution.phases", phases, "[1, 64]");
    const double u0 = pr.at("u0").get<double>();
    require_positive("restitution.u0", u0);
    std::vector<Case> out;
    const auto sweeps = scene_sweep(name(), sp, pr);
    for_each_setting(engines, sweeps, mappings, bores, [&](const Setting& st) {
      for (double h : hs) {
        for (double eta : etas) {
          const ScaledGroups g{0.0, eta, pr.at("xi").get<double>(),
                               pr.at("omega_bar").get<double>()};
          Case c = setting_case(name(), st, g, h, json{{"phases", phases}, {"u0", u0}}, "");
          c.label = "eta=" + fmt_g(c.eta()) + " h=" + step_label(c.h_over_T()) + st.label;
          out.push_back(std::move(c));
        }
      }
    });
    return out;
  }

  CaseResult run(const Case& c, RunContext& ctx) const override {
    return guarded([&] {
      CaseResult r;
      const double u0 = c.params.at("u0").get<double>();
      const int phases = c.params.at("phases").get<int>();
      // Onset phases (k + 1/2)/phases within the step (engines' shared measure_impact).
      const auto st = measure_case_impact(r, ctx, c, u0, 0.0, phases);
      std::vector<double> X, onset_u;
      for (const auto& obs : st.per_phase) {
        if (!obs.observed) continue;
        X.push_back(obs.restitution);
        onset_u.push_back(obs.contact.u_minus);
      }
      const std::string key = "restitution/" + canonical(json{{"s", to_json(c.scene)}, {"u0", u0}});
      if (!ctx.cache.count(key)) {
        const ContactEvent ref = engines::reference_impact(c.scene, u0, 0.0);
        ctx.cache[key] =
            json{{"X", ref.u_plus / ref.u_minus}, {"duration", ref.tau_exit - ref.tau_onset}};
      }
      const double X_ref = ctx.cache[key].at("X").get<double>();
      const double X_rigid = restitution_coefficient(c.scene.contact_damping);
      const double Xm = mean(X);
      r.measured = json{{"X_mean", number(Xm)},
                        {"X_std", number(stddev(X))},
                        {"X_min", number(min_of(X))},
                        {"X_max", number(max_of(X))},
                        {"phases_observed", X.size()},
                        {"max_contacts_per_impact", st.max_contacts},
                        {"u_minus_mean", number(mean(onset_u))}};
      r.reference = json{{"X_reference_integrator", X_ref},
                         {"X_rigid_eq7", X_rigid},
                         {"contact_duration_tau", ctx.cache[key].at("duration")},
                         {"kappa", c.scene.kappa()}};
      // A rigid engine is handed X(eta) itself: its yardstick is eq 7 (the rigid limit); a
      // compliant one is scored against the reference integrator at the same kappa.
      const bool rigid = case_yardstick(ctx, c) == Yardstick::rigid_closed_forms;
      const double err_ref = Xm / X_ref - 1.0, err_rigid = Xm / X_rigid - 1.0;
      const double err = rigid ? err_rigid : err_ref;
      r.errors =
          json{{"primary", number(err)},
               {"relative_vs_reference", number(err)},
               {"relative_vs_reference_integrator", number(err_ref)},
               {"relative_vs_rigid", number(err_rigid)},
               {"phase_spread", number((max_of(X) - min_of(X)) / (rigid ? X_rigid : X_ref))}};
      r.series = json{{"X_by_phase", X}};
      if (rigid) {
        r.checks.push_back({"restitution_vs_rigid_eq7", err_rigid, kRestitutionTolerance,
                            "1 (relative)",
                            "0.5 % as for the compliant engines' acceptance; a rigid engine "
                            "handed X(eta) should reach it at every h",
                            true});
      } else {
        r.checks.push_back({"restitution_vs_reference", err_ref, kRestitutionTolerance,
                            "1 (relative)", tolerances().front().reason, true});
      }
      return closed(std::move(r), ctx, c);
    });
  }

  json summarise(const json& params, const std::vector<json>& records) const override {
    // Per engine, setting and h: the largest |error| over eta; per engine, setting and eta: the
    // observed order of the error in h and its sign.
    struct Key {
      std::string engine, setting;
      double h;
      bool operator<(const Key& o) const {
        return std::tie(engine, setting, h) < std::tie(o.engine, o.setting, o.h);
      }
    };
    std::map<Key, std::vector<const json*>> by_h;
    std::map<std::tuple<std::string, std::string, double>, std::vector<const json*>> by_eta;
    for (const auto& rec : records) {
      const auto& pr = rec.at("case").at("params");
      const std::string e = engine_label(rec), s = setting_label(rec) + sweep_suffix(pr);
      by_h[{e, s, case_h_over_T(rec.at("case"))}].push_back(&rec);
      by_eta[{e, s, case_eta(rec.at("case"))}].push_back(&rec);
    }
    json rows = json::array();
    for (const auto& [k, recs] : by_h) {
      double worst = kNaN;  // NaN when no case of the group measured anything (all skipped)
      int passed = 0, total = 0, skipped = 0;
      for (const auto* r : recs) {
        const double err = number_at(r->at("errors"), "relative_vs_reference");
        if (std::isfinite(err))
          worst = std::isnan(worst) ? std::abs(err) : std::max(worst, std::abs(err));
        passed += r->at("status") == "passed";
        skipped += r->at("status") == "skipped";
        ++total;
      }
      rows.push_back(json{{"engine", k.engine},
                          {"setting", k.setting},
                          {"h_over_T", k.h},
                          {"max_abs_error_vs_reference", number(worst)},
                          {"scored_against", to_string(record_yardstick(*recs.front()))},
                          {"passed", passed},
                          {"skipped", skipped},
                          {"total", total}});
    }
    json orders = json::array();
    for (const auto& [k, recs] : by_eta) {
      std::vector<double> hs, errs;
      int negative = 0, positive = 0;
      for (const auto* r : recs) {
        const double err = number_at(r->at("errors"), "relative_vs_reference");
        hs.push_back(case_h_over_T(r->at("case")));
        errs.push_back(err);
        if (std::isfinite(err)) (err < 0 ? negative : positive)++;
      }
      orders.push_back(json{{"engine", std::get<0>(k)},
                            {"setting", std::get<1>(k)},
                            {"eta", std::get<2>(k)},
                            {"observed_order", number(loglog_slope(hs, errs))},
                            {"error_sign", !negative && !positive  ? "no data"
                                           : negative && !positive ? "negative"
                                           : positive && !negative ? "positive"
                                                                   : "mixed"}});
    }
    // The largest usable step per engine and setting: the largest h of the grid up to which
    // every case is healthy and within kUsableError of the reference (by_h is ordered by h).
    json usable = json::array();
    std::map<std::pair<std::string, std::string>, std::vector<std::pair<double, const json*>>>
        by_setting;
    for (const auto& [k, recs] : by_h) {
      for (const auto* r : recs) by_setting[{k.engine, k.setting}].push_back({k.h, r});
    }
    for (auto& [k, list] : by_setting) {
      std::sort(list.begin(), list.end(),
                [](const auto& a, const auto& b) { return a.first < b.first; });
      double best = kNaN, first_bad = kNaN, bad_error = kNaN;
      std::string why;
      bool skipped_only = true;
      for (std::size_t i = 0; i < list.size();) {
        const double h = list[i].first;
        bool ok = true, any = false;
        double worst = 0.0;
        for (; i < list.size() && list[i].first == h; ++i) {
          const json& r = *list[i].second;
          if (r.at("status") == "skipped") continue;
          any = true;
          if (r.at("status") == "unhealthy") {
            ok = false;
            if (why.empty()) why = "unhealthy: " + r.value("reason", std::string());
            continue;
          }
          const double err = std::abs(number_at(r.at("errors"), "relative_vs_reference"));
          if (!std::isfinite(err)) {
            ok = false;
            if (why.empty()) why = "no restitution measured";
            continue;
          }
          worst = std::max(worst, err);
        }
        if (!any) continue;
        skipped_only = false;
        if (ok && worst > kUsableError) {
          ok = false;
          why = "|error| " + fmt_g(100.0 * worst, 3) + " % > 10 %";
          bad_error = worst;
        }
        if (!ok) {
          first_bad = h;
          break;
        }
        best = h;
      }
      if (skipped_only) continue;
      usable.push_back(
          json{{"engine", k.first},
               {"setting", k.second},
               {"largest_usable_h_over_T", number(best)},
               {"first_unusable_h_over_T", number(first_bad)},
               {"first_unusable_error", number(bad_error)},
               {"reason", std::isnan(first_bad) ? "every h of the grid is usable" : why}});
    }
    return json{{"by_step", rows},
                {"orders", orders},
                {"largest_usable_step", usable},
                {"not_planned", not_planned_notes(params, records)}};
  }

  void report(ReportBuilder& out, const json& doc,
              const std::vector<json>& records) const override {
    const auto& pr = doc.at("params");
    const auto hs = pr.at("h_over_T").get<std::vector<double>>();
    const auto etas = pr.at("eta").get<std::vector<double>>();
    // The figure against eta uses h = T/50 when it is in the grid, else the finest step.
    double h_plot = *std::min_element(hs.begin(), hs.end());
    for (double h : hs) {
      if (std::abs(h - 0.02) < 1e-12) h_plot = h;
    }
    double eta_plot = etas[etas.size() / 2];
    for (double e : etas) {
      if (std::abs(e - 0.1) < 1e-12) eta_plot = e;
    }

    // One series per sweep: engine, mapping/bore and any scene sweep (kappa, iterations), at the
    // plotted h (against eta) or the plotted eta (against h).
    struct Series {
      std::string engine, mapping, bore, rows;
      std::set<std::string> sweeps;  // the sweeps of its records (one)
    };
    std::map<std::string, Series> by_series_eta, by_series_h;
    std::map<double, double> ref_by_eta;
    for (const auto& rec : records) {
      const auto& p = rec.at("case").at("params");
      const std::string sweep = sweep_suffix(p);
      const std::string series =
          engine_label(rec) +
          (record_yardstick(rec) == Yardstick::self ? std::string() : " " + setting_label(rec)) +
          sweep;
      const double eta = case_eta(rec.at("case")), h = case_h_over_T(rec.at("case"));
      const double Xm = number_at(rec.at("measured"), "X_mean");
      if (sweep.empty() && record_yardstick(rec) != Yardstick::rigid_closed_forms)
        ref_by_eta[eta] = number_at(rec.at("reference"), "X_reference_integrator");
      auto fill = [&](Series& s) {
        s.engine = engine_label(rec);
        s.mapping = rec.at("case").at("settings").at("mapping").get<std::string>();
        s.bore = rec.at("case").at("settings").at("bore").get<std::string>();
      };
      if (std::abs(h - h_plot) < 1e-12) {
        auto& s = by_series_eta[series];
        fill(s);
        s.rows += data_row({eta, Xm, number_at(rec.at("measured"), "X_min"),
                            number_at(rec.at("measured"), "X_max")});
        s.sweeps.insert(sweep_of(rec, {"eta"}));
      }
      if (std::abs(eta - eta_plot) < 1e-12) {
        auto& s = by_series_h[series];
        fill(s);
        s.rows += data_row({h, std::abs(number_at(rec.at("errors"), "relative_vs_reference"))});
        s.sweeps.insert(sweep_of(rec, {"h_over_T"}));
      }
    }
    auto style = [](const Series& s, const std::string& with) {
      return with + " pt " + std::to_string(setting_point_type(s.mapping, s.bore)) + " ps 0.9";
    };

    Plot a;
    a.name = "restitution_vs_eta";
    a.caption =
        "Restitution X against eta at h = " + step_label(h_plot) +
        ": eq 7 (rigid limit, line), the reference integrator at kappa = " +
        fmt_g(records.empty() ? kNaN : number_at(records.front().at("reference"), "kappa")) +
        " (circles), each engine and setting (one colour per engine, one marker per "
        "mapping/bore; mean over onset phases, bars: spread).";
    std::string rigid;
    double eta_max = 0.0;
    for (double e : etas) eta_max = std::max(eta_max, e);
    for (int i = 0; i <= 100; ++i) {
      const double eta = eta_max * i / 100.0;  // the grid's range
      rigid += data_row({eta, restitution_coefficient(eta)});
    }
    std::string refd;
    for (const auto& [eta, X] : ref_by_eta) refd += data_row({eta, X});
    a.data = {{"rigid", rigid}, {"ref", refd}};
    a.series.push_back(
        {"rigid", 1, 2, "X(eta), eq 7", "", "rgb 'black'", "l lw 2", {"closed form"}});
    a.series.push_back({"ref",
                        1,
                        2,
                        "reference integrator",
                        "",
                        "rgb 'black'",
                        "p pt 6 ps 1.6",
                        {"reference integrator h=" + step_label(h_plot)}});
    int i = 0;
    for (const auto& [series, s] : by_series_eta) {
      const std::string blk = std::string("s") + std::to_string(i++);
      a.data.push_back({blk, s.rows});
      a.series.push_back({blk,
                          1,
                          2,
                          series,
                          s.engine,
                          "",
                          style(s, "yerrorlines"),
                          std::vector<std::string>(s.sweeps.begin(), s.sweeps.end()),
                          {3, 4}});
    }
    a.xlabel = "contact damping eta (1)";
    a.ylabel = "restitution X = u^+ / u^- (1)";
    a.width = 900;
    out.plot(a);

    Plot b;
    b.name = "restitution_error_vs_h";
    b.caption = "|X / X_yardstick - 1| against h/T at eta = " + fmt_g(eta_plot) +
                ", against the yardstick of the engine's class: the reference integrator at the "
                "same kappa (compliant engines) or X(eta) of eq 7 (rigid engines); log-log, one "
                "colour per engine, one marker per mapping/bore; the dashed line is the 0.5 % "
                "tolerance.";
    double hmin = kNaN, hmax = kNaN;
    for (double h : hs) {
      hmin = std::isnan(hmin) ? h : std::min(hmin, h);
      hmax = std::isnan(hmax) ? h : std::max(hmax, h);
    }
    b.data = {
        {"tol", data_row({hmin, kRestitutionTolerance}) + data_row({hmax, kRestitutionTolerance})}};
    b.series.push_back({"tol", 1, 2, "tolerance", "", "rgb 'red'", "l dt 2", {"tolerance"}});
    i = 0;
    for (const auto& [series, s] : by_series_h) {
      const std::string blk = std::string("h") + std::to_string(i++);
      b.data.push_back({blk, s.rows});
      b.series.push_back({blk, 1, 2, series, s.engine, "", style(s, "lp"),
                          std::vector<std::string>(s.sweeps.begin(), s.sweeps.end())});
    }
    b.xlabel = "h / T (1)";
    b.ylabel = "|X / X_yardstick - 1| (1)";
    b.script = "set logscale xy\nset format y '10^{%T}'\n";
    b.width = 900;
    out.plot(b);

    std::vector<std::vector<std::string>> rows;
    for (const auto& r : doc.at("summary").at("by_step")) {
      rows.push_back({r.at("engine").get<std::string>(), r.at("setting").get<std::string>(),
                      step_label(r.at("h_over_T").get<double>()),
                      r.value("skipped", 0) == r.at("total").get<int>()
                          ? std::string("skipped (unsupported)")
                          : fmt_g(100.0 * number_at(r, "max_abs_error_vs_reference"), 3) + " %",
                      r.value("scored_against", std::string("reference integrator")),
                      std::to_string(r.at("passed").get<int>()) + "/" +
                          std::to_string(r.at("total").get<int>())});
    }
    out.table({"engine", "mapping/bore", "h", "max |error| over eta", "measured against", "passed"},
              rows);
    write_not_planned(out, doc.at("summary"));
    std::vector<std::vector<std::string>> orows;
    for (const auto& r : doc.at("summary").at("orders")) {
      orows.push_back({r.at("engine").get<std::string>(), r.at("setting").get<std::string>(),
                       fmt_g(r.at("eta").get<double>()), fmt_g(number_at(r, "observed_order"), 3),
                       r.at("error_sign").get<std::string>()});
    }
    out.table({"engine", "mapping/bore", "eta", "observed order in h", "sign of error"}, orows);
    const auto& summary = doc.at("summary");
    if (summary.contains("largest_usable_step")) {
      std::vector<std::vector<std::string>> urows;
      for (const auto& r : summary.at("largest_usable_step")) {
        const double best = number_at(r, "largest_usable_h_over_T");
        const double bad = number_at(r, "first_unusable_h_over_T");
        urows.push_back({r.at("engine").get<std::string>(), r.at("setting").get<std::string>(),
                         std::isfinite(best) ? step_label(best) : "none",
                         std::isfinite(bad) ? step_label(bad) : "-",
                         r.at("reason").get<std::string>()});
      }
      out.text(
          "Largest usable step: the largest h of the grid up to which every case is healthy "
          "and within 10 % of the reference integrator's restitution.");
      out.table({"engine", "mapping/bore", "largest usable h", "first unusable h", "why"}, urows);
    }
  }
};

}  // namespace

std::unique_ptr<Experiment> make_restitution_experiment() {
  return std::make_unique<Restitution>();
}

}  // namespace whirlbench::harness
