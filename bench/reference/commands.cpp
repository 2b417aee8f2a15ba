// `whirlbench reference <what>`: the paper's closed forms and the exact integrator of the full
// model from the command line (issue 2, "The command line, for people and for scripts").
// The shared machinery (options, --scene, --grid, --batch, output) is in reference/runner.hpp.
#include "common/commands.hpp"

#include <string_view>
#include <utility>

#include "reference/runner.hpp"

namespace whirlbench::cli {

namespace {

// Each `reference` command by its name; the name is checked against the spec when registered.
struct Command {
  std::string_view name;
  reference::CommandSpec (*spec)();
};
const Command kCommands[] = {
    {"restitution", reference::restitution_command}, {"impact", reference::impact_command},
    {"flight", reference::flight_command},           {"sequence", reference::sequence_command},
    {"precession-limit", reference::limit_command},  {"precession-rate", reference::rate_command},
    {"simulate", reference::simulate_command},
};

}  // namespace

void register_reference_commands(CLI::App& app, Action& action, std::string_view only) {
  CLI::App* reference = app.add_subcommand(
      "reference", "the paper's closed forms and the exact integrator of the full model");
  reference->require_subcommand(1);
  for (const Command& c : kCommands) {
    if (c.name != only) continue;
    reference::CommandSpec spec = c.spec();
    if (spec.name != c.name) break;  // the table is wrong: register them all
    reference::add_command(*reference, action, std::move(spec));
    return;
  }
  for (const Command& c : kCommands) reference::add_command(*reference, action, c.spec());
}

}  // namespace whirlbench::cli
