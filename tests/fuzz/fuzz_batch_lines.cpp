// Fuzz target: the `whirlbench reference <command> --batch` reader (reference/runner.hpp), as the
// executable runs it: the command line is parsed by the real CLI, the input's first byte picks the
// command (restitution, impact, flight, precession-limit, precession-rate: the closed forms, cheap
// for any point) and the rest is the JSON lines on stdin; stdout and stderr are discarded. A bad
// line is documented to give its error record and the exit status 2; a bound beyond its limit
// (input size, line length, line count, summed work) refuses the batch with InvalidParameter or
// BadInput. Any other exception, or another exit status, is a finding.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "common/bad_input.hpp"
#include "common/commands.hpp"
#include "fuzz_target.hpp"
#include "whirlbench/core/errors.hpp"

namespace {

constexpr std::array<const char*, 5> kCommands = {"restitution", "impact", "flight",
                                                  "precession-limit", "precession-rate"};

class NullBuffer : public std::streambuf {
 protected:
  int_type overflow(int_type c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

// Points a standard stream at another buffer for one scope.
class Redirect {
 public:
  Redirect(std::ios& stream, std::streambuf* to) : stream_(stream), old_(stream.rdbuf(to)) {}
  ~Redirect() { stream_.rdbuf(old_); }
  Redirect(const Redirect&) = delete;
  Redirect& operator=(const Redirect&) = delete;

 private:
  std::ios& stream_;
  std::streambuf* old_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace whirlbench;
  if (size == 0) return 0;
  const char* command = kCommands[data[0] % kCommands.size()];
  std::istringstream input(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  NullBuffer null;
  const Redirect in(std::cin, input.rdbuf()), out(std::cout, &null), err(std::cerr, &null);
  std::cin.clear();

  CLI::App app{"whirlbench"};
  app.require_subcommand(1);
  cli::Action action;
  cli::register_reference_commands(app, action);
  std::vector<std::string> args = {"reference", command, "--batch"};
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
  app.parse(args);
  if (!action) std::abort();
  try {
    const int status = action();
    if (status != cli::kExitOk && status != cli::kExitBadInput) std::abort();
  } catch (const InvalidParameter&) {
  } catch (const cli::BadInput&) {
  }
  return 0;
}
