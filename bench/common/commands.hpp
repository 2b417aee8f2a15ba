// How the command modules plug into the whirlbench executable. Each module adds its subcommands
// to the app and, in their callbacks, stores the action to run after parsing; the action returns
// the exit status (the table below).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace whirlbench::cli {

using Action = std::function<int()>;

// Exit status of every command (`run`, `merge`, `compare`, `report`, `reference ...`); the
// README's "Exit status" table is this one.
//   0  the work completed. A suite's findings (failed tolerances, unhealthy runs) are its
//      product, written to the results: they do not change the status unless asked (--fail-on).
//   1  some case failed its tolerance, only under `--fail-on failed`.
//   2  bad input: refused before any output (`reference --batch`: after every good line is
//      written, each bad line having its error record).
//   3  some run was unhealthy, only under `--fail-on failed` or `--fail-on unhealthy`; 3 wins
//      over 1 when both apply.
//   4  an internal error: I/O (unwritable output, full disk), an output folder held by another
//      run, a case whose worker process died twice (status "error"). Wins over 1 and 3.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitUnhealthy = 3;
inline constexpr int kExitInternal = 4;

// Which findings turn into a non-zero exit status (--fail-on failed|unhealthy).
struct FailOn {
  bool failed = false;     // 1 (or 3) when some case failed its tolerance (or was unhealthy)
  bool unhealthy = false;  // 3 when some run was unhealthy
};
// Parses the values of --fail-on ("failed", "unhealthy", "none"; comma lists allowed). Throws
// whirlbench::InvalidParameter for another value.
FailOn parse_fail_on(const std::vector<std::string>& values);
// The table above applied to what a command found: error (an internal fault recorded in the
// results) -> 4, unhealthy -> 3 and failed -> 1 as --fail-on asks, else 0.
int findings_exit_status(bool any_failed, bool any_unhealthy, bool any_error, FailOn fail_on);

// Refuses an empty value given to any option or argument of `app` (`--out ''`, `--engines ''`):
// throws whirlbench::InvalidParameter naming it. Call from the subcommand's callback.
void refuse_empty_values(const CLI::App& app);

// `whirlbench reference <what>` (bench/reference/). Given `only` (the word after `reference` on
// the command line) naming one of its commands, adds only that command (start-up time);
// otherwise, or when `only` names none, every command.
void register_reference_commands(CLI::App& app, Action& action, std::string_view only = {});
// `whirlbench list|run|report|merge|compare|engines` (bench/harness/). Defined as a weak no-op
// until the harness exists.
void register_harness_commands(CLI::App& app, Action& action);
// `whirlbench recipe` (bench/recipe/): an engine's native contact parameters for a Kelvin-Voigt
// wall.
void register_recipe_commands(CLI::App& app, Action& action);

}  // namespace whirlbench::cli
