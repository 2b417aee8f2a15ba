// Whole-process start-up of `whirlbench` (issue 9, "Faster, measured side by side"): each
// iteration starts the baseline process (baseline/main.cpp, the lightest C++ process linked as
// whirlbench is) and then the command under test (posix_spawn, wait4), and reads each child's CPU
// time (user + system) from the kernel's accounting of the finished child. The time column is the
// command's CPU per process (manual time); the counters, medians over the iterations:
//   cpu_ms           the command's CPU time per process
//   baseline_cpu_ms  the baseline's, in the same iterations
//   ratio            the command's CPU / the baseline's, pair by pair (the pairing keeps the ratio
//                    meaningful when the machine's speed drifts during the run)
//   excess_ms        the command's CPU - the baseline's, pair by pair: whirlbench's own start-up
//                    for --version; start-up plus the work for simulate
//   work_ms          (simulate) the same simulate() call in this process, thread CPU time, so
//                    cpu_ms - work_ms is the command's start-up, output and exit
//   whirlbench_benchmarks --benchmark_filter=Startup --benchmark_repetitions=3
// WHIRLBENCH_STARTUP_EXECUTABLE=PATH times another whirlbench build (an older commit's) against
// the same baseline instead of this tree's.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "whirlbench/core/full_model.hpp"

namespace whirlbench {
namespace {

constexpr int kIterations = 40;  // pairs of processes per case (one run: about 1 s)

double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1.0e-6 * static_cast<double>(t.tv_usec);
}

// Runs argv[0] (a path) with its standard streams on /dev/null; returns the child's user + system
// CPU seconds, or a negative number when it could not start or did not exit with status 0.
// posix_spawn (a vfork and exec): a plain fork would charge the child for copying this process's
// pages before the exec, which is no part of the command's start-up.
double child_cpu_seconds(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  ::posix_spawn_file_actions_init(&actions);
  for (int fd = 0; fd <= 2; ++fd) {
    ::posix_spawn_file_actions_addopen(&actions, fd, "/dev/null", O_RDWR, 0);
  }
  pid_t pid = -1;
  const int spawned = ::posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  ::posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1.0;
  int status = 0;
  rusage usage{};
  pid_t done = -1;
  do {
    done = ::wait4(pid, &status, 0, &usage);
  } while (done < 0 && errno == EINTR);
  if (done != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1.0;
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

double thread_cpu_seconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1.0e-9 * static_cast<double>(t.tv_nsec);
}

// The CLI case of issue 9: 51 contacts to rolling precession, the command's default tolerances.
const std::vector<std::string> kSimulateArgs = {
    "reference",   "simulate",           "--mu",    "0.2", "--eta", "0.005", "--xi", "0.1",
    "--omega-bar", "1.7391304347826089", "--kappa", "1e4", "--u0",  "0.5",   "--v0", "1.0"};

// The same run in this process (simulate_command.cpp's compute with these arguments).
double simulate_in_process_seconds() {
  const ScaledParameters p{
      .mu = 0.2, .eta = 0.005, .xi = 0.1, .omega_bar = 1.7391304347826089, .kappa = 1.0e4};
  const IntegratorOptions options;
  const ModelState start = state_before_impact(p, 0.5, 1.0);
  const double t0 = thread_cpu_seconds();
  const ModelResult r = simulate(p, start, options);
  benchmark::DoNotOptimize(r.tau_end);
  return thread_cpu_seconds() - t0;
}

void BM_Startup(benchmark::State& state, std::vector<std::string> args, bool with_work) {
  const char* other = std::getenv("WHIRLBENCH_STARTUP_EXECUTABLE");
  args.insert(args.begin(), other != nullptr && *other != '\0' ? other : WHIRLBENCH_EXECUTABLE);
  const std::vector<std::string> baseline = {WHIRLBENCH_STARTUP_BASELINE, "--version"};
  std::vector<double> cpu, base, ratio, excess, work;
  for (auto _ : state) {
    const double b = child_cpu_seconds(baseline);
    const double a = child_cpu_seconds(args);
    if (a < 0.0 || b < 0.0) {
      const std::string what = (a < 0.0 ? args[0] : baseline[0]) + " did not exit with status 0";
      state.SkipWithError(what.c_str());
      return;
    }
    state.SetIterationTime(a);
    cpu.push_back(a);
    base.push_back(b);
    if (b > 0.0) ratio.push_back(a / b);
    excess.push_back(a - b);
    if (with_work) work.push_back(simulate_in_process_seconds());
  }
  state.counters["cpu_ms"] = 1.0e3 * median(cpu);
  state.counters["baseline_cpu_ms"] = 1.0e3 * median(base);
  state.counters["ratio"] = median(ratio);
  state.counters["excess_ms"] = 1.0e3 * median(excess);
  if (with_work) state.counters["work_ms"] = 1.0e3 * median(work);
}
BENCHMARK_CAPTURE(BM_Startup, version, std::vector<std::string>{"--version"}, false)
    ->UseManualTime()
    ->Iterations(kIterations)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Startup, simulate_help,
                  std::vector<std::string>{"reference", "simulate", "--help"}, false)
    ->UseManualTime()
    ->Iterations(kIterations)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Startup, simulate, kSimulateArgs, true)
    ->UseManualTime()
    ->Iterations(kIterations)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace whirlbench
