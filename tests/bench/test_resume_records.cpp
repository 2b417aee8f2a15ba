// Purpose: --resume checks every case record before trusting it. A record with a field deleted or
// of the wrong type, not JSON at all, or whose case does not hash to its id is named on stderr and
// its case run again; the resumed run then completes with the same results as a fresh one.
// Also record_problem as a library function on hand-broken records.
#include <gtest/gtest.h>

#include "cli_support.hpp"
#include "harness/runner.hpp"

using namespace wbtest;

namespace {
const std::string kRun = small_restitution_run("0.1,0.4") + " --no-report";
}

TEST(ResumeRecords, InvalidRecordsAreNamedAndRunAgain) {
  const auto d = fresh_dir("resume_records");
  const auto out = d / "o";
  ASSERT_EQ(run_wb(kRun + " --out " + quote(out), d).status, 0);
  const json first = load(out);
  const auto& cases = first.at("cases");
  ASSERT_GE(cases.size(), 4u);
  auto file = [&](std::size_t k) {
    return out / "cases" / (cases[k].at("id").get<std::string>() + ".json");
  };
  // Four ways to break a record.
  json a = json::parse(slurp(file(0)));
  a.erase("status");
  std::ofstream(file(0)) << a.dump();
  json b = json::parse(slurp(file(1)));
  b["errors"] = nullptr;
  std::ofstream(file(1)) << b.dump();
  std::ofstream(file(2)) << "{\"id\": ";
  json c = json::parse(slurp(file(3)));
  c["case"]["scene"]["contact_damping"] = 0.3;  // no longer the case its id names
  std::ofstream(file(3)) << c.dump();

  for (int pass = 0; pass < 2; ++pass) {
    const auto r = run_wb(kRun + " --resume --out " + quote(out), d);
    ASSERT_EQ(r.status, 0) << r.err;
    if (pass == 0) {
      for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_NE(r.err.find(file(k).string() + " is not a valid case record"), std::string::npos)
            << k << "\n"
            << r.err;
      }
      EXPECT_NE(r.err.find("key 'status' missing"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("'errors' is null, not an object"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("is not the hash of its case"), std::string::npos) << r.err;
    } else {
      // The records were rewritten: a second resume trusts them all.
      EXPECT_EQ(r.err.find("not a valid case record"), std::string::npos) << r.err;
    }
    const json again = load(out);
    EXPECT_EQ(again.at("run").at("cases_resumed"), pass == 0 ? cases.size() - 4 : cases.size());
    EXPECT_EQ(whirlbench::harness::comparable(again).dump(),
              whirlbench::harness::comparable(first).dump());
  }
}

TEST(ResumeRecords, RecordProblemNamesTheFault) {
  const auto d = fresh_dir("record_problem");
  ASSERT_EQ(run_wb(kRun + " --out " + quote(d / "o"), d).status, 0);
  const json rec = load(d / "o").at("cases").at(0);
  using whirlbench::harness::record_problem;
  EXPECT_EQ(record_problem(rec), "");
  auto broken = [&](auto edit) {
    json r = rec;
    edit(r);
    return record_problem(r);
  };
  EXPECT_EQ(broken([](json& r) { r.erase("status"); }), "key 'status' missing");
  EXPECT_NE(broken([](json& r) { r["status"] = "great"; }).find("'status' is 'great'"),
            std::string::npos);
  EXPECT_NE(broken([](json& r) { r["checks"] = 3; }).find("'checks' is number"), std::string::npos);
  EXPECT_NE(broken([](json& r) { r["health"].erase("issue"); }).find("health: key 'issue'"),
            std::string::npos);
  EXPECT_NE(broken([](json& r) { r["case"].erase("scene"); }).find("case:"), std::string::npos);
  EXPECT_NE(broken([](json& r) { r["id"] = "0000000000000000"; }).find("not the hash"),
            std::string::npos);
  EXPECT_NE(record_problem(json::array()), "");
  EXPECT_NE(record_problem(json("x")), "");
}
