// Purpose: run the whirlbench executable's `reference` commands as a script would and check that
// each command's JSON parses and carries the library's own result for the same inputs, that
// --format table, --scene (and options overriding it), --grid and --batch work, that bad input
// exits 2 with one line on stderr, nothing on stdout and no output file, and that the trajectory
// file is written whole and parses.
//
// The executable and this test link the same core library and parse the same decimal inputs, and
// JSON prints doubles round-trip: results are compared for exact equality.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/scene_io.hpp"
#include "support/scenes.hpp"
#include "whirlbench/core/flight_law.hpp"
#include "whirlbench/core/full_model.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/core/impact_map.hpp"
#include "whirlbench/core/precession.hpp"

extern char** environ;

namespace whirlbench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Process {
  int status = -1;
  std::string out, err;
  json parsed() const { return json::parse(out); }
  std::vector<json> lines() const {
    std::vector<json> v;
    std::istringstream in(out);
    std::string line;
    while (std::getline(in, line)) v.push_back(json::parse(line));
    return v;
  }
  int stderr_lines() const {
    int n = 0;
    for (char c : err) n += c == '\n';
    return n;
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class ReferenceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("whirlbench_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "io");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `whirlbench args...` with stdin from `input`, capturing stdout and stderr in files (no
  // pipe can fill up and block).
  Process run(const std::vector<std::string>& args, const std::string& input = "") {
    const fs::path in = dir_ / "io" / "stdin", out = dir_ / "io" / "stdout",
                   err = dir_ / "io" / "stderr";
    std::ofstream(in) << input;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, in.c_str(), O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> all{WHIRLBENCH_EXE};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    Process r;
    if (posix_spawn(&pid, WHIRLBENCH_EXE, &actions, nullptr, argv.data(), environ) != 0) {
      ADD_FAILURE() << "cannot start " << WHIRLBENCH_EXE;
      posix_spawn_file_actions_destroy(&actions);
      return r;
    }
    posix_spawn_file_actions_destroy(&actions);
    int status = 0;
    waitpid(pid, &status, 0);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  Process ok(const std::vector<std::string>& args, const std::string& input = "") {
    Process r = run(args, input);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    return r;
  }

  // Bad input: exit 2, exactly one line on stderr naming `parameter`, nothing on stdout.
  void expect_refused(const std::vector<std::string>& args, const std::string& parameter,
                      const std::string& input = "") {
    const Process r = run(args, input);
    std::string cmd;
    for (const auto& a : args) cmd += a + " ";
    EXPECT_EQ(r.status, 2) << cmd;
    EXPECT_EQ(r.out, "") << cmd;
    EXPECT_EQ(r.stderr_lines(), 1) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find(parameter), std::string::npos) << cmd << "\n" << r.err;
  }

  fs::path write_scene(const Scene& s) {
    const fs::path p = dir_ / "scene.toml";
    std::ofstream(p) << cli::scene_to_toml(s);
    return p;
  }

  fs::path dir_;
};

TEST_F(ReferenceCli, Version) {
  const Process r = ok({"--version"});
  EXPECT_NE(r.out.find("whirlbench"), std::string::npos);
  EXPECT_NE(r.out.find("commit"), std::string::npos);
}

TEST_F(ReferenceCli, Restitution) {
  const json j = ok({"reference", "restitution", "--eta", "0.3"}).parsed();
  EXPECT_EQ(j.at("restitution").get<double>(), restitution_coefficient(0.3));
  EXPECT_EQ(j.at("contact_duration").get<double>(), contact_duration(0.3));
  EXPECT_EQ(j.at("restitution_zero_penetration").get<double>(),
            restitution_at_zero_penetration(0.3));
  EXPECT_EQ(j.at("input").at("eta").get<double>(), 0.3);
}

TEST_F(ReferenceCli, ImpactInEveryRegime) {
  // v- below, inside and above the sticking plateau 1 -/+ q, q = mu (1 + X) u- ~ 0.35 here.
  for (const char* v : {"-0.5", "0.9", "1.2", "2.5"}) {
    SCOPED_TRACE(v);
    const json j =
        ok({"reference", "impact", "--mu", "0.2", "--eta", "0.1", "--u", "1", "--v", v}).parsed();
    const ImpactOutcome o = apply_impact_law(0.2, 0.1, 1.0, std::stod(v));
    EXPECT_EQ(j.at("u_plus").get<double>(), o.u_plus);
    EXPECT_EQ(j.at("v_plus").get<double>(), o.v_plus);
    EXPECT_EQ(j.at("q").get<double>(), o.q);
    EXPECT_EQ(j.at("regime").get<std::string>(), std::string(to_string(o.regime)));
  }
}

TEST_F(ReferenceCli, FlightByEveryMethod) {
  const std::vector<std::pair<std::string, FlightMethod>> methods{
      {"exact", FlightMethod::exact},
      {"appendix-b", FlightMethod::appendix_b},
      {"appendix-b-printed", FlightMethod::appendix_b_printed}};
  for (const auto& [name, method] : methods) {
    SCOPED_TRACE(name);
    const json j = ok({"reference", "flight", "--xi", "0.05", "--omega-bar", "2", "--u", "0.3",
                       "--v", "0.6", "--method", name})
                       .parsed();
    const FlightOutcome o = flight_map(0.05, 2.0, 0.3, 0.6, method);
    EXPECT_EQ(j.at("evaluable").get<bool>(), o.evaluable);
    if (!o.evaluable) continue;
    ASSERT_EQ(j.at("impact").get<bool>(), o.impact);
    if (!o.impact) continue;
    EXPECT_EQ(j.at("tau").get<double>(), o.tau);
    EXPECT_EQ(j.at("u_minus").get<double>(), o.u_minus);
    EXPECT_EQ(j.at("v_minus").get<double>(), o.v_minus);
    EXPECT_EQ(j.at("dtheta").get<double>(), o.dtheta);
  }
}

TEST_F(ReferenceCli, Sequence) {
  const json j = ok({"reference", "sequence", "--mu", "0.3", "--eta", "0.2", "--xi", "0.05",
                     "--omega-bar", "3", "--u0", "0.5", "--v0", "0.2", "--keep-first", "5"})
                     .parsed();
  SequenceOptions o;
  o.keep_first = 5;
  const SequenceResult r = impact_sequence(0.3, 0.2, 0.05, 3.0, 0.5, 0.2, o);
  EXPECT_EQ(j.at("outcome").get<std::string>(), std::string(to_string(r.outcome)));
  EXPECT_EQ(j.at("contact_reached").get<bool>(), r.contact_reached);
  EXPECT_EQ(j.at("impacts").get<int>(), r.impacts);
  EXPECT_EQ(j.at("tau").get<double>(), r.tau);
  EXPECT_EQ(j.at("u_min").get<double>(), r.u_min);
  ASSERT_EQ(j.at("first").size(), r.first.size());
  for (std::size_t i = 0; i < r.first.size(); ++i) {
    EXPECT_EQ(j.at("first")[i].at("u_minus").get<double>(), r.first[i].u_minus);
    EXPECT_EQ(j.at("first")[i].at("v_plus").get<double>(), r.first[i].v_plus);
    EXPECT_EQ(j.at("first")[i].at("tau").get<double>(), r.first[i].tau);
  }
  EXPECT_EQ(j.contains("precession"), r.precession.has_value());
  if (r.Omega_bar_0) {
    EXPECT_EQ(j.at("Omega_bar_0").get<double>(), *r.Omega_bar_0);
  }
}

TEST_F(ReferenceCli, SequenceUndampedReportsTheLimitVelocity) {
  const json j = ok({"reference", "sequence", "--mu", "0.3", "--eta", "0.2", "--xi", "0",
                     "--omega-bar", "3", "--u0", "0.5", "--v0", "0.2"})
                     .parsed();
  EXPECT_EQ(j.at("v_inf").get<double>(), undamped_limit_velocity(0.3, 0.2, 0.5, 0.2));
}

TEST_F(ReferenceCli, PrecessionLimit) {
  const json j = ok({"reference", "precession-limit", "--mu", "0.2", "--xi", "0.1", "--omegaB",
                     "10", "--R", "0.6", "--r", "0.5"})
                     .parsed();
  EXPECT_EQ(j.at("omega_bar_lim").get<double>(), *precession_limit(0.2, 0.1));
  EXPECT_EQ(j.at("omega_lim").get<double>(), *precession_limit_si(0.2, 0.1, 10.0, 0.6, 0.5));

  const json none = ok({"reference", "precession-limit", "--mu", "0", "--xi", "0.1"}).parsed();
  EXPECT_TRUE(none.at("omega_bar_lim").is_null());
  EXPECT_NE(none.at("note").get<std::string>().find("mu = 0"), std::string::npos);
}

TEST_F(ReferenceCli, PrecessionRate) {
  // Case (c): omega_bar_lim = 1.618 < Omega_bar_0 = 2 < omega_bar = 3, rising to rolling.
  const json j = ok({"reference", "precession-rate", "--mu", "0.2", "--xi", "0.1", "--omega-bar",
                     "3", "--Omega0", "2", "--tau", "0.5"})
                     .parsed();
  const PrecessionEvolution e = precession_evolution(0.2, 0.1, 3.0, 2.0);
  EXPECT_EQ(j.at("Omega_bar").get<double>(), *e.Omega_bar_at(0.5));
  EXPECT_EQ(j.at("case").get<std::string>(), to_string(e.precession_case));
  EXPECT_EQ(j.at("end").get<std::string>(), to_string(e.end));
  EXPECT_EQ(j.at("phases").size(), e.phases.size());

  // Case (d): Omega_bar_0 = 1.2 below the limit, falling to loss of contact; long after it the
  // rate is null and the disk is out of contact.
  const PrecessionEvolution loss = precession_evolution(0.2, 0.1, 3.0, 1.2);
  ASSERT_EQ(loss.end, PrecessionEnd::loss_of_contact);
  const std::string later = std::to_string(loss.tau_end + 1.0);
  const json k = ok({"reference", "precession-rate", "--mu", "0.2", "--xi", "0.1", "--omega-bar",
                     "3", "--Omega0", "1.2", "--tau", later})
                     .parsed();
  EXPECT_TRUE(k.at("Omega_bar").is_null());
  EXPECT_FALSE(k.at("in_contact").get<bool>());
  EXPECT_EQ(k.at("end").get<std::string>(), "loss_of_contact");
}

// A short run: a few contacts at a modest stiffness keep the test fast.
const std::vector<std::string> kSimulate{
    "reference", "simulate", "--mu", "0.3",  "--eta", "0.3",  "--xi", "0.05",      "--omega-bar",
    "3",         "--kappa",  "1000", "--u0", "0.5",   "--v0", "0.2",  "--tau-max", "20"};

// kSimulate's scaled parameters.
ScaledParameters simulate_parameters() {
  return whirlbench::test::params(0.3, 0.3, 0.05, 3.0, 1000.0);
}

TEST_F(ReferenceCli, SimulateMatchesTheLibraryAndWritesTheTrajectory) {
  const fs::path csv = dir_ / "trajectory.csv";
  std::vector<std::string> args = kSimulate;
  args.insert(args.end(), {"--trajectory", csv.string(), "--trajectory-interval", "0.05"});
  const json j = ok(args).parsed();

  IntegratorOptions o;
  o.tau_max = 20.0;
  o.trajectory_interval = 0.05;
  const ScaledParameters p = simulate_parameters();
  const ModelResult r = simulate(p, state_before_impact(p, 0.5, 0.2), o);
  EXPECT_EQ(j.at("outcome").get<std::string>(), std::string(to_string(r.outcome)));
  EXPECT_EQ(j.at("contacts").get<std::size_t>(), r.contacts.size());
  EXPECT_EQ(j.at("tau_end").get<double>(), r.tau_end);
  ASSERT_EQ(j.at("contact_events").size(), std::min<std::size_t>(r.contacts.size(), 1000));
  for (std::size_t i = 0; i < j.at("contact_events").size(); ++i) {
    const json& c = j.at("contact_events")[i];
    EXPECT_EQ(c.at("tau_onset").get<double>(), r.contacts[i].tau_onset);
    EXPECT_EQ(c.at("u_minus").get<double>(), r.contacts[i].u_minus);
    ASSERT_EQ(c.at("ended").get<bool>(), r.contacts[i].ended);
    if (!r.contacts[i].ended) continue;  // no exit values yet: null
    EXPECT_EQ(c.at("u_plus").get<double>(), r.contacts[i].u_plus);
    EXPECT_EQ(c.at("v_plus").get<double>(), r.contacts[i].v_plus);
  }

  // The file: a header and one parseable row per sample.
  std::ifstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "tau,x,y,vx,vy,phase,normal_force,friction_force");
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 8u) << line;
    for (std::size_t c : {0u, 1u, 2u, 3u, 4u, 6u, 7u}) {
      EXPECT_TRUE(std::isfinite(std::stod(cells[c]))) << line;
    }
    EXPECT_TRUE(cells[5] == "flight" || cells[5] == "slip" || cells[5] == "stick") << line;
    ++rows;
  }
  EXPECT_EQ(rows, r.trajectory.size());
  EXPECT_EQ(j.at("trajectory").at("samples").get<std::size_t>(), rows);
  EXPECT_GT(rows, 0u);
}

TEST_F(ReferenceCli, TableFormat) {
  const Process r = ok({"reference", "impact", "--mu", "0.2", "--eta", "0.1", "--u", "1", "--v",
                        "0", "--format", "table"});
  EXPECT_NE(r.out.front(), '{');
  EXPECT_NE(r.out.find("u_plus"), std::string::npos);
  EXPECT_NE(r.out.find("regime"), std::string::npos);
  const Process rows =
      ok({"reference", "restitution", "--grid", "eta=0:0.5:3", "--format", "table"});
  int n = 0;
  for (char c : rows.out) n += c == '\n';
  EXPECT_EQ(n, 4) << "a header and three rows\n" << rows.out;
}

TEST_F(ReferenceCli, SceneSuppliesParametersAndOptionsOverride) {
  Scene s;
  s.friction = 0.27;
  s.contact_damping = 0.15;
  s.bending_damping = 0.05;
  s.spin = -11.0;
  const fs::path scene = write_scene(s);

  const json j =
      ok({"reference", "impact", "--scene", scene.string(), "--u", "0.5", "--v", "0"}).parsed();
  EXPECT_EQ(j.at("input").at("mu").get<double>(), 0.27);
  EXPECT_EQ(j.at("input_source").at("mu"), "scene");
  EXPECT_EQ(j.at("u_plus").get<double>(), apply_impact_law(0.27, 0.15, 0.5, 0.0).u_plus);

  const json o = ok({"reference", "impact", "--scene", scene.string(), "--mu", "0.4", "--u", "0.5",
                     "--v", "0"})
                     .parsed();
  EXPECT_EQ(o.at("input").at("mu").get<double>(), 0.4);
  EXPECT_EQ(o.at("input_source").at("mu"), "option");
  EXPECT_EQ(o.at("input").at("eta").get<double>(), 0.15);
  EXPECT_EQ(o.at("v_plus").get<double>(), apply_impact_law(0.4, 0.15, 0.5, 0.0).v_plus);

  // The scaled spin is derived from the SI fields.
  const json f =
      ok({"reference", "flight", "--scene", scene.string(), "--u", "0.3", "--v", "0.6"}).parsed();
  EXPECT_EQ(f.at("input").at("omega_bar").get<double>(), s.omega_bar());
  EXPECT_EQ(f.at("tau").get<double>(), flight_map(0.05, s.omega_bar(), 0.3, 0.6).tau);

  // precession-limit takes eq 21's SI values from the scene.
  const json l = ok({"reference", "precession-limit", "--scene", scene.string()}).parsed();
  EXPECT_EQ(l.at("omega_lim").get<double>(),
            *precession_limit_si(0.27, 0.05, s.bending_frequency, s.bore_radius, s.disk_radius));
}

TEST_F(ReferenceCli, SimulateStartsFromTheScenesInitialState) {
  Scene s;  // the documented default scene: omega_bar = 2, kappa = 1e4
  // Inside the bore (rho = (R - r) / 2), moving out fast enough to reach the wall.
  s.initial = InitialState{0.05, 0.3, 2.0, 4.0};
  const fs::path scene = write_scene(s);
  const json j =
      ok({"reference", "simulate", "--scene", scene.string(), "--tau-max", "5"}).parsed();
  EXPECT_EQ(j.at("start"), "scene_initial");
  IntegratorOptions o;
  o.tau_max = 5.0;
  const ModelResult r = simulate(s.scaled(), s.scaled_initial_state(), o);
  EXPECT_EQ(j.at("outcome").get<std::string>(), std::string(to_string(r.outcome)));
  EXPECT_EQ(j.at("contacts").get<std::size_t>(), r.contacts.size());
  EXPECT_EQ(j.at("tau_end").get<double>(), r.tau_end);
  EXPECT_GT(r.contacts.size(), 0u) << "the start was meant to reach the wall";
}

TEST_F(ReferenceCli, BadInputExitsTwoWithOneLineAndNothingOnStdout) {
  expect_refused({"reference", "restitution", "--eta", "1"}, "--eta");
  expect_refused({"reference", "restitution", "--eta", "abc"}, "--eta");
  expect_refused({"reference", "restitution"}, "--eta");  // missing
  expect_refused({"reference", "impact", "--mu", "-0.1", "--eta", "0.1", "--u", "1", "--v", "0"},
                 "--mu");
  expect_refused({"reference", "flight", "--xi", "0.1", "--omega-bar", "2", "--u", "1", "--v", "0",
                  "--method", "guess"},
                 "--method");
  expect_refused({"reference", "restitution", "--eta", "0.1", "--colour", "red"}, "--colour");
  expect_refused({"reference", "restitution", "--eta", "0.1", "--format", "xml"}, "--format");
  expect_refused({"reference", "restitution", "--scene", (dir_ / "none.toml").string()},
                 "none.toml");
  std::ofstream(dir_ / "bad.toml") << "mass = 1\nstiffness = 2\n";
  expect_refused({"reference", "restitution", "--scene", (dir_ / "bad.toml").string()},
                 "stiffness");
  // Range checks give the valid range.
  const Process r = run({"reference", "restitution", "--eta", "1"});
  EXPECT_NE(r.err.find("[0, 1)"), std::string::npos) << r.err;
}

TEST_F(ReferenceCli, BadInputCreatesNoOutputFile) {
  const fs::path csv = dir_ / "never.csv";
  std::vector<std::string> args = kSimulate;
  args.insert(args.end(), {"--trajectory", csv.string(), "--rtol", "0"});
  expect_refused(args, "--rtol");
  args = kSimulate;
  args.insert(args.end(), {"--trajectory", (dir_ / "missing" / "t.csv").string()});
  expect_refused(args, "missing");
  // Only the test's own io folder is left: no file, no temporary file.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir_)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"io"});
}

TEST_F(ReferenceCli, GridGivesOneLinePerPointInOrder) {
  const Process r = ok({"reference", "impact", "--mu", "0.2", "--eta", "0.1", "--grid", "u=0.1:1:4",
                        "--grid", "v=-1,0,1"});
  const auto lines = r.lines();
  ASSERT_EQ(lines.size(), 12u);
  const double us[] = {0.1, 0.4, 0.7, 1.0};
  const double vs[] = {-1.0, 0.0, 1.0};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const json& j = lines[i];
    // Linspace points: lo + (hi - lo) i / (n - 1), a rounding away from the decimals above.
    EXPECT_NEAR(j.at("input").at("u").get<double>(), us[i / 3], 1e-15);
    EXPECT_EQ(j.at("input").at("v").get<double>(), vs[i % 3]);
    const ImpactOutcome o = apply_impact_law(0.2, 0.1, j.at("input").at("u").get<double>(),
                                             j.at("input").at("v").get<double>());
    EXPECT_EQ(j.at("u_plus").get<double>(), o.u_plus);
    EXPECT_EQ(j.at("v_plus").get<double>(), o.v_plus);
  }
  // A point outside the valid range refuses the whole grid before printing anything.
  expect_refused({"reference", "restitution", "--grid", "eta=0:1:3"}, "--eta");
  expect_refused({"reference", "restitution", "--grid", "zeta=0:1:3"}, "zeta");
}

TEST_F(ReferenceCli, BatchGivesOneLinePerInputLine) {
  const std::string input =
      "{\"u\": 0.5, \"v\": 0}\n"
      "\n"
      "{\"u\": 0.5, \"v\": 3, \"mu\": 0.1}\n";
  const Process r = ok({"reference", "impact", "--mu", "0.2", "--eta", "0.1", "--batch"}, input);
  const auto lines = r.lines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].at("line"), 1);
  EXPECT_EQ(lines[0].at("v_plus").get<double>(), apply_impact_law(0.2, 0.1, 0.5, 0.0).v_plus);
  EXPECT_EQ(lines[1].at("line"), 3);
  EXPECT_EQ(lines[1].at("v_plus").get<double>(), apply_impact_law(0.1, 0.1, 0.5, 3.0).v_plus);

  // Bad lines give error lines; the others still run; the exit status is 2.
  const std::string bad =
      "{\"u\": 0.5, \"v\": 0}\n"
      "{\"u\": -1, \"v\": 0}\n"
      "not json\n"
      "{\"u\": 0.5, \"w\": 0}\n";
  const Process b = run({"reference", "impact", "--mu", "0.2", "--eta", "0.1", "--batch"}, bad);
  EXPECT_EQ(b.status, 2);
  EXPECT_EQ(b.stderr_lines(), 1) << b.err;
  const auto out = b.lines();
  ASSERT_EQ(out.size(), 4u);
  EXPECT_FALSE(out[0].contains("error"));
  EXPECT_EQ(out[1].at("parameter"), "--u");
  EXPECT_TRUE(out[2].contains("error"));
  EXPECT_NE(out[3].at("error").get<std::string>().find("'w'"), std::string::npos);
}

}  // namespace
}  // namespace whirlbench
