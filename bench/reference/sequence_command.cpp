// `reference sequence`: the impact map (paper Section 3, Figs 5-6) iterated from (u0, v0) before a
// first impact, with the hand-over to continuous contact (Section 4). The iteration itself is
// core/impact_map.hpp.
#include "reference/runner.hpp"
#include "whirlbench/core/impact_map.hpp"

namespace whirlbench::cli::reference {
namespace {

Json sequence(const Point& p) {
  SequenceOptions o;
  o.max_impacts = static_cast<int>(std::min<long long>(p.integer("max_impacts"), 2147483647));
  o.u_min = p.real("u_min");
  o.keep_first = static_cast<int>(std::min<long long>(p.integer("keep_first"), 2147483647));
  o.flight = flight_method(p);
  const double omega_bar = p.real("omega_bar");
  const SequenceResult r = impact_sequence(p.real("mu"), p.real("eta"), p.real("xi"), omega_bar,
                                           p.real("u0"), p.real("v0"), o);
  Json j = Json::object();
  j["outcome"] = std::string(to_string(r.outcome));
  j["contact_reached"] = r.contact_reached;
  j["impacts"] = r.impacts;
  j["tau"] = r.tau;
  j["u_min"] = r.u_min;
  Json first = Json::array();
  for (const ImpactRecord& i : r.first) {
    first.push_back({{"u_minus", i.u_minus},
                     {"v_minus", i.v_minus},
                     {"u_plus", i.u_plus},
                     {"v_plus", i.v_plus},
                     {"tau", i.tau},
                     {"theta", i.theta},
                     {"regime", std::string(to_string(i.regime))}});
  }
  j["first"] = first;
  if (r.Omega_bar_0) {
    j["Omega_bar_0"] = *r.Omega_bar_0;
  } else {
    j["Omega_bar_0"] = nullptr;
    j["Omega_bar_0_note"] = "no hand-over to continuous contact";
  }
  if (r.precession) {
    Json prec = precession_json(*r.precession);
    prec["time_origin"] = "the hand-over (tau above)";
    j["precession"] = prec;
  }
  if (r.v_inf) {
    j["v_inf"] = *r.v_inf;
    // Section 3: for xi = 0 the impacts press into contact only if |v_inf| omega_bar > 1.
    j["v_inf_omega_bar"] = *r.v_inf * omega_bar;
  }
  return j;
}

}  // namespace

CommandSpec sequence_command() {
  const SequenceOptions defaults;
  return {
      .name = "sequence",
      .summary = "impacts and flights from (u0, v0) to an outcome (Section 3, Figs 5-6)",
      .params =
          {
              mu_param(),
              eta_param(),
              xi_param(),
              omega_bar_param(),
              real_option("u0", "normal speed before the first impact, / (r |omega|), at most 1e3",
                          Range{0.0, 1.0e3, false, true}),
              real_option("v0",
                          "tangential velocity before the first impact, / (r |omega|), size at "
                          "most 1e3",
                          Range{-1.0e3, 1.0e3, true, true}),
              integer_option(
                  "max-impacts",
                  "limit on impacts (reaching it: outcome undecided); at most 1e7 (work)",
                  Range{1.0, 1.0e7, true, true}, defaults.max_impacts),
              real_option("u-min", "below this u the impacts hand over to continuous contact",
                          above(0.0), defaults.u_min),
              integer_option(
                  "keep-first",
                  "how many impacts to list in 'first'; at most 1e6 (about 200 MB of JSON)",
                  Range{0.0, 1.0e6, true, true}, defaults.keep_first),
              method_param("flight map between impacts"),
          },
      .compute = sequence,
      .units = {{"tau", "1 / omegaB"},
                {"u, v", "r |omega|"},
                {"Omega_bar_0", "omegaB (scaled orbital rate theta')"},
                {"theta", "rad"}},
  };
}

}  // namespace whirlbench::cli::reference
