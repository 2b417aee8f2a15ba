// Fuzz target: the `whirlbench run --config FILE` reader, as `run` meets it: the input is written
// to a file and planned by make_plan (harness/runner.hpp) in the default, quick and extended
// suites, with no engine loaded (so every table, key, value and bound of the file is checked and
// every experiment plans, but no case is built for an engine). Bad input is documented to throw
// InvalidParameter (harness) or BadInput (an unreadable file); anything else is a finding.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/bad_input.hpp"
#include "fuzz_target.hpp"
#include "harness/runner.hpp"
#include "whirlbench/core/errors.hpp"

namespace {

// One file per process (libFuzzer's -fork and -jobs run several), removed at exit.
struct ConfigFile {
  std::filesystem::path path = std::filesystem::temp_directory_path() /
                               ("whirlbench-fuzz-config-" + std::to_string(::getpid()) + ".toml");
  ~ConfigFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace whirlbench;
  static const ConfigFile file;
  static const engines::Registry no_engines;
  {
    std::ofstream out(file.path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) std::abort();  // the machine, not the reader
  }
  for (const char* suite : {"default", "quick", "extended"}) {
    harness::RunOptions options;
    options.config_file = file.path.string();
    options.suite = suite;
    try {
      const harness::Plan plan = harness::make_plan(no_engines, options);
      if (!plan.cases.empty()) std::abort();  // no engine: no case
    } catch (const InvalidParameter&) {
    } catch (const cli::BadInput&) {
    }
  }
  return 0;
}
