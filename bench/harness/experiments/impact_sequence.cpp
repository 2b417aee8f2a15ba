// Experiment "impact_sequence" (rigid engines): the whole sequence of impacts (u-, v-, u+, v+) an
// engine produces from an impacting start, against the rigid impact map (Section 3, core
// impact_sequence) run from the engine's own first impact, impact by impact, until contact or
// loss. Reported per start: the index of the first impact that departs from the map and why; over
// the grid: the minimum, median and maximum index and a count per reason.
//
// Reasons (the first that applies at the departing impact n, from the map's own sequence):
//   - zeno_accumulation: the map's impacts from n to its hand-over to continuous contact all lie
//     within one step h (the accumulation is faster than the step can sample);
//   - step_too_large: the map's flight before impact n is shorter than kResolvableSteps steps;
//   - velocity_threshold: the engine stopped bouncing (its contact n became continuous) although
//     the map's impact n leaves the wall on a flight of at least kResolvableSteps steps;
//   - mismatch: the impact was resolvable and the engine's (u+, v+) differ from the map's;
//   - agrees_to_end: no departure until the map's hand-over, its loss or the end of the run.
// Compliant engines have no rigid impact map to follow (their contact lasts): not planned.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "harness/case_support.hpp"
#include "harness/experiment.hpp"
#include "harness/report_builder.hpp"
#include "harness/scenarios.hpp"
#include "harness/stats.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/core/impact_map.hpp"

namespace whirlbench::harness {
namespace {

// |u+ - u+_map| / u-_map and |v+ - v+_map| (units of r |omega|) above which an impact departs:
// 1 %, about 25 times the observer's measurement error of a rigid impact at h = T/50 (restitution
// within 3.6e-4 of eq 7 at eta 0.1, 8e-4 at eta 0.4, `whirlbench run restitution --engines
// siconos --quick`).
constexpr double kDepartTolerance = 0.01;
// A flight shorter than this many steps cannot be resolved by a time stepper (the onset and the
// exit of the impact would fall in the same or adjacent steps).
constexpr double kResolvableSteps = 4.0;
// An engine contact lasting more than this many samples is continuous contact, not an impact: a
// rigid impact acts within one step (two samples when it straddles a step boundary).
constexpr int kImpactSamples = 3;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Impacts kept per case for the report's figure (u+ against the map, impact by impact): past
// every departure index measured on the evolution grid (at most 36, `whirlbench run
// impact_sequence --suite extended --engines siconos,box2d,dart:rigid`).
constexpr std::size_t kSeriesImpacts = 60;

const char* const kReasons[] = {"zeno_accumulation", "step_too_large", "velocity_threshold",
                                "mismatch", "agrees_to_end"};

class ImpactSequence final : public Experiment {
 public:
  std::string name() const override { return "impact_sequence"; }
  std::string description() const override {
    return "Rigid engines: the whole impact sequence (u-, v-, u+, v+) against the rigid impact "
           "map from the engine's own first impact, impact by impact, until contact or loss; the "
           "index where it departs and why (Zeno accumulation, a step too large, a velocity "
           "threshold, a mismatch) over a grid of starts.";
  }
  std::vector<ParamSpec> parameters() const override {
    return {
        {"mu", 0.2, 0.2, "1", "friction coefficient (the evolution experiment's base)"},
        {"eta", 0.005, 0.005, "1", "contact damping ratio (the evolution experiment's base)"},
        {"omegaB_over_omega", 1.15, 1.15, "1", "omegaB / |omega| (the evolution base, Fig 6)"},
        {"xi", 0.1, 0.1, "1", "bending damping ratio (the evolution experiment's base)"},
        {"u0", json::array({0.5, 1.0}), json::array({0.5}), "1",
         "normal speeds at the first impact, r |omega| (extended: the evolution map grid)",
         json::array({0.25, 0.5, 1.0, 2.0})},
        {"v0", json::array({0.0, 1.0}), json::array({0.0}), "1",
         "tangential velocities at the first impact (extended: the evolution map grid)",
         json::array({-1.0, -0.5, 0.0, 0.5, 1.0, 1.5})},
        {"h_over_T", 0.02, 0.02, "1", "time step / T"},
        {"tau_max", 150.0, 150.0, "1/omegaB", "longest run"},
    };
  }
  std::vector<ToleranceSpec> tolerances() const override {
    return {{"departure", kDepartTolerance, "1",
             "1 % of u- (normal) or of r |omega| (tangential): about 25 times the observer's "
             "measurement error of a rigid impact at T/50; informational (where the sequence "
             "departs is the finding)",
             false}};
  }

  std::vector<Case> cases(const json& pr, const json& sp,
                          const std::vector<EngineChoice>& engines) const override {
    const double mu = pr.at("mu").get<double>(), eta = pr.at("eta").get<double>();
    const double xi = pr.at("xi").get<double>(), wr = pr.at("omegaB_over_omega").get<double>();
    require_positive("impact_sequence.omegaB_over_omega", wr);
    require_in_range("impact_sequence.eta", eta, 0.0, 1.0, false, false);
    require_positive("impact_sequence.tau_max", pr.at("tau_max").get<double>());
    const double radius_ratio = sp.at("radius_ratio").get<double>();
    std::vector<Case> out;
    const auto base = base_sweep(sp);
    std::vector<EngineChoice> rigid;
    for (const auto& e : engines) {
      if (yardstick(e.capabilities) == Yardstick::rigid_closed_forms) rigid.push_back(e);
    }
    for_each_setting(rigid, base, {"matched"}, {"exact"}, [&](const Setting& st) {
      for (double u0 : pr.at("u0").get<std::vector<double>>()) {
        require_positive("impact_sequence.u0", u0);
        for (double v0 : pr.at("v0").get<std::vector<double>>()) {
          out.push_back(setting_case(name(), st, {mu, eta, xi, radius_ratio / wr},
                                     pr.at("h_over_T").get<double>(),
                                     json{{"u0", u0}, {"v0", v0}, {"tau_max", pr.at("tau_max")}},
                                     "u0=" + fmt_g(u0) + " v0=" + fmt_g(v0) + st.label));
        }
      }
    });
    return out;
  }

  CaseResult run(const Case& c, RunContext& ctx) const override {
    return guarded([&] {
      CaseResult r;
      const double u0 = c.params.at("u0").get<double>(), v0 = c.params.at("v0").get<double>();
      const double wB = c.scene.bending_frequency;
      const double h = c.settings.time_step;
      Scene s = c.scene;
      s.initial = engines::state_arriving_at_wall(s, u0, v0, 10.5 * h);
      engines::RunOptions o;
      o.duration = c.params.at("tau_max").get<double>() / wB;
      o.hold = 5.0 / wB;
      auto engine = make_engine(ctx, c);
      const auto run = engines::run_engine(*engine, s, c.settings, o);
      record_run(r, run);
      const auto& cs = run.contacts;
      if (cs.empty() || !cs.front().onset_observed) {
        r.not_observed = "no first impact observed";
        r.finalise();
        return r;
      }
      // The map from the engine's own first impact.
      const ScaledParameters p = c.scene.scaled();
      SequenceOptions so;
      so.keep_first = 100000;
      const SequenceResult map = impact_sequence(p.mu, p.eta, p.xi, p.omega_bar, cs.front().u_minus,
                                                 cs.front().v_minus, so);
      const double h_tau = h * wB;
      int agreed = 0;
      std::string reason = "agrees_to_end";
      double du = kNaN, dv = kNaN;
      const std::size_t n_map = map.first.size();
      for (std::size_t k = 0;; ++k) {
        if (k >= n_map) break;  // the map handed over, was lost or stopped: the end
        const ImpactRecord& m = map.first[k];
        const bool engine_has = k < cs.size();
        const bool engine_impact = engine_has && cs[k].ended && cs[k].samples <= kImpactSamples;
        const double flight_before = k == 0 ? kInf : m.tau - map.first[k - 1].tau;  // scaled time
        const double rest = map.contact_reached ? map.tau - m.tau : kInf;
        if (engine_impact) {
          du = std::abs(cs[k].u_plus - m.u_plus) / std::max(m.u_minus, 1e-300);
          dv = std::abs(cs[k].v_plus - m.v_plus);
          if (du <= kDepartTolerance && dv <= kDepartTolerance) {
            ++agreed;
            continue;
          }
        }
        if (!engine_has && !run.in_contact) break;  // the run ended in flight: nothing to compare
        reason = rest < h_tau                               ? "zeno_accumulation"
                 : flight_before < kResolvableSteps * h_tau ? "step_too_large"
                 : !engine_impact                           ? "velocity_threshold"
                                                            : "mismatch";
        break;
      }
      r.measured = json{{"agreed_impacts", agreed},
                        {"departure_index", agreed + 1},
                        {"reason", reason},
                        {"engine_impacts", cs.size()},
                        {"outcome", to_string(run.outcome)},
                        {"u_minus_first", cs.front().u_minus},
                        {"v_minus_first", cs.front().v_minus},
                        {"departure_u_plus_error", number(du)},
                        {"departure_v_plus_error", number(dv)}};
      r.reference = json{{"impact_map_impacts", map.impacts},
                         {"impact_map_outcome", to_string(map.outcome)},
                         {"impact_map_handed_over", map.contact_reached},
                         {"impact_map_tau_handover", map.tau},
                         {"u_min", map.u_min}};
      r.errors = json{{"primary", agreed + 1}};
      // The first impacts' u+ (r |omega|), the engine's and the map's, for the figure.
      json eu = json::array(), mu_plus = json::array();
      for (std::size_t k = 0; k < std::min(kSeriesImpacts, cs.size()); ++k)
        eu.push_back(number(cs[k].ended ? cs[k].u_plus : kNaN));
      for (std::size_t k = 0; k < std::min(kSeriesImpacts, n_map); ++k)
        mu_plus.push_back(map.first[k].u_plus);
      r.series = json{{"u_plus", eu}, {"u_plus_impact_map", mu_plus}};
      return closed(std::move(r), ctx, c);
    });
  }

  json summarise(const json&, const std::vector<json>& records) const override {
    std::map<std::string, std::vector<const json*>> by_engine;
    for (const auto& r : records) by_engine[engine_label(r) + " " + setting_label(r)].push_back(&r);
    json rows = json::array();
    for (const auto& [k, recs] : by_engine) {
      std::vector<double> idx;
      json counts = json::object();
      for (const char* reason : kReasons) counts[reason] = 0;
      for (const auto* r : recs) {
        const auto& m = r->at("measured");
        if (!m.contains("departure_index")) continue;
        idx.push_back(m.at("departure_index").get<double>());
        counts[m.at("reason").get<std::string>()] =
            counts[m.at("reason").get<std::string>()].get<int>() + 1;
      }
      std::sort(idx.begin(), idx.end());
      const double median = idx.empty() ? kNaN
                            : idx.size() % 2
                                ? idx[idx.size() / 2]
                                : 0.5 * (idx[idx.size() / 2 - 1] + idx[idx.size() / 2]);
      rows.push_back(json{{"engine", k},
                          {"starts", idx.size()},
                          {"min_index", number(idx.empty() ? kNaN : idx.front())},
                          {"median_index", number(median)},
                          {"max_index", number(idx.empty() ? kNaN : idx.back())},
                          {"reasons", counts},
                          {"scored_against", to_string(Yardstick::rigid_closed_forms)}});
    }
    return json{{"by_engine", rows},
                {"not_planned",
                 json::array({"compliant engines: their contacts last, there is no rigid impact "
                              "map to follow impact by impact"})}};
  }

  // The departure index against u0, one series per engine, setting and v0 (a sweep over u0).
  static void plot_departures(ReportBuilder& out, const std::vector<json>& records) {
    struct Series {
      std::string engine, rows;
      double v0 = 0.0;
      std::set<std::string> sweeps;
    };
    std::map<std::string, Series> series;
    std::set<double> v0s;
    for (const auto& r : records) {
      const auto& m = r.at("measured");
      if (!m.contains("departure_index")) continue;
      const auto& p = r.at("case").at("params");
      const double v0 = p.at("v0").get<double>();
      v0s.insert(v0);
      const std::string label = engine_label(r) + " " + setting_label(r) + " v0=" + fmt_g(v0);
      auto& s = series[label];
      s.engine = engine_label(r);
      s.v0 = v0;
      s.rows += data_row({p.at("u0").get<double>(), m.at("departure_index").get<double>()});
      s.sweeps.insert(sweep_of(r, {"u0"}));
    }
    if (series.empty()) return;
    Plot p;
    p.name = "impact_sequence_departure";
    p.width = 900;
    p.caption =
        "Where each rigid engine's impact sequence departs from the rigid impact map (its "
        "yardstick, run from the engine's own first impact): the index of the first impact whose "
        "u+ or v+ differ from the map's by more than 1 %, against the first impact's normal speed "
        "u0, one colour per engine, one marker per tangential velocity v0.";
    int i = 0;
    for (const auto& [label, s] : series) {
      const std::string blk = "d" + std::to_string(i++);
      p.data.push_back({blk, s.rows});
      const int k = static_cast<int>(std::distance(v0s.begin(), v0s.find(s.v0)));
      p.series.push_back({blk, 1, 2, label, s.engine, "",
                          "lp pt " + std::to_string(4 + 2 * (k % 6)) + " ps 1.1",
                          std::vector<std::string>(s.sweeps.begin(), s.sweeps.end())});
    }
    p.xlabel = "u0, the first impact's normal speed (r |omega|)";
    p.ylabel = "departure index (1)";
    p.script = "set logscale x\n";
    out.plot(p);
  }

  // Each engine's u+ impact by impact over the rigid impact map's, one panel per start (the
  // four starts spread over the grid).
  static void plot_sequences(ReportBuilder& out, const std::vector<json>& records) {
    std::map<std::pair<double, double>, std::vector<const json*>> by_start;
    for (const auto& r : records) {
      if (!r.at("series").contains("u_plus")) continue;
      const auto& p = r.at("case").at("params");
      by_start[{p.at("u0").get<double>(), p.at("v0").get<double>()}].push_back(&r);
    }
    if (by_start.empty()) return;
    Plot p;
    p.name = "impact_sequence_u_plus";
    p.width = 900;
    p.height = 620;
    p.caption =
        "u+ of each impact, engine (points, one colour per engine) over the rigid impact map "
        "(black line; the map run from the first engine's own first impact, as each engine's "
        "departure index is measured against the map from its own), for four starts spread over "
        "the grid (log scale: the map's u+ falls by X each impact until the hand-over).";
    // Four starts spread over the grid's (u0, v0) order (all of them when there are four or fewer).
    std::set<std::size_t> chosen;
    const std::size_t n = by_start.size();
    for (std::size_t i = 0; i < std::min<std::size_t>(4, n); ++i)
      chosen.insert(n <= 4 ? i : i * (n - 1) / 3);
    int b = 0;
    std::size_t index = 0;
    for (const auto& [start, recs] : by_start) {
      if (!chosen.count(index++)) continue;
      PlotPanel panel;
      panel.title = "u0=" + fmt_g(start.first) + " v0=" + fmt_g(start.second);
      panel.xlabel = "impact index (1)";
      panel.ylabel = "u+ (r |omega|)";
      panel.script = "set logscale y\nset format y '10^{%T}'\n";
      std::string maprows;
      const auto& mp = recs.front()->at("series").at("u_plus_impact_map");
      for (std::size_t k = 0; k < mp.size(); ++k)
        maprows += data_row({static_cast<double>(k + 1), mp[k].get<double>()});
      const std::string mblk = "m" + std::to_string(b++);
      p.data.push_back({mblk, maprows});
      panel.series.push_back({mblk,
                              1,
                              2,
                              "rigid impact map",
                              "",
                              "rgb 'black'",
                              "l lw 2",
                              {"rigid impact map " + panel.title}});
      for (const json* r : recs) {
        const auto& eu = r->at("series").at("u_plus");
        std::string rows;
        for (std::size_t k = 0; k < eu.size(); ++k)
          rows += data_row(
              {static_cast<double>(k + 1), eu[k].is_number() ? eu[k].get<double>() : kNaN});
        const std::string eblk = "e" + std::to_string(b++);
        p.data.push_back({eblk, rows});
        const std::string label = engine_label(*r) + " " + setting_label(*r);
        panel.series.push_back({eblk,
                                1,
                                2,
                                label,
                                engine_label(*r),
                                "",
                                "p pt 7 ps 0.8",
                                {label + " " + panel.title}});
      }
      p.panels.push_back(std::move(panel));
    }
    p.columns = 2;
    out.plot(p);
  }

  void report(ReportBuilder& out, const json& doc,
              const std::vector<json>& records) const override {
    out.text(
        "Each rigid engine's impact sequence against the rigid impact map from the engine's own "
        "first impact: the index of the first impact whose (u+, v+) differ from the map's by more "
        "than 1 % (of u- or of r |omega|), and why. zeno_accumulation: the map's remaining "
        "impacts fall within one step; step_too_large: the map's flight before it is shorter than "
        "4 steps; velocity_threshold: the engine stopped bouncing on a resolvable flight; "
        "mismatch: a resolvable impact with other values; agrees_to_end: none departs.");
    write_not_planned(out, doc.at("summary"));
    plot_departures(out, records);
    plot_sequences(out, records);
    std::vector<std::vector<std::string>> rows;
    for (const auto& r : doc.at("summary").at("by_engine")) {
      std::string counts;
      for (const char* reason : kReasons) {
        const int n = r.at("reasons").value(reason, 0);
        if (n > 0)
          counts += (counts.empty() ? "" : ", ") + std::string(reason) + " " + std::to_string(n);
      }
      rows.push_back({r.at("engine").get<std::string>(), std::to_string(r.at("starts").get<int>()),
                      fmt_g(number_at(r, "min_index")), fmt_g(number_at(r, "median_index")),
                      fmt_g(number_at(r, "max_index")), counts,
                      r.at("scored_against").get<std::string>()});
    }
    out.table({"engine", "starts", "min index", "median index", "max index", "reasons",
               "measured against"},
              rows);
    // summary.md: where each rigid engine's sequence departs from the rigid impact map.
    out.markdown(
        "| engine | starts | departure index min / median / max (vs the rigid impact map) | "
        "reasons |");
    out.markdown("|---|---|---|---|");
    for (const auto& r : rows) {
      out.markdown("| " + r[0] + " | " + r[1] + " | " + r[2] + " / " + r[3] + " / " + r[4] + " | " +
                   r[5] + " |");
    }
    std::vector<std::vector<std::string>> cases;
    for (const auto& r : records) {
      const auto& m = r.at("measured");
      if (!m.contains("departure_index")) continue;
      cases.push_back(
          {engine_label(r), r.at("case").value("label", r.value("label", std::string())),
           std::to_string(m.at("departure_index").get<int>()), m.at("reason").get<std::string>(),
           std::to_string(r.at("reference").at("impact_map_impacts").get<int>())});
    }
    out.table({"engine", "start", "departure index", "reason", "map impacts to hand-over"}, cases);
  }
};

}  // namespace

std::unique_ptr<Experiment> make_impact_sequence_experiment() {
  return std::make_unique<ImpactSequence>();
}

}  // namespace whirlbench::harness
