// Purpose: the figures compare engines honestly, checked on the data of the figures a real run
// draws (plots/<name>.json, written beside each structured figure): one colour per engine in
// every figure (and different engines in different colours), no legend entry without points,
// units on every axis label, and no series whose points come from two sweeps (the sticking map
// once joined the reference's two h sweeps with one line). Also the engine choice: a case of an
// engine's default variant hashes the variant's name (MuJoCo's default is "native"), and the
// sticking gate judges friction apart from restitution.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "harness/json_util.hpp"
#include "harness/report_builder.hpp"

namespace fs = std::filesystem;
using whirlbench::harness::json;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string exe() {
  return std::string("'") + WHIRLBENCH_EXE + "'";
}

// The engines loaded from the build tree, from `whirlbench engines`.
std::set<std::string> engines_found(const fs::path& dir) {
  const fs::path out = dir.string() + "_engines.txt";
  sh("WHIRLBENCH_ENGINE_PATH= " + exe() + " engines > '" + out.string() + "' 2>&1");
  std::set<std::string> found;
  std::istringstream in(slurp(out));
  std::string line;
  while (std::getline(in, line)) {
    const auto sp = line.find(" version ");
    if (sp != std::string::npos && line[0] != ' ') found.insert(line.substr(0, line.find(' ')));
  }
  return found;
}

class Figures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::path(::testing::TempDir()) / ("whirlbench_figures_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    found_ = engines_found(dir_);
    std::string engines = "reference";
    for (const char* e : {"ode", "bullet", "mujoco"}) {
      if (found_.count(e)) engines += std::string(",") + e;
    }
    // Two h sweeps and both mappings in the sticking map; the transients of every engine.
    status_ = sh("WHIRLBENCH_ENGINE_PATH= " + exe() +
                 " run sticking transients --quick --engines " + engines +
                 " --set sticking.points=3 --set sticking.h_over_T=0.1,0.02 "
                 "--set sticking.mappings=textbook,matched --set transients.Omega_bar_0=2.0 "
                 "--out '" +
                 dir_.string() + "' > '" + dir_.string() + ".log' 2>&1");
    for (const auto& f : fs::directory_iterator(dir_ / "plots")) {
      if (f.path().extension() == ".json")
        figures_[f.path().stem().string()] = whirlbench::harness::read_json_file(f.path());
    }
  }
  static fs::path dir_;
  static int status_;
  static std::set<std::string> found_;
  static std::map<std::string, json> figures_;
};
fs::path Figures::dir_;
int Figures::status_ = -1;
std::set<std::string> Figures::found_;
std::map<std::string, json> Figures::figures_;

}  // namespace

TEST_F(Figures, TheRunDrewTheStructuredFigures) {
  // Exit 1: some cases fail their tolerance (a finding), never 2 or 4.
  ASSERT_TRUE(status_ == 0 || status_ == 1 || status_ == 3) << slurp(dir_.string() + ".log");
  for (const char* f : {"sticking_tangential_map", "transients_Omega_bar", "transients_error"}) {
    EXPECT_TRUE(figures_.count(f)) << f;
  }
}

TEST_F(Figures, OneColourPerEngineAcrossFigures) {
  std::map<std::string, std::string> colour_of;  // engine name -> colour
  std::map<std::string, std::string> engine_of;  // colour -> engine name
  for (const auto& [name, fig] : figures_) {
    for (const auto& s : fig.at("series")) {
      const std::string label = s.at("engine").get<std::string>();
      if (label.empty()) continue;  // a yardstick
      const std::string engine = label.substr(0, label.find(':'));
      const std::string colour = s.at("colour").get<std::string>();
      const auto [it, fresh] = colour_of.emplace(engine, colour);
      EXPECT_EQ(it->second, colour) << engine << " has two colours (figure " << name << ")";
      const auto [jt, fresh2] = engine_of.emplace(colour, engine);
      EXPECT_EQ(jt->second, engine) << "engines " << jt->second << " and " << engine
                                    << " share a colour (figure " << name << ")";
    }
  }
  EXPECT_GE(colour_of.size(), 1u);
}

TEST_F(Figures, NoLegendEntryWithoutPoints) {
  for (const auto& [name, fig] : figures_) {
    for (const auto& s : fig.at("series")) {
      EXPECT_GT(s.at("points").get<int>(), 0) << name << ": " << s.at("title");
    }
    for (const auto& s : fig.at("dropped")) {
      EXPECT_EQ(s.at("points").get<int>(), 0) << name;
    }
  }
}

TEST_F(Figures, EveryAxisLabelStatesItsUnit) {
  // "quantity (unit)": "1" for a dimensionless quantity.
  for (const auto& [name, fig] : figures_) {
    for (const char* axis : {"xlabel", "ylabel"}) {
      const std::string l = fig.at(axis).get<std::string>();
      const auto open = l.rfind(" (");
      EXPECT_TRUE(!l.empty() && l.back() == ')' && open != std::string::npos && open + 3 < l.size())
          << name << " " << axis << ": '" << l << "'";
    }
  }
}

TEST_F(Figures, NoSeriesSpansTwoSweeps) {
  for (const auto& [name, fig] : figures_) {
    for (const auto& s : fig.at("series")) {
      EXPECT_EQ(s.at("sweeps").size(), 1u)
          << name << ": " << s.at("title") << " joins " << s.at("sweeps").dump();
    }
  }
  // The sticking map has one series per (engine, mapping/bore, h): the reference's two h sweeps
  // are two series.
  const auto& st = figures_.at("sticking_tangential_map");
  int reference_sweeps = 0;
  for (const auto& s : st.at("series")) reference_sweeps += s.at("engine") == "reference";
  EXPECT_EQ(reference_sweeps, 2);
}

// Friction judged apart from restitution: ODE with the textbook mapping at h = T/10 loses
// restitution (X = 0.494 against 0.746 at eta = 0.1; measured with `whirlbench run sticking`),
// which alone moves the slip lines by mu (X_eng - X) u- = -0.137 q (reverse) and +0.144 q
// (forward), outside the 5 % of q tolerance; against eqs 8-10 at its own restitution the same
// impacts are within 0.005 q. So the gate (the friction error) passes where the comparison with
// the reference's v+ fails.
TEST_F(Figures, StickingGatesOnFrictionAtTheEnginesOwnRestitution) {
  if (!found_.count("ode")) GTEST_SKIP() << "the ODE plugin is not built: NOT checked";
  const json doc = whirlbench::harness::read_json_file(dir_ / "results.json");
  int seen = 0;
  for (const auto& r : doc.at("cases")) {
    if (r.at("experiment") != "sticking" || r.at("engine") != "ode:step") continue;
    const auto& c = r.at("case");
    if (c.at("settings").at("mapping") != "textbook" || c.at("params").at("h_over_T") != 0.1)
      continue;
    const double v0 = c.at("params").at("v0").get<double>();
    if (std::abs(v0 - 1.0) < 0.5 * c.at("params").at("q").get<double>()) continue;  // sticking
    ++seen;
    const double friction = r.at("errors").at("v_plus_friction_over_q").get<double>();
    const double vs_ref = r.at("errors").at("v_plus_vs_reference_over_q").get<double>();
    EXPECT_LE(std::abs(friction), 0.05) << "v- = " << v0;
    EXPECT_GT(std::abs(vs_ref), 0.10) << "v- = " << v0;  // the restitution deficit
    EXPECT_EQ(r.at("status"), "passed") << r.at("reason");
  }
  EXPECT_EQ(seen, 2);  // v- = 1 -/+ 2 q
}

TEST_F(Figures, TheDefaultVariantIsHashedByName) {
  if (!found_.count("mujoco")) GTEST_SKIP() << "the MuJoCo plugin is not built: NOT checked";
  auto list = [&](const std::string& engines) {
    const fs::path out = dir_.string() + "_list_" + std::to_string(engines.size()) + ".txt";
    sh("WHIRLBENCH_ENGINE_PATH= " + exe() + " run restitution --quick --list-cases --engines " +
       engines + " > '" + out.string() + "' 2>/dev/null");
    return slurp(out);
  };
  const std::string by_default = list("mujoco"), native = list("mujoco:native"),
                    compensated = list("mujoco:compensated");
  // Lines: id, experiment, engine label, case label.
  ASSERT_FALSE(by_default.empty());
  EXPECT_NE(by_default.find("mujoco:native"), std::string::npos) << by_default.substr(0, 400);
  EXPECT_EQ(by_default, native);  // the same cases, the same ids
  EXPECT_NE(by_default, compensated);
  // No id of the default is an id of the compensated variant.
  std::istringstream in(by_default);
  std::string line;
  while (std::getline(in, line)) {
    const std::string id = line.substr(0, 16);
    if (id.size() == 16) {
      EXPECT_EQ(compensated.find(id), std::string::npos) << id;
    }
  }
}

// The builder itself: a series with no finite point is not drawn and gets no legend entry; the
// others are drawn in their engine's colour with their title, and the labels are set.
TEST(StructuredPlot, DropsSeriesWithoutPointsAndColoursByEngine) {
  using namespace whirlbench::harness;
  Plot p;
  p.name = "t";
  p.xlabel = "x (m)";
  p.ylabel = "y (s)";
  p.data = {{"a", data_row({0.0, 1.0}) + data_row({1.0, 2.0})},
            {"b", data_row({0.0, kNaN}) + data_row({kNaN, 1.0})}};
  p.series = {{"a", 1, 2, "ode:step matched/exact", "ode:step", "", "lp pt 7", {"s1"}},
              {"b", 1, 2, "bullet:si matched/exact", "bullet:si", "", "lp pt 7", {"s2"}}};
  const auto [script, desc] = structured_plot_script(p);
  EXPECT_NE(script.find("ode:step matched/exact"), std::string::npos) << script;
  EXPECT_EQ(script.find("bullet:si"), std::string::npos) << script;
  EXPECT_NE(script.find(engine_colour("ode:step")), std::string::npos) << script;
  EXPECT_NE(script.find("set xlabel 'x (m)'"), std::string::npos) << script;
  EXPECT_NE(script.find("set key outside"), std::string::npos) << script;
  ASSERT_EQ(desc.at("series").size(), 1u);
  EXPECT_EQ(desc.at("series")[0].at("points"), 2);
  ASSERT_EQ(desc.at("dropped").size(), 1u);
  EXPECT_EQ(engine_colour("ode:step"), engine_colour("ode:quickstep"));
  EXPECT_NE(engine_colour("ode"), engine_colour("bullet"));
}
