// Fuzz target: the case-record reader of `run --resume` (DIR/cases/<id>.json) and of `merge`,
// `compare` and `report` (results.json's "cases"): the text parsed as JSON, then checked by
// harness::record_problem, which names what is wrong and is documented never to throw. A record it
// accepts must then be usable by what resume and merge do with it without any exception: its case
// (Case::from_json, the id), its exit status, its engine, setting and yardstick labels and the
// summary's setting. Text that is not JSON (or holds a number no double holds) is documented to
// throw InvalidParameter from harness::parse_json_text, merge's reader of results.json.
#include <cstdlib>
#include <string>

#include "fuzz_target.hpp"
#include "harness/experiment.hpp"
#include "harness/runner.hpp"
#include "harness/scenarios.hpp"
#include "harness/summary.hpp"
#include "whirlbench/core/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace whirlbench::harness;
  json rec;
  try {
    rec = parse_json_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
  } catch (const whirlbench::InvalidParameter&) {
    return 0;
  }
  const std::string problem = record_problem(rec);
  if (!problem.empty()) return 0;
  const Case c = Case::from_json(rec.at("case"));
  if (c.id() != rec.at("id").get<std::string>()) std::abort();
  (void)exit_status(json::array({rec}), whirlbench::cli::FailOn{true, true});
  (void)engine_label(rec);
  (void)setting_label(rec);
  (void)record_yardstick(rec);
  (void)case_setting(rec);
  return 0;
}
