// Experiment "sticking": the tangential impact map at fixed u-, mu and eta, sweeping v- across
// and beyond the sticking plateau 1 -/+ q (q = mu (1 + X) u-, eqs 8-10). Measured v+ against the
// reference integrator at the same kappa and against eqs 8-10; the regime of each impact; the
// plateau edges each engine produces against 1 -/+ q.
//
// Friction is judged apart from restitution: the tangential impulse is bounded by mu times the
// normal impulse, mu (1 + X) u-, so an engine whose restitution X is off (a textbook mapping at a
// coarse step loses energy in the normal direction) moves its slip lines by mu (X_eng - X) u-
// even when its friction is exact. The gating check therefore compares v+ with eqs 8-10
// evaluated at the engine's own restitution of the same impact, X_eng = u+/u-, and its own u-
// and v- (q_eng = mu (1 + X_eng) u-): what is left is the friction error. The comparison with the
// reference integrator's v+ (friction and restitution together) is kept beside it,
// informational.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <set>
#include <tuple>

#include "harness/case_support.hpp"
#include "harness/experiment.hpp"
#include "harness/report_builder.hpp"
#include "harness/scenarios.hpp"
#include "harness/stats.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"

namespace whirlbench::harness {
namespace {

// 5 % of the plateau half-width q: fine enough to place each regime boundary to a twentieth of
// the plateau, coarse enough for the O(kappa^-1/2) curvature and bending effects shared by engine
// and reference (the comparison is at the same kappa).
constexpr double kVplusTolerance = 0.05;  // in units of q
// Regime of an impact, the same rule for every source (engine, reference integrator): stick when
// |v+ - 1| <= kStickBand q, else the direction of the change in v (eqs 8-10). 2 % of q is above
// the offset of v+ from 1 that a sticking contact leaves at finite stiffness (about 2e-4 for the
// reference integrator, 8e-4 for ODE at the default scene, i.e. 0.1-0.5 % of q) and places each
// plateau edge to 2 % of q. The observer's own sticking time is not used: near an edge the disk
// sticks for less than a step at the very end of the contact, which a sampled slip misses.
constexpr double kStickBand = 0.02;

std::string regime_from_v_plus(double v_minus, double v_plus, double q) {
  if (!std::isfinite(v_plus)) return "none";
  if (std::abs(v_plus - 1.0) <= kStickBand * q) return "stick";
  return v_plus > v_minus ? "reverse_slip" : "forward_slip";
}

class Sticking final : public Experiment {
 public:
  std::string name() const override { return "sticking"; }
  std::string description() const override {
    return "Tangential impact map: v- swept across and beyond the sticking plateau 1 -/+ q at "
           "fixed u-, mu, eta; v+ against the reference integrator and eqs 8-10, the regime of "
           "each impact and the plateau edges each engine produces.";
  }
  std::vector<ParamSpec> parameters() const override {
    return {
        fixed_parameter("u0", 0.5, "1", "normal speed before impact, units of r |omega|"),
        fixed_parameter("mu", 0.2, "1", "friction coefficient"),
        fixed_parameter("eta", 0.1, "1", "contact damping ratio"),
        fixed_parameter("xi", 0.1, "1", "bending damping ratio"),
        fixed_parameter("omega_bar", 2.0, "1", "scaled spin"),
        {"points", 41, 7, "1", "v- values, evenly over [1 - span q, 1 + span q]"},
        {"span", 2.0, 2.0, "1", "half-width of the sweep in units of q"},
        {"h_over_T", json::array({0.1, 0.02}), json::array({0.02}), "1", "time steps / T"},
        {"mappings", json::array({"textbook", "matched"}), json::array({"matched"}), "",
         "contact mappings"},
        {"bores", json::array({"exact"}), json::array({"exact"}), "", "bore representations"},
        {"phases", 4, 2, "1", "contact-onset phases per case"},
    };
  }
  std::vector<ToleranceSpec> tolerances() const override {
    return {
        {"v_plus_vs_eqs8_10_at_own_restitution", kVplusTolerance, "q (plateau half-width)",
         "the friction error: v+ against eqs 8-10 at the engine's own restitution X_eng = u+/u- "
         "and its own u-, v- of the same impact, minus the reference integrator's own offset from "
         "eqs 8-10 at its restitution (the O(kappa^-1/2) curvature and bending effects of a finite "
         "stiffness, shared at the same kappa). 5 % of q places each regime boundary to a "
         "twentieth of the plateau",
         true},
        {"v_plus_vs_reference", kVplusTolerance, "q (plateau half-width)",
         "friction and restitution together: v+ against the reference integrator at the same "
         "kappa (5 % of q as above); informational, since a restitution error alone moves the "
         "slip lines by mu (X_eng - X) u- and is judged by the restitution experiment",
         false}};
  }

  std::vector<Case> cases(const json& pr, const json& sp,
                          const std::vector<EngineChoice>& engines) const override {
    const double u0 = pr.at("u0").get<double>(), mu = pr.at("mu").get<double>();
    const double eta = pr.at("eta").get<double>();
    require_positive("sticking.u0", u0);
    require_positive("sticking.mu", mu);
    const int points = pr.at("points").get<int>();
    if (points < 2 || points > 1000) throw InvalidParameter("sticking.points", points, "[2, 1000]");
    const int phases = pr.at("phases").get<int>();
    if (phases < 1 || phases > 64) throw InvalidParameter("sticking.phases", phases, "[1, 64]");
    const double span = pr.at("span").get<double>();
    require_positive("sticking.span", span);
    const double q = mu * (1.0 + restitution_coefficient(eta)) * u0;  // eqs 8-10
    std::vector<Case> out;
    const auto base = base_sweep(sp);
    for_each_setting(
        engines, base, pr.at("mappings").get<std::vector<std::string>>(),
        pr.at("bores").get<std::vector<std::string>>(), [&](const Setting& st) {
          for (double h : pr.at("h_over_T").get<std::vector<double>>()) {
            for (int i = 0; i < points; ++i) {
              const double v0 = 1.0 + span * q * (2.0 * i / (points - 1) - 1.0);
              const ScaledGroups g{mu, eta, pr.at("xi").get<double>(),
                                   pr.at("omega_bar").get<double>()};
              Case c = setting_case(name(), st, g, h,
                                    json{{"u0", u0}, {"v0", v0}, {"q", q}, {"phases", phases}}, "");
              c.label = "v-=" + fmt_g(v0) + " h=" + step_label(c.h_over_T()) + st.label;
              out.push_back(std::move(c));
            }
          }
        });
    return out;
  }

  CaseResult run(const Case& c, RunContext& ctx) const override {
    return guarded([&] {
      CaseResult r;
      const double u0 = c.params.at("u0").get<double>(), v0 = c.params.at("v0").get<double>();
      const double q = c.params.at("q").get<double>();
      const int phases = c.params.at("phases").get<int>();
      const auto st = measure_case_impact(r, ctx, c, u0, v0, phases);
      std::vector<double> vplus, vminus, uminus, uplus, x_own, vplus_own, vplus_rigid_own;
      int stuck = 0;
      const double X_eq7 = restitution_coefficient(c.scene.contact_damping);
      for (const auto& obs : st.per_phase) {
        if (!obs.observed) continue;
        vplus.push_back(obs.contact.v_plus);
        vminus.push_back(obs.contact.v_minus);
        uminus.push_back(obs.contact.u_minus);
        uplus.push_back(obs.contact.u_plus);
        stuck += obs.contact.time_sticking > 0.0;
        // Eqs 8-10 at this impact's own restitution X_eng = u+/u- and its own u-, v-.
        const double x =
            obs.contact.u_minus > 0.0 ? obs.contact.u_plus / obs.contact.u_minus : kNaN;
        x_own.push_back(x);
        vplus_own.push_back(std::isfinite(x) && x >= 0.0 && x <= 1.0
                                ? apply_impact_law_with_restitution(
                                      c.scene.friction, x, obs.contact.u_minus, obs.contact.v_minus)
                                      .v_plus
                                : kNaN);
        // The rigid closed form (eqs 8-10 at X(eta), the restitution a rigid engine is handed)
        // from this impact's own u-, v-.
        vplus_rigid_own.push_back(obs.contact.u_minus >= 0.0
                                      ? apply_impact_law_with_restitution(c.scene.friction, X_eq7,
                                                                          obs.contact.u_minus,
                                                                          obs.contact.v_minus)
                                            .v_plus
                                      : kNaN);
      }
      const std::string key =
          "sticking/" + canonical(json{{"s", to_json(c.scene)}, {"u0", u0}, {"v0", v0}});
      if (!ctx.cache.count(key)) {
        const ContactEvent ref = engines::reference_impact(c.scene, u0, v0);
        // The reference integrator's own offset from eqs 8-10 at its own restitution: the
        // finite-stiffness effects (curvature, bending) that the friction error must not carry.
        const double x_ref = ref.u_plus / u0;
        const double own =
            apply_impact_law_with_restitution(c.scene.friction, x_ref, u0, v0).v_plus;
        ctx.cache[key] = json{{"v_plus", ref.v_plus},
                              {"u_plus", ref.u_plus},
                              {"restitution", x_ref},
                              {"v_plus_eqs8_10_at_own_restitution", own},
                              {"time_sticking_tau", ref.time_sticking}};
      }
      const json& ref = ctx.cache[key];
      const auto rigid = apply_impact_law(c.scene.friction, c.scene.contact_damping, u0, v0);
      const std::string regime = regime_from_v_plus(v0, mean(vplus), q);
      const std::string ref_regime = regime_from_v_plus(v0, ref.at("v_plus").get<double>(), q);
      const double vp = mean(vplus);
      const double x_eng = mean(x_own);
      r.measured = json{{"v_plus_mean", number(vp)},
                        {"v_plus_spread", number(max_of(vplus) - min_of(vplus))},
                        {"v_minus_mean", number(mean(vminus))},
                        {"u_minus_mean", number(mean(uminus))},
                        {"u_plus_mean", number(mean(uplus))},
                        {"restitution", number(x_eng)},
                        {"q_own_restitution", number(c.scene.friction * (1.0 + x_eng) * u0)},
                        {"regime", regime},
                        {"phases_with_sticking_samples", stuck},
                        {"phases_observed", vplus.size()}};
      const double vp_own = mean(vplus_own);
      r.reference = json{
          {"v_plus_reference_integrator", ref.at("v_plus")},
          {"regime_reference_integrator", ref_regime},
          {"time_sticking_tau_reference_integrator", ref.at("time_sticking_tau")},
          {"restitution_reference_integrator", ref.at("restitution")},
          {"v_plus_rigid_eqs8_10", rigid.v_plus},
          {"regime_rigid", to_string(rigid.regime)},
          {"v_plus_eqs8_10_at_engine_restitution", number(vp_own)},
          {"v_plus_eqs8_10_at_reference_restitution", ref.at("v_plus_eqs8_10_at_own_restitution")},
          {"q", q}};
      const double err = (vp - ref.at("v_plus").get<double>()) / q;
      // Friction error: the engine's offset from eqs 8-10 at its own restitution, less the
      // reference integrator's offset from eqs 8-10 at its own (the finite-kappa part).
      const double ref_offset = ref.at("v_plus").get<double>() -
                                ref.at("v_plus_eqs8_10_at_own_restitution").get<double>();
      const double err_friction = (vp - vp_own - ref_offset) / q;
      // A rigid engine is scored against the rigid closed form itself: eqs 8-10 at X(eta) from
      // its own u-, v- (no finite-kappa offset to remove), its regime against eqs 8-10's.
      const bool rigid_engine = case_yardstick(ctx, c) == Yardstick::rigid_closed_forms;
      const double vp_rigid_own = mean(vplus_rigid_own);
      const double err_rigid = (vp - vp_rigid_own) / q;
      const std::string rigid_regime = regime_from_v_plus(v0, rigid.v_plus, q);
      r.reference["v_plus_rigid_eqs8_10_at_engine_onset"] = number(vp_rigid_own);
      r.errors = json{
          {"primary", number(rigid_engine ? err_rigid : err_friction)},
          {"v_plus_friction_over_q", number(err_friction)},
          {"v_plus_vs_reference_over_q", number(err)},
          {"v_plus_vs_rigid_over_q", number((vp - rigid.v_plus) / q)},
          {"v_plus_vs_rigid_at_engine_onset_over_q", number(err_rigid)},
          {"restitution_vs_reference", number(x_eng - ref.at("restitution").get<double>())},
          {"restitution_vs_rigid_eq7", number(x_eng - X_eq7)},
          {"regime_agrees_with_reference", regime == (rigid_engine ? rigid_regime : ref_regime)}};
      const auto tol = tolerances();
      if (rigid_engine) {
        r.checks.push_back({"v_plus_vs_rigid_eqs8_10", err_rigid, kVplusTolerance, "q",
                            "v+ against eqs 8-10 at X(eta) from the engine's own u-, v- (the "
                            "rigid closed form the engine is handed); 5 % of q as for the "
                            "compliant engines",
                            true});
      } else {
        r.checks.push_back({"v_plus_vs_eqs8_10_at_own_restitution", err_friction, kVplusTolerance,
                            "q", tol[0].reason, true});
        r.checks.push_back(
            {"v_plus_vs_reference", err, kVplusTolerance, "q", tol[1].reason, false});
      }
      return closed(std::move(r), ctx, c);
    });
  }

  json summarise(const json& params, const std::vector<json>& records) const override {
    // Per engine, setting and h: regime agreement with the reference, and the plateau edges:
    // bracketed between the last slipping and first sticking v- (and by the slip lines' fit).
    std::map<std::tuple<std::string, std::string, double>, std::vector<const json*>> groups;
    for (const auto& r : records) {
      groups[{engine_label(r), setting_label(r), case_h_over_T(r.at("case"))}].push_back(&r);
    }
    json rows = json::array();
    for (auto& [k, group] : groups) {
      auto& recs = group;  // a plain reference: clang 14 cannot capture a structured binding
      std::sort(recs.begin(), recs.end(), [](const json* a, const json* b) {
        return a->at("case").at("params").at("v0").get<double>() <
               b->at("case").at("params").at("v0").get<double>();
      });
      int agree = 0, n = 0;
      std::vector<double> rev_q, fwd_q;
      auto edges = [&](const char* field, const char* where) {
        double lo_last_rev = kNaN, lo_first_stick = kNaN, hi_last_stick = kNaN, hi_first_fwd = kNaN;
        for (const auto* r : recs) {
          const double v0 = r->at("case").at("params").at("v0").get<double>();
          const auto& src = r->at(where);
          if (!src.contains(field) || !src.at(field).is_string()) continue;
          const std::string g = src.at(field).get<std::string>();
          if (g == "reverse_slip") lo_last_rev = v0;
          if (g == "stick" && std::isnan(lo_first_stick)) lo_first_stick = v0;
          if (g == "stick") hi_last_stick = v0;
          if (g == "forward_slip" && std::isnan(hi_first_fwd)) hi_first_fwd = v0;
        }
        return json{{"lower", json::array({number(lo_last_rev), number(lo_first_stick)})},
                    {"upper", json::array({number(hi_last_stick), number(hi_first_fwd)})}};
      };
      double q = kNaN, worst_friction = 0.0, worst_reference = 0.0;
      int friction_fail = 0, reference_fail = 0;
      std::vector<double> restitution;
      for (const auto* r : recs) {
        q = r->at("case").at("params").at("q").get<double>();
        // The gating error: friction at own restitution (compliant), or against the rigid
        // closed form (rigid) -- "primary" in both cases.
        const double ef = number_at(r->at("errors"), "primary");
        const double er = number_at(r->at("errors"), "v_plus_vs_reference_over_q");
        if (std::isfinite(ef)) worst_friction = std::max(worst_friction, std::abs(ef));
        if (std::isfinite(er)) worst_reference = std::max(worst_reference, std::abs(er));
        friction_fail += !(std::abs(ef) <= kVplusTolerance);
        reference_fail += !(std::abs(er) <= kVplusTolerance);
        const double x = number_at(r->at("measured"), "restitution");
        if (std::isfinite(x)) restitution.push_back(x);
        const std::string g = r->at("measured").value("regime", std::string());
        ++n;
        agree += r->at("errors").value("regime_agrees_with_reference", false);
        const double v0 = r->at("case").at("params").at("v0").get<double>();
        const double vp = number_at(r->at("measured"), "v_plus_mean");
        if (g == "reverse_slip") rev_q.push_back(vp - v0);
        if (g == "forward_slip") fwd_q.push_back(v0 - vp);
      }
      rows.push_back(json{{"engine", std::get<0>(k)},
                          {"setting", std::get<1>(k)},
                          {"h_over_T", std::get<2>(k)},
                          {"q", number(q)},
                          {"regime_agreement", agree},
                          {"impacts", n},
                          {"edges_engine", edges("regime", "measured")},
                          {"edges_reference", edges("regime_reference_integrator", "reference")},
                          {"lower_edge_from_slip_line", number(1.0 - mean(rev_q))},
                          {"upper_edge_from_slip_line", number(1.0 + mean(fwd_q))},
                          {"rigid_edges", json::array({number(1.0 - q), number(1.0 + q)})},
                          {"restitution_mean", number(mean(restitution))},
                          {"worst_friction_error_over_q", number(worst_friction)},
                          {"worst_vs_reference_over_q", number(worst_reference)},
                          {"outside_tolerance_friction", friction_fail},
                          {"outside_tolerance_vs_reference", reference_fail},
                          {"scored_against", to_string(record_yardstick(*recs.front()))}});
    }
    return json{{"groups", rows}, {"not_planned", not_planned_notes(params, records)}};
  }

  void report(ReportBuilder& out, const json& doc,
              const std::vector<json>& records) const override {
    const auto& pr = doc.at("params");
    const double u0 = pr.at("u0").get<double>(), mu = pr.at("mu").get<double>();
    const double eta = pr.at("eta").get<double>();
    const double q = mu * (1.0 + restitution_coefficient(eta)) * u0;
    const double span = pr.at("span").get<double>();
    Plot p;
    p.name = "sticking_tangential_map";
    p.caption = "Tangential impact map v+ against v- at u- = " + fmt_g(u0) + ", mu = " + fmt_g(mu) +
                ", eta = " + fmt_g(eta) +
                ": eqs 8-10 (line) with the plateau v+ = 1 between "
                "1 - q and 1 + q (dashed, q = " +
                fmt_g(q) +
                "), the reference integrator at "
                "the same kappa (circles), and each engine and setting.";
    std::string rigid, refd;
    for (int i = 0; i <= 400; ++i) {
      const double v = 1.0 + span * q * (2.0 * i / 400.0 - 1.0);  // the sweep's range
      rigid += data_row({v, apply_impact_law(mu, eta, u0, v).v_plus});
    }
    // One series per sweep: engine, mapping/bore and h (the reference engine's two h sweeps are
    // two series, never one line joining them).
    struct Sweep {
      std::string engine, mapping, bore;
      double h = 0.0;
      std::map<double, double> points;  // v- -> v+
      std::set<std::string> sources;    // the sweeps of the records it holds (one)
    };
    std::map<std::string, Sweep> sweeps;
    std::set<double> steps;
    std::map<double, double> ref;
    for (const auto& r : records) {
      const double v0 = r.at("case").at("params").at("v0").get<double>();
      const double h = case_h_over_T(r.at("case"));
      ref[v0] = number_at(r.at("reference"), "v_plus_reference_integrator");
      const std::string key = engine_label(r) + " " + setting_label(r) + " h=" + step_label(h);
      auto& sw = sweeps[key];
      sw.engine = engine_label(r);
      sw.mapping = r.at("case").at("settings").at("mapping").get<std::string>();
      sw.bore = r.at("case").at("settings").at("bore").get<std::string>();
      sw.h = h;
      sw.points[v0] = number_at(r.at("measured"), "v_plus_mean");
      sw.sources.insert(canonical(json{{"engine", r.at("case").at("engine")},
                                       {"variant", r.at("case").at("variant")},
                                       {"mapping", sw.mapping},
                                       {"bore", sw.bore},
                                       {"h_over_T", h}}));
      steps.insert(h);
    }
    for (const auto& [v, vp] : ref) refd += data_row({v, vp});
    p.data = {{"rigid", rigid}, {"ref", refd}};
    p.series.push_back(
        {"rigid", 1, 2, "eqs 8-10 (rigid)", "", "rgb 'black'", "l lw 2", {"closed form"}});
    p.series.push_back({"ref",
                        1,
                        2,
                        "reference integrator",
                        "",
                        "rgb 'black'",
                        "p pt 6 ps 1.8",
                        {"reference integrator"}});
    int i = 0;
    for (const auto& [key, sw] : sweeps) {
      const std::string blk = std::string("e") + std::to_string(i++);
      std::string rows;
      for (const auto& [v, vp] : sw.points) rows += data_row({v, vp});
      p.data.push_back({blk, rows});
      // Dash per step (solid for the finest), marker per mapping/bore, colour per engine.
      const int dash = 1 + static_cast<int>(std::distance(steps.begin(), steps.find(sw.h)));
      p.series.push_back({blk,
                          1,
                          2,
                          key,
                          sw.engine,
                          "",
                          "lp pt " + std::to_string(setting_point_type(sw.mapping, sw.bore)) +
                              " ps 0.8 dt " + std::to_string(dash),
                          {sw.sources.begin(), sw.sources.end()}});
    }
    p.xlabel = "v^- (r |omega|)";
    p.ylabel = "v^+ (r |omega|)";
    p.width = 1000;
    p.height = 520;
    p.script = "set arrow from " + fmt_g(1 - q, 8) + ", graph 0 to " + fmt_g(1 - q, 8) +
               ", graph 1 nohead dt 2 lc rgb 'gray40'\n"
               "set arrow from " +
               fmt_g(1 + q, 8) + ", graph 0 to " + fmt_g(1 + q, 8) +
               ", graph 1 nohead dt 2 lc rgb 'gray40'\n";
    out.plot(p);

    std::vector<std::vector<std::string>> rows;
    for (const auto& g : doc.at("summary").at("groups")) {
      auto br = [](const json& e) {
        return "[" + fmt_g(number_at(json{{"v", e[0]}}, "v")) + ", " +
               fmt_g(number_at(json{{"v", e[1]}}, "v")) + "]";
      };
      rows.push_back(
          {g.at("engine").get<std::string>(), g.at("setting").get<std::string>(),
           step_label(g.at("h_over_T").get<double>()),
           std::to_string(g.at("regime_agreement").get<int>()) + "/" +
               std::to_string(g.at("impacts").get<int>()),
           br(g.at("edges_engine").at("lower")) + " / " + br(g.at("edges_engine").at("upper")),
           br(g.at("edges_reference").at("lower")) + " / " +
               br(g.at("edges_reference").at("upper")),
           fmt_g(number_at(g, "lower_edge_from_slip_line")) + " / " +
               fmt_g(number_at(g, "upper_edge_from_slip_line")),
           fmt_g(1.0 - q) + " / " + fmt_g(1.0 + q), fmt_g(number_at(g, "restitution_mean")),
           fmt_g(number_at(g, "worst_friction_error_over_q"), 3) + " (" +
               std::to_string(g.value("outside_tolerance_friction", 0)) + " outside, vs " +
               g.value("scored_against", std::string("reference integrator")) + ")",
           fmt_g(number_at(g, "worst_vs_reference_over_q"), 3) + " (" +
               std::to_string(g.value("outside_tolerance_vs_reference", 0)) + " outside)"});
    }
    out.text(
        "Regimes, the same rule for every source: stick when |v+ - 1| <= 0.02 q, else reverse or "
        "forward slip by the sign of v+ - v-. Edges are bracketed by the last slipping and first "
        "sticking v- of the sweep, and estimated from the slip lines (v+ - v- averaged over the "
        "slipping impacts). Two error columns, both in units of q: the friction error (gating), "
        "v+ against eqs 8-10 at the engine's own restitution X = u+/u- and its own u-, v- of "
        "each impact, less the reference integrator's own offset from eqs 8-10 at its "
        "restitution; and v+ against the reference integrator (informational: friction and "
        "restitution together). A restitution deficit alone moves the slip lines by "
        "mu (X_engine - X) u-: the textbook mapping at a coarse step shows it in the second "
        "column and not in the first. A rigid engine (measured against the rigid closed forms) "
        "is handed X(eta): its gating error is v+ against eqs 8-10 at X(eta) from its own u-, v-, "
        "and its regimes are compared with eqs 8-10's.");
    write_not_planned(out, doc.at("summary"));
    out.table({"engine", "mapping/bore", "h", "regime agrees with reference",
               "plateau edges (engine, bracket)", "plateau edges (reference, bracket)",
               "edges from the slip lines", "1 - q / 1 + q (rigid)", "restitution X (engine)",
               "worst |friction error| / q (gating)", "worst |v+ - reference| / q"},
              rows);
    out.markdown(
        "| engine | mapping/bore | h | restitution X | worst friction error / q "
        "(gating) | worst v+ - reference / q |");
    out.markdown("|---|---|---|---|---|---|");
    for (const auto& r : rows) {
      out.markdown("| " + r[0] + " | " + r[1] + " | " + r[2] + " | " + r[8] + " | " + r[9] + " | " +
                   r[10] + " |");
    }
  }
};

}  // namespace

std::unique_ptr<Experiment> make_sticking_experiment() {
  return std::make_unique<Sticking>();
}

}  // namespace whirlbench::harness
