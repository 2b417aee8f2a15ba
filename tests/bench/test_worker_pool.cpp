// Purpose: the worker pool of `whirlbench run` (harness/worker_pool.hpp), driven with small
// shell workers: every request ends exactly once with its own worker's answer, for one worker and
// for more workers than requests; the greeting line reaches every worker first; a worker that
// dies is replaced and its request runs once more (answered if the retry lives, died_twice with
// how the second worker ended if not); a request past the time limit ends timed_out, without a
// retry; a stop request ends the pool early.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "harness/worker_pool.hpp"

namespace {

namespace fs = std::filesystem;
using whirlbench::harness::PoolEvents;
using whirlbench::harness::PoolOptions;
using whirlbench::harness::run_worker_pool;
using whirlbench::harness::TaskEnd;
using whirlbench::harness::TaskOutcome;

// A worker in sh: reads the greeting (if `greeted`), then answers each request line R with
// "G|R" (G: the greeting) unless R asks for something else: "die" kills the worker (SIGKILL),
// "die-once:FILE" kills it only while FILE does not exist (creating it), "sleep" sleeps 10 s.
PoolOptions sh_pool(int jobs, bool greeted) {
  const std::string script =
      std::string(greeted ? "read -r g; " : "g=none; ") +
      "while read -r r; do case \"$r\" in "
      "die) kill -9 $$ ;; "
      "die-once:*) f=${r#die-once:}; if [ ! -e \"$f\" ]; then : > \"$f\"; kill -9 $$; fi ;; "
      "sleep) sleep 10 ;; "
      "esac; echo \"$g|$r\"; done";
  PoolOptions o;
  o.command = {"/bin/sh", "-c", script};
  o.jobs = jobs;
  return o;
}

struct Ended {
  std::map<std::size_t, TaskOutcome> outcomes;
  std::vector<std::size_t> retried;
  int ends = 0;  // calls of `finished` (each request must end once)
};

std::size_t run(const std::vector<std::string>& requests, const PoolOptions& o, Ended& e) {
  static const std::atomic<bool> no_stop{false};
  PoolEvents ev;
  ev.finished = [&](std::size_t i, const TaskOutcome& t) {
    ++e.ends;
    e.outcomes[i] = t;
  };
  ev.retrying = [&](std::size_t i, const std::string&) { e.retried.push_back(i); };
  return run_worker_pool(requests, o, ev, no_stop);
}

std::vector<std::string> numbered(int n) {
  std::vector<std::string> r;
  for (int i = 0; i < n; ++i) {
    std::string q = "q";
    q += std::to_string(i);
    r.push_back(q);
  }
  return r;
}

TEST(WorkerPool, EveryRequestEndsOnceWithItsOwnAnswer) {
  for (const int jobs : {1, 3, 20}) {
    auto o = sh_pool(jobs, true);
    o.greeting = "hello";
    const auto requests = numbered(12);
    Ended e;
    EXPECT_EQ(run(requests, o, e), requests.size()) << jobs;
    EXPECT_EQ(e.ends, 12) << jobs;
    for (std::size_t i = 0; i < requests.size(); ++i) {
      ASSERT_EQ(e.outcomes.count(i), 1u) << jobs << " " << i;
      EXPECT_EQ(e.outcomes[i].end, TaskEnd::answered);
      EXPECT_EQ(e.outcomes[i].answer, "hello|" + requests[i]) << jobs;
    }
    EXPECT_TRUE(e.retried.empty());
  }
}

TEST(WorkerPool, NoGreetingMeansTheFirstLineIsARequest) {
  Ended e;
  EXPECT_EQ(run({"a", "b"}, sh_pool(1, false), e), 2u);
  EXPECT_EQ(e.outcomes[0].answer, "none|a");
  EXPECT_EQ(e.outcomes[1].answer, "none|b");
}

TEST(WorkerPool, ADeadWorkerIsReplacedAndItsRequestRunsOnceMore) {
  const fs::path marker =
      fs::temp_directory_path() / ("whirlbench_pool_marker_" + std::to_string(::getpid()));
  fs::remove(marker);
  const std::string once = "die-once:" + marker.string();
  Ended e;
  EXPECT_EQ(run({"a", once, "b", "die", "c"}, sh_pool(2, false), e), 5u);
  fs::remove(marker);
  EXPECT_EQ(e.ends, 5);
  // Killed once: the retry in a fresh worker answers.
  EXPECT_EQ(e.outcomes[1].end, TaskEnd::answered);
  EXPECT_EQ(e.outcomes[1].answer, "none|" + once);
  // Killed every time: ended after the second death, naming the signal.
  EXPECT_EQ(e.outcomes[3].end, TaskEnd::died_twice);
  EXPECT_EQ(e.outcomes[3].why, "killed by signal 9 (Killed)");
  // The other requests are answered by the replacement workers.
  for (const std::size_t i : {0u, 2u, 4u}) EXPECT_EQ(e.outcomes[i].end, TaskEnd::answered) << i;
  std::sort(e.retried.begin(), e.retried.end());
  EXPECT_EQ(e.retried, (std::vector<std::size_t>{1, 3}));
}

TEST(WorkerPool, ARequestPastTheTimeLimitEndsTimedOutWithoutARetry) {
  auto o = sh_pool(1, false);
  // s: the "sleep" request takes 10 s, the others a few ms (2 s leaves room for a loaded machine).
  o.timeout_s = 2.0;
  Ended e;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(run({"a", "sleep", "b"}, o, e), 3u);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(e.outcomes[1].end, TaskEnd::timed_out);
  EXPECT_EQ(e.outcomes[0].answer, "none|a");
  EXPECT_EQ(e.outcomes[2].answer, "none|b");  // by a fresh worker
  EXPECT_TRUE(e.retried.empty());
  EXPECT_LT(took, 8.0);  // the sleeping worker was killed at 2 s, not waited for (10 s)
}

TEST(WorkerPool, StopEndsThePoolEarly) {
  std::atomic<bool> stop{false};
  PoolEvents ev;
  int ends = 0;
  ev.finished = [&](std::size_t, const TaskOutcome&) {
    ++ends;
    stop = true;  // as SIGINT would, after the first answer
  };
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = run_worker_pool({"a", "sleep", "sleep", "b"}, sh_pool(1, false), ev, stop);
  EXPECT_EQ(n, 1u);
  EXPECT_EQ(ends, 1);
  // The running worker (in its 10 s sleep) is sent SIGTERM and reaped, not waited for.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 8.0);
}

TEST(WorkerPool, NoRequestsStartNoWorker) {
  PoolOptions o;  // no command: starting a worker would throw
  Ended e;
  EXPECT_EQ(run({}, o, e), 0u);
  o.command.clear();
  EXPECT_THROW(run({"a"}, o, e), std::runtime_error);
}

}  // namespace
