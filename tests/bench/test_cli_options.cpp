// Purpose: each option of `whirlbench run` takes one value per occurrence, so an experiment name
// or a flag after it is never swallowed as its value; the comma-list forms keep working; empty
// values are refused with exit 2 and nothing written. Checked through --list-cases (the plan,
// no case run).
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "cli_support.hpp"

using namespace wbtest;

namespace {

// The planned cases as "experiment engine label" lines (the id column left out).
std::vector<std::string> plan_lines(const Result& r) {
  std::vector<std::string> lines;
  std::istringstream in(r.out);
  std::string l;
  while (std::getline(in, l)) lines.push_back(l);
  return lines;
}

std::set<std::string> column(const Result& r, int k) {
  std::set<std::string> s;
  for (const auto& l : plan_lines(r)) {
    std::istringstream w(l);
    std::string x;
    for (int i = 0; i <= k; ++i) w >> x;
    s.insert(x);
  }
  return s;
}

}  // namespace

TEST(CliOptions, AnExperimentAfterAnOptionIsAnExperiment) {
  const auto d = fresh_dir("opts_one_value");
  const auto a = run_wb("run --engines reference restitution --quick --list-cases", d);
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(column(a, 1), std::set<std::string>{"restitution"}) << a.out;
  EXPECT_EQ(column(a, 2), std::set<std::string>{"reference"}) << a.out;

  const auto b =
      run_wb("run --set restitution.eta=0.1 restitution --engines reference --list-cases", d);
  ASSERT_EQ(b.status, 0) << b.err;
  const auto b2 =
      run_wb("run restitution --set restitution.eta=0.1 --engines reference --list-cases", d);
  ASSERT_EQ(b2.status, 0) << b2.err;
  EXPECT_EQ(b.out, b2.out);
  EXPECT_EQ(column(b, 1), std::set<std::string>{"restitution"});

  const std::string id = *column(a, 0).begin();
  std::string args = "run --case ";
  args.append(id).append(" restitution --engines reference --quick --list-cases");
  const auto c = run_wb(args, d);
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(plan_lines(c).size(), 1u) << c.out;
  EXPECT_EQ(column(c, 0), std::set<std::string>{id});
}

TEST(CliOptions, CommaListsKeepWorking) {
  const auto d = fresh_dir("opts_commas");
  const std::string base = "run restitution --quick --list-cases";
  const auto one = run_wb(base + " --engines reference --set restitution.eta=0.1", d);
  ASSERT_EQ(one.status, 0) << one.err;
  const auto two = run_wb(base + " --engines reference --set restitution.eta=0.1,0.4", d);
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_EQ(plan_lines(two).size(), 2 * plan_lines(one).size()) << two.out;
  const auto arr = run_wb(base + " --engines reference --set 'restitution.eta=[0.1,0.4]'", d);
  ASSERT_EQ(arr.status, 0) << arr.err;
  EXPECT_EQ(arr.out, two.out);
  // An engine list, repeated names collapsed; a repeated option adds to the list.
  const auto list = run_wb(base + " --engines reference,reference --set restitution.eta=0.1", d);
  ASSERT_EQ(list.status, 0) << list.err;
  EXPECT_EQ(list.out, one.out);
  const auto rep =
      run_wb(base + " --engines reference --engines reference --set restitution.eta=0.1", d);
  ASSERT_EQ(rep.status, 0) << rep.err;
  EXPECT_EQ(rep.out, one.out);
  // A TOML array for onset's friction grid.
  const auto o1 =
      run_wb("run onset --quick --list-cases --engines reference --set onset.mu=0.1", d);
  const auto o2 =
      run_wb("run onset --quick --list-cases --engines reference --set onset.mu=[0.1,0.3]", d);
  ASSERT_EQ(o1.status, 0) << o1.err;
  ASSERT_EQ(o2.status, 0) << o2.err;
  EXPECT_EQ(plan_lines(o2).size(), 2 * plan_lines(o1).size()) << o2.out;
}

TEST(CliOptions, EmptyValuesAreRefused) {
  const auto d = fresh_dir("opts_empty");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"run restitution --engines '' --quick", "--engines"},
      {"run restitution --engines , --list-cases", "--engines"},
      {"run restitution --engines reference,,reference --quick", "--engines"},
      {"run restitution --engines reference --quick --config ''", "--config"},
      {"run restitution --engines reference --quick --set restitution.eta=", "--set"},
      {"run '' --engines reference --quick", "experiment"},
      {"run restitution --engines reference --quick --case ''", "--case"},
  };
  for (const auto& [args, name] : bad) {
    const auto out = d / "out";
    fs::remove_all(out);
    const auto r = run_wb(args + " --out " + quote(out), d);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
    EXPECT_TRUE(r.out.empty()) << args << "\n" << r.out;
  }
  const auto o = run_wb("run restitution --engines reference --quick --out ''", d);
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("--out"), std::string::npos) << o.err;
  EXPECT_EQ(run_wb("reference restitution --eta 0.1 --scene ''", d).status, 2);
  EXPECT_EQ(run_wb("merge '' " + quote(d), d).status, 2);
}
