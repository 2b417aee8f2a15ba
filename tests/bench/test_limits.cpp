// Purpose: every size a user controls is bounded before any work or output (exit 2, a message
// naming the parameter, its value and the valid range, nothing on stdout, no file written), and
// a command ended by a signal leaves no temporary file behind. One test per class of limit:
// reference sampling and durations, reference counts, the batch forms (grid points, summed work,
// batch lines and bytes), the harness's experiment parameters and the plan's size.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>
#include <utility>

#include "cli_support.hpp"

using namespace wbtest;

namespace {

const std::string kSim =
    "reference simulate --mu .2 --eta .1 --xi .1 --omega-bar 2 --kappa 1e4 --u0 .5 --v0 .5";

// Exit 2, nothing on stdout, and stderr holds `message` exactly (one line).
void expect_refused(const Result& r, const std::string& message) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "whirlbench: " + message + "\n");
}

bool no_temporary_files(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return false;
  }
  return true;
}

}  // namespace

TEST(Limits, TrajectorySamplesAndDurations) {
  const auto d = fresh_dir("limits_sampling");
  const auto t = d / "t.csv";
  expect_refused(run_wb(kSim + " --trajectory " + quote(t) + " --trajectory-interval 1e-300", d),
                 "parameter '--trajectory-interval' = 1e-300 is invalid: valid range [0.001, inf) "
                 "with --tau-max 2000 (at most 2e6 samples, 244 MB of CSV)");
  EXPECT_FALSE(fs::exists(t));
  EXPECT_TRUE(no_temporary_files(d));
  // The bound follows --tau-max: 10 / 2e6 = 5e-6.
  expect_refused(
      run_wb(kSim + " --tau-max 10 --trajectory " + quote(t) + " --trajectory-interval 4e-6", d),
      "parameter '--trajectory-interval' = 4e-06 is invalid: valid range "
      "[5e-06, inf) with --tau-max 10 (at most 2e6 samples, 244 MB of CSV)");
  // Within the bound the trajectory is written (1e-3 over tau_end = 3.2: 3,197 samples).
  const auto ok = run_wb(kSim + " --trajectory " + quote(t) + " --trajectory-interval 1e-3", d);
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_TRUE(fs::exists(t));
  expect_refused(run_wb(kSim + " --tau-max 1e8", d),
                 "parameter '--tau-max' = 1e8 is invalid: valid range (0, 10000000], finite");
}

TEST(Limits, ReferenceCounts) {
  const auto d = fresh_dir("limits_counts");
  const std::string seq =
      "reference sequence --mu .2 --eta .1 --xi .1 --omega-bar 2 --u0 .5 --v0 .5";
  // Each count one past its bound, and the message that names the bound (all integers).
  const std::pair<std::string, std::string> refused[] = {
      {kSim + " --max-contacts 2e6", "'--max-contacts' = 2e6 is invalid: valid range [1, 1000000]"},
      {kSim + " --events 2e6", "'--events' = 2e6 is invalid: valid range [0, 1000000]"},
      {seq + " --max-impacts 1e9", "'--max-impacts' = 1e9 is invalid: valid range [1, 10000000]"},
      {seq + " --keep-first 1e7", "'--keep-first' = 1e7 is invalid: valid range [0, 1000000]"},
  };
  for (const auto& [args, message] : refused) {
    SCOPED_TRACE(args);
    expect_refused(run_wb(args, d), "parameter " + message + ", finite, an integer");
  }
}

TEST(Limits, BatchForms) {
  const auto d = fresh_dir("limits_batch");
  expect_refused(run_wb("reference restitution --grid eta=0:0.5:2000000", d),
                 "--grid 'eta=0:0.5:2000000': N = 2000000 must be an integer in [1, 1e6]");
  expect_refused(run_wb("reference impact --mu .2 --eta .1 --grid u=0:1:1000 --grid v=0:1:1001", d),
                 "parameter '--grid' = 1.001e+06 points is invalid: valid range at most 1e+06 "
                 "points for reference impact (output under about 1 GB); split the grid");
  // simulate: the scaled time summed over the points (11 x 1e6 > 1e7), before any point runs.
  expect_refused(
      run_wb(kSim + " --grid tau-max=1e6,1e6,1e6,1e6,1e6,1e6,1e6,1e6,1e6,1e6,1e6", d),
      "parameter '--grid: --tau-max summed over the points (scaled time simulated)' = 1.1e+07 is "
      "invalid: valid range at most 1e+07 (about an hour of work); split the grid");
  const auto work = d / "work.jsonl", wide = d / "wide.jsonl", many = d / "many.jsonl";
  {
    std::ofstream w(work);
    for (int i = 0; i < 11; ++i) w << "{\"tau_max\": 1e6}\n";
    std::ofstream(wide) << std::string(100000, 'a') << "\n";
    std::ofstream m(many);
    for (int i = 0; i < 1000001; ++i) m << "{}\n";
  }
  expect_refused(run_wb(kSim + " --batch < " + quote(work), d),
                 "parameter '--batch: --tau-max summed over the points (scaled time simulated)' = "
                 "1.1e+07 is invalid: valid range at most 1e+07 (about an hour of work); split "
                 "the batch");
  expect_refused(run_wb("reference restitution --batch < " + quote(wide), d),
                 "parameter '--batch line 1' = 100000 bytes is invalid: valid range at most 65536 "
                 "bytes a line (an object of option values)");
  expect_refused(run_wb("reference restitution --batch < " + quote(many), d),
                 "parameter '--batch input' = more than 1000000 lines is invalid: valid range at "
                 "most 1000000 lines (output under about 1 GB); split the batch");
  expect_refused(run_wb("reference restitution --batch < /dev/zero", d),
                 "parameter '--batch input' = more than 64 MiB is invalid: valid range at most 64 "
                 "MiB (67108864 bytes) on stdin; split the batch");
}

TEST(Limits, ExperimentParameters) {
  const auto d = fresh_dir("limits_experiments");
  const auto out = d / "o";
  const auto cfg = d / "c.toml";
  std::ofstream(cfg) << "[evolution]\norbit_sample_tau = 1e-300\n";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"evolution --config " + quote(cfg),
       "parameter 'evolution.orbit_sample_tau' = 1e-300 is invalid: valid range [0.008, 80] "
       "(1/omegaB: at most 1e4 samples over evolution.tau_max = 80)"},
      {"transients --set transients.sample_tau=1e-5",
       "parameter 'transients.sample_tau' = 1e-05 is invalid: valid range [0.004, 40] (1/omegaB: "
       "at most 1e4 samples over transients.tau_max = 40)"},
      {"restitution --set restitution.phases=1000000",
       "parameter 'restitution.phases' = 1000000 is invalid: valid range [1, 100], an integer "
       "(contact-onset phases per case; default 8)"},
      {"onset --set onset.iterations=1000",
       "parameter 'onset.iterations' = 1000 is invalid: valid range [1, 60], an integer "
       "(bisection steps; 60 reach double precision)"},
      {"evolution --set evolution.tau_max=1e9",
       "parameter 'evolution.tau_max' = 1000000000.0 is invalid: valid range (0, 10000] (scaled "
       "duration "
       "of one run; default at most 150)"},
      {"restitution --set restitution.h_over_T=1e-9",
       "parameter 'restitution.h_over_T' = 1e-09 is invalid: valid range [0.0001, 1] (time step "
       "/ contact time T; 1e-4: 1e4 steps per T)"},
      {"onset --set onset.facets=[3]",
       "parameter 'onset.facets' = 3 is invalid: valid range an integer in [16, 65536] (a "
       "faceted bore: 16 facets give 11.5 % of the gap as radial error)"},
      {"restitution --set restitution.eta=[" +
           [] {
             std::string v;
             for (int i = 1; i <= 65; ++i)
               v.append(i > 1 ? "," : "").append(std::to_string(i * 0.001));
             return v;
           }() +
           "]",
       "parameter 'restitution.eta' = 65 values is invalid: valid range at most 64 values (a "
       "grid is the product of its arrays)"},
  };
  for (const auto& [args, message] : bad) {
    SCOPED_TRACE(args);
    expect_refused(run_wb("run " + args + " --engines reference --quick --out " + quote(out), d),
                   message);
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(Limits, PlannedCases) {
  const auto d = fresh_dir("limits_plan");
  auto values = [](int n, double step) {
    std::string v;
    for (int i = 1; i <= n; ++i) v.append(i > 1 ? "," : "").append(std::to_string(i * step));
    return "[" + v + "]";
  };
  const std::string grid =
      "run onset --set onset.mu=" + values(64, 0.01) + " --set onset.xi=" + values(64, 0.01);
  // 64 x 64 x 2 starts x 13 steps = 106,496 cases: counted, then refused.
  expect_refused(run_wb(grid + " --set onset.h_over_T=" + values(13, 0.001) +
                            " --engines reference --list-cases",
                        d),
                 "parameter 'plan' = 106496 cases is invalid: valid range at most 100000 cases "
                 "(fewer experiments, engines or grid values)");
  // 64 x 64 x 2 x 64 x every engine: more than the bounded planning memory holds; refused without
  // taking the machine's memory.
  expect_refused(
      run_wb(grid + " --set onset.h_over_T=" + values(64, 0.001) + " --engines all --list-cases", d,
             ""),
      "parameter 'plan' = more cases of onset than 1 GB holds is invalid: valid range "
      "at most 100000 cases (fewer experiments, engines or grid values)");
}

TEST(Limits, TemporaryFilesRemovedOnSignals) {
  const auto d = fresh_dir("limits_signals");
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    SCOPED_TRACE(sig);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::signal(SIGINT, SIG_DFL);  // a shell's background job would ignore it
      fs::current_path(d);
      ::execl(WHIRLBENCH_EXE, WHIRLBENCH_EXE, "reference", "simulate", "--mu", "0", "--eta", "0",
              "--xi", "0", "--omega-bar", "2", "--kappa", "1e4", "--Omega0", "1.5", "--tau-max",
              "1e6", "--trajectory", "t.csv", "--trajectory-interval", "1",
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // The temporary file exists while the run goes on (1e6 of scaled time: about 200 s).
    bool seen = false;
    for (int i = 0; i < 200 && !seen; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      seen = !no_temporary_files(d);
    }
    EXPECT_TRUE(seen);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_TRUE(no_temporary_files(d));
    EXPECT_FALSE(fs::exists(d / "t.csv"));
  }
}
