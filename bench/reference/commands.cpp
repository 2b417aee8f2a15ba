// `whirlbench reference <what>`: the paper's closed forms and the exact integrator of the full
// model from the command line (issue 2, "The command line, for people and for scripts").
// The shared machinery (options, --scene, --grid, --batch, output) is in reference/runner.hpp.
#include "common/commands.hpp"

#include <initializer_list>
#include <string_view>

#include "reference/runner.hpp"

namespace whirlbench::cli {

namespace {

// Each group of `reference` commands and the words it adds (see register_reference_commands).
struct Group {
  std::initializer_list<std::string_view> words;
  void (*add)(CLI::App&, Action&);
};
const Group kGroups[] = {
    {{"restitution", "impact", "flight"}, reference::add_impact_commands},
    {{"sequence"}, reference::add_sequence_command},
    {{"precession-limit", "precession-rate"}, reference::add_precession_commands},
    {{"simulate"}, reference::add_simulate_command},
};

}  // namespace

void register_reference_commands(CLI::App& app, Action& action, std::string_view only) {
  CLI::App* reference = app.add_subcommand(
      "reference", "the paper's closed forms and the exact integrator of the full model");
  reference->require_subcommand(1);
  for (const Group& g : kGroups) {
    for (std::string_view w : g.words) {
      if (w != only) continue;
      g.add(*reference, action);
      const auto added = reference->get_subcommands([](const CLI::App*) { return true; });
      for (const CLI::App* sub : added) {
        if (sub->check_name(std::string(only))) return;
      }
      for (CLI::App* sub : added) reference->remove_subcommand(sub);  // the list is wrong: all
      break;
    }
  }
  for (const Group& g : kGroups) g.add(*reference, action);
}

}  // namespace whirlbench::cli
