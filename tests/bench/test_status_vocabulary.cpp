// The one status vocabulary (harness CaseStatus) and the numerical health vocabulary of a record
// (harness record_health_issues): both C++ enums with to_string/parse, both listed in
// bench/harness/results.schema.json so that the schema checker and the record reader refuse
// anything else, and results written with the version 2 words read with them mapped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "harness/experiment.hpp"
#include "harness/json_schema.hpp"
#include "harness/results.hpp"
#include "harness/runner.hpp"
#include "harness/scenarios.hpp"
#include "harness/summary.hpp"
#include "whirlbench/core/errors.hpp"

namespace fs = std::filesystem;
using whirlbench::InvalidParameter;
using whirlbench::harness::CaseResult;
using whirlbench::harness::CaseStatus;
using whirlbench::harness::json;
namespace h = whirlbench::harness;
namespace eng = whirlbench::engines;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json schema() {
  return json::parse(slurp(fs::path(WHIRLBENCH_SOURCE_DIR) / "bench/harness/results.schema.json"));
}

const json& case_schema() {
  static const json s = schema().at("properties").at("cases").at("items");
  return s;
}

// A valid record of the current vocabulary, from the fuzz corpus (a restitution case of the
// reference engine whose worker died twice: status error).
json error_record() {
  return json::parse(slurp(fs::path(WHIRLBENCH_SOURCE_DIR) /
                           "tests/fuzz/corpus/case_record/valid-status-error.json"));
}

// A finalised result whose run's health is `issue` (with `reason`); `not_observed` as the
// measurement left it ("" when it observed what it looked for).
CaseResult finalised(eng::HealthIssue issue, const std::string& reason,
                     const std::string& not_observed = "") {
  CaseResult r;
  eng::Health health;
  health.issue = issue;
  health.reason = reason;
  r.health = h::health_json(health);
  r.not_observed = not_observed;
  r.finalise();
  return r;
}

std::vector<std::string> schema_errors(const json& record) {
  return h::validate_against_schema(record, case_schema());
}

}  // namespace

TEST(StatusVocabulary, EveryStatusRoundTripsAndNothingElseParses) {
  std::set<std::string> words;
  for (CaseStatus s : h::case_statuses()) {
    EXPECT_EQ(h::parse_case_status(h::to_string(s)), s);
    words.insert(h::to_string(s));
  }
  EXPECT_EQ(words, (std::set<std::string>{"passed", "failed", "unhealthy", "skipped", "error"}));
  for (const char* bad : {"", "Passed", "ok", "worker_died", "unhealthy "}) {
    try {
      h::parse_case_status(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InvalidParameter& e) {
      EXPECT_NE(std::string(e.what()).find("status"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("passed, failed, unhealthy, skipped, error"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(StatusVocabulary, TheSchemaListsExactlyTheCppEnums) {
  const json& props = case_schema().at("properties");
  std::vector<std::string> statuses, issues;
  for (CaseStatus s : h::case_statuses()) statuses.push_back(h::to_string(s));
  for (eng::HealthIssue i : h::record_health_issues()) issues.push_back(eng::to_string(i));
  EXPECT_EQ(props.at("status").at("enum").get<std::vector<std::string>>(), statuses);
  EXPECT_EQ(
      props.at("health").at("properties").at("issue").at("enum").get<std::vector<std::string>>(),
      issues);
  const json counts =
      schema().at("properties").at("experiments").at("items").at("properties").at("counts");
  EXPECT_EQ(counts.at("required").get<std::vector<std::string>>(), statuses);
}

TEST(StatusVocabulary, HealthIssuesAreNumericalFailuresOnly) {
  for (eng::HealthIssue i : h::record_health_issues())
    EXPECT_EQ(h::parse_health_issue(eng::to_string(i)), i);
  // The engine throwing is a fault of its code (status error), not a numerical failure; the
  // harness's own faults and a missing impact are no health issues either.
  for (const std::string& bad :
       {eng::to_string(eng::HealthIssue::engine_failure), std::string("exception"),
        std::string("worker_died"), std::string("no_impact")}) {
    EXPECT_THROW(h::parse_health_issue(bad), InvalidParameter) << bad;
    json rec = error_record();
    rec["health"]["issue"] = bad;
    EXPECT_FALSE(schema_errors(rec).empty()) << bad;
    EXPECT_NE(h::record_problem(rec).find("health.issue"), std::string::npos)
        << bad << ": " << h::record_problem(rec);
  }
  const json rec = error_record();
  EXPECT_TRUE(schema_errors(rec).empty()) << schema_errors(rec).front();
  EXPECT_EQ(h::record_problem(rec), "");
}

TEST(StatusVocabulary, FinaliseOrdersHealthBeforeAMissingMeasurement) {
  const CaseResult r = finalised(eng::HealthIssue::none, "", "no first impact observed");
  EXPECT_EQ(r.status, CaseStatus::failed);
  EXPECT_EQ(r.reason, "not observed: no first impact observed");
  // A numerical failure is the verdict even when the impact was missed too.
  const CaseResult u = finalised(eng::HealthIssue::not_finite, "NaN", "no first impact observed");
  EXPECT_EQ(u.status, CaseStatus::unhealthy);
  EXPECT_EQ(u.reason, "NaN");
  // An error stays an error.
  CaseResult e;
  e.status = CaseStatus::error;
  e.finalise();
  EXPECT_EQ(e.status, CaseStatus::error);
  EXPECT_EQ(e.to_json().at("status"), "error");
}

TEST(StatusVocabulary, Version2RecordsAreMapped) {
  // Each of version 2's non-numerical health words, as its writers wrote it (status unhealthy, or
  // error for a worker that died twice).
  for (const std::string old : {"exception", "worker_died", "engine_failure"}) {
    json rec = error_record();
    rec["status"] = "unhealthy";
    rec["reason"] = "";
    rec["health"] = json{{"issue", old}, {"reason", "engine threw: boom"}, {"time_s", nullptr}};
    ASSERT_FALSE(h::record_problem(rec).empty());
    EXPECT_TRUE(h::upgrade_record_vocabulary(rec)) << old;
    EXPECT_EQ(rec.at("status"), "error") << old;
    EXPECT_EQ(rec.at("reason"), "engine threw: boom") << old;
    EXPECT_EQ(rec.at("health"), h::not_checked_health_json()) << old;
    EXPECT_EQ(h::record_problem(rec), "") << old;
  }
  // A run stopped at --case-timeout stays unhealthy, its health not checked.
  json slow = error_record();
  slow["status"] = "unhealthy";
  slow["reason"] =
      "the worker process was stopped after --case-timeout 0.001 s while running the case";
  slow["health"] = json{{"issue", "worker_died"}, {"reason", slow["reason"]}, {"time_s", nullptr}};
  EXPECT_TRUE(h::upgrade_record_vocabulary(slow));
  EXPECT_EQ(slow.at("status"), "unhealthy");
  EXPECT_EQ(slow.at("health"), h::not_checked_health_json());
  EXPECT_EQ(h::record_problem(slow), "");
  json rec = error_record();
  rec["status"] = "unhealthy";
  rec["health"] = json{{"issue", "no_impact"},
                       {"reason", "an impact did not begin and end within the run"},
                       {"time_s", nullptr}};
  EXPECT_TRUE(h::upgrade_record_vocabulary(rec));
  EXPECT_EQ(rec.at("status"), "failed");
  EXPECT_EQ(rec.at("reason"), "not observed: an impact did not begin and end within the run");
  EXPECT_EQ(rec.at("health").at("issue"), "none");
  EXPECT_EQ(h::record_problem(rec), "");
  // A record of the current vocabulary is left alone.
  json now = error_record();
  const json before = now;
  EXPECT_FALSE(h::upgrade_record_vocabulary(now));
  EXPECT_EQ(now, before);
}

TEST(StatusVocabulary, Version2DocumentsAreReadMappedAndOthersRefused) {
  const fs::path dir = fs::path(::testing::TempDir()) / "whirlbench_status_vocabulary";
  fs::remove_all(dir);
  fs::create_directories(dir);
  json rec = error_record();
  rec["status"] = "unhealthy";
  rec["health"] =
      json{{"issue", "no_impact"}, {"reason", "no first impact observed"}, {"time_s", nullptr}};
  const json v2 = {
      {"schema", h::kSchemaName},
      {"schema_version", 2},
      {"experiments",
       json::array(
           {{{"name", "restitution"},
             {"counts", {{"passed", 0}, {"failed", 0}, {"unhealthy", 1}, {"skipped", 0}}}}})},
      {"cases", json::array({rec})}};
  std::ofstream(dir / "results.json") << v2.dump();
  const json doc = h::load_document(dir);
  EXPECT_EQ(doc.at("schema_version"), h::kSchemaVersion);
  EXPECT_EQ(doc.at("cases")[0].at("status"), "failed");
  EXPECT_EQ(doc.at("experiments")[0].at("counts"),
            (json{{"passed", 0}, {"failed", 1}, {"unhealthy", 0}, {"skipped", 0}, {"error", 0}}));
  json v1 = v2;
  v1["schema_version"] = 1;
  std::ofstream(dir / "results.json") << v1.dump();
  try {
    h::load_document(dir);
    ADD_FAILURE() << "a version 1 document was read";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("schema_version"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(StatusVocabulary, ErrorsAreListedApartFromUnhealthyRunsAndExitFour) {
  json err = error_record();
  json sick = error_record();
  sick["status"] = "unhealthy";
  sick["reason"] = "gain";
  sick["health"] = json{{"issue", "energy_gain"}, {"reason", "gain"}, {"time_s", 0.01}};
  const json doc = {{"experiments", json::array()}, {"cases", json::array({err, sick})}};
  const json s = h::settings_summary(doc);
  ASSERT_EQ(s.at("error").size(), 1u);
  ASSERT_EQ(s.at("unhealthy").size(), 1u);
  EXPECT_EQ(s.at("unhealthy")[0].at("reason"), "gain");
  EXPECT_EQ(h::exit_status(json::array({err}), whirlbench::cli::FailOn{}), 4);
  EXPECT_EQ(h::exit_status(json::array({sick}), whirlbench::cli::FailOn{}), 0);
}

// A case's step is resolved where the case is made (make_settings: h_over_T * T); a record or a
// worker's request with an unresolved step (0, the engines' "T/50" default) is refused, naming
// the parameter, instead of being resolved again further down.
TEST(ResolvedTimeStep, ARecordWithAnUnresolvedStepIsRefused) {
  json rec = error_record();
  ASSERT_EQ(h::record_problem(rec), "");
  for (double bad : {0.0, -1.0e-4}) {
    rec["case"]["settings"]["time_step"] = bad;
    const std::string p = h::record_problem(rec);
    EXPECT_NE(p.find("case.settings.time_step"), std::string::npos) << bad << ": " << p;
    EXPECT_THROW(h::Case::from_json(rec.at("case")), InvalidParameter) << bad;
  }
}

// An engine that throws (directly, or inside run_engine, which records the observer's
// engine_failure) is a fault of its code: status error, never unhealthy; UnsupportedFeature stays
// skipped.
TEST(StatusVocabulary, GuardedTurnsThrowsIntoErrors) {
  const CaseResult thrown = h::guarded([]() -> CaseResult { throw std::runtime_error("boom"); });
  EXPECT_EQ(thrown.status, CaseStatus::error);
  EXPECT_NE(thrown.reason.find("boom"), std::string::npos) << thrown.reason;
  EXPECT_EQ(thrown.health, h::not_checked_health_json());
  const CaseResult inside = h::guarded(
      [] { return finalised(eng::HealthIssue::engine_failure, "engine threw: solver exploded"); });
  EXPECT_EQ(inside.status, CaseStatus::error);
  EXPECT_EQ(inside.reason, "engine threw: solver exploded");
  EXPECT_EQ(h::parse_health_issue(inside.health.at("issue").get<std::string>()),
            eng::HealthIssue::none);
  const CaseResult sick = h::guarded([] { return finalised(eng::HealthIssue::not_finite, "NaN"); });
  EXPECT_EQ(sick.status, CaseStatus::unhealthy);
  const CaseResult unsupported =
      h::guarded([]() -> CaseResult { throw eng::UnsupportedFeature("no faceted bore"); });
  EXPECT_EQ(unsupported.status, CaseStatus::skipped);
}

// --resume reads a case record of the version 2 vocabulary mapped (a missed impact: failed, kept)
// instead of refusing it; a mapped error (a worker that died) is run again.
TEST(StatusVocabulary, ResumeReadsVersion2RecordsMapped) {
  const fs::path dir = fs::path(::testing::TempDir()) / "whirlbench_status_resume";
  fs::remove_all(dir);
  const std::string run =
      std::string("WHIRLBENCH_ENGINE_PATH= '") + WHIRLBENCH_EXE +
      "' run restitution --engines reference --quick --set restitution.eta=0.1,0.4 "
      "--set restitution.h_over_T=0.05 --no-report --quiet --out '" +
      dir.string() + "'";
  ASSERT_EQ(std::system((run + " 2> /dev/null").c_str()), 0);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "cases")) files.push_back(e.path());
  ASSERT_GE(files.size(), 2u);
  std::sort(files.begin(), files.end());
  json missed = json::parse(slurp(files[0]));
  missed["status"] = "unhealthy";
  missed["health"] = json{{"issue", "no_impact"},
                          {"reason", "an impact did not begin and end within the run"},
                          {"time_s", nullptr}};
  std::ofstream(files[0]) << missed.dump(1);
  json died = json::parse(slurp(files[1]));
  died["status"] = "unhealthy";
  died["health"] = json{{"issue", "worker_died"}, {"reason", "killed"}, {"time_s", nullptr}};
  std::ofstream(files[1]) << died.dump(1);
  const fs::path log = dir.string() + ".log";
  ASSERT_EQ(std::system((run + " --resume 2> '" + log.string() + "'").c_str()), 0);
  const json doc = json::parse(slurp(dir / "results.json"));
  EXPECT_EQ(doc.at("run").at("cases_resumed"), files.size() - 1) << slurp(log);
  EXPECT_EQ(doc.at("run").at("invalid_records_rerun"), 0) << slurp(log);
  for (const auto& c : doc.at("cases")) {
    if (c.at("id") == missed.at("id")) {
      EXPECT_EQ(c.at("status"), "failed");
      EXPECT_EQ(c.at("reason"), "not observed: an impact did not begin and end within the run");
    } else {
      EXPECT_EQ(c.at("status"), "passed") << c.at("reason");  // the died one, run again
    }
  }
  EXPECT_NE(slurp(log).find("status error"), std::string::npos) << slurp(log);
  fs::remove_all(dir);
}
