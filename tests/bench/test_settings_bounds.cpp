// Purpose: engine settings of the [scene] table are checked before any case runs: solver
// iterations 0 or -5, 1e9 or 3 facets, kappa 1e300 exit 2 naming the setting and its range, with
// no output folder written (the reference engine ignores these settings, so before the check such
// runs "passed").
#include <gtest/gtest.h>

#include "cli_support.hpp"

using namespace wbtest;

TEST(SettingsBounds, RefusedBeforeAnyCaseRuns) {
  const auto d = fresh_dir("settings_bounds");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"scene.solver_iterations=0", "[1, 100000]"},
      {"scene.solver_iterations=-5", "[1, 100000]"},
      {"scene.facets=1e9", "[16, 65536]"},
      {"scene.facets=3", "[16, 65536]"},
      {"scene.kappa=1e300", "[1, 1e8]"},
  };
  for (const auto& [set, range] : bad) {
    const auto out = d / "o";
    const auto r = run_wb(
        "run restitution --engines reference --quick --set " + set + " --out " + quote(out), d);
    EXPECT_EQ(r.status, 2) << set << "\n" << r.err;
    EXPECT_NE(r.err.find(set.substr(0, set.find('='))), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(range), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << set;
  }
  // The documented defaults and the ends of the ranges are accepted.
  const auto ok = run_wb(
      "run restitution --engines reference --quick --list-cases --set scene.facets=16 "
      "--set scene.solver_iterations=1 --set scene.kappa=1e8",
      d);
  EXPECT_EQ(ok.status, 0) << ok.err;
}
