// Purpose: the named suites (default, quick, extended) and the extended suite's sweeps. A suite
// selects each parameter's value, user overrides still win, bad suite names are refused with the
// parameter named and nothing written; scene sweeps vary one scene parameter at a time and reach
// the cases' scenes and settings; the restitution summary's largest usable step follows its
// rule; the evolution experiment's dense start grid is summarised over exactly its starts, with
// the xi = 0 closed form. With no --engines the default suite runs each engine's default variant
// and the variants it declares in Capabilities::in_default_suite (ODE's quickstep); an explicit
// --engines list is not extended.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "harness/experiment.hpp"
#include "harness/json_util.hpp"
#include "harness/results.hpp"
#include "harness/runner.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_map.hpp"
#include "whirlbench/engines/registry.hpp"

namespace fs = std::filesystem;
using whirlbench::harness::json;
using whirlbench::harness::resolve_parameters;
using whirlbench::harness::Suite;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) /
                     ("whirlbench_suites_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int run_wb(const std::string& args, const fs::path& scratch) {
  const std::string cmd = std::string("WHIRLBENCH_ENGINE_PATH= '") + WHIRLBENCH_EXE + "' " + args +
                          " > '" + (scratch / "stdout.txt").string() + "' 2> '" +
                          (scratch / "stderr.txt").string() + "'";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const whirlbench::harness::Experiment& experiment(const std::string& name) {
  const auto* e = whirlbench::harness::find_experiment(name);
  if (!e) throw std::runtime_error("no experiment " + name);
  return *e;
}

TEST(Suites, EachSuiteSelectsItsValuesAndOverridesWin) {
  EXPECT_EQ(whirlbench::harness::parse_suite("default"), Suite::standard);
  EXPECT_EQ(whirlbench::harness::parse_suite("quick"), Suite::quick);
  EXPECT_EQ(whirlbench::harness::parse_suite("extended"), Suite::extended);
  try {
    whirlbench::harness::parse_suite("huge");
    FAIL() << "an unknown suite was accepted";
  } catch (const whirlbench::InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "suite");
  }
  const auto specs = experiment("restitution").parameters();
  const json def = resolve_parameters("restitution", specs, json(), Suite::standard);
  const json quick = resolve_parameters("restitution", specs, json(), Suite::quick);
  const json ext = resolve_parameters("restitution", specs, json(), Suite::extended);
  for (const auto& p : specs) {
    EXPECT_EQ(def.at(p.name), p.default_value) << p.name;
    EXPECT_EQ(quick.at(p.name), p.quick_value) << p.name;
    EXPECT_EQ(ext.at(p.name), p.extended_value.is_null() ? p.default_value : p.extended_value)
        << p.name;
  }
  // The extended suite goes above T/5 and sweeps kappa from 1e3 to 1e6.
  const auto hs = ext.at("h_over_T").get<std::vector<double>>();
  EXPECT_GT(*std::max_element(hs.begin(), hs.end()), 0.2);
  EXPECT_EQ(ext.at("kappa"), json::array({1e3, 1e4, 1e5, 1e6}));
  EXPECT_TRUE(def.at("kappa").empty());
  // The bool form is the quick or default suite.
  EXPECT_EQ(resolve_parameters("restitution", specs, json(), true), quick);
  EXPECT_EQ(resolve_parameters("restitution", specs, json(), false), def);
  // An override wins over the suite's value.
  const json o = resolve_parameters("restitution", specs, json{{"h_over_T", json::array({0.05})}},
                                    Suite::extended);
  EXPECT_EQ(o.at("h_over_T"), json::array({0.05}));
  EXPECT_EQ(o.at("kappa"), ext.at("kappa"));
}

TEST(Suites, ABadSuiteExitsTwoAndWritesNothing) {
  const auto d = fresh_dir("bad");
  EXPECT_EQ(run_wb("run restitution --engines reference --suite huge --out '" +
                       (d / "out").string() + "'",
                   d),
            2);
  EXPECT_NE(slurp(d / "stderr.txt").find("suite"), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "out"));
  EXPECT_EQ(run_wb("run restitution --engines reference --quick --suite extended --out '" +
                       (d / "out").string() + "'",
                   d),
            2);
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(Suites, SceneSweepsVaryOneParameterAtATimeAndReachTheCases) {
  const json sp =
      resolve_parameters("scene", whirlbench::harness::scene_parameters(), json(), Suite::standard);
  const json pr{{"kappa", json::array({1e3, 1e4, 1e5})},
                {"solver_iterations", json::array({10, 50})},
                {"facets", json::array()}};
  const auto sw = whirlbench::harness::scene_sweep("x", sp, pr);
  // The base, kappa 1e3 and 1e5 (1e4 is the scene's), 10 iterations (50 is the scene's).
  ASSERT_EQ(sw.size(), 4u);
  EXPECT_TRUE(sw[0].swept.empty());
  EXPECT_EQ(sw[0].scene_params, sp);
  EXPECT_EQ(sw[1].swept, (json{{"kappa", 1e3}}));
  EXPECT_EQ(sw[2].swept, (json{{"kappa", 1e5}}));
  EXPECT_EQ(sw[3].swept, (json{{"solver_iterations", 10}}));
  EXPECT_EQ(sw[3].scene_params.at("kappa"), sp.at("kappa"));  // one at a time
  EXPECT_EQ(sw[1].scene_params.at("solver_iterations"), sp.at("solver_iterations"));
  try {
    whirlbench::harness::scene_sweep("onset", sp, json{{"facets", json::array({2.5})}});
    FAIL() << "a fractional facet count was accepted";
  } catch (const whirlbench::InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "onset.facets");
  }

  // Through an experiment: the swept values are in the cases' scenes, settings and params.
  const auto& rest = experiment("restitution");
  json p = resolve_parameters("restitution", rest.parameters(), json(), Suite::extended);
  p["eta"] = json::array({0.1});
  p["h_over_T"] = json::array({0.02});
  p["mappings"] = json::array({"matched"});
  p["bores"] = json::array({"exact"});
  const auto cases = rest.cases(p, sp, {{"bullet", ""}});
  // Base + 3 kappa values + 4 iteration counts.
  ASSERT_EQ(cases.size(), 8u);
  int kappas = 0, iterations = 0;
  for (const auto& c : cases) {
    if (c.params.contains("kappa")) {
      ++kappas;
      EXPECT_NEAR(c.scene.kappa(), c.params.at("kappa").get<double>(),
                  1e-9 * c.params.at("kappa").get<double>());
    } else {
      EXPECT_NEAR(c.scene.kappa(), 1e4, 1e-5);
    }
    if (c.params.contains("solver_iterations")) {
      ++iterations;
      EXPECT_EQ(c.settings.solver_iterations, c.params.at("solver_iterations").get<int>());
    } else {
      EXPECT_EQ(c.settings.solver_iterations, 50);
    }
  }
  EXPECT_EQ(kappas, 3);
  EXPECT_EQ(iterations, 4);
  // The reference engine has no solver iterations: no iteration sweep for it.
  whirlbench::harness::EngineChoice reference{"reference", ""};
  reference.capabilities.exact_between_steps = true;  // what the reference plugin declares
  EXPECT_EQ(rest.cases(p, sp, {reference}).size(), 4u);

  // Onset: the faceted-bore check, one case per facet count, on the faceted bore.
  const auto& onset = experiment("onset");
  json op = resolve_parameters("onset", onset.parameters(), json(), Suite::extended);
  op["kappa"] = json::array({1e4});
  op["solver_iterations"] = json::array({50});
  op["mu"] = json::array({0.2});
  op["xi"] = json::array({0.1});
  op["starts"] = json::array({"rolling"});
  std::vector<int> facets;
  for (const auto& c : onset.cases(op, sp, {{"ode", ""}})) {
    if (c.params.value("check", std::string()) != "faceted_onset") continue;
    EXPECT_EQ(c.settings.bore, whirlbench::engines::BoreKind::faceted);
    EXPECT_EQ(c.settings.facets, c.params.at("facets").get<int>());
    facets.push_back(c.settings.facets);
  }
  EXPECT_EQ(facets, (std::vector<int>{64, 256, 1024}));
}

// A restitution record as the summary reads it.
// eta and h/T are the scene's and the settings' (Case::eta, Case::h_over_T).
json restitution_record(double h, double eta, double error, const std::string& status) {
  whirlbench::Scene scene;
  scene.contact_damping = eta;
  return json{{"case",
               {{"engine", "bullet"},
                {"variant", ""},
                {"params", json::object()},
                {"scene", whirlbench::harness::to_json(scene)},
                {"settings",
                 {{"mapping", "matched"},
                  {"bore", "exact"},
                  {"time_step", h * scene.contact_time_scale()}}}}},
              {"status", status},
              {"reason", status == "unhealthy" ? "energy gain" : ""},
              {"errors", {{"relative_vs_reference", error}}}};
}

TEST(Suites, TheLargestUsableStepIsTheLastHBeforeTheFirstFailure) {
  const auto& rest = experiment("restitution");
  auto usable = [&](const std::vector<json>& records) {
    const json s = rest.summarise(json::object(), records);
    EXPECT_EQ(s.at("largest_usable_step").size(), 1u);
    return s.at("largest_usable_step").at(0);
  };
  // Errors within 10 % up to h = T/5 (the worst eta decides), 20 % at 0.3 T, fine again at 0.5 T:
  // the usable step stops at the first failure.
  std::vector<json> r = {
      restitution_record(0.1, 0.1, 0.01, "failed"), restitution_record(0.1, 0.4, -0.05, "failed"),
      restitution_record(0.2, 0.1, 0.02, "failed"), restitution_record(0.2, 0.4, -0.09, "failed"),
      restitution_record(0.3, 0.1, 0.02, "failed"), restitution_record(0.3, 0.4, -0.2, "failed"),
      restitution_record(0.5, 0.1, 0.01, "failed"), restitution_record(0.5, 0.4, 0.01, "failed")};
  json u = usable(r);
  EXPECT_DOUBLE_EQ(u.at("largest_usable_h_over_T").get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(u.at("first_unusable_h_over_T").get<double>(), 0.3);
  EXPECT_NEAR(u.at("first_unusable_error").get<double>(), 0.2, 1e-15);
  // An unhealthy run ends the usable range whatever its error.
  r[2] = restitution_record(0.2, 0.1, 0.0, "unhealthy");
  u = usable(r);
  EXPECT_DOUBLE_EQ(u.at("largest_usable_h_over_T").get<double>(), 0.1);
  EXPECT_NE(u.at("reason").get<std::string>().find("unhealthy"), std::string::npos);
}

TEST(Suites, TheDenseStartGridIsSummarisedOverItsStarts) {
  const auto d = fresh_dir("dense");
  const fs::path out = d / "out";
  // The extended suite's evolution with everything but a small dense grid shrunk.
  const std::string args =
      "run evolution --engines reference --suite extended --no-report --jobs 2 --out '" +
      out.string() +
      "' --set evolution.vary_mu=0.2 --set evolution.vary_eta=0.005 "
      "--set evolution.vary_omegaB_over_omega=1.15 --set evolution.vary_xi=0.1 "
      "--set evolution.map_u0=0.5 --set evolution.map_v0=0.0 --set evolution.trend_u0=0.5 "
      "--set evolution.trend_v0=0.0 --set evolution.tau_max=60 "
      "--set evolution.dense_eta=0.01,0.3 --set evolution.dense_xi=0.1 "
      "--set evolution.dense_u0=0.2,1.0 --set evolution.dense_v0=-1.0,0.0,0.6,1.5";
  ASSERT_EQ(run_wb(args, d), 0) << slurp(d / "stderr.txt");
  const json doc = whirlbench::harness::load_document(out);
  EXPECT_EQ(doc.at("run").at("suite"), "extended");
  json summary;
  for (const auto& e : doc.at("experiments")) {
    if (e.at("name") == "evolution") summary = e.at("summary");
  }
  ASSERT_EQ(summary.at("dense_trends").size(), 1u);
  const json& t = summary.at("dense_trends").at(0);
  EXPECT_EQ(t.at("grid_states"), 8);
  // Recount the rigid map's rolling fraction from the records of the dense starts.
  for (const auto& src : t.at("sources")) {
    if (src.at("source") != "impact map (rigid)") continue;
    const std::vector<double> etas = {0.01, 0.3};
    for (std::size_t k = 0; k < etas.size(); ++k) {
      int n = 0, rolling = 0;
      for (const auto& r : doc.at("cases")) {
        const auto& p = r.at("case").at("params");
        if (p.at("orbit").get<bool>() ||
            std::abs(whirlbench::harness::case_eta(r.at("case")) - etas[k]) > 1e-12)
          continue;
        const double u = p.at("u0").get<double>(), v = p.at("v0").get<double>();
        if (!((u == 0.2 || u == 1.0) && (v == -1.0 || v == 0.0 || v == 0.6 || v == 1.5))) continue;
        ++n;
        rolling += r.at("reference").at("outcome_impact_map") == "rolling_precession";
      }
      EXPECT_EQ(n, 8);
      EXPECT_EQ(src.at("starts").at(k), n);
      EXPECT_DOUBLE_EQ(src.at("precession_fraction").at(k).get<double>(),
                       static_cast<double>(rolling) / n);
    }
  }
  // The xi = 0 closed form over the same starts, at the scene's omega_bar = 5 / 1.15.
  const json& cf = summary.at("dense_closed_form_xi0");
  ASSERT_TRUE(cf.contains("precession_fraction"));
  EXPECT_NEAR(cf.at("omega_bar").get<double>(), 5.0 / 1.15, 1e-12);
  const std::vector<double> etas = {0.01, 0.3};
  for (std::size_t k = 0; k < etas.size(); ++k) {
    int rolling = 0;
    for (double u : {0.2, 1.0}) {
      for (double v : {-1.0, 0.0, 0.6, 1.5}) {
        rolling += whirlbench::undamped_evolution(0.2, etas[k], 5.0 / 1.15, u, v).outcome ==
                   whirlbench::Outcome::rolling_precession;
      }
    }
    EXPECT_DOUBLE_EQ(cf.at("precession_fraction").at(k).get<double>(), rolling / 8.0);
  }
}

TEST(Suites, BulletAsShippedKeepsBulletsDefaults) {
  const auto d = fresh_dir("shipped");
  if (run_wb("engines", d) != 0 || slurp(d / "stdout.txt").find("\nbullet ") == std::string::npos)
    GTEST_SKIP() << "no bullet plugin in this build";
  const std::string grid =
      " --quick --no-report --set restitution.eta=0.1 --set restitution.h_over_T=0.02"
      " --set restitution.mappings=matched --out '";
  ASSERT_LE(
      run_wb("run restitution --engines bullet:shipped,bullet" + grid + (d / "o").string() + "'",
             d),
      3);
  const json doc = whirlbench::harness::load_document(d / "o");
  json shipped, tuned;
  for (const auto& r : doc.at("cases")) {
    (r.at("case").at("variant") == "shipped" ? shipped : tuned) = r;
  }
  ASSERT_FALSE(shipped.is_null());
  ASSERT_FALSE(tuned.is_null());
  const json& u = shipped.at("settings_used");
  EXPECT_EQ(u.at("variant"), "shipped");
  EXPECT_EQ(u.at("split_impulse").get<std::string>().rfind("on", 0), 0u);
  EXPECT_FALSE(u.contains("contact_stiffness_disk"));  // no Kelvin-Voigt spring
  EXPECT_NE(u.at("contact_processing_threshold").get<std::string>().find("speculative"),
            std::string::npos);
  EXPECT_EQ(tuned.at("settings_used").at("split_impulse"), "off");
  // Different physics: the restitution differs from the tuned contact's (measured 0.843 against
  // 0.744 at eta = 0.1, far beyond the tuned contact's 0.08 % error).
  EXPECT_GT(std::abs(shipped.at("measured").at("X_mean").get<double>() -
                     tuned.at("measured").at("X_mean").get<double>()),
            0.01);
}

TEST(Suites, TheDefaultEnginesAddEachEnginesSuiteVariants) {
  using whirlbench::harness::EngineChoice;
  using whirlbench::harness::resolve_engines;
  const auto reg = whirlbench::engines::Registry::discover({WHIRLBENCH_PLUGIN_DIR});
  auto labels = [](const std::vector<EngineChoice>& v) {
    std::vector<std::string> out;
    for (const auto& e : v) out.push_back(e.label());
    return out;
  };
  // Expected from the capability alone: the default variant, then each declared suite variant.
  std::vector<std::string> expected;
  for (const auto& n : reg.engine_names()) {
    const auto info = reg.info(n);
    if (!info.suite_exclusion.empty()) continue;  // left out of the default suite, with a reason
    expected.push_back(info.variant().name.empty() ? n : n + ":" + info.variant().name);
    for (std::size_t k = 1; k < info.variants.size(); ++k) {  // the default always runs
      const auto& v = info.variants[k];
      SCOPED_TRACE(n + ":" + v.name);
      if (v.capabilities.in_default_suite) expected.push_back(n + ":" + v.name);
    }
  }
  EXPECT_EQ(labels(resolve_engines(reg, {})), expected);
  EXPECT_EQ(labels(resolve_engines(reg, {"all"})), expected);
  const auto names = reg.engine_names();
  if (std::find(names.begin(), names.end(), "ode") == names.end()) {
    GTEST_SKIP() << "no ode plugin in this build";
  }
  const auto ode = reg.info("ode");
  EXPECT_TRUE(ode.capabilities("quickstep").in_default_suite);
  EXPECT_FALSE(ode.capabilities("step").in_default_suite);
  const auto def = labels(resolve_engines(reg, {}));
  EXPECT_EQ(std::count(def.begin(), def.end(), "ode:step"), 1);
  EXPECT_EQ(std::count(def.begin(), def.end(), "ode:quickstep"), 1);
  // An explicit list is taken as given.
  EXPECT_EQ(labels(resolve_engines(reg, {"ode"})), std::vector<std::string>{"ode:step"});
  EXPECT_EQ(labels(resolve_engines(reg, {"ode:quickstep"})),
            std::vector<std::string>{"ode:quickstep"});
}

}  // namespace
