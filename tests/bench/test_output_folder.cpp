// Purpose: one run (or merge) at a time per output folder, and a folder holds only what its last
// run wrote. A second run while the folder's lock is held exits 4 with a message naming the
// folder; a lock file left by a run that was killed does not block (the flock died with it); a
// run of fewer experiments into an old folder leaves no stale CSV, plot or case file behind.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include "cli_support.hpp"

using namespace wbtest;

namespace {
const std::string kSmall = small_restitution_run("0.1");
}

TEST(OutputFolder, SecondRunIsRefusedWhileTheLockIsHeld) {
  const auto d = fresh_dir("folder_lock");
  const auto out = d / "o";
  fs::create_directories(out);
  // A lock file from a run that was killed (its pid long gone, no flock held): not a held lock.
  std::ofstream(out / ".whirlbench.lock") << "999999999\n";
  const auto stale = run_wb(kSmall + " --no-report --out " + quote(out), d);
  ASSERT_EQ(stale.status, 0) << stale.err;

  // Held by another process (this test, as a run in progress would).
  const int fd = ::open((out / ".whirlbench.lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string before = slurp(out / "results.json");
  const auto held = run_wb(kSmall + " --no-report --out " + quote(out), d);
  EXPECT_EQ(held.status, 4) << held.err;
  EXPECT_NE(held.err.find("is in use by another whirlbench run"), std::string::npos) << held.err;
  EXPECT_NE(held.err.find(out.string()), std::string::npos) << held.err;
  EXPECT_EQ(slurp(out / "results.json"), before);  // nothing touched
  const auto merge_held = run_wb("merge " + quote(out) + " " + quote(out), d);
  EXPECT_EQ(merge_held.status, 4) << merge_held.err;
  ::close(fd);
  EXPECT_EQ(run_wb(kSmall + " --no-report --out " + quote(out), d).status, 0);
}

TEST(OutputFolder, ANewRunRemovesWhatItDoesNotWrite) {
  const auto d = fresh_dir("folder_stale");
  const auto out = d / "o";
  const auto big = run_wb(
      "run restitution sticking --engines reference --quick --set restitution.phases=2 "
      "--set sticking.points=3 --out " +
          quote(out),
      d);
  ASSERT_EQ(big.status, 0) << big.err;
  ASSERT_TRUE(fs::exists(out / "csv" / "sticking.csv"));
  const auto small = run_wb(kSmall + " --out " + quote(out), d);
  ASSERT_EQ(small.status, 0) << small.err;
  EXPECT_TRUE(fs::exists(out / "csv" / "restitution.csv"));
  EXPECT_FALSE(fs::exists(out / "csv" / "sticking.csv"));
  if (fs::exists(out / "plots")) {
    for (const auto& e : fs::directory_iterator(out / "plots"))
      EXPECT_EQ(e.path().filename().string().find("sticking"), std::string::npos) << e.path();
  }
  const json doc = load(out);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(out / "cases")) files += e.is_regular_file();
  EXPECT_EQ(files, doc.at("cases").size());
}
