// Placeholder until the reference commands land: registers nothing.
#include "common/commands.hpp"

namespace whirlbench::cli {
void register_reference_commands(CLI::App&, Action&) {}
}  // namespace whirlbench::cli
