// Purpose: the harness as a user drives it. Results must not depend on --jobs (1 against 2
// worker processes, compared field by field with only timings, the date and the run record's
// jobs and command taken out), shards 1/2 and 2/2 merged must equal the full run, --resume must
// skip finished cases, bad input must exit 2 leaving no output, a case's reproduction command must
// reproduce it, and compare must list exactly the cases that changed. Also the parameter resolution
// and the case identity as library functions. Runs use the reference engine and tiny grids
// (seconds).
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "harness/experiment.hpp"
#include "harness/json_util.hpp"
#include "harness/results.hpp"
#include "harness/runner.hpp"
#include "harness/stats.hpp"
#include "whirlbench/core/errors.hpp"

using namespace wbtest;

namespace {

// A tiny plan over every experiment with the reference engine: thirteen cases.
const std::string kTiny =
    "--engines reference --quick --no-report "
    "--set restitution.eta=0.1,0.4 --set restitution.h_over_T=0.05 "
    "--set sticking.points=3 --set onset.starts=rolling --set onset.iterations=2 "
    "--set onset.reference_iterations=3 --set transients.Omega_bar_0=2.0,1.4 "
    "--set evolution.vary_mu=0.2 --set evolution.vary_eta=0.005 "
    "--set evolution.vary_omegaB_over_omega=1.15 --set evolution.vary_xi=0.1 "
    "--set evolution.map_u0=0.5 --set evolution.map_v0=0.0,1.0 --set evolution.tau_max=40 "
    "--set convergence.h_over_T=0.1 --set convergence.timing_simulated_s=0.01";

// The fields of two run documents that differ, compared field by field (every key, every array
// element, numbers bit for bit), written here rather than through the harness's own
// comparable(), so that a field the harness would drop is still compared. Left out: timings (any
// "timing" object, the run's wall time), the date, and the run record's jobs and command (which
// name the option that differs).
void differences(const json& a, const json& b, const std::string& path,
                 std::vector<std::string>& out) {
  static const std::set<std::string> skipped = {"/run/jobs", "/run/command", "/run/date",
                                                "/run/wall_time_s", "/provenance/date"};
  if (skipped.count(path) != 0) return;
  if (a.type() != b.type()) {
    out.push_back(path + ": " + a.dump() + " vs " + b.dump());
    return;
  }
  if (a.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const auto& k : keys) {
      if (k == "timing") continue;
      const std::string p = path + "/" + k;
      if (!a.contains(k) || !b.contains(k)) {
        if (skipped.count(p) == 0) out.push_back(p + ": present in only one document");
        continue;
      }
      differences(a.at(k), b.at(k), p, out);
    }
  } else if (a.is_array()) {
    if (a.size() != b.size()) {
      out.push_back(path + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) +
                    " elements");
      return;
    }
    for (std::size_t i = 0; i < a.size(); ++i)
      differences(a[i], b[i], path + "/" + std::to_string(i), out);
  } else if (a != b) {
    out.push_back(path + ": " + a.dump() + " vs " + b.dump());
  }
}

// Expects no difference; lists the first few.
void expect_same_documents(const json& one, const json& two) {
  std::vector<std::string> diff;
  differences(one, two, "", diff);
  std::string shown;
  for (std::size_t i = 0; i < diff.size() && i < 10; ++i) shown += "\n  " + diff[i];
  EXPECT_TRUE(diff.empty()) << diff.size()
                            << " field(s) differ between --jobs 1 and --jobs 2:" << shown;
}

std::set<std::string> ids(const json& doc) {
  std::set<std::string> s;
  for (const auto& c : doc.at("cases")) s.insert(c.at("id").get<std::string>());
  return s;
}

}  // namespace

TEST(Harness, ResultsDoNotDependOnJobs) {
  const auto d = fresh_dir("jobs");
  const auto a = run_wb("run " + kTiny + " --jobs 1 --out '" + (d / "j1").string() + "'", d);
  const auto b = run_wb("run " + kTiny + " --jobs 2 --out '" + (d / "j2").string() + "'", d);
  // The documents are compared whatever the runs found (a case failing its tolerance in one run
  // only is exactly what this test is for); bad input (2) would mean no documents.
  ASSERT_NE(a.status, 2) << a.err;
  ASSERT_NE(b.status, 2) << b.err;
  const json one = load(d / "j1"), two = load(d / "j2");
  ASSERT_GE(one.at("cases").size(), 12u);
  EXPECT_EQ(one.at("run").at("jobs"), 1);
  EXPECT_EQ(two.at("run").at("jobs"), 2);
  // Field by field, bit for bit, timings aside; then the harness's own comparable form agrees.
  expect_same_documents(one, two);
  EXPECT_EQ(whirlbench::harness::comparable(one).dump(),
            whirlbench::harness::comparable(two).dump());
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.status, 0) << a.err;
  // Every experiment contributed, in registry order, each case once.
  std::vector<std::string> order;
  for (const auto& c : one.at("cases")) {
    const auto e = c.at("experiment").get<std::string>();
    if (order.empty() || order.back() != e) order.push_back(e);
  }
  EXPECT_EQ(order, (std::vector<std::string>{"restitution", "sticking", "onset", "transients",
                                             "evolution", "convergence"}));
  EXPECT_EQ(ids(one).size(), one.at("cases").size());
}

TEST(Harness, ResultsDoNotDependOnJobsWithAnEngineThatIsNotThreadSafe) {
  // ODE (Debian's build is not thread safe; quickstep reorders rows with a global generator) in
  // 1 and 2 worker processes.
  const auto d = fresh_dir("jobs_ode");
  const auto e = run_wb("engines", d);
  if (e.out.find("\node ") == std::string::npos && e.out.find("ode ") == std::string::npos) {
    GTEST_SKIP()
        << "the ODE plugin is not built here: only the reference engine's runs are compared";
  }
  const std::string args =
      "run sticking restitution --engines ode:step,ode:quickstep --quick --no-report "
      "--set sticking.points=4 --set restitution.eta=0.1";
  // Exit status 0 or 1 (an engine may miss a tolerance); 2 would be bad input.
  ASSERT_NE(run_wb(args + " --jobs 1 --out '" + (d / "j1").string() + "'", d).status, 2);
  ASSERT_NE(run_wb(args + " --jobs 2 --out '" + (d / "j2").string() + "'", d).status, 2);
  const json one = load(d / "j1"), two = load(d / "j2");
  ASSERT_GE(one.at("cases").size(), 8u);
  expect_same_documents(one, two);
  EXPECT_EQ(whirlbench::harness::comparable(one).dump(),
            whirlbench::harness::comparable(two).dump());
}

TEST(Harness, ShardsMergeIntoTheFullRun) {
  const auto d = fresh_dir("shards");
  ASSERT_EQ(run_wb("run " + kTiny + " --jobs 2 --out '" + (d / "full").string() + "'", d).status,
            0);
  ASSERT_EQ(run_wb("run " + kTiny + " --jobs 1 --shard 1/2 --out '" + (d / "s1").string() + "'", d)
                .status,
            0);
  ASSERT_EQ(run_wb("run " + kTiny + " --jobs 1 --shard 2/2 --out '" + (d / "s2").string() + "'", d)
                .status,
            0);
  const auto m = run_wb("merge '" + (d / "merged").string() + "' '" + (d / "s1").string() + "' '" +
                            (d / "s2").string() + "'",
                        d);
  ASSERT_EQ(m.status, 0) << m.err;
  const json full = load(d / "full"), s1 = load(d / "s1"), s2 = load(d / "s2"),
             merged = load(d / "merged");
  // The slices are disjoint, both non-empty, and together the full plan.
  const auto i1 = ids(s1), i2 = ids(s2), all = ids(full);
  EXPECT_FALSE(i1.empty());
  EXPECT_FALSE(i2.empty());
  for (const auto& id : i1) EXPECT_FALSE(i2.count(id)) << id;
  std::set<std::string> u = i1;
  u.insert(i2.begin(), i2.end());
  EXPECT_EQ(u, all);
  EXPECT_EQ(whirlbench::harness::comparable(merged).dump(),
            whirlbench::harness::comparable(full).dump());
  // The same slice twice is the same slice.
  ASSERT_EQ(run_wb("run " + kTiny + " --jobs 2 --shard 1/2 --out '" + (d / "s1b").string() + "'", d)
                .status,
            0);
  EXPECT_EQ(ids(load(d / "s1b")), i1);
}

TEST(Harness, ResumeSkipsFinishedCases) {
  const auto d = fresh_dir("resume");
  const auto out = d / "r";
  ASSERT_EQ(run_wb("run " + kTiny + " --out '" + out.string() + "'", d).status, 0);
  const json first = load(out);
  const std::size_t n = first.at("cases").size();
  // An interrupted run: one case file and the run document are missing.
  const std::string lost = first.at("cases")[3].at("id").get<std::string>();
  const std::string kept = first.at("cases")[0].at("id").get<std::string>();
  const std::string kept_before = slurp(out / "cases" / (kept + ".json"));
  fs::remove(out / "cases" / (lost + ".json"));
  fs::remove(out / "results.json");
  const auto again = run_wb("run " + kTiny + " --resume --out '" + out.string() + "'", d);
  ASSERT_EQ(again.status, 0) << again.err;
  const json second = load(out);
  EXPECT_EQ(second.at("run").at("cases_resumed"), n - 1);
  EXPECT_TRUE(fs::exists(out / "cases" / (lost + ".json")));
  // A finished case was not run again: its file, wall time included, is untouched.
  EXPECT_EQ(slurp(out / "cases" / (kept + ".json")), kept_before);
  EXPECT_EQ(whirlbench::harness::comparable(second).dump(),
            whirlbench::harness::comparable(first).dump());
}

TEST(Harness, BadInputExitsTwoAndWritesNothing) {
  const auto d = fresh_dir("bad");
  std::ofstream(d / "broken.toml") << "[restitution\neta = 0.1\n";
  std::ofstream(d / "unknown.toml") << "[nosuch]\nx = 1\n";
  const std::vector<std::string> bad = {
      "run nosuch",
      "run restitution --engines nosuch",
      "run restitution --engines reference:nosuch",
      "run restitution --engines reference --set restitution.nosuch=1",
      "run restitution --engines reference --set restitution.eta=fast",
      "run restitution --engines reference --set restitution.eta=1.5",
      "run restitution --engines reference --set restitution.h_over_T=0",
      "run restitution --engines reference --set noequals",
      "run restitution --engines reference --shard 3/2",
      "run restitution --engines reference --shard x",
      "run restitution --engines reference --jobs -1",
      "run restitution --engines reference --config '" + (d / "missing.toml").string() + "'",
      "run restitution --engines reference --config '" + (d / "broken.toml").string() + "'",
      "run restitution --engines reference --config '" + (d / "unknown.toml").string() + "'",
      "run restitution --engines reference --case 0123456789abcdef",
      "run restitution --engines reference --quick --nosuchflag",
  };
  for (const auto& args : bad) {
    const auto out = d / "out";
    fs::remove_all(out);
    const auto r = run_wb(args + " --out '" + out.string() + "'", d);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << args << ": output written for bad input";
    EXPECT_NE(r.err.find("whirlbench"), std::string::npos) << args << ": no message";
  }
  EXPECT_EQ(run_wb("report '" + (d / "nothing").string() + "'", d).status, 2);
  EXPECT_EQ(
      run_wb("merge '" + (d / "m").string() + "' '" + (d / "nothing").string() + "'", d).status, 2);
  EXPECT_FALSE(fs::exists(d / "m"));
  EXPECT_EQ(run_wb("compare '" + (d / "a").string() + "' '" + (d / "b").string() + "'", d).status,
            2);
}

TEST(Harness, ExitStatusNamesFailureAndUnhealthyRuns) {
  const auto d = fresh_dir("status");
  // A case that cannot finish within its time limit is stopped and recorded as unhealthy.
  const auto slow = run_wb(
      "run onset --engines reference --quick --set onset.starts=rolling "
      "--case-timeout 0.001 --no-report --fail-on unhealthy --out '" +
          (d / "slow").string() + "'",
      d);
  EXPECT_EQ(slow.status, 3) << slow.err;
  const json doc = load(d / "slow");
  ASSERT_FALSE(doc.at("cases").empty());
  EXPECT_EQ(doc.at("cases")[0].at("status"), "unhealthy");
  EXPECT_NE(doc.at("cases")[0].at("reason").get<std::string>().find("case-timeout"),
            std::string::npos);
  // A tolerance no run can meet at a step of T: the restitution error there is far above 0.5 %
  // for every engine, the reference's sampled observation included.
  const auto coarse = run_wb(
      "run restitution --engines reference --set restitution.eta=0.4 "
      "--set restitution.h_over_T=1 --set restitution.phases=2 "
      "--no-report --fail-on failed --out '" +
          (d / "coarse").string() + "'",
      d);
  const json c = load(d / "coarse");
  const std::string st = c.at("cases")[0].at("status").get<std::string>();
  EXPECT_EQ(coarse.status, st == "unhealthy" ? 3 : st == "failed" ? 1 : 0);
  EXPECT_NE(st, "passed") << c.at("cases")[0].at("errors").dump();
}

TEST(Harness, EachCaseCarriesTheCommandThatReproducesIt) {
  const auto d = fresh_dir("repro");
  ASSERT_EQ(run_wb("run " + kTiny + " --out '" + (d / "all").string() + "'", d).status, 0);
  const json all = load(d / "all");
  for (const std::size_t k : {std::size_t{1}, all.at("cases").size() - 1}) {
    const json& rec = all.at("cases")[k];
    std::string cmd = rec.at("command").get<std::string>();
    ASSERT_EQ(cmd.rfind("whirlbench run ", 0), 0u) << cmd;
    const auto out = cmd.find(" --out ");
    ASSERT_NE(out, std::string::npos);
    cmd = cmd.substr(std::string("whirlbench ").size(), out - std::string("whirlbench ").size());
    const auto r =
        run_wb(cmd + " --no-report --out '" + (d / ("one" + std::to_string(k))).string() + "'", d);
    ASSERT_NE(r.status, 2) << cmd << "\n" << r.err;
    const json one = load(d / ("one" + std::to_string(k)));
    ASSERT_EQ(one.at("cases").size(), 1u) << cmd;
    json a = rec, b = one.at("cases")[0];
    a.erase("timing");
    b.erase("timing");
    a.erase("order");
    b.erase("order");
    EXPECT_EQ(a.dump(), b.dump()) << cmd;
  }
}

TEST(Harness, CompareListsTheChangedCases) {
  const auto d = fresh_dir("compare");
  const std::string base = "run restitution --engines reference --quick --no-report";
  ASSERT_EQ(run_wb(base + " --out '" + (d / "old").string() + "'", d).status, 0);
  // The same results: nothing changed.
  const auto same =
      run_wb("compare '" + (d / "old").string() + "' '" + (d / "old").string() + "'", d);
  EXPECT_EQ(same.status, 0) << same.out;
  EXPECT_NE(same.out.find("0 cases changed"), std::string::npos) << same.out;
  // An "upgrade": one case's error moves by 10 tolerances, another's status flips, a third
  // moves by a hair (below the threshold).
  json doc = load(d / "old");
  auto& cases = doc.at("cases");
  ASSERT_GE(cases.size(), 3u);
  const std::string moved = cases[0].at("id"), flipped = cases[1].at("id"),
                    hair = cases[2].at("id");
  cases[0]["errors"]["primary"] = cases[0]["errors"]["primary"].get<double>() + 0.05;
  cases[1]["status"] = "failed";
  cases[2]["errors"]["primary"] = cases[2]["errors"]["primary"].get<double>() + 1e-6;
  fs::create_directories(d / "new");
  std::ofstream(d / "new" / "results.json") << doc.dump(1);
  const auto r = run_wb(
      "compare '" + (d / "old").string() + "' '" + (d / "new").string() + "' --fail-on failed", d);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("changed  " + moved), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("changed  " + flipped), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("passed -> failed"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(hair), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 cases changed"), std::string::npos) << r.out;
  // Another grid: the cases of each side only are listed as removed and added.
  ASSERT_EQ(run_wb(base + " --set restitution.eta=0.1,0.2 --out '" + (d / "grid").string() + "'", d)
                .status,
            0);
  const auto g =
      run_wb("compare '" + (d / "old").string() + "' '" + (d / "grid").string() + "'", d);
  EXPECT_EQ(g.status, 0);  // changes alone are compare's product (exit 0)
  EXPECT_NE(g.out.find("removed"), std::string::npos) << g.out;
  EXPECT_NE(g.out.find("added"), std::string::npos) << g.out;
}

TEST(Harness, ScenarioFileAndSetOverrideTheGrids) {
  const auto d = fresh_dir("config");
  const auto cfg = d / "scenario.toml";
  std::ofstream(cfg) << "# SI scene and a restitution grid\n[scene]\nkappa = 5000.0\nmass = 2.0\n"
                        "[restitution]\neta = [0.2, 0.3]\nh_over_T = 0.05\nphases = 2\n";
  const auto r =
      run_wb("run restitution --engines reference --no-report --config '" + cfg.string() +
                 "' --set restitution.eta=0.25 --out '" + (d / "o").string() + "'",
             d);
  ASSERT_EQ(r.status, 0) << r.err;
  const json doc = load(d / "o");
  ASSERT_EQ(doc.at("cases").size(), 1u);  // --set replaced the file's two values by one
  const auto& c = doc.at("cases")[0].at("case");
  EXPECT_EQ(c.at("scene").at("contact_damping"), 0.25);
  EXPECT_EQ(c.at("params").at("phases"), 2);
  EXPECT_EQ(c.at("scene").at("mass"), 2.0);
  // K = kappa M omegaB^2 with omegaB = 10 rad/s (the documented scene).
  EXPECT_DOUBLE_EQ(c.at("scene").at("contact_stiffness").get<double>(), 5000.0 * 2.0 * 100.0);
  const std::string cmd = doc.at("cases")[0].at("command");
  EXPECT_NE(cmd.find("--config " + fs::absolute(cfg).lexically_normal().string()),
            std::string::npos)
      << cmd;
  EXPECT_NE(cmd.find("--set restitution.eta=0.25"), std::string::npos) << cmd;
  EXPECT_EQ(doc.at("experiments")[0].at("params").at("eta"), json::array({0.25}));
}

TEST(Harness, ListAndEnginesDescribeWhatIsThere) {
  const auto d = fresh_dir("list");
  const auto l = run_wb("list", d);
  EXPECT_EQ(l.status, 0);
  for (const auto& e : whirlbench::harness::experiments()) {
    EXPECT_NE(l.out.find(e->name() + "\n"), std::string::npos) << e->name();
    for (const auto& t : e->tolerances())
      EXPECT_NE(l.out.find(t.reason), std::string::npos) << t.name;
  }
  const auto e = run_wb("engines", d);
  EXPECT_EQ(e.status, 0);
  EXPECT_NE(e.out.find("reference"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("precision float64"), std::string::npos) << e.out;
}

TEST(HarnessLibrary, ParametersResolveWithNamedErrors) {
  using whirlbench::harness::resolve_parameters;
  const auto* rest = whirlbench::harness::find_experiment("restitution");
  ASSERT_NE(rest, nullptr);
  const json def = resolve_parameters("restitution", rest->parameters(), json(), false);
  const json quick = resolve_parameters("restitution", rest->parameters(), json(), true);
  EXPECT_GT(def.at("eta").size(), quick.at("eta").size());
  // A scalar where a list is expected is a list of one.
  const json one = resolve_parameters("restitution", rest->parameters(), json{{"eta", 0.3}}, false);
  EXPECT_EQ(one.at("eta"), json::array({0.3}));
  try {
    resolve_parameters("restitution", rest->parameters(), json{{"etta", 0.3}}, false);
    FAIL() << "an unknown key was accepted";
  } catch (const whirlbench::InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "restitution.etta");
    EXPECT_NE(std::string(e.what()).find("eta"), std::string::npos);  // names the known keys
  }
  EXPECT_THROW(resolve_parameters("restitution", rest->parameters(), json{{"phases", 2.5}}, false),
               whirlbench::InvalidParameter);
  EXPECT_THROW(resolve_parameters("restitution", rest->parameters(), json{{"mappings", 3}}, false),
               whirlbench::InvalidParameter);
}

TEST(HarnessLibrary, CaseIdentityIsItsCanonicalForm) {
  const auto* rest = whirlbench::harness::find_experiment("restitution");
  const json sp =
      resolve_parameters("scene", whirlbench::harness::scene_parameters(), json(), true);
  const json pr = resolve_parameters("restitution", rest->parameters(), json(), true);
  const auto cases = rest->cases(pr, sp, {{"reference", ""}});
  ASSERT_GE(cases.size(), 2u);
  std::set<std::string> seen;
  for (const auto& c : cases) {
    EXPECT_EQ(c.id().size(), 16u);
    EXPECT_TRUE(seen.insert(c.id()).second) << "two cases share an id";
    // Through JSON and back (as a worker receives it): the same identity.
    const auto back = whirlbench::harness::Case::from_json(json::parse(c.canonical_json().dump()));
    EXPECT_EQ(back.id(), c.id());
  }
  // Any change to what the case is changes its id; its label and order do not.
  auto c = cases.front();
  const std::string id = c.id();
  c.label = "another label";
  c.order = 99;
  EXPECT_EQ(c.id(), id);
  c.settings.time_step *= 1.0 + 1e-15;
  EXPECT_NE(c.id(), id);
  // The settings added with the regularised-friction and error-controlled engines enter the
  // canonical form only when set, so the cases of earlier runs keep their ids; set, they change it.
  auto d = cases.front();
  const std::string id0 = d.id();
  const json canonical = whirlbench::harness::to_json(d.settings);
  EXPECT_FALSE(canonical.contains("friction_transition_speed"));
  EXPECT_FALSE(canonical.contains("integrator_accuracy"));
  d.settings.friction_transition_speed = 0.003;
  EXPECT_NE(d.id(), id0);
  const auto d_back = whirlbench::harness::Case::from_json(json::parse(d.canonical_json().dump()));
  EXPECT_EQ(d_back.settings.friction_transition_speed, 0.003);
  EXPECT_EQ(d_back.id(), d.id());
  d.settings.friction_transition_speed = 0.0;
  d.settings.integrator_accuracy = 1.0e-6;
  EXPECT_NE(d.id(), id0);
  d.settings.integrator_accuracy = 0.0;
  EXPECT_EQ(d.id(), id0);
}

// A case's eta and h/T have one source, its scene and settings: params holds neither, every
// label that names them agrees with Case::eta / Case::h_over_T, and a case whose scene and step
// are changed shows the new values in its record, its summary setting and its CSV columns.
TEST(HarnessLibrary, EtaAndStepComeFromTheSceneAndSettings) {
  using namespace whirlbench::harness;
  const json sp = resolve_parameters("scene", scene_parameters(), json(), true);
  for (const auto& e : experiments()) {
    const json pr = resolve_parameters(e->name(), e->parameters(), json(), true);
    for (const auto& c : e->cases(pr, sp, {{"reference", ""}})) {
      SCOPED_TRACE(e->name() + ": " + c.label);
      EXPECT_FALSE(c.params.contains("eta"));
      EXPECT_FALSE(c.params.contains("h_over_T"));
      EXPECT_EQ(c.eta(), c.scene.contact_damping);
      EXPECT_EQ(case_h_over_T(c.canonical_json()), c.h_over_T());
      if (c.label.find(" h=") != std::string::npos) {
        EXPECT_NE(c.label.find(" h=" + step_label(c.h_over_T())), std::string::npos);
      }
      if (c.label.find("eta=") != std::string::npos) {
        EXPECT_NE(c.label.find("eta=" + fmt_g(c.eta())), std::string::npos);
      }
    }
  }
  const auto* rest = find_experiment("restitution");
  const json pr = resolve_parameters("restitution", rest->parameters(), json(), true);
  auto c = rest->cases(pr, sp, {{"reference", ""}}).front();
  // The grid value comes back bit for bit from h = h_over_T T.
  EXPECT_EQ(c.h_over_T(), pr.at("h_over_T").front().get<double>());
  c.scene.contact_damping = 0.3;
  c.settings.time_step = 0.04 * c.scene.contact_time_scale();
  EXPECT_EQ(c.eta(), 0.3);
  EXPECT_EQ(c.h_over_T(), 0.04);
  CaseResult r;
  r.finalise();
  const json rec = make_record(c, r, "");
  EXPECT_EQ(case_eta(rec.at("case")), 0.3);
  EXPECT_EQ(case_h_over_T(rec.at("case")), 0.04);
  json doc = {{"cases", json::array({rec})}};
  doc["cases"][0]["experiment"] = "restitution";
  doc["cases"][0]["engine"] = "reference";
  doc["cases"][0]["label"] = c.label;
  doc["cases"][0]["status"] = "passed";
  doc["cases"][0]["reason"] = "";
  const std::string csv = csv_for_experiment(doc, "restitution");
  const std::string header = csv.substr(0, csv.find('\n'));
  const std::string row = csv.substr(csv.find('\n') + 1);
  auto column = [&](const std::string& name) {
    int index = 0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < header.find(name); ++i) index += header[i] == ',';
    for (int i = 0; i < index; ++i) at = row.find(',', at) + 1;
    return row.substr(at, row.find_first_of(",\n", at) - at);
  };
  ASSERT_NE(header.find("case.eta"), std::string::npos) << header;
  ASSERT_NE(header.find("case.h_over_T"), std::string::npos) << header;
  EXPECT_EQ(std::stod(column("case.eta")), 0.3);
  EXPECT_EQ(std::stod(column("case.h_over_T")), 0.04);
}
