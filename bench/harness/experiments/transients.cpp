// Experiment "transients": Omega_bar(tau) from sliding starts in Fig 7's cases (b) above the
// spin, (c) between eq 20 and the spin, (d) below eq 20, against the corrected eqs 22-24 (core
// precession_evolution: time enters as mu beta tau) and against the reference integrator at the
// same kappa: the largest error and the time to rolling or to loss of contact.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "harness/case_support.hpp"
#include "harness/experiment.hpp"
#include "harness/report_builder.hpp"
#include "harness/scenarios.hpp"
#include "harness/stats.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/precession.hpp"

namespace whirlbench::harness {
namespace {

// 0.01 in Omega_bar (about 0.5 % of the orbital rates here, 1.4 to 3.2): the reference at the
// same kappa shares every finite-stiffness effect, so what is left is the engine's step error.
constexpr double kOmegaTolerance = 0.01;
// 2 % of the time to rolling or loss of contact (times are O(1-10) in tau; the sampling
// resolution of 0.02 tau is below it).
constexpr double kEventTimeTolerance = 0.02;

struct Event {
  std::string kind = "none";  // rolling | loss_of_contact | none
  double tau = kNaN;
};

class Transients final : public Experiment {
 public:
  std::string name() const override { return "transients"; }
  std::string description() const override {
    return "Omega_bar(tau) from sliding starts in Fig 7's cases (b), (c), (d) against the "
           "corrected eqs 22-24 and the reference integrator at the same kappa: largest error, "
           "time to rolling or to loss of contact.";
  }
  std::vector<ParamSpec> parameters() const override {
    return {
        {"mu", 0.2, 0.2, "1", "friction coefficient"},
        {"xi", 0.1, 0.1, "1", "bending damping ratio"},
        {"eta", 0.1, 0.1, "1", "contact damping ratio"},
        {"omega_bar", 2.5, 2.5, "1", "scaled spin (eq 20 gives 1.618 at mu 0.2, xi 0.1)"},
        {"Omega_bar_0", json::array({3.2, 2.8, 2.2, 1.8, 1.5, 1.3}), json::array({3.2, 2.0, 1.4}),
         "1",
         "initial orbital rates: Fig 7's cases (b) above the spin, (c) between eq 20 and the spin, "
         "(d) below eq 20"},
        {"sample_tau", 0.02, 0.02, "1/omegaB", "sampling interval of Omega_bar(tau)"},
        {"tau_after", 2.0, 1.0, "1/omegaB", "how long to follow past the event"},
        {"tau_max", 40.0, 40.0, "1/omegaB", "longest run"},
        {"h_over_T", json::array({0.02}), json::array({0.02}), "1", "time steps / T"},
        {"mappings", json::array({"textbook", "matched"}), json::array({"matched"}), "",
         "contact mappings"},
        {"bores", json::array({"exact"}), json::array({"exact"}), "", "bore representations"},
    };
  }
  std::vector<ToleranceSpec> tolerances() const override {
    return {
        {"Omega_bar_vs_reference", kOmegaTolerance, "omegaB",
         "0.01 in Omega_bar (~0.5 % of the rates here): the reference at the same kappa "
         "shares every finite-stiffness effect, what is left is the engine's error",
         true},
        {"event_time_vs_reference", kEventTimeTolerance, "1 (relative)",
         "2 % of the time to rolling or loss of contact (sampling resolution 0.02 tau)", true},
        {"event_kind_vs_reference", 0.0, "1", "the same end (rolling or loss of contact)", true}};
  }

  std::vector<Case> cases(const json& pr, const json& sp,
                          const std::vector<EngineChoice>& engines) const override {
    const double mu = pr.at("mu").get<double>(), xi = pr.at("xi").get<double>();
    const double omega_bar = pr.at("omega_bar").get<double>();
    require_positive("transients.mu", mu);
    require_positive("transients.sample_tau", pr.at("sample_tau").get<double>());
    require_positive("transients.tau_max", pr.at("tau_max").get<double>());
    std::vector<Case> out;
    for (double W0 : pr.at("Omega_bar_0").get<std::vector<double>>()) {
      if (!(W0 > 1.0))
        throw InvalidParameter("transients.Omega_bar_0", W0,
                               "(1, inf): contact needs Omega_bar > 1 (eq 16)");
      const auto pe = precession_evolution(mu, xi, omega_bar, W0);
      const auto base = base_sweep(sp);
      for_each_setting(engines, base, pr.at("mappings").get<std::vector<std::string>>(),
                       pr.at("bores").get<std::vector<std::string>>(), [&](const Setting& st) {
                         const ScaledGroups g{mu, pr.at("eta").get<double>(), xi, omega_bar};
                         for (double h : pr.at("h_over_T").get<std::vector<double>>()) {
                           out.push_back(setting_case(name(), st, g, h,
                                                      json{{"Omega_bar_0", W0},
                                                           {"case", to_string(pe.precession_case)},
                                                           {"sample_tau", pr.at("sample_tau")},
                                                           {"tau_after", pr.at("tau_after")},
                                                           {"tau_max", pr.at("tau_max")}},
                                                      ""));
                           out.back().label = "Omega0=" + fmt_g(W0) + " (" +
                                              to_string(pe.precession_case) +
                                              ") h=" + step_label(out.back().h_over_T()) + st.label;
                         }
                       });
    }
    return out;
  }

  CaseResult run(const Case& c, RunContext& ctx) const override {
    return guarded([&] {
      CaseResult r;
      const double W0 = c.params.at("Omega_bar_0").get<double>();
      const double dtau = c.params.at("sample_tau").get<double>();
      const double after = c.params.at("tau_after").get<double>();
      const double tau_max = c.params.at("tau_max").get<double>();
      const ScaledParameters p = c.scene.scaled();
      const double wB = c.scene.bending_frequency;
      const ModelState z0 = state_in_contact(p, W0);
      Scene s = c.scene;
      s.initial = s.si_state(z0);
      std::vector<double> taus, W_eng;
      std::vector<bool> eng_contact;
      Event ev;
      double next_sample = 0.0, stop = tau_max;
      engines::RunOptions o;
      o.duration = tau_max / wB;
      o.stop_on_outcome = false;
      o.on_sample = [&](const engines::Sample& x) {
        const double tau = x.time * wB;
        if (tau + 1e-12 >= next_sample) {
          taus.push_back(tau);
          W_eng.push_back(Omega_bar_of(s, x));
          eng_contact.push_back(x.normal_force > 0.0);
          next_sample += dtau;
        }
      };
      o.stop_when = [&](const engines::Observer& ob) {
        const double tau = ob.time() * wB;
        if (ev.kind == "none") {
          const auto& cs = ob.contacts();
          if (!cs.empty() && cs.front().ended) {
            ev = {"loss_of_contact", cs.front().exit_time * wB};
            stop = std::min(tau_max, tau + after);
          } else if (ob.in_contact() && ob.rolling()) {
            ev = {"rolling", tau};
            stop = std::min(tau_max, tau + after);
          }
        }
        return tau >= stop;
      };
      auto engine = make_engine(ctx, c);
      record_run(r, engines::run_engine(*engine, s, c.settings, o));

      // The reference integrator at the engine's sample times, then on to its own event.
      IntegratorOptions io;
      io.tau_max = tau_max + 1.0;
      FullModel m(p, z0, io);
      Event rev;
      auto ref_event = [&] {
        if (rev.kind != "none") return;
        const auto& cs = m.contacts();
        if (!cs.empty() && cs.front().ended) {
          rev = {"loss_of_contact", cs.front().tau_exit};
        } else if (m.phase() == ContactPhase::stick) {
          rev = {"rolling", m.tau() - (cs.empty() ? 0.0 : cs.back().time_sticking)};
        }
      };
      std::vector<double> W_ref;
      std::vector<bool> ref_contact;
      for (double tau : taus) {
        if (tau > m.tau()) m.advance_to(tau);
        ref_event();
        W_ref.push_back(orbital_rate(m.state()));
        ref_contact.push_back(rev.kind != "loss_of_contact");
      }
      while (rev.kind == "none" && m.tau() < tau_max) {
        m.advance_to(m.tau() + 0.1 * dtau);
        ref_event();
      }
      const auto pe = precession_evolution(p.mu, p.xi, p.omega_bar, W0);
      double err_ref = 0.0, err_cf = 0.0;
      std::vector<double> W_cf;
      for (std::size_t k = 0; k < taus.size(); ++k) {
        const auto cf = pe.Omega_bar_at(taus[k]);
        W_cf.push_back(cf ? *cf : kNaN);
        if (eng_contact[k] && ref_contact[k])
          err_ref = std::max(err_ref, std::abs(W_eng[k] - W_ref[k]));
        if (eng_contact[k] && cf) err_cf = std::max(err_cf, std::abs(W_eng[k] - *cf));
      }
      const std::string cf_kind = pe.end == PrecessionEnd::rolling           ? "rolling"
                                  : pe.end == PrecessionEnd::loss_of_contact ? "loss_of_contact"
                                                                             : "none";
      r.measured =
          json{{"event", ev.kind}, {"event_tau", number(ev.tau)}, {"samples", taus.size()}};
      r.reference =
          json{{"event_reference_integrator", rev.kind},
               {"event_tau_reference_integrator", number(rev.tau)},
               {"event_closed_form", cf_kind},
               {"event_tau_closed_form", number(pe.tau_end)},
               {"precession_case", to_string(pe.precession_case)},
               {"omega_bar_lim_eq20", number(precession_limit(p.mu, p.xi).value_or(kNaN))}};
      // A rigid engine is scored against the closed forms (eqs 22-24, the rigid limit); a
      // compliant one against the reference integrator at the same kappa.
      const bool rigid_engine = case_yardstick(ctx, c) == Yardstick::rigid_closed_forms;
      const double et = ev.tau / rev.tau - 1.0, et_cf = ev.tau / pe.tau_end - 1.0;
      r.errors = json{{"primary", number(rigid_engine ? err_cf : err_ref)},
                      {"max_abs_Omega_bar_vs_reference", number(err_ref)},
                      {"max_abs_Omega_bar_vs_closed_form", number(err_cf)},
                      {"event_time_vs_reference", number(et)},
                      {"event_time_vs_closed_form", number(et_cf)},
                      {"event_agrees_with_reference", ev.kind == rev.kind},
                      {"event_agrees_with_closed_form", ev.kind == cf_kind}};
      // Decimated curves for the report (at most ~400 points).
      const std::size_t stride = std::max<std::size_t>(1, taus.size() / 400);
      json st = json::array(), se = json::array(), sr = json::array(), sc = json::array();
      for (std::size_t k = 0; k < taus.size(); k += stride) {
        st.push_back(taus[k]);
        se.push_back(eng_contact[k] ? number(W_eng[k]) : json(nullptr));
        sr.push_back(ref_contact[k] ? number(W_ref[k]) : json(nullptr));
        sc.push_back(number(W_cf[k]));
      }
      r.series = json{{"tau", st},
                      {"Omega_bar", se},
                      {"Omega_bar_reference", sr},
                      {"Omega_bar_closed_form", sc}};
      const auto& tol = tolerances();
      if (rigid_engine) {
        r.checks.push_back({"Omega_bar_vs_closed_form", err_cf, kOmegaTolerance, "omegaB",
                            "0.01 in Omega_bar as for the compliant engines, against the corrected "
                            "eqs 22-24 (the rigid limit a rigid engine is)",
                            true});
        r.checks.push_back(
            {"event_time_vs_closed_form", et_cf, kEventTimeTolerance, "1", tol[1].reason, true});
        r.checks.push_back({"event_kind_vs_closed_form", ev.kind == cf_kind ? 0.0 : 1.0, 0.0, "1",
                            tol[2].reason, true});
      } else {
        r.checks.push_back(
            {"Omega_bar_vs_reference", err_ref, kOmegaTolerance, "omegaB", tol[0].reason, true});
        r.checks.push_back(
            {"event_time_vs_reference", et, kEventTimeTolerance, "1", tol[1].reason, true});
        r.checks.push_back({"event_kind_vs_reference", ev.kind == rev.kind ? 0.0 : 1.0, 0.0, "1",
                            tol[2].reason, true});
      }
      return closed(std::move(r), ctx, c);
    });
  }

  json summarise(const json&, const std::vector<json>& records) const override {
    json rows = json::array();
    for (const auto& r : records) {
      rows.push_back(json{
          {"engine", engine_label(r)},
          {"setting", setting_label(r)},
          {"Omega_bar_0", r.at("case").at("params").at("Omega_bar_0")},
          {"case", r.at("case").at("params").at("case")},
          {"status", r.at("status")},
          {"event", r.at("measured").value("event", std::string("none"))},
          {"event_tau", r.at("measured").value("event_tau", json(nullptr))},
          {"event_reference", r.at("reference").value("event_reference_integrator", std::string())},
          {"event_tau_reference",
           r.at("reference").value("event_tau_reference_integrator", json(nullptr))},
          {"event_tau_closed_form",
           r.at("reference").value("event_tau_closed_form", json(nullptr))},
          {"max_error_vs_reference",
           r.at("errors").value("max_abs_Omega_bar_vs_reference", json(nullptr))},
          {"max_error_vs_closed_form",
           r.at("errors").value("max_abs_Omega_bar_vs_closed_form", json(nullptr))}});
    }
    return json{{"rows", rows}};
  }

  void report(ReportBuilder& out, const json& doc,
              const std::vector<json>& records) const override {
    Plot p;
    p.name = "transients_Omega_bar";
    const auto& pr = doc.at("params");
    p.caption = "Omega_bar(tau) from sliding starts (mu = " + fmt_g(pr.at("mu").get<double>()) +
                ", xi = " + fmt_g(pr.at("xi").get<double>()) +
                ", omega_bar = " + fmt_g(pr.at("omega_bar").get<double>()) +
                "), one curve per start Omega_bar_0: corrected eqs 22-24 (thick grey), the "
                "reference integrator at the same kappa (black dashed) and each engine (one colour "
                "each). Dotted: eq 20 and the spin.";
    int i = 0;
    std::map<double, bool> refs_done;
    std::set<std::string> titled, titled_error;
    Plot e;
    e.name = "transients_error";
    e.width = 900;
    e.caption =
        "|Omega_bar(engine) - Omega_bar(yardstick)| along each transient, against the "
        "yardstick of the engine's class: the reference integrator at the same kappa (compliant "
        "engines) or the closed form of eqs 22-24 (rigid engines, the limit it describes); log "
        "scale, a curve ends when either loses contact. The dashed line is the 0.01 tolerance.";
    for (const auto& r : records) {
      const auto& s = r.at("series");
      if (!s.contains("tau")) continue;
      const double W0 = r.at("case").at("params").at("Omega_bar_0").get<double>();
      std::string rows, refrows;
      for (std::size_t k = 0; k < s.at("tau").size(); ++k) {
        auto val = [&](const char* f) {
          return s.at(f)[k].is_number() ? s.at(f)[k].get<double>() : kNaN;
        };
        rows += data_row({s.at("tau")[k].get<double>(), val("Omega_bar")});
        refrows += data_row({s.at("tau")[k].get<double>(), val("Omega_bar_closed_form"),
                             val("Omega_bar_reference")});
      }
      const std::string start = "Omega_bar_0=" + fmt_g(W0);
      if (!refs_done[W0]) {
        // The closed form and the reference integrator of this start, once per start.
        refs_done[W0] = true;
        const std::string blk = std::string("c") + std::to_string(i);
        p.data.push_back({blk, refrows});
        p.series.push_back({blk,
                            1,
                            2,
                            refs_done.size() == 1 ? "eqs 22-24 (closed form)" : "",
                            "",
                            "rgb '#bbbbbb'",
                            "l lw 5",
                            {"eqs 22-24 " + start}});
        p.series.push_back({blk,
                            1,
                            3,
                            refs_done.size() == 1 ? "reference integrator" : "",
                            "",
                            "rgb 'black'",
                            "l dt 2 lw 1.5",
                            {"reference integrator " + start}});
      }
      const std::string blk = std::string("e") + std::to_string(i++);
      p.data.push_back({blk, rows});
      // One colour per engine, one dash per mapping/bore, one legend entry per engine and
      // setting whatever the start.
      const bool is_ref = record_yardstick(r) == Yardstick::self;
      const std::string label = engine_label(r) + (is_ref ? std::string() : " " + setting_label(r));
      const auto& st = r.at("case").at("settings");
      const int dash = is_ref ? 1
                       : setting_point_type(st.at("mapping").get<std::string>(),
                                            st.at("bore").get<std::string>()) == 7
                           ? 1
                           : 3;
      // The engine's curve of this start in a figure: titled once per figure.
      auto curve = [&](const std::string& block, std::set<std::string>& titled_in,
                       const std::string& width) {
        const bool fresh = titled_in.insert(label).second;
        return PlotSeries{block,
                          1,
                          2,
                          fresh ? label : "",
                          engine_label(r),
                          "",
                          "l lw " + width + " dt " + std::to_string(dash),
                          {label + " " + start}};
      };
      p.series.push_back(curve(blk, titled, "1.2"));
      std::string diff;
      const char* yard = record_yardstick(r) == Yardstick::rigid_closed_forms
                             ? "Omega_bar_closed_form"
                             : "Omega_bar_reference";
      for (std::size_t k = 0; k < s.at("tau").size(); ++k) {
        const auto& a = s.at("Omega_bar")[k];
        const auto& b = s.at(yard)[k];
        if (a.is_number() && b.is_number()) {
          diff +=
              data_row({s.at("tau")[k].get<double>(), std::abs(a.get<double>() - b.get<double>())});
        }
      }
      const std::string dblk = std::string("d") + std::to_string(i);
      e.data.push_back({dblk, diff});
      e.series.push_back(curve(dblk, titled_error, "1"));
    }
    const double lim = *precession_limit(pr.at("mu").get<double>(), pr.at("xi").get<double>());
    p.xlabel = "tau = omegaB t (1)";
    p.ylabel = "Omega_bar = theta' / omegaB (1)";
    p.script = "set arrow from graph 0, first " + fmt_g(lim, 8) + " to graph 1, first " +
               fmt_g(lim, 8) + " nohead dt 3\nset arrow from graph 0, first " +
               fmt_g(pr.at("omega_bar").get<double>(), 8) + " to graph 1, first " +
               fmt_g(pr.at("omega_bar").get<double>(), 8) + " nohead dt 3\n";
    p.width = 900;
    if (i > 0) out.plot(p);
    {
      // The tolerance as a series over the transients' tau range.
      double tmax = 0.0;
      for (const auto& r : records) {
        const auto& s = r.at("series");
        if (s.contains("tau") && !s.at("tau").empty())
          tmax = std::max(tmax, s.at("tau").back().get<double>());
      }
      e.data.push_back(
          {"tol", data_row({0.0, kOmegaTolerance}) + data_row({tmax, kOmegaTolerance})});
      e.series.push_back({"tol", 1, 2, "tolerance", "", "rgb 'red'", "l dt 2", {"tolerance"}});
    }
    e.xlabel = "tau = omegaB t (1)";
    e.ylabel = "|Omega_bar - yardstick| (1)";
    e.script = "set logscale y\nset format y '10^{%T}'\n";
    if (i > 0) out.plot(e);
    std::vector<std::vector<std::string>> t;
    for (const auto& r : doc.at("summary").at("rows")) {
      t.push_back({r.at("engine").get<std::string>(), r.at("setting").get<std::string>(),
                   fmt_g(r.at("Omega_bar_0").get<double>()), r.at("case").get<std::string>(),
                   r.at("event").get<std::string>() + " at " + fmt_g(number_at(r, "event_tau")),
                   r.at("event_reference").get<std::string>() + " at " +
                       fmt_g(number_at(r, "event_tau_reference")),
                   fmt_g(number_at(r, "event_tau_closed_form")),
                   fmt_g(number_at(r, "max_error_vs_reference"), 3),
                   fmt_g(number_at(r, "max_error_vs_closed_form"), 3),
                   r.at("status").get<std::string>()});
    }
    out.table({"engine", "mapping/bore", "Omega_bar_0", "Fig 7 case", "engine: end at tau",
               "reference: end at tau", "eqs 22-24: end at tau", "max |dOmega| vs reference",
               "max |dOmega| vs eqs 22-24", "status"},
              t);
  }
};

}  // namespace

std::unique_ptr<Experiment> make_transients_experiment() {
  return std::make_unique<Transients>();
}

}  // namespace whirlbench::harness
