// The machinery shared by the `whirlbench reference <what>` commands: typed options, --scene,
// the batch forms (--grid, --batch), validation before any output, JSON or table output.
//
// Where a parameter's value comes from, highest precedence first:
//   1. the point: a --grid axis, or a key of the --batch line;
//   2. the command-line option (--mu 0.3);
//   3. the --scene file (SI), through the scaled group derived from it (mu <- friction,
//      omega_bar <- r |omega| / ((R - r) omegaB), ...);
//   4. the option's documented default, if it has one; otherwise the option is required.
// The output's "input" object echoes every value used and "input_source" says where each came from.
//
// Batch forms (one process, many points; output JSON lines, one object per point, "input" echoed):
//   --grid KEY=LO:HI:N   N evenly spaced values from LO to HI inclusive (N = 1 gives LO);
//   --grid KEY=A,B,C     a list of values.
//     Repeated --grid options form the cartesian product, the first one varying slowest. KEY is
//     an option name without dashes ("omega-bar" and "omega_bar" both work). Every point is
//     checked before anything is printed: a bad grid exits 2 with nothing on stdout.
//   --batch              JSON lines on stdin, each an object of option values ({"u": 0.5, "v": 0}
//     for numbers, true/false for flags, strings for choices); blank lines are skipped. Each line
//     gives one output line, in order, with "line" (1-based). A bad line (not JSON, unknown key,
//     value out of range, a computation refused by the library) gives {"line": n, "error": "...",
//     "parameter": ..., "value": ..., "valid_range": ...} and the run goes on; the exit status is
//     then 2, with a one-line summary on stderr.
//   In the grid form a computation the library refuses gives such an error line too (exit 2).
// `--format table` prints a table instead (one row per point in the batch forms).
#pragma once

#include <functional>
#include <istream>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/commands.hpp"
#include "common/json_output.hpp"
#include "whirlbench/core/flight_law.hpp"
#include "whirlbench/core/precession.hpp"
#include "whirlbench/core/scene.hpp"

namespace whirlbench::cli::reference {

enum class Kind { real, integer, flag, text };

// Bounds of the batch forms. Points: 1e6 output lines of at most about 1 kB (the longest, a
// `sequence` line with its first impacts, is about 1 kB) stay under about 1 GB. --batch input:
// lines of at most 64 KiB (an object of option values is under 1 kB), 64 MiB in all (read whole
// before any line is computed, so that a bound is met before any output).
inline constexpr long long kMaxPoints = 1000000;
inline constexpr std::size_t kMaxBatchLineBytes = 65536;
inline constexpr std::size_t kMaxBatchInputBytes = 64u << 20;

// An interval of allowed values; the value must also be finite. An infinite end is open.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = true, hi_closed = true;
  bool contains(double x) const;
  std::string text() const;
};
Range any_finite();
Range at_least(double lo);   // [lo, inf)
Range above(double lo);      // (lo, inf)
Range unit_interval_open();  // [0, 1)

struct Param {
  std::string option;  // command-line name without the dashes, e.g. "omega-bar"
  Kind kind = Kind::real;
  std::string help;
  Range range = any_finite();
  std::optional<Json> default_value;  // none: required unless the command's check says otherwise
  bool required = true;               // false: may be absent (the check decides)
  std::vector<std::string> choices;   // Kind::text: the allowed values (empty: any text)
  std::function<double(const Scene&)> from_scene;  // the value a scene file supplies, if any
  std::string scene_field;                         // which scene field(s) it comes from (help)
  bool output_file = false;  // a file the command writes: never a --grid axis nor common to --batch

  std::string key() const;  // the JSON name: option with '-' -> '_'
};

// The values of one point, resolved and validated.
class Point {
 public:
  bool has(const std::string& key) const { return values_.contains(key); }
  double real(const std::string& key) const;
  long long integer(const std::string& key) const;
  bool flag(const std::string& key) const;
  std::string text(const std::string& key) const;
  const Json& values() const { return values_; }
  const Json& sources() const { return sources_; }
  const Scene* scene() const { return scene_; }

  void set(const std::string& key, Json value, const std::string& source);

 private:
  Json values_ = Json::object();
  Json sources_ = Json::object();
  const Scene* scene_ = nullptr;
  friend class PointResolver;
};

struct CommandSpec {
  std::string name;     // "impact"
  std::string summary;  // one line for --help
  std::vector<Param> params;
  // Rules between parameters (throws InvalidParameter or BadInput); may fill in derived values.
  std::function<void(Point&)> check{};
  // The result (no "input": the runner adds it). Throws InvalidParameter for refused input.
  std::function<Json(const Point&)> compute{};
  // The units of the result's numbers: the single form prints them last, as "units" (with any
  // the result adds under "units", such as those of a scene's values); the batch forms omit them.
  Json units = Json::object();
  // The batch forms' bounds, checked over every point before anything is printed: at most
  // max_points points (--grid points, --batch lines), and, if `work` is set, the sum of work(point)
  // over the points at most work_limit (work_name says what is summed).
  long long max_points = kMaxPoints;
  std::function<double(const Point&)> work{};
  double work_limit = 0.0;
  std::string work_name{};
};

// The --batch input: every line of `in` (without its newline), read whole. Throws
// InvalidParameter for more than kMaxBatchInputBytes in all, a line longer than
// kMaxBatchLineBytes, or more than max_lines lines (blank ones included).
std::vector<std::string> read_batch_input(std::istream& in, long long max_lines);

// Adds `reference <spec.name>` to the `reference` subcommand.
void add_command(CLI::App& reference, Action& action, CommandSpec spec);

// The commands (bench/reference/*.cpp), each `reference <name>`; commands.cpp registers them.
CommandSpec restitution_command();  // impact_commands.cpp
CommandSpec impact_command();
CommandSpec flight_command();
CommandSpec sequence_command();  // sequence_command.cpp
CommandSpec limit_command();     // precession_commands.cpp: precession-limit
CommandSpec rate_command();      // precession-rate
CommandSpec simulate_command();  // simulate_command.cpp

// JSON of a Section 4 evolution (shared by `sequence` and `precession-rate`): case, end,
// tau_end, phases.
Json precession_json(const PrecessionEvolution& evolution);

// Parameters by kind (no default: required).
Param real_option(std::string option, std::string help, Range range = any_finite());
Param integer_option(std::string option, std::string help, Range range, long long default_value);
Param flag_option(std::string option, std::string help);
Param text_option(std::string option, std::string help, std::vector<std::string> choices,
                  std::string default_value);
// A real option with a default.
Param real_option(std::string option, std::string help, Range range, double default_value);
// A real option that may be absent (the command's check decides).
Param optional_real_option(std::string option, std::string help, Range range = any_finite());

// Parameters common to several commands, with their scene mapping.
Param mu_param();
Param eta_param();
Param xi_param();
Param omega_bar_param();
Param kappa_param();
// The flight map between impacts (`flight`, `sequence`), a choice of core's FlightMethod names,
// and its value at a point.
Param method_param(std::string help);
FlightMethod flight_method(const Point& point);

}  // namespace whirlbench::cli::reference
