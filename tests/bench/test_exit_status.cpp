// Purpose: the exit-status table (common/commands.hpp, README "Exit status"), as run, merge,
// compare and reference apply it: 0 the work completed whatever the suite found, 1 a failed
// tolerance and 3 an unhealthy run only under --fail-on (3 wins when both apply), 2 bad input,
// 4 an internal error (here: an output folder that cannot be created).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "cli_support.hpp"
#include "common/commands.hpp"

using namespace wbtest;
using whirlbench::cli::FailOn;
using whirlbench::cli::findings_exit_status;

namespace {

// Every case failed: a step of T cannot resolve an impact lasting T (the restitution error is
// tens of percent against a tolerance of 0.5 %), yet the run is healthy.
const std::string kFailing =
    "run restitution --engines reference --set restitution.eta=0.4 --set restitution.h_over_T=1 "
    "--set restitution.phases=2 --quick --no-report";
// Every case unhealthy: stopped by a case time limit no case can meet.
const std::string kUnhealthy =
    "run onset --engines reference --quick --set onset.starts=rolling --case-timeout 0.001 "
    "--no-report";

}  // namespace

TEST(ExitStatus, TableAppliesFailOnAndPrecedence) {
  const FailOn none{}, failed{true, false}, unhealthy{false, true}, both{true, true};
  EXPECT_EQ(findings_exit_status(true, true, false, none), 0);
  EXPECT_EQ(findings_exit_status(true, false, false, failed), 1);
  EXPECT_EQ(findings_exit_status(true, false, false, unhealthy), 0);
  EXPECT_EQ(findings_exit_status(false, true, false, unhealthy), 3);
  EXPECT_EQ(findings_exit_status(true, true, false, failed), 3);  // 3 wins
  EXPECT_EQ(findings_exit_status(true, true, false, both), 3);
  EXPECT_EQ(findings_exit_status(false, false, true, none), 4);  // a worker died twice
  EXPECT_EQ(findings_exit_status(false, false, false, both), 0);
  const auto f = whirlbench::cli::parse_fail_on({"failed,unhealthy"});
  EXPECT_TRUE(f.failed && f.unhealthy);
  EXPECT_THROW(whirlbench::cli::parse_fail_on({"sometimes"}), std::invalid_argument);
}

TEST(ExitStatus, RunMergeAndCompareFollowTheTable) {
  const auto d = fresh_dir("exit_run");
  const auto fail = run_wb(kFailing + " --out " + quote(d / "fail"), d);
  EXPECT_EQ(fail.status, 0) << fail.err;  // findings are the product
  const json f = load(d / "fail");
  ASSERT_FALSE(f.at("cases").empty());
  for (const auto& c : f.at("cases")) ASSERT_EQ(c.at("status"), "failed") << c.dump();
  EXPECT_EQ(run_wb(kFailing + " --fail-on failed --out " + quote(d / "fail1"), d).status, 1);
  EXPECT_EQ(run_wb(kFailing + " --fail-on unhealthy --out " + quote(d / "fail2"), d).status, 0);

  const auto sick = run_wb(kUnhealthy + " --out " + quote(d / "sick"), d);
  EXPECT_EQ(sick.status, 0) << sick.err;
  EXPECT_EQ(load(d / "sick").at("cases").at(0).at("status"), "unhealthy");
  EXPECT_EQ(run_wb(kUnhealthy + " --fail-on unhealthy --out " + quote(d / "sick1"), d).status, 3);
  EXPECT_EQ(run_wb(kUnhealthy + " --fail-on failed --out " + quote(d / "sick2"), d).status, 3);

  // merge: both findings in one result set.
  const std::string m =
      "merge " + quote(d / "m") + " " + quote(d / "fail") + " " + quote(d / "sick");
  EXPECT_EQ(run_wb(m, d).status, 0);
  EXPECT_EQ(run_wb(m + " --fail-on unhealthy", d).status, 3);
  EXPECT_EQ(run_wb(m + " --fail-on failed", d).status, 3);  // 3 wins over 1
  EXPECT_EQ(
      run_wb("merge " + quote(d / "m2") + " " + quote(d / "fail") + " --fail-on failed", d).status,
      1);

  // compare: changes are its product; --fail-on judges the changed cases.
  const auto c = run_wb("compare " + quote(d / "fail") + " " + quote(d / "m"), d);
  EXPECT_EQ(c.status, 0) << c.out;
  EXPECT_NE(c.out.find("added"), std::string::npos) << c.out;
  EXPECT_EQ(
      run_wb("compare " + quote(d / "fail") + " " + quote(d / "m") + " --fail-on unhealthy", d)
          .status,
      3);
  EXPECT_EQ(run_wb("compare " + quote(d / "fail") + " " + quote(d / "fail"), d).status, 0);
  EXPECT_EQ(
      run_wb("compare " + quote(d / "fail") + " " + quote(d / "fail") + " --fail-on failed", d)
          .status,
      0);  // nothing changed
  EXPECT_EQ(run_wb("run restitution --fail-on sometimes --out " + quote(d / "x"), d).status, 2);
  EXPECT_FALSE(fs::exists(d / "x"));
}

TEST(ExitStatus, CompareExactNamesTheFirstDifference) {
  const auto d = fresh_dir("exit_exact");
  ASSERT_EQ(run_wb(kFailing + " --out " + quote(d / "a"), d).status, 0);
  ASSERT_EQ(run_wb(kFailing + " --jobs 1 --out " + quote(d / "b"), d).status, 0);
  // The same cases run again: only timings, the date and the command differ.
  const auto same = run_wb("compare --exact " + quote(d / "a") + " " + quote(d / "b"), d);
  EXPECT_EQ(same.status, 0) << same.out << same.err;
  // One number moved by one unit in the last place.
  json doc = load(d / "a");
  json& value = doc.at("cases").at(0).at("errors").at("primary");
  value = std::nextafter(value.get<double>(), std::numeric_limits<double>::infinity());
  fs::create_directories(d / "ulp");
  std::ofstream(d / "ulp" / "results.json") << doc.dump();
  const auto moved = run_wb("compare --exact " + quote(d / "a") + " " + quote(d / "ulp"), d);
  EXPECT_EQ(moved.status, 1) << moved.out << moved.err;
  EXPECT_NE(moved.out.find("differ: first at /cases/0("), std::string::npos) << moved.out;
  EXPECT_NE(moved.out.find("/errors/primary"), std::string::npos) << moved.out;
  EXPECT_EQ(
      run_wb("compare --exact " + quote(d / "a") + " " + quote(d / "b") + " --threshold 0.2", d)
          .status,
      2);
}

TEST(ExitStatus, InternalErrorsAreFour) {
  const auto d = fresh_dir("exit_internal");
  // An output folder under a regular file cannot be created: an I/O failure, not a finding and
  // not a parameter out of range.
  std::ofstream(d / "plain") << "x\n";
  const auto r = run_wb(
      "run restitution --engines reference --quick --no-report --out " + quote(d / "plain" / "out"),
      d);
  EXPECT_EQ(r.status, 4) << r.err;
  EXPECT_NE(r.err.find("internal error"), std::string::npos) << r.err;
  const auto mr = run_wb(kFailing + " --out " + quote(d / "ok"), d);
  ASSERT_EQ(mr.status, 0) << mr.err;
  EXPECT_EQ(run_wb("merge " + quote(d / "plain" / "m") + " " + quote(d / "ok"), d).status, 4);
}

TEST(ExitStatus, ReferenceCommands) {
  const auto d = fresh_dir("exit_reference");
  EXPECT_EQ(run_wb("reference restitution --eta 0.1", d).status, 0);
  EXPECT_EQ(run_wb("reference restitution --eta 1.5", d).status, 2);
  EXPECT_TRUE(run_wb("reference restitution --eta 1.5", d).out.empty());
  // --batch: every good line is written, then exit 2 for the bad one.
  const auto b =
      run_wb("reference restitution --batch", d,
             "printf '{\"eta\":0.1}\\n{\"eta\":7}\\n{\"eta\":0.2}\\n' | WHIRLBENCH_ENGINE_PATH=");
  EXPECT_EQ(b.status, 2) << b.err;
  std::istringstream lines(b.out);
  std::string l;
  int n = 0, errors = 0;
  while (std::getline(lines, l)) {
    ++n;
    errors += json::parse(l).contains("error");
  }
  EXPECT_EQ(n, 3) << b.out;
  EXPECT_EQ(errors, 1) << b.out;
}

// A full disk, as a file-size limit makes it (ulimit -f: writes past 8 KiB fail with EFBIG, the
// SIGXFSZ signal ignored): an internal error naming the file, exit 4, no results.json and no
// temporary file left.
TEST(ExitStatus, AWriteFailureIsFour) {
  const auto d = fresh_dir("exit_full_disk");
  const auto r = run_wb(kFailing + " --out " + quote(d / "o"), d,
                        "trap '' XFSZ; ulimit -f 16; WHIRLBENCH_ENGINE_PATH=");
  EXPECT_EQ(r.status, 4) << r.err;
  EXPECT_NE(r.err.find("internal error: writing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "o" / "results.json"));
  for (const auto& dir : {d / "o", d / "o" / "cases"}) {
    for (const auto& e : fs::directory_iterator(dir)) {
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
    }
  }
}
