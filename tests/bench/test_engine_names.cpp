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

}  // namespace
