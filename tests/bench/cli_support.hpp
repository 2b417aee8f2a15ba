// Shared by the command-line suites of tests/bench: run the whirlbench executable (build-tree
// plugins only) and read what it wrote.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "harness/results.hpp"

namespace wbtest {

namespace fs = std::filesystem;
using whirlbench::harness::json;

struct Result {
  int status = -1;  // the exit status; 128 + N when killed by signal N
  std::string out, err;
};

inline fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) /
                     ("whirlbench_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string quote(const fs::path& p) {
  std::string q = "'";  // appended, not "'" + s: GCC 12 warns (-Wrestrict) on that form
  q.append(p.string()).append("'");
  return q;
}

// Runs `whirlbench ARGS` through the shell (so ARGS may hold redirections and pipes before it).
inline Result run_wb(const std::string& args, const fs::path& scratch,
                     const std::string& env = "WHIRLBENCH_ENGINE_PATH=") {
  const auto o = scratch / "stdout.txt", e = scratch / "stderr.txt";
  const std::string cmd =
      env + " '" + WHIRLBENCH_EXE + "' " + args + " > '" + o.string() + "' 2> '" + e.string() + "'";
  const int rc = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

inline json load(const fs::path& dir) {
  return whirlbench::harness::load_document(dir);
}

}  // namespace wbtest
