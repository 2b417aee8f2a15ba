// Placeholder until the harness lands: registers nothing.
#include "common/commands.hpp"

namespace whirlbench::cli {
void register_harness_commands(CLI::App&, Action&) {}
}  // namespace whirlbench::cli
