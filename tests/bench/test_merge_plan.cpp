// Purpose: merge compares the shards against the suite's case list planned again from their
// recorded parameters and engines. Missing cases are an error naming the count and the shards
// (unless --partial, which lists them in results.json); identical duplicates are one case;
// conflicting ones are refused naming the case; the result does not depend on the order of the
// arguments; the --quick marker is kept.
#include <gtest/gtest.h>

#include <set>

#include "cli_support.hpp"

using namespace wbtest;

namespace {

const std::string kPlan =
    "run restitution sticking --engines reference --quick --no-report "
    "--set restitution.eta=0.1,0.4 --set restitution.phases=2 --set sticking.points=3";

std::set<std::string> ids(const json& doc) {
  std::set<std::string> s;
  for (const auto& c : doc.at("cases")) s.insert(c.at("id").get<std::string>());
  return s;
}

}  // namespace

TEST(MergePlan, MissingDuplicateAndConflictingCases) {
  const auto d = fresh_dir("merge_plan");
  ASSERT_EQ(run_wb(kPlan + " --out " + quote(d / "full"), d).status, 0);
  for (int k = 1; k <= 3; ++k) {
    const auto r = run_wb(kPlan + " --shard " + std::to_string(k) + "/3 --out " +
                              quote(d / ("s" + std::to_string(k))),
                          d);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const json full = load(d / "full");
  const std::size_t n = full.at("cases").size();
  const std::size_t n3 = load(d / "s3").at("cases").size();
  ASSERT_GT(n3, 0u);
  ASSERT_LT(n3, n);

  // Two of three shards: the missing third is an error naming the count and the shards.
  const auto two =
      run_wb("merge " + quote(d / "m2") + " " + quote(d / "s1") + " " + quote(d / "s2"), d);
  EXPECT_EQ(two.status, 2) << two.err;
  EXPECT_NE(
      two.err.find(std::to_string(n3) + " of " + std::to_string(n) + " planned cases missing"),
      std::string::npos)
      << two.err;
  EXPECT_NE(two.err.find((d / "s1").string()), std::string::npos) << two.err;
  EXPECT_NE(two.err.find((d / "s2").string()), std::string::npos) << two.err;
  EXPECT_FALSE(fs::exists(d / "m2"));
  // --partial writes them, listing the missing ones.
  const auto part = run_wb(
      "merge --partial " + quote(d / "mp") + " " + quote(d / "s1") + " " + quote(d / "s2"), d);
  ASSERT_EQ(part.status, 0) << part.err;
  const json mp = load(d / "mp");
  EXPECT_EQ(mp.at("cases").size(), n - n3);
  ASSERT_EQ(mp.at("run").at("cases_missing").size(), n3);
  std::set<std::string> missing;
  for (const auto& c : mp.at("run").at("cases_missing")) missing.insert(c.at("id"));
  EXPECT_EQ(missing, ids(load(d / "s3")));
  EXPECT_EQ(mp.at("run").at("quick"), true);  // the quick marker is kept

  // All three, in two orders, and with a whole-run duplicate: the same document.
  const auto a = run_wb("merge " + quote(d / "ma") + " " + quote(d / "s1") + " " + quote(d / "s2") +
                            " " + quote(d / "s3"),
                        d);
  ASSERT_EQ(a.status, 0) << a.err;
  const auto b = run_wb("merge " + quote(d / "mb") + " " + quote(d / "s3") + " " +
                            quote(d / "full") + " " + quote(d / "s2") + " " + quote(d / "s1"),
                        d);
  ASSERT_EQ(b.status, 0) << b.err;
  const auto c = run_wb("merge " + quote(d / "mc") + " " + quote(d / "full") + " " +
                            quote(d / "s3") + " " + quote(d / "s2") + " " + quote(d / "s1"),
                        d);
  ASSERT_EQ(c.status, 0) << c.err;
  const json ma = load(d / "ma"), mb = load(d / "mb"), mc = load(d / "mc");
  EXPECT_EQ(whirlbench::harness::comparable(ma).dump(),
            whirlbench::harness::comparable(full).dump());
  EXPECT_EQ(ma.at("run").at("quick"), true);
  // With the duplicates of "full", the chosen copy of each case is the same whatever the order
  // (wall times included).
  EXPECT_EQ(mb.at("cases").dump(), mc.at("cases").dump());
  EXPECT_EQ(whirlbench::harness::comparable(mb).dump(),
            whirlbench::harness::comparable(full).dump());

  // A conflicting duplicate: the same case with another result.
  json s1 = load(d / "s1");
  ASSERT_FALSE(s1.at("cases").empty());
  const std::string victim = s1.at("cases")[0].at("id");
  s1["cases"][0]["errors"]["primary"] = 0.123;
  fs::create_directories(d / "s1x");
  std::ofstream(d / "s1x" / "results.json") << s1.dump(1);
  const auto x =
      run_wb("merge " + quote(d / "mx") + " " + quote(d / "full") + " " + quote(d / "s1x"), d);
  EXPECT_EQ(x.status, 2) << x.err;
  EXPECT_NE(x.err.find("case " + victim), std::string::npos) << x.err;
  EXPECT_FALSE(fs::exists(d / "mx"));

  // Another suite: --quick and default results are not one plan.
  ASSERT_EQ(run_wb("run restitution --engines reference --no-report --set restitution.eta=0.1 "
                   "--set restitution.phases=2 --out " +
                       quote(d / "slow"),
                   d)
                .status,
            0);
  const auto q = run_wb(
      "merge --partial " + quote(d / "mq") + " " + quote(d / "s1") + " " + quote(d / "slow"), d);
  EXPECT_EQ(q.status, 2) << q.err;
  EXPECT_NE(q.err.find("--quick"), std::string::npos) << q.err;

  // A broken record in a shard names the shard and the case.
  json s2 = load(d / "s2");
  s2["cases"][0].erase("status");
  fs::create_directories(d / "s2x");
  std::ofstream(d / "s2x" / "results.json") << s2.dump(1);
  const auto br = run_wb("merge --partial " + quote(d / "mbr") + " " + quote(d / "s2x"), d);
  EXPECT_EQ(br.status, 2) << br.err;
  EXPECT_NE(br.err.find("key 'status' missing"), std::string::npos) << br.err;
  EXPECT_NE(br.err.find((d / "s2x").string()), std::string::npos) << br.err;
}
