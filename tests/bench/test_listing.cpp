// Purpose: `list` and `engines` with --format json (the same content as the text form), `run -k
// PATTERN` (for run and --list-cases: exactly the planned cases whose name holds every pattern)
// and `run --quiet` (no progress or summary, the same results).
#include <gtest/gtest.h>

#include "cli_support.hpp"

using namespace wbtest;

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

}  // namespace

TEST(Listing, ListAndEnginesAsJson) {
  const auto d = fresh_dir("listing_json");
  const auto text = run_wb("list", d);
  const auto js = run_wb("list --format json", d);
  ASSERT_EQ(js.status, 0) << js.err;
  const json j = json::parse(js.out);
  ASSERT_GE(j.at("experiments").size(), 6u);
  for (const auto& e : j.at("experiments")) {
    // Each experiment and each of its parameters is a line of the text form.
    EXPECT_NE(text.out.find(std::string("\n").append(e.at("name").get<std::string>()).append("\n")),
              std::string::npos);
    for (const auto& p : e.at("parameters")) {
      EXPECT_NE(
          text.out.find(std::string("    ").append(p.at("name").get<std::string>()).append(" ")),
          std::string::npos)
          << p.at("name");
    }
  }
  EXPECT_EQ(j.at("scene").size(), 7u);

  const auto ej = run_wb("engines --format json", d, "WHIRLBENCH_ENGINE_PATH=");
  ASSERT_EQ(ej.status, 0) << ej.err;
  const json e = json::parse(ej.out);
  bool reference = false;
  for (const auto& p : e.at("plugins")) {
    if (p.at("name") == "reference") reference = p.at("loaded").get<bool>();
  }
  EXPECT_TRUE(reference) << ej.out;
  const auto bad = run_wb("engines --format yaml", d);
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err,
            "whirlbench: parameter '--format' = 'yaml' is invalid: valid range text | "
            "json\n");
}

TEST(Listing, NamePatternSelectsExactlyTheMatchingCases) {
  const auto d = fresh_dir("listing_k");
  const auto all = run_wb("run --quick --engines reference --list-cases", d);
  ASSERT_EQ(all.status, 0) << all.err;
  // The expected selection from the unfiltered plan: lines holding both patterns.
  std::vector<std::string> expected;
  for (const auto& l : lines_of(all.out)) {
    if (l.find("restitution") != std::string::npos && l.find("eta=0.1 ") != std::string::npos)
      expected.push_back(l);
  }
  ASSERT_FALSE(expected.empty());
  const auto some =
      run_wb("run --quick --engines reference -k restitution -k 'eta=0.1 ' --list-cases", d);
  ASSERT_EQ(some.status, 0) << some.err;
  EXPECT_EQ(lines_of(some.out), expected);
  const auto none = run_wb("run --quick --engines reference -k zzz --list-cases", d);
  EXPECT_EQ(none.status, 2);
  EXPECT_EQ(none.out, "");
  EXPECT_NE(none.err.find("parameter '-k' = 'zzz' is invalid: valid range a part of some planned "
                          "case's name (EXPERIMENT ENGINE LABEL, as --list-cases prints); none "
                          "of the "),
            std::string::npos)
      << none.err;
  // A run with -k writes exactly those cases.
  const auto out = d / "o";
  const auto run = run_wb("run restitution --quick --engines reference -k 'eta=0.1 ' --out " +
                              quote(out) + " --no-report",
                          d);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(load(out).at("cases").size(), expected.size());
}

TEST(Listing, QuietRunWritesTheSameResultsSilently) {
  const auto d = fresh_dir("listing_quiet");
  const auto loud = run_wb(
      "run restitution --quick --engines reference --no-report --out " + quote(d / "loud"), d);
  const auto quiet = run_wb(
      "run restitution --quick --engines reference --no-report --quiet "
      "--out " +
          quote(d / "quiet"),
      d);
  ASSERT_EQ(loud.status, 0) << loud.err;
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_NE(loud.err, "");
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(load(d / "loud").at("cases").size(), load(d / "quiet").at("cases").size());
}
