// How the command modules plug into the whirlbench executable. Each module adds its subcommands
// to the app and, in their callbacks, stores the action to run after parsing; the action returns
// the exit status (0 ok, 1 a case failed its tolerance, 2 bad input, 3 an unhealthy run).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace whirlbench::cli {

using Action = std::function<int()>;

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitUnhealthy = 3;

// `whirlbench reference <what>` (bench/reference/).
void register_reference_commands(CLI::App& app, Action& action);
// `whirlbench list|run|report|merge|compare|engines` (bench/harness/). Defined as a weak no-op
// until the harness exists.
void register_harness_commands(CLI::App& app, Action& action);

}  // namespace whirlbench::cli
