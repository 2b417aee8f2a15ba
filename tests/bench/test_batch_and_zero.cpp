// Purpose: a --batch line that fails in any way (here a number JSON cannot hold, 1e400) becomes an
// error record with its line number and the batch goes on (exit 2 at the end); -0 is read as 0
// wherever a number comes in (option, batch line, grid, scene file, --set), so the restitution
// command's contact duration is +pi, never -pi.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cli_support.hpp"

using namespace wbtest;

namespace {
std::vector<json> json_lines(const std::string& text) {
  std::vector<json> v;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) v.push_back(json::parse(l));
  return v;
}
}  // namespace

TEST(Batch, ABadLineIsAnErrorRecordAndTheBatchGoesOn) {
  const auto d = fresh_dir("batch_bad");
  std::ofstream(d / "in.jsonl") << "{\"eta\":0.1}\n{\"eta\":1e400}\n{\"eta\":0.2}\n";
  const auto r = run_wb("reference restitution --batch < " + quote(d / "in.jsonl"), d);
  EXPECT_EQ(r.status, 2) << r.err;
  const auto rows = json_lines(r.out);
  ASSERT_EQ(rows.size(), 3u) << r.out;
  EXPECT_EQ(rows[1].at("line"), 2);
  EXPECT_NE(rows[1].at("error").get<std::string>().find("1e400"), std::string::npos) << rows[1];
  EXPECT_TRUE(rows[0].contains("restitution"));
  EXPECT_TRUE(rows[2].contains("restitution"));
  EXPECT_NE(r.err.find("1 of 3 line(s) refused (first: line 2"), std::string::npos) << r.err;
}

TEST(NegativeZero, IsZeroEverywhere) {
  const auto d = fresh_dir("negative_zero");
  const double pi = std::acos(-1.0);
  auto duration = [](const json& j) { return j.at("contact_duration").get<double>(); };
  const auto opt = run_wb("reference restitution --eta -0", d);
  ASSERT_EQ(opt.status, 0) << opt.err;
  EXPECT_DOUBLE_EQ(duration(json::parse(opt.out)), pi);
  EXPECT_FALSE(std::signbit(json::parse(opt.out).at("input").at("eta").get<double>()));

  std::ofstream(d / "in.jsonl") << "{\"eta\":-0.0}\n";
  const auto b = run_wb("reference restitution --batch < " + quote(d / "in.jsonl"), d);
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_DOUBLE_EQ(duration(json_lines(b.out).at(0)), pi);

  const auto g = run_wb("reference restitution --grid eta=-0,0", d);
  ASSERT_EQ(g.status, 0) << g.err;
  for (const auto& row : json_lines(g.out)) EXPECT_DOUBLE_EQ(duration(row), pi) << row;

  std::ofstream(d / "scene.toml")
      << "mass = 1.0\ndisk_radius = 0.5\nbore_radius = 0.6\ncontact_stiffness = 1e6\n"
         "contact_damping = -0.0\nfriction = 0.2\nspin = -4.0\nbending_frequency = 10.0\n"
         "bending_damping = 0.1\n";
  const auto s = run_wb("reference restitution --scene " + quote(d / "scene.toml"), d);
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_DOUBLE_EQ(duration(json::parse(s.out)), pi);

  const auto run =
      run_wb(small_restitution_run("-0.0") + " --no-report --out " + quote(d / "o"), d);
  ASSERT_EQ(run.status, 0) << run.err;
  const json doc = load(d / "o");
  ASSERT_FALSE(doc.at("cases").empty());
  EXPECT_FALSE(
      std::signbit(doc.at("cases")[0].at("case").at("scene").at("contact_damping").get<double>()));
}
