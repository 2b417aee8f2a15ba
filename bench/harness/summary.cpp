#include "harness/summary.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "harness/scenarios.hpp"
#include "harness/stats.hpp"

namespace whirlbench::harness {
namespace {

bool informational(const json& experiment_doc) {
  const auto& t = experiment_doc.value("tolerances", json::array());
  if (t.empty()) return false;
  return std::none_of(t.begin(), t.end(), [](const json& x) { return x.value("gating", true); });
}

void add(json& counts, const std::string& status) {
  counts[status] = counts.value(status, 0) + 1;
}

}  // namespace

json case_setting(const json& rec) {
  const auto& c = rec.at("case");
  const auto& s = c.at("settings");
  // The record's yardstick says what the setting is (never the engine's name): the exact
  // integrator scored against itself, a rigid engine (no contact mapping), or a compliant one.
  const Yardstick yardstick = record_yardstick(rec);
  const bool exact = yardstick == Yardstick::self;
  const bool rigid = yardstick == Yardstick::rigid_closed_forms;
  json out;
  out["variant"] = c.value("variant", std::string());
  out["mapping"] = exact   ? std::string("-")
                   : rigid ? std::string("rigid")
                           : s.at("mapping").get<std::string>();
  out["bore"] = exact ? std::string("-") : s.at("bore").get<std::string>();
  out["facets"] = s.value("facets", 0);
  const double h = case_h_over_T(c);
  out["h_over_T"] = number(h);
  out["iterations"] = s.value("solver_iterations", 0);
  // An engine exact between steps has no constraint solver: its iterations do not apply.
  out["exact_integrator"] = exact;
  std::string why;
  if (!exact) {
    if (out["mapping"] == "textbook") why += "textbook mapping";
    if (out["bore"] == "faceted") why += std::string(why.empty() ? "" : ", ") + "faceted bore";
    // A step above T/20 (a relative margin of 1e-9 keeps T/20 itself recommended).
    if (h > kStressStepOverT * (1.0 + 1e-9))
      why += std::string(why.empty() ? "" : ", ") + "h above T/20";
  }
  out["stress"] = !why.empty();
  out["stress_reason"] = why;
  std::string label;
  if (exact) {
    label = "exact integrator, samples every " + step_label(h);
  } else {
    const std::string v = out["variant"].get<std::string>();
    label = (v.empty() ? std::string() : v + ", ") + out["mapping"].get<std::string>() + "/" +
            out["bore"].get<std::string>() +
            (out["bore"] == "faceted" ? " (" + std::to_string(out["facets"].get<int>()) + ")"
                                      : std::string()) +
            ", h = " + step_label(h) + ", " + std::to_string(out["iterations"].get<int>()) +
            " iterations";
  }
  out["label"] = label;
  return out;
}

json settings_summary(const json& doc) {
  json info = json::array();
  std::vector<std::string> experiments_in_order;
  for (const auto& e : doc.at("experiments")) {
    experiments_in_order.push_back(e.at("name").get<std::string>());
    if (informational(e)) info.push_back(e.at("name"));
  }
  auto is_info = [&](const std::string& x) {
    return std::find(info.begin(), info.end(), x) != info.end();
  };
  // Engines (names for the cheapest table, labels for the counts), in order of appearance.
  std::vector<std::string> names, labels;
  for (const auto& r : doc.at("cases")) {
    const auto n = r.at("case").at("engine").get<std::string>();
    const auto l = r.at("engine").get<std::string>();
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    if (std::find(labels.begin(), labels.end(), l) == labels.end()) labels.push_back(l);
  }

  json cheapest = json::array();
  for (const auto& x : experiments_in_order) {
    if (is_info(x)) continue;
    for (const auto& n : names) {
      struct Group {
        json setting;
        int ran = 0, passed = 0;
        double cpu = 0.0, sim = 0.0;
        bool timed = true;
      };
      std::map<std::string, Group> groups;
      for (const auto& r : doc.at("cases")) {
        if (r.at("experiment") != x || r.at("case").at("engine") != n) continue;
        const json s = case_setting(r);
        auto& g = groups[s.at("label").get<std::string>()];
        g.setting = s;
        const std::string st = r.at("status").get<std::string>();
        if (st == "skipped") continue;
        ++g.ran;
        g.passed += st == "passed";
        const json t = r.value("timing", json::object());
        const double cpu = number_at(t, "engine_cpu_s"), sim = number_at(t, "simulated_s");
        if (std::isfinite(cpu) && std::isfinite(sim)) {
          g.cpu += cpu;
          g.sim += sim;
        } else {
          g.timed = false;
        }
      }
      if (groups.empty()) continue;
      std::vector<const Group*> ok;
      int tried = 0;
      for (const auto& [label, g] : groups) {
        if (g.ran == 0) continue;
        ++tried;
        if (g.passed == g.ran) ok.push_back(&g);
      }
      // Deterministic order: largest h, fewest iterations, recommended first, then the name.
      std::sort(ok.begin(), ok.end(), [](const Group* a, const Group* b) {
        const double ha = number_at(a->setting, "h_over_T"), hb = number_at(b->setting, "h_over_T");
        if (ha != hb) return ha > hb;
        const int ia = a->setting.at("iterations").get<int>();
        const int ib = b->setting.at("iterations").get<int>();
        if (ia != ib) return ia < ib;
        const bool sa = a->setting.at("stress").get<bool>(),
                   sb = b->setting.at("stress").get<bool>();
        if (sa != sb) return !sa;
        return a->setting.at("label").get<std::string>() <
               b->setting.at("label").get<std::string>();
      });
      json best = nullptr;
      if (!ok.empty()) {
        const Group& g = *ok.front();
        best = g.setting;
        best["cases"] = g.ran;
        best["engine_cpu_s_per_simulated_s"] =
            g.timed && g.sim > 0.0 ? number(g.cpu / g.sim) : json(nullptr);
      }
      cheapest.push_back(json{{"engine", n},
                              {"experiment", x},
                              {"settings_tried", tried},
                              {"settings_passing", ok.size()},
                              {"best", best}});
    }
  }

  json counts = json::array();
  for (const auto& l : labels) {
    for (const auto& x : experiments_in_order) {
      json rec = json::object(), str = json::object(), inf = json::object();
      bool any = false;
      for (const auto& r : doc.at("cases")) {
        if (r.at("experiment") != x || r.at("engine") != l) continue;
        any = true;
        const std::string st = r.at("status").get<std::string>();
        if (is_info(x)) {
          // A measurement: only its health is a verdict.
          add(inf, st == "unhealthy" || st == "skipped" || st == "error" ? st : "measured");
        } else if (case_setting(r).at("stress").get<bool>()) {
          add(str, st);
        } else {
          add(rec, st);
        }
      }
      if (!any) continue;
      counts.push_back(json{{"engine", l},
                            {"experiment", x},
                            {"informational", is_info(x)},
                            {"recommended", rec},
                            {"stress", str},
                            {"measured", inf}});
    }
  }

  json unhealthy = json::array(), error = json::array();
  for (const auto& r : doc.at("cases")) {
    const CaseStatus st = parse_case_status(r.at("status").get<std::string>());
    if (st != CaseStatus::unhealthy && st != CaseStatus::error) continue;
    (st == CaseStatus::error ? error : unhealthy)
        .push_back(json{{"id", r.at("id")},
                        {"engine", r.at("engine")},
                        {"experiment", r.at("experiment")},
                        {"label", r.at("label")},
                        {"reason", r.at("reason")},
                        {"command", r.at("command")}});
  }
  return json{{"informational", info},
              {"stress_rule",
               "textbook mapping, faceted bore, or h above T/20 (T = pi sqrt(M/K), the contact "
               "duration scale)"},
              {"cheapest", cheapest},
              {"counts", counts},
              {"unhealthy", unhealthy},
              {"error", error}};
}

}  // namespace whirlbench::harness
