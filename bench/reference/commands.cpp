// `whirlbench reference <what>`: the paper's closed forms and the exact integrator of the full
// model from the command line (issue 2, "The command line, for people and for scripts").
// The shared machinery (options, --scene, --grid, --batch, output) is in reference/runner.hpp.
#include "common/commands.hpp"

#include "reference/runner.hpp"

namespace whirlbench::cli {

void register_reference_commands(CLI::App& app, Action& action) {
  CLI::App* reference = app.add_subcommand(
      "reference", "the paper's closed forms and the exact integrator of the full model");
  reference->require_subcommand(1);
  reference::add_impact_commands(*reference, action);
  reference::add_sequence_command(*reference, action);
  reference::add_precession_commands(*reference, action);
  reference::add_simulate_command(*reference, action);
}

}  // namespace whirlbench::cli
