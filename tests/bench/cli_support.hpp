// Shared by the command-line suites of tests/bench: run the whirlbench executable (build-tree
// plugins only) and read what it wrote.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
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

// A path of this process's own in the test's temporary folder, removed and not created (a run
// given it as --out creates it).
inline fs::path fresh_path(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) /
                     ("whirlbench_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// The same, created empty.
inline fs::path fresh_dir(const std::string& name) {
  const fs::path d = fresh_path(name);
  fs::create_directories(d);
  return d;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string quote(const fs::path& p) {
  std::string q = "'";  // appended, not "'" + s: GCC 12 warns (-Wrestrict) on that form
  q.append(p.string()).append("'");
  return q;
}

// Runs a shell command; its exit status (-1 when it did not exit).
inline int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The start of a shell command that runs the whirlbench executable with the build tree's plugins
// only: append its arguments.
inline std::string wb_command() {
  return std::string("WHIRLBENCH_ENGINE_PATH= '") + WHIRLBENCH_EXE + "'";
}

// Runs `whirlbench ARGS` through the shell (so ARGS may hold redirections and pipes before it).
inline Result run_wb(const std::string& args, const fs::path& scratch,
                     const std::string& env = "WHIRLBENCH_ENGINE_PATH=") {
  const auto o = scratch / "stdout.txt", e = scratch / "stderr.txt";
  Result r;
  r.status = sh(env + " '" + WHIRLBENCH_EXE + "' " + args + " > '" + o.string() + "' 2> '" +
                e.string() + "'");
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

// The arguments of a small quick run: restitution with the reference engine at the given
// comma-separated etas, two onset phases.
inline std::string small_restitution_run(const std::string& etas) {
  return "run restitution --engines reference --quick --set restitution.eta=" + etas +
         " --set restitution.phases=2";
}

inline json load(const fs::path& dir) {
  return whirlbench::harness::load_document(dir);
}

// The engines the build tree's plugins provide, by name, from `whirlbench engines` (its output
// kept in `<prefix>_engines.txt`).
inline std::set<std::string> engines_found(const fs::path& prefix) {
  const fs::path out = prefix.string() + "_engines.txt";
  sh(wb_command() + " engines > " + quote(out) + " 2>&1");
  std::set<std::string> found;
  std::istringstream in(slurp(out));
  std::string line;
  while (std::getline(in, line)) {
    const auto sp = line.find(" version ");
    if (sp != std::string::npos && line[0] != ' ') found.insert(line.substr(0, line.find(' ')));
  }
  return found;
}

}  // namespace wbtest
