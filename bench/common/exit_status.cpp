#include <string>
#include <vector>

#include "common/commands.hpp"
#include "whirlbench/core/errors.hpp"

namespace whirlbench::cli {

FailOn parse_fail_on(const std::vector<std::string>& values) {
  FailOn f;
  for (const auto& all : values) {
    std::size_t start = 0;
    while (true) {
      const auto comma = all.find(',', start);
      const std::string v =
          all.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (v == "failed") {
        f.failed = true;
      } else if (v == "unhealthy") {
        f.unhealthy = true;
      } else if (v == "none") {
      } else {
        throw InvalidParameter("--fail-on", "'" + v + "'", "failed | unhealthy | none");
      }
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return f;
}

int findings_exit_status(bool any_failed, bool any_unhealthy, bool any_error, FailOn fail_on) {
  if (any_error) return kExitInternal;
  // --fail-on failed is the stricter level: an unhealthy run is worse than a failed tolerance.
  if (any_unhealthy && (fail_on.unhealthy || fail_on.failed)) return kExitUnhealthy;
  if (any_failed && fail_on.failed) return kExitFailed;
  return kExitOk;
}

void refuse_empty_values(const CLI::App& app) {
  for (const CLI::Option* opt : app.get_options()) {
    if (opt->count() == 0 || opt->get_expected_min() == 0) continue;  // absent, or a flag
    for (const auto& v : opt->results()) {
      if (v.find_first_not_of(" \t") == std::string::npos) {
        throw InvalidParameter(opt->get_name(), "'" + v + "'", "a non-empty value");
      }
    }
  }
}

}  // namespace whirlbench::cli
