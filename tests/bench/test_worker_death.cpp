// Purpose: a worker process killed while it runs a case (SIGKILL, injected through
// WHIRLBENCH_FAULT_KILL_WORKER) is an infrastructure failure: the case is run again once in a new
// worker; when that worker dies too the case is recorded in status "error" (exit 4, not an
// unhealthy engine run), and --resume runs it again.
#include <gtest/gtest.h>

#include "cli_support.hpp"

using namespace wbtest;

namespace {
const std::string kRun =
    "run restitution --engines reference --quick --set restitution.eta=0.1,0.4 "
    "--set restitution.phases=2 --no-report --jobs 2";
}

TEST(WorkerDeath, RetriedOnceThenRecordedAsErrorAndResumed) {
  const auto d = fresh_dir("worker_death");
  ASSERT_EQ(run_wb(kRun + " --out " + quote(d / "clean"), d).status, 0);
  const json clean = load(d / "clean");
  ASSERT_GE(clean.at("cases").size(), 2u);
  const std::string id = clean.at("cases")[1].at("id");

  // Killed once: the retry succeeds and the results are those of a clean run.
  const auto once = run_wb(
      kRun + " --out " + quote(d / "once"), d,
      "WHIRLBENCH_ENGINE_PATH= WHIRLBENCH_FAULT_KILL_WORKER=" + id + "@" + (d / "marker").string());
  ASSERT_EQ(once.status, 0) << once.err;
  EXPECT_TRUE(fs::exists(d / "marker"));
  EXPECT_NE(once.err.find("running it again"), std::string::npos) << once.err;
  EXPECT_EQ(whirlbench::harness::comparable(load(d / "once")).dump(),
            whirlbench::harness::comparable(clean).dump());

  // Killed every time: status "error", exit 4, the other cases complete.
  const auto twice = run_wb(kRun + " --out " + quote(d / "twice"), d,
                            "WHIRLBENCH_ENGINE_PATH= WHIRLBENCH_FAULT_KILL_WORKER=" + id);
  EXPECT_EQ(twice.status, 4) << twice.err;
  const json t = load(d / "twice");
  for (const auto& c : t.at("cases")) {
    if (c.at("id") == id) {
      EXPECT_EQ(c.at("status"), "error") << c.dump();
      EXPECT_NE(c.at("reason").get<std::string>().find("died twice"), std::string::npos);
      EXPECT_NE(c.at("reason").get<std::string>().find("signal 9"), std::string::npos);
    } else {
      EXPECT_EQ(c.at("status"), "passed") << c.dump();
    }
  }
  // --resume runs the error case again (and only it).
  const auto again = run_wb(kRun + " --resume --out " + quote(d / "twice"), d);
  ASSERT_EQ(again.status, 0) << again.err;
  const json r = load(d / "twice");
  EXPECT_EQ(r.at("run").at("cases_resumed"), clean.at("cases").size() - 1);
  EXPECT_EQ(whirlbench::harness::comparable(r).dump(),
            whirlbench::harness::comparable(clean).dump());
}
