// Purpose: every whirlbench invocation in the README's shell examples runs as written against the
// built executable, in a temporary folder holding the README's own example files (the TOML
// blocks introduced as `my-run.toml` and `my-scene.toml`). Skipped, with the reason printed:
// the setup and build scripts (scripts/*.sh install packages and build; this test runs the built
// executable) and the cluster example (a Slurm array running the full suite 16 times; the shards
// and merge are tested by test_merge_plan). The `run` examples are planned (`--list-cases`
// appended: the full runs take minutes to hours; planning checks every input the run would), and
// `report` and `compare` read results a quick reference run writes first (setup, stated here).
#include <gtest/gtest.h>

#include <regex>

#include "cli_support.hpp"

using namespace wbtest;

namespace {

struct Block {
  std::string lang, intro, text;
};

std::vector<Block> code_blocks(const std::string& md) {
  std::vector<Block> out;
  std::istringstream in(md);
  std::string line, last_text;
  Block* open = nullptr;
  std::vector<Block> blocks;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      if (!open) {
        out.push_back({line.substr(3), last_text, ""});
        open = &out.back();
      } else {
        open = nullptr;
      }
      continue;
    }
    if (open) {
      open->text += line + "\n";
    } else if (!line.empty()) {
      last_text = line;
    }
  }
  return out;
}

std::string file_named_in(const std::string& intro) {
  std::smatch m;
  static const std::regex name("`(my-[a-z-]+\\.toml)`");
  return std::regex_search(intro, m, name) ? m[1].str() : "";
}

}  // namespace

TEST(ReadmeExamples, RunAsWritten) {
  const auto d = fresh_dir("readme");
  const std::string md = slurp(fs::path(WHIRLBENCH_SOURCE_DIR) / "README.md");
  const auto blocks = code_blocks(md);
  std::vector<std::string> commands;
  for (const auto& b : blocks) {
    if (b.lang == "toml") {
      const std::string name = file_named_in(b.intro);
      if (!name.empty()) std::ofstream(d / name) << b.text;
      continue;
    }
    if (b.lang != "sh") continue;
    std::istringstream in(b.text);
    std::string line;
    while (std::getline(in, line)) {
      if (line.find_first_not_of(' ') == std::string::npos || line[0] == '#') continue;
      if (line.rfind("scripts/", 0) == 0) {
        std::printf("skipped (setup/build script): %s\n", line.c_str());
        continue;
      }
      if (line.find("SLURM") != std::string::npos || line.rfind("whirlbench merge", 0) == 0) {
        std::printf("skipped (cluster example): %s\n", line.c_str());
        continue;
      }
      if (line.rfind("B=", 0) == 0) continue;  // the executable: the built one
      commands.push_back(line);
    }
  }
  ASSERT_TRUE(fs::exists(d / "my-run.toml"));
  ASSERT_TRUE(fs::exists(d / "my-scene.toml"));
  ASSERT_GE(commands.size(), 15u);
  // Setup: results for `report out` and `compare old-results new-results`.
  for (const char* dir : {"out", "old-results", "new-results"}) {
    const auto r = run_wb("run restitution --quick --engines reference --out " + quote(d / dir), d);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  for (const std::string& cmd : commands) {
    SCOPED_TRACE(cmd);
    std::string shell = cmd;  // comments cut: " #" starts one in every example
    const auto hash = shell.find(" #");
    if (hash != std::string::npos) shell.resize(hash);
    if (shell.find("$B run ") != std::string::npos) shell += " --list-cases";
    std::ofstream(d / "example.sh")
        << "cd " << quote(d) << " && B='" WHIRLBENCH_EXE "' && " << shell << "\n";
    const auto so = d / "so.txt", se = d / "se.txt";
    const std::string full = "WHIRLBENCH_ENGINE_PATH= bash " + quote(d / "example.sh") + " > " +
                             quote(so) + " 2> " + quote(se);
    const int rc = std::system(full.c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << slurp(se);
  }
}
