// `reference restitution`, `reference impact`, `reference flight`: the law of impact (eqs 7-10,
// 25 corrected) and the law of flight (eq 11, Appendix B, the exact map). The formulas live in
// core/impact_law.hpp and core/flight_law.hpp; this file only maps options to calls and results
// to JSON.
#include <cmath>

#include "reference/runner.hpp"
#include "whirlbench/core/flight_law.hpp"
#include "whirlbench/core/impact_law.hpp"

namespace whirlbench::cli::reference {
namespace {

Json restitution(const Point& p) {
  const double eta = p.real("eta");
  Json j = Json::object();
  j["restitution"] = restitution_coefficient(eta);
  j["contact_duration"] = contact_duration(eta);
  j["restitution_zero_penetration"] = restitution_at_zero_penetration(eta);
  if (const Scene* s = p.scene()) {
    // The scene's M and K give the duration in seconds, tau_I sqrt(M / K), at this point's eta.
    Scene at_eta = *s;
    at_eta.contact_damping = eta;
    j["contact_duration_s"] = at_eta.contact_duration();
  }
  if (p.scene()) j["units"] = {{"contact_duration_s", "s"}};
  return j;
}

Json impact(const Point& p) {
  const ImpactOutcome o = apply_impact_law(p.real("mu"), p.real("eta"), p.real("u"), p.real("v"));
  Json j = Json::object();
  j["u_plus"] = o.u_plus;
  j["v_plus"] = o.v_plus;
  j["regime"] = std::string(to_string(o.regime));
  j["q"] = o.q;
  j["restitution"] = restitution_coefficient(p.real("eta"));
  return j;
}

Json flight(const Point& p) {
  const FlightOutcome o =
      flight_map(p.real("xi"), p.real("omega_bar"), p.real("u"), p.real("v"), flight_method(p));
  Json j = Json::object();
  j["method"] = p.text("method");
  j["evaluable"] = o.evaluable;
  if (!o.evaluable) {
    j["impact"] = nullptr;
    j["impact_note"] = "the printed formulas cannot be evaluated here (see note)";
    for (const char* k : {"tau", "u_minus", "v_minus", "dtheta"}) j[k] = nullptr;
  } else {
    j["impact"] = o.impact;
    if (o.impact) {
      j["tau"] = o.tau;
      j["u_minus"] = o.u_minus;
      j["v_minus"] = o.v_minus;
      j["dtheta"] = o.dtheta;
    } else {
      const char* why = "no further impact: the flight never returns to the wall";
      for (const char* k : {"tau", "u_minus", "v_minus", "dtheta"}) {
        j[k] = nullptr;
        j[std::string(k) + "_note"] = why;
      }
    }
  }
  j["note"] = o.note;
  return j;
}

}  // namespace

CommandSpec restitution_command() {
  return {
      .name = "restitution",
      .summary = "coefficient of restitution X(eta) (eq 7) and contact duration (eq 25 corrected)",
      .params = {eta_param()},
      .compute = restitution,
      .units =
          {
              {"restitution", "1 (u+ / u-, contact released at zero force)"},
              {"contact_duration", "sqrt(M / K)"},
              {"restitution_zero_penetration", "1 (if released at zero penetration instead)"},
          },
  };
}

CommandSpec impact_command() {
  return {
      .name = "impact",
      .summary = "the impact map (u-, v-) -> (u+, v+) and its regime (eqs 7-10)",
      .params = {mu_param(), eta_param(),
                 real_option("u", "normal speed before impact, / (r |omega|)", at_least(0.0)),
                 real_option("v",
                             "tangential velocity before impact, / (r |omega|); rolling is 1")},
      .compute = impact,
      .units = {{"u_plus", "r |omega|"}, {"v_plus", "r |omega|"}, {"q", "r |omega|"}},
  };
}

CommandSpec flight_command() {
  return {
      .name = "flight",
      .summary = "the flight map from just after an impact to just before the next (eq 11, App. B)",
      .params = {xi_param(), omega_bar_param(),
                 real_option("u", "normal speed just after the impact (inward), / (r |omega|)",
                             at_least(0.0)),
                 real_option("v", "tangential velocity just after the impact, / (r |omega|)"),
                 method_param(
                     "flight map: exact (closed-form oscillator), appendix-b (corrected), "
                     "appendix-b-printed (as printed, evaluated literally where it can be)")},
      .compute = flight,
      .units = {{"tau", "1 / omegaB"},
                {"u_minus", "r |omega|"},
                {"v_minus", "r |omega|"},
                {"dtheta", "rad"}},
  };
}

}  // namespace whirlbench::cli::reference
