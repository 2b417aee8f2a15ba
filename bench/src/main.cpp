// whirlbench: the exact reference for the disk-in-bore whirl model and a validation bench for
// physics engines. Exit status: 0 ok, 1 a case failed its tolerance, 2 bad input, 3 unhealthy run.
#include <exception>
#include <iostream>

#include "common/bad_input.hpp"
#include "common/commands.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/version.hpp"

int main(int argc, char** argv) {
  using namespace whirlbench::cli;
  CLI::App app{
      "whirlbench: exact reference and physics-engine validation bench for drillstring whirl"};
  app.set_version_flag("--version", std::string("whirlbench ") + whirlbench::kVersion +
                                        " (commit " + whirlbench::kGitCommit + ")");
  app.require_subcommand(1);
  Action action;
  register_reference_commands(app, action);
  register_harness_commands(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "whirlbench: " << one_line(e.what()) << "\n";
    return kExitBadInput;
  } catch (const whirlbench::InvalidParameter& e) {
    std::cerr << "whirlbench: " << one_line(e.what()) << "\n";
    return kExitBadInput;
  } catch (const BadInput& e) {
    std::cerr << "whirlbench: " << one_line(e.what()) << "\n";
    return kExitBadInput;
  }
  if (!action) return kExitOk;
  try {
    return action();
  } catch (const whirlbench::InvalidParameter& e) {
    std::cerr << "whirlbench: " << one_line(e.what()) << "\n";
    return kExitBadInput;
  } catch (const BadInput& e) {
    std::cerr << "whirlbench: " << one_line(e.what()) << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "whirlbench: error: " << one_line(e.what()) << "\n";
    return kExitFailed;
  }
}
