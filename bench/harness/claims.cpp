// The report's "paper claims" section, computed from a run's summaries (onset and evolution):
// each claim of the paper's abstract and Section 5 with what the rigid closed forms, the
// reference integrator at the same kappa and each engine show.
//
// Sources: "<name> engine" (the reference engine) is an engine exact between steps (EngineInfo
// capability exact_between_steps, from the provenance), i.e. the exact integrator run as an
// engine plugin, through the same observer, bisection and grids as every engine (a check of the
// bench's measurement chain);
// "reference integrator" is the same integrator called directly as the yardstick each engine is
// scored against (onset: a finer bisection, reference_iterations); "impact map (rigid)" and
// "eq 20 (rigid limit)" are the closed forms.
//
// A finding counts as evidence only from a source that meets the claim's precondition: the
// friction and contact-damping trends and every onset threshold (eq 20 is the limit of Coulomb
// sliding at mu N) need Coulomb friction (EngineInfo::coulomb_friction, carried in the
// provenance). An engine without it gets "not evidence" with the reason, never supports or
// contradicts: MuJoCo's friction grows with its contact damping b = 2 eta omega, so a rising
// precession fraction with eta says nothing about the paper's wall.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "harness/experiment.hpp"
#include "harness/report.hpp"
#include "harness/report_builder.hpp"

namespace whirlbench::harness {
namespace {

// Eq 20's band: 2 %, twice the onset experiment's 1 % tolerance on each threshold, beyond the
// O(1/kappa) finite-stiffness shift of the onset (1e-4 at kappa = 1e4).
constexpr double kEq20Band = 0.02;

const json* experiment(const json& doc, const std::string& name) {
  for (const auto& e : doc.at("experiments")) {
    if (e.at("name") == name) return &e;
  }
  return nullptr;
}

// The engine of an engine label ("mujoco:native" -> "mujoco"); "" for a yardstick source.
std::string engine_of(const std::string& label) {
  if (label == "reference integrator" || label == "impact map (rigid)" ||
      label == "eq 20 (rigid limit)") {
    return "";
  }
  return label.substr(0, label.find(':'));
}

// A capability flag of the variant a label names ("ode:quickstep"; no variant: the engine's
// first), from the provenance's per-variant capabilities (an engine-level flag in documents
// written before capabilities were per variant); `otherwise` for a yardstick source or an engine
// not in the provenance.
bool declares(const json& doc, const std::string& label, const char* flag, bool otherwise) {
  const std::string e = engine_of(label);
  if (e.empty()) return otherwise;
  const auto colon = label.find(':');
  const std::string variant = colon == std::string::npos ? "" : label.substr(colon + 1);
  const json prov = doc.value("provenance", json::object());
  for (const auto& info : prov.value("engines", json::array())) {
    if (info.value("name", std::string()) != e) continue;
    const json variants = info.value("variants", json::array());
    for (std::size_t k = 0; k < variants.size(); ++k) {
      const json& v = variants[k];
      if (!v.is_object()) break;
      if (v.value("name", std::string()) == variant || (variant.empty() && k == 0)) {
        return v.value(flag, otherwise);
      }
    }
    return info.value(flag, otherwise);
  }
  return otherwise;
}

// How a source is shown: an engine exact between steps (the exact integrator run as an engine
// plugin) as "<name> engine", apart from the yardstick integrator it is.
std::string display(const json& doc, const std::string& label) {
  return declares(doc, label, "exact_between_steps", false) ? label + " engine" : label;
}

// Why a source's finding is not evidence for a claim needing Coulomb friction ("" if it is).
// Engines not in the provenance are taken as Coulomb.
std::string coulomb_precondition(const json& doc, const std::string& label) {
  if (declares(doc, label, "coulomb_friction", true)) return "";
  return "the claim needs Coulomb friction (sticking inside the cone, sliding at mu N) and " +
         engine_of(label) +
         "'s friction is not Coulomb (EngineInfo coulomb_friction = false): its trend "
         "is a property of its own friction model";
}

json finding(const json& doc, const std::string& label, const std::string& suffix,
             std::string verdict, std::string evidence, bool needs_coulomb) {
  if (needs_coulomb) {
    const std::string why = coulomb_precondition(doc, label);
    if (!why.empty()) {
      evidence = "would be '" + verdict + "': " + evidence;
      verdict = "not evidence";
      return json{{"source", display(doc, label) + suffix},
                  {"verdict", verdict},
                  {"reason", why},
                  {"evidence", evidence}};
    }
  }
  return json{{"source", display(doc, label) + suffix},
              {"verdict", verdict},
              {"reason", ""},
              {"evidence", evidence}};
}

// An onset summary row of an engine exact between steps (scored against itself: its setting,
// "exact integrator", is not shown).
bool scored_against_itself(const json& row) {
  return row.value("scored_against", std::string()) == to_string(Yardstick::self);
}

// Onset thresholds grouped by source: {source -> {(start, fixed value) -> [(varied, threshold)]}}.
// vary = "mu" groups by xi; vary = "xi" groups by mu. Rolling starts only (the threshold on
// omega_bar, eq 20's subject).
using Series = std::map<double, std::vector<std::pair<double, double>>>;

std::map<std::string, Series> onset_series(const json& rows, const std::string& vary) {
  std::map<std::string, Series> out;
  std::set<std::string> ref_done;
  const std::string fixed = vary == "mu" ? "xi" : "mu";
  for (const auto& r : rows) {
    if (r.at("start") != "rolling") continue;
    const double f = r.at(fixed).get<double>(), v = r.at(vary).get<double>();
    const std::string src =
        r.at("engine").get<std::string>() +
        (scored_against_itself(r) ? std::string() : " " + r.at("setting").get<std::string>());
    out[src][f].push_back({v, number_at(r, "threshold")});
    const std::string rk = fmt_g(f) + "/" + fmt_g(v);
    if (!ref_done.count(rk)) {
      ref_done.insert(rk);
      out["reference integrator"][f].push_back({v, number_at(r, "reference")});
      out["eq 20 (rigid limit)"][f].push_back({v, r.at("eq20").get<double>()});
    }
  }
  return out;
}

// "decreasing"/"increasing"/"flat"/"mixed" over each group; the evidence as text.
std::pair<std::string, std::string> monotone(const Series& s, const std::string& vary,
                                             const std::string& fixed) {
  bool any = false, all_dec = true, all_inc = true;
  std::string evidence;
  for (auto [f, pts] : s) {
    std::sort(pts.begin(), pts.end());
    if (pts.size() < 2) continue;
    any = true;
    std::string e = fixed + " " + fmt_g(f) + ": ";
    for (std::size_t i = 0; i < pts.size(); ++i) {
      e += (i ? " -> " : "") + fmt_g(pts[i].second, 4);
      if (i && !(pts[i].second < pts[i - 1].second)) all_dec = false;
      if (i && !(pts[i].second > pts[i - 1].second)) all_inc = false;
    }
    e += " as " + vary + " " + fmt_g(pts.front().first) + " -> " + fmt_g(pts.back().first);
    evidence += (evidence.empty() ? "" : "; ") + e;
  }
  if (!any) return {"no data", "needs at least two values of " + vary + " in the onset grid"};
  return {all_dec ? "decreasing" : all_inc ? "increasing" : "mixed", evidence};
}

json trend_findings(const json& doc, const json* evo, const std::string& parameter,
                    const std::string& favoured, bool needs_coulomb) {
  json out = json::array();
  if (!evo) return out;
  for (const auto& t : evo->at("summary").at("trends")) {
    if (t.at("parameter") != parameter) continue;
    for (const auto& s : t.at("sources")) {
      const std::string dir = s.at("direction").get<std::string>();
      std::string fr;
      for (std::size_t i = 0; i < s.at("precession_fraction").size(); ++i) {
        const auto& f = s.at("precession_fraction")[i];
        fr += (i ? ", " : "") + parameter + "=" + fmt_g(t.at("values")[i].get<double>()) + ": " +
              (f.is_number() ? fmt_g(f.get<double>(), 3) : std::string("n/a"));
      }
      const std::string verdict = dir == favoured                      ? "supports"
                                  : dir == "flat"                      ? "no effect seen"
                                  : dir == "mixed" || dir == "no data" ? dir
                                                                       : "contradicts";
      out.push_back(finding(doc, s.at("source").get<std::string>(), " (evolution)", verdict,
                            "precession fraction over " +
                                std::to_string(t.at("grid_states").get<std::size_t>()) +
                                " initial states: " + fr + " (" + dir + ")",
                            needs_coulomb));
    }
  }
  return out;
}

json onset_findings(const json& doc, const json* onset, const std::string& vary,
                    const std::string& wanted) {
  json out = json::array();
  if (!onset) return out;
  const std::string fixed = vary == "mu" ? "xi" : "mu";
  for (const auto& [src, s] : onset_series(onset->at("summary").at("thresholds"), vary)) {
    const auto [dir, evidence] = monotone(s, vary, fixed);
    const std::string verdict = dir == wanted                        ? "supports"
                                : dir == "no data" || dir == "mixed" ? dir
                                                                     : "contradicts";
    // Every onset threshold is the limit of Coulomb sliding (eq 20): Coulomb friction needed.
    out.push_back(
        finding(doc, src, " (onset)", verdict, "threshold on omega_bar " + evidence, true));
  }
  return out;
}

void append(json& into, const json& more) {
  for (const auto& m : more) into.push_back(m);
}

}  // namespace

json paper_claims(const json& doc) {
  const json* onset = experiment(doc, "onset");
  const json* evo = experiment(doc, "evolution");
  json claims = json::array();
  auto add_claim = [&](const char* claim, const char* how, json findings) {
    claims.push_back(json{{"claim", claim}, {"how", how}, {"findings", std::move(findings)}});
  };

  // A parameter's onset findings (the threshold's direction) and evolution findings (the
  // precession fraction's), in that order.
  auto onset_and_trend = [&](const std::string& parameter, const std::string& threshold,
                             const std::string& fraction, bool trend_needs_coulomb) {
    json f = onset_findings(doc, onset, parameter, threshold);
    append(f, trend_findings(doc, evo, parameter, fraction, trend_needs_coulomb));
    return f;
  };

  const json f1 = onset_and_trend("mu", "decreasing", "increasing", true);
  add_claim("Friction favours precession",
            "Onset: the threshold on omega_bar falls as mu rises (xi fixed). "
            "Evolution: the fraction of initial impact states that end in rolling "
            "precession rises with mu (other parameters at Fig 6's base). "
            "Precondition: Coulomb friction (mu is Coulomb's coefficient).",
            f1);

  json f2 = trend_findings(doc, evo, "eta", "increasing", true);
  add_claim("Contact damping favours precession",
            "Evolution: the precession fraction rises with eta. (eta does not "
            "enter eq 20: it acts only through the way impacts accumulate into "
            "contact.) Precondition: Coulomb friction (a friction law that depends "
            "on the contact damping, as MuJoCo's does through b = 2 eta omega, "
            "confounds the trend).",
            f2);

  json f3 = trend_findings(doc, evo, "omegaB_over_omega", "decreasing", false);
  add_claim("Bending stiffness opposes precession",
            "Evolution: the precession fraction falls as omegaB/omega rises. (By "
            "eq 21 the dimensional spin threshold is proportional to omegaB.)",
            f3);

  const json f4 = onset_and_trend("xi", "increasing", "decreasing", false);
  add_claim("Bending damping opposes precession",
            "Onset: the threshold rises with xi (mu fixed). Evolution: the "
            "precession fraction falls as xi rises. Precondition for the onset "
            "findings: Coulomb friction (the threshold is the limit of sliding at "
            "mu N).",
            f4);

  json f5 = json::array();
  if (onset) {
    // source label (engine label + setting, start) -> (engine label, deviations from eq 20)
    std::map<std::string, std::pair<std::string, std::vector<double>>> dev;
    std::set<std::string> ref_done;
    for (const auto& r : onset->at("summary").at("thresholds")) {
      const double lim = r.at("eq20").get<double>();
      const std::string start = r.at("start").get<std::string>();
      const std::string eng = r.at("engine").get<std::string>();
      const std::string src =
          eng +
          (scored_against_itself(r) ? std::string() : " " + r.at("setting").get<std::string>());
      auto& d = dev[src + "|" + start];
      d.first = eng;
      d.second.push_back(number_at(r, "threshold") / lim - 1.0);
      const std::string rk =
          start + fmt_g(r.at("mu").get<double>()) + "/" + fmt_g(r.at("xi").get<double>());
      if (!ref_done.count(rk)) {
        ref_done.insert(rk);
        auto& y = dev["reference integrator|" + start];
        y.first = "reference integrator";
        y.second.push_back(number_at(r, "reference") / lim - 1.0);
      }
    }
    for (const auto& [key, ed] : dev) {
      const auto& [eng, d] = ed;
      double m = 0.0;
      bool finite = !d.empty();
      for (double x : d) {
        if (!std::isfinite(x))
          finite = false;
        else
          m = std::max(m, std::abs(x));
      }
      const std::string verdict = !finite          ? "not bracketed everywhere"
                                  : m <= kEq20Band ? "supports"
                                                   : "deviates";
      const auto bar = key.find('|');
      const std::string shown = key.substr(0, bar), start = key.substr(bar + 1);
      json f = finding(doc, eng, "", verdict,
                       "largest |threshold / eq 20 - 1| over " + std::to_string(d.size()) +
                           " (mu, xi) points: " + fmt_g(100.0 * m, 3) + " %",
                       true);
      f["source"] = display(doc, shown) + " (" + start + " start)";
      f5.push_back(f);
    }
  }
  add_claim("Eq 20 is the onset of precession",
            "Onset: each bisected threshold against eq 20, omega_bar_lim = xi/mu + "
            "sqrt(1 + (xi/mu)^2); 'supports' when every point is within 2 % (the "
            "finite-stiffness shift is O(1/kappa)). Precondition: Coulomb friction "
            "(eq 20 is the limit of sliding at mu N).",
            f5);
  return claims;
}

}  // namespace whirlbench::harness
