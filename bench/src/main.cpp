// whirlbench: the exact reference for the disk-in-bore whirl model and a validation bench for
// physics engines. Exit status: the table in common/commands.hpp (0 the work completed, 1 / 3 a
// failed / unhealthy case under --fail-on, 2 bad input, 4 an internal error).
#include <cstdio>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <iostream>
#include <string_view>

#include "common/atomic_file.hpp"
#include "common/bad_input.hpp"
#include "common/commands.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/version.hpp"

namespace {

using whirlbench::cli::Action;

// The command modules and the first words of their commands. Only the module a command line
// names is registered (registering every command's options and validators costs more start-up
// than a small command's work); a first word no module claims (`--help`, a typo) registers them
// all, so help and the unknown-command error list every command. A list that misses a word its
// module adds only costs time: the word is then not found and every module is registered.
struct Module {
  std::initializer_list<std::string_view> words;
  void (*add)(CLI::App&, Action&, std::string_view);
};
void add_reference(CLI::App& app, Action& action, std::string_view next) {
  whirlbench::cli::register_reference_commands(app, action, next);
}
void add_harness(CLI::App& app, Action& action, std::string_view) {
  whirlbench::cli::register_harness_commands(app, action);
}
void add_recipe(CLI::App& app, Action& action, std::string_view) {
  whirlbench::cli::register_recipe_commands(app, action);
}
const Module kModules[] = {
    {{"reference"}, add_reference},
    {{"list", "engines", "run", "report", "merge", "compare", "worker"}, add_harness},
    {{"recipe"}, add_recipe},
};

// Registers the module of argv[1] (told argv[2], for the reference commands' own choice), or
// every module.
void register_commands(CLI::App& app, Action& action, int argc, char** argv) {
  const std::string_view word = argc > 1 ? argv[1] : "";
  const std::string_view next = argc > 2 ? argv[2] : "";
  for (const Module& m : kModules) {
    for (std::string_view w : m.words) {
      if (w != word) continue;
      m.add(app, action, next);
      const auto added = app.get_subcommands([](const CLI::App*) { return true; });
      for (const CLI::App* sub : added) {
        if (sub->check_name(std::string(word))) return;
      }
      // The module did not add the word after all: fall back to the whole set.
      for (CLI::App* sub : added) app.remove_subcommand(sub);
      break;
    }
  }
  for (const Module& m : kModules) m.add(app, action, {});
}

// The one line on stderr of an error that ends the command, and its exit status.
int fail(const std::exception& e, int status, const char* kind = "") {
  std::cerr << "whirlbench: " << kind << whirlbench::cli::one_line(e.what()) << "\n";
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace whirlbench::cli;
  const std::string version = std::string("whirlbench ") + whirlbench::kVersion + " (commit " +
                              whirlbench::kGitCommit + ")";
  // `whirlbench --version` alone answers before any command is registered: start-up is then the
  // process's own (registering every command's options costs more than the answer).
  if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
    std::printf("%s\n", version.c_str());
    return kExitOk;
  }
  install_temp_file_cleanup();  // no `.NAME.tmp.*` outlives an interrupted command
  CLI::App app{
      "whirlbench: exact reference and physics-engine validation bench for drillstring whirl"};
  app.set_version_flag("--version", version);
  app.require_subcommand(1);
  Action action;
  register_commands(app, action, argc, argv);
  // An unknown command word ("reference bogus") is named, with the valid ones (CLI11 would say
  // only that a subcommand is required).
  {
    const CLI::App* at = &app;
    std::string path = "whirlbench";
    for (int i = 1; i < argc; ++i) {
      const std::string word = argv[i];
      if (word.empty() || word[0] == '-') break;
      const auto subs = at->get_subcommands([](const CLI::App*) { return true; });
      if (subs.empty()) break;
      const CLI::App* next = nullptr;
      std::string valid;
      for (const CLI::App* s : subs) {
        if (s->check_name(word)) next = s;
        if (!s->get_group().empty()) valid += (valid.empty() ? "" : ", ") + s->get_name();
      }
      if (!next) {
        std::cerr << "whirlbench: unknown command '" << path << " " << word << "' (valid: " << valid
                  << ")\n";
        return kExitBadInput;
      }
      at = next;
      path += " " + word;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(e, kExitBadInput);
  } catch (const whirlbench::InvalidParameter& e) {
    return fail(e, kExitBadInput);
  } catch (const BadInput& e) {
    return fail(e, kExitBadInput);
  }
  if (!action) return kExitOk;
  try {
    return action();
  } catch (const whirlbench::InvalidParameter& e) {
    return fail(e, kExitBadInput);
  } catch (const BadInput& e) {
    return fail(e, kExitBadInput);
  } catch (const std::exception& e) {
    // Not the user's input: I/O (unwritable output, full disk), a held lock, a failed worker.
    return fail(e, kExitInternal, "internal error: ");
  }
}
