// Purpose: no engine's name decides how the bench treats it; its capabilities do. A quick run of
// the reference engine (onset, evolution, restitution: the experiments whose summaries, figures
// and paper claims single out an engine exact between steps) is written again with the engine
// renamed (every string value "reference" in the document, the provenance's engine name among
// them, and each case id recomputed), and both are reported. The renamed report must be the
// original with the new name: the same summary.md (cheapest setting, counts, paper claims) and
// the same figure descriptions (plots/*.json, every series' title, points and sweeps), colours
// aside (engine_colour maps a name to a colour: presentation only) and the order of lines listed
// by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "harness/experiment.hpp"

namespace {

using wbtest::json;
using wbtest::fs::path;
using whirlbench::harness::Case;

constexpr const char* kOther = "exactsim";  // a name no engine has

// Every string value (never a key) equal to from becomes to.
json renamed(const json& j, const std::string& from, const std::string& to) {
  if (j.is_object()) {
    json out = json::object();
    for (const auto& [k, v] : j.items()) out[k] = renamed(v, from, to);
    return out;
  }
  if (j.is_array()) {
    json out = json::array();
    for (const auto& v : j) out.push_back(renamed(v, from, to));
    return out;
  }
  return j.is_string() && j.get<std::string>() == from ? json(to) : j;
}

// A figure's description without its colours.
json without_colours(const json& j) {
  if (j.is_object()) {
    json out = json::object();
    for (const auto& [k, v] : j.items()) {
      if (k != "colour") out[k] = without_colours(v);
    }
    return out;
  }
  if (j.is_array()) {
    json out = json::array();
    for (const auto& v : j) out.push_back(without_colours(v));
    return out;
  }
  return j;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

std::vector<std::string> sorted_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::sort(lines.begin(), lines.end());
  return lines;
}

TEST(EngineNames, AnEngineWithTheReferencesCapabilitiesIsTreatedAsTheReference) {
  const path scratch = wbtest::fresh_dir("engine_names");
  const path a = scratch / "reference", b = scratch / "renamed";
  const auto run = wbtest::run_wb(
      "run --quick --engines reference onset evolution restitution -q "
      "--no-report --out " +
          wbtest::quote(a),
      scratch, "WHIRLBENCH_ENGINE_PATH=" WHIRLBENCH_PLUGIN_DIR);
  ASSERT_EQ(run.status, 0) << run.err;

  // The same document with the engine renamed: a plugin of another name with the reference's
  // capabilities (the provenance carries them) that measured the same numbers.
  json doc = renamed(wbtest::load(a), "reference", kOther);
  ASSERT_EQ(doc.at("provenance").at("engines").at(0).at("name"), kOther);
  for (auto& rec : doc.at("cases")) rec["id"] = Case::from_json(rec.at("case")).id();
  wbtest::fs::create_directories(b);
  {
    std::ofstream out(b / "results.json");
    out << doc.dump();
  }
  for (const path& d : {a, b}) {
    const auto rep = wbtest::run_wb("report " + wbtest::quote(d), scratch);
    ASSERT_EQ(rep.status, 0) << rep.err;
  }

  // summary.md: the same lines but for the name, in any order (rows listed by source name, as
  // the paper claims' findings are, sort the new name elsewhere).
  EXPECT_EQ(sorted_lines(replaced(wbtest::slurp(b / "summary.md"), kOther, "reference")),
            sorted_lines(wbtest::slurp(a / "summary.md")));
  int figures = 0;
  for (const auto& f : wbtest::fs::directory_iterator(a / "plots")) {
    if (f.path().extension() != ".json") continue;
    ++figures;
    const path other = b / "plots" / f.path().filename();
    ASSERT_TRUE(wbtest::fs::exists(other)) << other;
    const json mine = without_colours(json::parse(wbtest::slurp(f.path())));
    const json theirs = json::parse(
        replaced(without_colours(json::parse(wbtest::slurp(other))).dump(), kOther, "reference"));
    EXPECT_EQ(theirs, mine) << f.path().filename();
  }
  // Onset's two thresholds, restitution's two and evolution's orbits, map and trends.
  EXPECT_GE(figures, 8);
}

// Fig 6 draws a rigid engine over its own yardstick, the rigid impact map's orbit from the same
// start, not over the compliant reference integrator's. Siconos's orbit lies within a median
// 0.0008-0.005 (R - r) of the map's points and 0.028-0.063 of the integrator's (measured on eight
// of the default grid's nine orbit starts, the ninth decided at once; 2026-12-18): on the quick
// grid the map's orbit must be the nearer one for every start, and the figure must draw it (and
// not the integrator's) beside the rigid engine.
double median_distance(const json& series, const char* fx, const char* fy) {
  std::vector<double> d;
  const auto &x = series.at("x"), &y = series.at("y"), &qx = series.at(fx), &qy = series.at(fy);
  for (std::size_t i = 0; i < x.size(); ++i) {
    double best = 1e300;
    for (std::size_t k = 0; k < qx.size(); ++k)
      best = std::min(best, std::hypot(x[i].get<double>() - qx[k].get<double>(),
                                       y[i].get<double>() - qy[k].get<double>()));
    d.push_back(best);
  }
  std::sort(d.begin(), d.end());
  return d.empty() ? 0.0 : d[d.size() / 2];
}

TEST(EngineNames, RigidEnginesOrbitsAreDrawnOverTheRigidImpactMap) {
  const path scratch = wbtest::fresh_dir("rigid_orbits");
  const path out = scratch / "out";
  const auto run = wbtest::run_wb(
      "run evolution --quick --engines siconos -k orbit -q --out " + wbtest::quote(out), scratch,
      "WHIRLBENCH_ENGINE_PATH=" WHIRLBENCH_PLUGIN_DIR);
  if (run.err.find("unknown engine") != std::string::npos) GTEST_SKIP() << "no siconos plugin";
  ASSERT_EQ(run.status, 0) << run.err;
  int orbits = 0;
  const json doc = wbtest::load(out);  // kept: a range-for over a temporary's member dangles
  for (const auto& rec : doc.at("cases")) {
    const json& s = rec.at("series");
    ASSERT_TRUE(s.contains("x_impact_map")) << rec.at("label");
    if (s.at("x").size() < 3) continue;  // decided at once: nothing to compare
    ++orbits;
    const double to_map = median_distance(s, "x_impact_map", "y_impact_map");
    const double to_integrator = median_distance(s, "x_reference", "y_reference");
    EXPECT_LT(to_map, to_integrator) << rec.at("label");
    // Twice the largest median measured (0.005): the orbit of the engine's own yardstick.
    EXPECT_LT(to_map, 0.01) << rec.at("label");
  }
  EXPECT_GE(orbits, 5);
  const json fig = json::parse(wbtest::slurp(out / "plots" / "evolution_orbits_mu.json"));
  for (const auto& panel : fig.at("panels")) {
    bool map = false, integrator = false;
    for (const auto& s : panel.at("series")) {
      const std::string t = s.at("title").get<std::string>();
      map |= t.rfind("rigid impact map", 0) == 0 && s.at("points").get<int>() > 0;
      integrator |= t.rfind("reference integrator", 0) == 0;
    }
    EXPECT_TRUE(map) << panel.at("title");
    EXPECT_FALSE(integrator) << panel.at("title");
  }
}

}  // namespace
