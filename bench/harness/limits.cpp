#include "harness/limits.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <new>

#include "whirlbench/core/errors.hpp"

namespace whirlbench::harness {

const char* const kLimitsHelp =
    "Limits (checked before any case runs; beyond them: exit 2 naming the parameter): an array "
    "parameter holds at most 64 values; a plan at most 100000 cases (the extended suite plans "
    "36773); phases [1, 100]; iterations, reference_iterations [1, 60]; tau_max, tau_cap, hold, "
    "tau_after, precession_tau (0, 1e4] (1/omegaB); timing_simulated_s (0, 100] s; h_over_T "
    "[1e-4, 1]; orbit_sample_tau, sample_tau at least tau_max / 1e4 (1e4 samples a case); "
    "[scene] solver_iterations [1, 1e5], facets [16, 65536], kappa [1, 1e8], also in sweeps.";

namespace {

struct Bound {
  double lo, hi;
  bool lo_closed, integer;
  const char* why;
};

// Per-case sizes, by parameter name (the same name means the same thing in every experiment).
// Each upper bound is about 100 times the default suite's value (the work of a case grows in
// proportion), except the bisection steps (60 halvings take a bracket to double precision).
const std::map<std::string, Bound>& bounds() {
  static const std::map<std::string, Bound> b = {
      {"phases", {1, 100, true, true, "contact-onset phases per case; default 8"}},
      {"iterations", {1, 60, true, true, "bisection steps; 60 reach double precision"}},
      {"reference_iterations", {1, 60, true, true, "bisection steps; 60 reach double precision"}},
      {"tau_max", {0, 1.0e4, false, false, "scaled duration of one run; default at most 150"}},
      {"tau_cap", {0, 1.0e4, false, false, "scaled duration of one trial; default 200"}},
      {"hold", {0, 1.0e4, false, false, "scaled duration; default 20"}},
      {"tau_after", {0, 1.0e4, false, false, "scaled duration; default 2"}},
      {"precession_tau", {0, 1.0e4, false, false, "scaled duration; default 1"}},
      {"timing_simulated_s", {0, 100, false, false, "simulated seconds timed; default 0.2"}},
      {"h_over_T", {1.0e-4, 1, true, false, "time step / contact time T; 1e-4: 1e4 steps per T"}},
  };
  return b;
}

std::string range_text(const Bound& b) {
  return std::string(b.lo_closed ? "[" : "(") + fmt_g(b.lo, 8) + ", " + fmt_g(b.hi, 8) + "]" +
         (b.integer ? ", an integer" : "") + " (" + b.why + ")";
}

void check_value(const std::string& where, const json& shown, const json& v, const Bound& b) {
  const double x = v.is_number() ? v.get<double>() : kNaN;
  const bool ok =
      (b.lo_closed ? x >= b.lo : x > b.lo) && x <= b.hi && (!b.integer || std::floor(x) == x);
  if (!ok) throw InvalidParameter(where, shown.dump(), range_text(b));
}

}  // namespace

void check_scene_setting(const std::string& key, const json& v, const std::string& where) {
  // At least one solver iteration, at most 1e5 (work); a faceted bore of 16 to 65536 facets (16
  // facets already put the polygon's radial error R (1 - cos(pi/n)) = 11.5 mm at 11.5 % of the
  // documented 0.1 m gap; 65536 bounds the mesh); kappa in [1, 1e8] (at 1e8 a contact lasts
  // T = 31 us, so a step of T/50 costs about 1.6e6 steps per simulated second).
  auto integer_in = [&](double lo, double hi, const std::string& why) {
    const double x = v.is_number() ? v.get<double>() : kNaN;
    if (!(x >= lo && x <= hi) || std::floor(x) != x) {
      throw InvalidParameter(
          where, v.dump(),
          "an integer in [" + fmt_g(lo, 8) + ", " + fmt_g(hi, 8) + "] (" + why + ")");
    }
  };
  if (key == "solver_iterations") {
    integer_in(1, 1.0e5, "constraint-solver iterations");
  } else if (key == "facets") {
    integer_in(16, 65536, "a faceted bore: 16 facets give 11.5 % of the gap as radial error");
  } else if (key == "kappa") {
    const double k = v.is_number() ? v.get<double>() : kNaN;
    if (!(k >= 1.0 && k <= 1.0e8)) {
      throw InvalidParameter(where, v.dump(),
                             "[1, 1e8] (K / (M omegaB^2); at 1e8 a contact lasts 31 us)");
    }
  }
}

void check_parameter_limits(const std::string& experiment, const json& params) {
  for (const auto& [key, value] : params.items()) {
    const std::string where = experiment + "." + key;
    if (value.is_array() && value.size() > kMaxArrayValues) {
      throw InvalidParameter(where, std::to_string(value.size()) + " values",
                             "at most " + std::to_string(kMaxArrayValues) +
                                 " values (a grid is the product of its arrays)");
    }
    const auto b = bounds().find(key);
    if (b != bounds().end()) {
      if (value.is_array()) {
        for (const auto& e : value) check_value(where, e, e, b->second);
      } else {
        check_value(where, value, value, b->second);
      }
    }
    // Scene sweeps: every value within the [scene] bound.
    if ((key == "kappa" || key == "solver_iterations" || key == "facets") && value.is_array()) {
      for (const auto& e : value) check_scene_setting(key, e, where);
    }
  }
  // Sampling intervals: at most kMaxSamplesPerCase samples over the longest run.
  for (const char* key : {"orbit_sample_tau", "sample_tau"}) {
    if (!params.contains(key) || !params.contains("tau_max")) continue;
    const json& v = params.at(key);
    const double dt = v.is_number() ? v.get<double>() : kNaN;
    const double tau_max = params.at("tau_max").get<double>();
    const double lo = tau_max / kMaxSamplesPerCase;
    if (!(dt >= lo && dt <= tau_max)) {
      throw InvalidParameter(experiment + "." + key, v.dump(),
                             "[" + fmt_g(lo, 8) + ", " + fmt_g(tau_max, 8) +
                                 "] (1/omegaB: at most 1e4 samples over " + experiment +
                                 ".tau_max = " + fmt_g(tau_max, 8) + ")");
    }
  }
}

void check_case_count(std::size_t cases) {
  if (cases > kMaxPlannedCases) {
    throw InvalidParameter("plan", std::to_string(cases) + " cases",
                           "at most " + std::to_string(kMaxPlannedCases) +
                               " cases (fewer experiments, engines or grid values)");
  }
}

double case_count_bound(const json& params, std::size_t engines) {
  double bound = static_cast<double>(engines);
  for (const auto& [key, value] : params.items()) {
    if (value.is_array() && !value.empty()) bound *= static_cast<double>(value.size());
  }
  return bound;
}

void with_planning_memory_limit(const std::function<void()>& plan) {
  rlimit old{};
  if (::getrlimit(RLIMIT_AS, &old) != 0) return plan();
  // The current address space (bytes): the first field of /proc/self/statm, in pages.
  std::ifstream statm("/proc/self/statm");
  unsigned long long pages = 0;
  statm >> pages;
  const auto size = pages * static_cast<unsigned long long>(::sysconf(_SC_PAGESIZE));
  rlimit limited = old;
  limited.rlim_cur = static_cast<rlim_t>(size + kPlanningMemory);
  if (old.rlim_cur != RLIM_INFINITY && old.rlim_cur < limited.rlim_cur) return plan();
  if (pages == 0 || ::setrlimit(RLIMIT_AS, &limited) != 0) return plan();
  try {
    plan();
  } catch (...) {
    ::setrlimit(RLIMIT_AS, &old);
    throw;
  }
  ::setrlimit(RLIMIT_AS, &old);
}

}  // namespace whirlbench::harness
