// Purpose: the figures compare engines honestly, checked on the data of the figures a real run
// of every experiment draws (plots/<name>.json, written beside each structured figure): every
// figure is structured, one colour per engine in every figure (and different engines in
// different colours; ten and more engines by name), no legend entry without points, units on
// every axis label, the legend outside the data and ranges fitted to it, no series whose points
// come from two sweeps (the sticking map once joined the reference's two h sweeps with one
// line), each engine's orbit over the reference integrator's from the same start (Fig 6) and its
// Omega_bar(tau) over the closed form (Fig 7). Also the engine choice: a case of an
// engine's default variant hashes the variant's name (MuJoCo's default is "native"), and the
// sticking gate judges friction apart from restitution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "cli_support.hpp"
#include "harness/experiment.hpp"
#include "harness/json_util.hpp"
#include "harness/report_builder.hpp"

using namespace wbtest;

namespace {

class Figures : public ::testing::Test {
 public:
  static void SetUpTestSuite() {
    dir_ = fresh_path("figures");
    found_ = engines_found(dir_);
    std::string engines = "reference";
    // Box2D: a rigid engine (the cheapest), whose figures are drawn against the rigid yardsticks.
    for (const char* e : {"ode", "ode:quickstep", "bullet", "mujoco", "box2d"}) {
      const std::string name(e);
      if (found_.count(name.substr(0, name.find(':')))) engines += "," + name;
    }
    // Every experiment (quick grids); two h sweeps and both mappings in the sticking map.
    status_ = sh(wb_command() + " run --quick --jobs 2 --engines " + engines +
                 " --set sticking.points=3 --set sticking.h_over_T=0.1,0.02 "
                 "--set sticking.mappings=textbook,matched --set transients.Omega_bar_0=2.0 "
                 "--out '" +
                 dir_.string() + "' > '" + dir_.string() + ".log' 2>&1");
    for (const auto& f : fs::directory_iterator(dir_ / "plots")) {
      if (f.path().extension() == ".json")
        figures_[f.path().stem().string()] = whirlbench::harness::read_json_file(f.path());
      if (f.path().extension() == ".png") drawn_.insert(f.path().stem().string());
    }
  }
  // The panels of a figure: itself when it has one.
  static std::vector<json> panels(const json& fig) {
    if (!fig.contains("panels")) return {fig};
    return fig.at("panels").get<std::vector<json>>();
  }
  static std::set<std::string> drawn_;
  static fs::path dir_;
  static int status_;
  static std::set<std::string> found_;
  static std::map<std::string, json> figures_;
};
fs::path Figures::dir_;
int Figures::status_ = -1;
std::set<std::string> Figures::found_;
std::map<std::string, json> Figures::figures_;
std::set<std::string> Figures::drawn_;

}  // namespace

namespace {

// The checks, on the one quick run of every experiment that the fixture makes (one run: each
// check is a function called by the single test below).
const fs::path& dir_ = Figures::dir_;
const int& status_ = Figures::status_;
const std::set<std::string>& found_ = Figures::found_;
const std::map<std::string, json>& figures_ = Figures::figures_;
const std::set<std::string>& drawn_ = Figures::drawn_;
std::vector<json> panels(const json& fig) {
  return Figures::panels(fig);
}

void EveryFigureIsStructured() {
  // Exit 1: some cases fail their tolerance (a finding), never 2 or 4.
  ASSERT_TRUE(status_ == 0 || status_ == 1 || status_ == 3) << slurp(dir_.string() + ".log");
  for (const char* f :
       {"restitution_vs_eta", "restitution_error_vs_h", "sticking_tangential_map", "onset_rolling",
        "onset_rolling_absolute", "onset_sliding", "onset_sliding_absolute", "transients_Omega_bar",
        "transients_error", "evolution_orbits_mu", "evolution_orbits_eta",
        "evolution_orbits_omegaB_over_omega", "evolution_orbits_xi", "evolution_outcome_map",
        "evolution_trends", "convergence_impact", "convergence_precession", "work_precision_impact",
        "work_precision_precession"}) {
    EXPECT_TRUE(figures_.count(f)) << f;
  }
  // Every figure drawn has its description: none is drawn from a hand-written plot command.
  for (const auto& name : drawn_) EXPECT_TRUE(figures_.count(name)) << name << " is not structured";
}

void OneColourPerEngineAcrossFigures() {
  std::map<std::string, std::string> colour_of;  // engine name -> colour
  std::map<std::string, std::string> engine_of;  // colour -> engine name
  std::set<std::string> labels;                  // engine labels seen
  for (const auto& [name, fig] : figures_) {
    for (const auto& panel : panels(fig)) {
      for (const auto& s : panel.at("series")) {
        const std::string label = s.at("engine").get<std::string>();
        if (label.empty()) continue;  // a yardstick
        labels.insert(label);
        const std::string engine = label.substr(0, label.find(':'));
        const std::string colour = s.at("colour").get<std::string>();
        const auto [it, fresh] = colour_of.emplace(engine, colour);
        EXPECT_EQ(it->second, colour) << engine << " has two colours (figure " << name << ")";
        const auto [jt, fresh2] = engine_of.emplace(colour, engine);
        EXPECT_EQ(jt->second, engine) << "engines " << jt->second << " and " << engine
                                      << " share a colour (figure " << name << ")";
      }
    }
  }
  EXPECT_GE(colour_of.size(), 1u);
  // Two variants of one engine (ode:step, ode:quickstep) share its colour.
  if (found_.count("ode")) {
    EXPECT_TRUE(labels.count("ode:step") && labels.count("ode:quickstep"));
  }
}

void NoLegendEntryWithoutPoints() {
  int dropped = 0;
  for (const auto& [name, fig] : figures_) {
    for (const auto& panel : panels(fig)) {
      for (const auto& s : panel.at("series")) {
        EXPECT_GT(s.at("points").get<int>(), 0) << name << ": " << s.at("title");
      }
      for (const auto& s : panel.at("dropped")) {
        EXPECT_EQ(s.at("points").get<int>(), 0) << name;
        ++dropped;
      }
    }
  }
  // The outcome map has a series per outcome in every panel, most of them empty: not drawn.
  EXPECT_GT(dropped, 0);
}

void EveryAxisLabelStatesItsUnit() {
  // "quantity (unit)": "1" for a dimensionless quantity.
  for (const auto& [name, fig] : figures_) {
    for (const auto& panel : panels(fig)) {
      for (const char* axis : {"xlabel", "ylabel"}) {
        const std::string l = panel.at(axis).get<std::string>();
        const auto open = l.rfind(" (");
        EXPECT_TRUE(!l.empty() && l.back() == ')' && open != std::string::npos &&
                    open + 3 < l.size())
            << name << " " << axis << ": '" << l << "'";
      }
    }
  }
}

void LegendsOutsideTheDataAndRangesFittedToIt() {
  for (const auto& [name, fig] : figures_) {
    EXPECT_EQ(fig.at("key").get<std::string>().rfind("outside", 0), 0u) << name;
    const std::string gp = slurp(dir_ / "plots" / (name + ".gp"));
    std::size_t panels_n = panels(fig).size(), keys = 0, fits = 0;
    for (std::size_t at = 0; (at = gp.find("\nset key outside", at)) != std::string::npos; ++at)
      ++keys;
    for (std::size_t at = 0; (at = gp.find("\nset autoscale fix", at)) != std::string::npos; ++at)
      ++fits;
    EXPECT_EQ(keys, panels_n) << name;
    EXPECT_EQ(fits, panels_n) << name;
  }
}

void NoSeriesSpansTwoSweeps() {
  for (const auto& [name, fig] : figures_) {
    for (const auto& panel : panels(fig)) {
      for (const auto& s : panel.at("series")) {
        EXPECT_EQ(s.at("sweeps").size(), 1u)
            << name << ": " << s.at("title") << " joins " << s.at("sweeps").dump();
      }
    }
  }
  // The sticking map has one series per (engine, mapping/bore, h): the reference's two h sweeps
  // are two series.
  const auto& st = figures_.at("sticking_tangential_map");
  int reference_sweeps = 0;
  for (const auto& s : st.at("series")) reference_sweeps += s.at("engine") == "reference";
  EXPECT_EQ(reference_sweeps, 2);
}

// Fig 6: in every orbit panel, each engine's orbit is drawn after (over) the reference
// integrator's orbit from the same start; the trends over their yardsticks; Fig 7: each
// engine's Omega_bar(tau) after the closed form.
void EnginesOverTheirYardsticks() {
  int orbit_panels = 0;
  for (const auto& [name, fig] : figures_) {
    if (name.rfind("evolution_orbits_", 0) != 0) continue;
    for (const auto& panel : panels(fig)) {
      int yard_at = -1, i = 0, engines = 0;
      for (const auto& s : panel.at("series")) {
        const std::string t = s.at("title").get<std::string>();
        if (t.rfind("reference integrator", 0) == 0) {
          EXPECT_EQ(yard_at, -1) << name << " " << panel.at("title") << ": two reference orbits";
          yard_at = i;
        }
        if (!s.at("engine").get<std::string>().empty()) {
          ++engines;
          EXPECT_GE(yard_at, 0) << name << " " << panel.at("title") << ": " << t
                                << " without the reference orbit under it";
        }
        ++i;
      }
      EXPECT_GE(engines, 1) << name << " " << panel.at("title");
      ++orbit_panels;
    }
  }
  EXPECT_EQ(orbit_panels, 8);  // 4 parameters x 2 values (quick grid)
  // The trends: the reference integrator and the rigid map under every engine's curve.
  for (const auto& panel : panels(figures_.at("evolution_trends"))) {
    bool engine_seen = false;
    for (const auto& s : panel.at("series")) {
      const bool engine = !s.at("engine").get<std::string>().empty();
      EXPECT_FALSE(!engine && engine_seen)
          << panel.at("title") << ": " << s.at("title") << " drawn over an engine";
      engine_seen = engine_seen || engine;
    }
  }
  const auto& tr = figures_.at("transients_Omega_bar");
  bool closed_form = false;
  int engines = 0;
  for (const auto& s : tr.at("series")) {
    if (s.at("title") == "eqs 22-24 (closed form)") closed_form = true;
    if (!s.at("engine").get<std::string>().empty()) {
      ++engines;
      EXPECT_TRUE(closed_form) << s.at("title") << " drawn before the closed form";
    }
  }
  EXPECT_GE(engines, 1);
}

// Rigid engines (the records scored against the rigid closed forms) are drawn against their
// rigid yardstick, structured as the compliant ones are: in each figure of that yardstick a
// rigid engine's series comes after the closed form's (eq 7, eqs 8-10, eq 20, eqs 22-24, the
// rigid impact map in every panel of the impact sequence), and the figures that compare with a
// yardstick name it in their axis label (not "reference") when rigid engines are in them.
void RigidEnginesOverTheirRigidYardsticks() {
  const json doc = whirlbench::harness::read_json_file(dir_ / "results.json");
  std::set<std::string> rigid;  // engine labels of rigid records
  for (const auto& r : doc.at("cases")) {
    if (r.value("reference", json::object()).value("scored_against", std::string()) ==
        "rigid closed forms") {
      const std::string v = r.at("case").value("variant", std::string());
      rigid.insert(r.at("case").at("engine").get<std::string>() + (v.empty() ? "" : ":" + v));
    }
  }
  if (rigid.empty()) {
    std::cout << "[note] no rigid engine plugin is built: the rigid figures were NOT checked\n";
    return;
  }
  // Figure -> the title of its rigid yardstick series.
  const std::map<std::string, std::string> yardstick_of = {
      {"restitution_vs_eta", "X(eta), eq 7"},
      {"sticking_tangential_map", "eqs 8-10 (rigid)"},
      {"onset_rolling", "eq 20"},
      {"onset_sliding", "eq 20"},
      {"transients_Omega_bar", "eqs 22-24 (closed form)"},
      {"impact_sequence_u_plus", "rigid impact map"},
  };
  for (const auto& [name, yard] : yardstick_of) {
    ASSERT_TRUE(figures_.count(name)) << name;
    int panels_with_rigid = 0;
    for (const auto& panel : panels(figures_.at(name))) {
      bool yard_seen = false, rigid_seen = false;
      for (const auto& s : panel.at("series")) {
        if (s.at("title") == yard) yard_seen = true;
        const std::string e = s.at("engine").get<std::string>();
        if (rigid.count(e)) {
          rigid_seen = true;
          EXPECT_TRUE(yard_seen) << name << ": " << s.at("title") << " drawn without " << yard
                                 << " under it";
        }
      }
      panels_with_rigid += rigid_seen;
    }
    EXPECT_GE(panels_with_rigid, 1) << name << " draws no rigid engine";
  }
  // The departure index of every rigid engine, and nothing but rigid engines, against u0.
  ASSERT_TRUE(figures_.count("impact_sequence_departure"));
  std::set<std::string> drawn;
  for (const auto& s : figures_.at("impact_sequence_departure").at("series")) {
    const std::string e = s.at("engine").get<std::string>();
    EXPECT_TRUE(rigid.count(e)) << e << " is not a rigid engine";
    drawn.insert(e);
  }
  EXPECT_EQ(drawn, rigid);
  // Axis labels that name the yardstick: a rigid engine's error is not the reference's.
  for (const char* name : {"restitution_error_vs_h", "transients_error"}) {
    const std::string y = figures_.at(name).at("ylabel").get<std::string>();
    EXPECT_EQ(y.find("reference"), std::string::npos) << name << ": " << y;
  }
}

// Friction judged apart from restitution: ODE with the textbook mapping at h = T/10 loses
// restitution (X = 0.494 against 0.746 at eta = 0.1; measured with `whirlbench run sticking`),
// which alone moves the slip lines by mu (X_eng - X) u- = -0.137 q (reverse) and +0.144 q
// (forward), outside the 5 % of q tolerance; against eqs 8-10 at its own restitution the same
// impacts are within 0.005 q. So the gate (the friction error) passes where the comparison with
// the reference's v+ fails.
void StickingGatesOnFrictionAtTheEnginesOwnRestitution() {
  if (!found_.count("ode")) {
    std::cout << "[note] the ODE plugin is not built: the sticking gate was NOT checked\n";
    return;
  }
  const json doc = whirlbench::harness::read_json_file(dir_ / "results.json");
  int seen = 0;
  for (const auto& r : doc.at("cases")) {
    if (r.at("experiment") != "sticking" || r.at("engine") != "ode:step") continue;
    const auto& c = r.at("case");
    if (c.at("settings").at("mapping") != "textbook" ||
        whirlbench::harness::case_h_over_T(c) != 0.1)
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

void TheDefaultVariantIsHashedByName() {
  if (!found_.count("mujoco")) {
    std::cout << "[note] the MuJoCo plugin is not built: the variant hash was NOT checked\n";
    return;
  }
  auto list = [&](const std::string& engines) {
    const fs::path out = dir_.string() + "_list_" + std::to_string(engines.size()) + ".txt";
    sh(wb_command() + " run restitution --quick --list-cases --engines " + engines + " > '" +
       out.string() + "' 2>/dev/null");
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

}  // namespace

TEST_F(Figures, OfAQuickRunOfEveryExperiment) {
  {
    SCOPED_TRACE("EveryFigureIsStructured");
    EveryFigureIsStructured();
  }
  {
    SCOPED_TRACE("OneColourPerEngineAcrossFigures");
    OneColourPerEngineAcrossFigures();
  }
  {
    SCOPED_TRACE("NoLegendEntryWithoutPoints");
    NoLegendEntryWithoutPoints();
  }
  {
    SCOPED_TRACE("EveryAxisLabelStatesItsUnit");
    EveryAxisLabelStatesItsUnit();
  }
  {
    SCOPED_TRACE("LegendsOutsideTheDataAndRangesFittedToIt");
    LegendsOutsideTheDataAndRangesFittedToIt();
  }
  {
    SCOPED_TRACE("NoSeriesSpansTwoSweeps");
    NoSeriesSpansTwoSweeps();
  }
  {
    SCOPED_TRACE("EnginesOverTheirYardsticks");
    EnginesOverTheirYardsticks();
  }
  {
    SCOPED_TRACE("RigidEnginesOverTheirRigidYardsticks");
    RigidEnginesOverTheirRigidYardsticks();
  }
  {
    SCOPED_TRACE("StickingGatesOnFrictionAtTheEnginesOwnRestitution");
    StickingGatesOnFrictionAtTheEnginesOwnRestitution();
  }
  {
    SCOPED_TRACE("TheDefaultVariantIsHashedByName");
    TheDefaultVariantIsHashedByName();
  }
}

// Colours come from the engine's name, never from its position in a run: every engine with a
// fixed colour (at least the ten whirlbench runs or will run) has its own, none of them black or
// grey (the yardsticks') but the reference engine's, and a name outside the table gets the same
// colour every time, whatever else is plotted.
TEST(EngineColour, DistinctAndStableByName) {
  using namespace whirlbench::harness;
  const auto& names = engines_with_fixed_colours();
  ASSERT_GE(names.size(), 10u);
  for (const char* e : {"reference", "bullet", "bullet-float32", "ode", "mujoco", "dart", "simbody",
                        "siconos", "box2d"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), e), names.end()) << e;
  }
  std::set<std::string> colours;
  for (const auto& n : names) {
    const std::string c = engine_colour(n);
    EXPECT_TRUE(colours.insert(c).second) << n << " shares " << c;
    EXPECT_EQ(engine_colour(n + ":some_variant"), c) << n;
    EXPECT_EQ(engine_colour(n + " matched/exact"), c) << n;
    if (n != "reference") {
      for (const char* yard : {"rgb '#000000'", "rgb '#7f7f7f'", "rgb '#999999'"})
        EXPECT_NE(c, yard) << n;
    }
  }
  const std::string other = engine_colour("some-new-engine");
  EXPECT_EQ(other, engine_colour("some-new-engine:variant"));
  EXPECT_EQ(colours.count(other), 0u) << "a new engine takes a known engine's colour";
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
