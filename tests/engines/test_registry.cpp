// Purpose: the plugin loader. Plugins built outside engines/ (tests/engines/fake_plugin) are found
// through WHIRLBENCH_ENGINE_PATH and used across the module boundary (whirlbench's exceptions
// included); a plugin built for another ABI version, one without the entry point and a file that
// is not a shared object are reported as failed with the reason; the search order, shadowing and
// file-name filter hold; the build tree's plugins load, "reference" first, and export nothing but
// the entry point.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/engines/plugin.hpp"
#include "whirlbench/engines/registry.hpp"

namespace {

namespace fs = std::filesystem;
using whirlbench::InvalidParameter;
using whirlbench::Scene;
using namespace whirlbench::engines;

const std::string kFakeDir = WHIRLBENCH_FAKE_PLUGIN_DIR;
const std::string kBuildDir = WHIRLBENCH_TEST_PLUGIN_DIR;

const PluginRecord* find_record(const Registry& r, const std::string& file_part) {
  for (const auto& p : r.plugins()) {
    if (fs::path(p.path).filename().string().find(file_part) != std::string::npos) return &p;
  }
  return nullptr;
}

// A scratch directory removed at the end of the test.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() /
           ("whirlbench_registry_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

TEST(Registry, FindsAnExternalPluginThroughTheEnvironment) {
  ASSERT_EQ(::setenv("WHIRLBENCH_ENGINE_PATH", (kFakeDir + "::/nonexistent/dir").c_str(), 1), 0);
  const Registry r = Registry::discover();
  ::unsetenv("WHIRLBENCH_ENGINE_PATH");
  ASSERT_FALSE(r.search_path().empty());
  EXPECT_EQ(r.search_path().front(), kFakeDir);
  ASSERT_TRUE(r.has("fake")) << "search path starts with " << r.search_path().front();
  const PluginRecord* rec = find_record(r, "whirlbench_engine_fake.so");
  ASSERT_NE(rec, nullptr);
  EXPECT_TRUE(rec->loaded) << rec->error;
  EXPECT_EQ(fs::path(rec->path).parent_path(), fs::path(kFakeDir));
  EXPECT_EQ(r.info("fake").version, "fake 1.0");
  EXPECT_EQ(r.info("fake").variant_names(), std::vector<std::string>{"plain"});
  EXPECT_EQ(r.info("fake").variant().name, "plain");  // "" selects the first
  EXPECT_THROW(r.info("fake").variant("bogus"), whirlbench::InvalidParameter);

  // Use it across the boundary: reset, step, observe.
  EnginePtr e = r.create("fake");
  Scene scene;
  scene.initial.rho = 0.05;
  EngineSettings settings;
  settings.time_step = 1.0e-3;
  e->reset(scene, settings);
  e->step();
  e->step();
  const Sample s = e->observe();
  EXPECT_DOUBLE_EQ(s.time, 2.0e-3);
  EXPECT_EQ(s.spin, scene.spin);
  EXPECT_LT(s.x, 0.05);  // pulled towards the centre by the bending spring
}

TEST(Registry, ExceptionsCrossTheModuleBoundary) {
  const Registry r = Registry::discover({kFakeDir});
  EnginePtr e = r.create("fake");
  EngineSettings bad_variant;
  bad_variant.variant = "bogus";
  EXPECT_THROW(e->reset(Scene{}, bad_variant), InvalidParameter);
  EngineSettings faceted;
  faceted.bore = BoreKind::faceted;
  EXPECT_THROW(e->reset(Scene{}, faceted), UnsupportedFeature);
}

TEST(Registry, ReportsAWrongAbiVersionWithTheReason) {
  const Registry r = Registry::discover({kFakeDir});
  const PluginRecord* rec = find_record(r, "fake_future_abi");
  ASSERT_NE(rec, nullptr);
  EXPECT_FALSE(rec->loaded);
  EXPECT_FALSE(r.has("fake_future_abi"));
  EXPECT_EQ(rec->name, "fake_future_abi");
  const std::string expected = "plugin ABI version " + std::to_string(kPluginAbiVersion + 1) +
                               ", this whirlbench expects " + std::to_string(kPluginAbiVersion);
  EXPECT_NE(rec->error.find(expected), std::string::npos) << rec->error;
}

TEST(Registry, ReportsAMissingEntryPoint) {
  const Registry r = Registry::discover({kFakeDir});
  const PluginRecord* rec = find_record(r, "fake_no_entry");
  ASSERT_NE(rec, nullptr);
  EXPECT_FALSE(rec->loaded);
  EXPECT_NE(rec->error.find("no entry point 'whirlbench_engine_plugin'"), std::string::npos)
      << rec->error;
}

TEST(Registry, ReportsAFileThatIsNotASharedObject) {
  TempDir dir("garbage");
  std::ofstream(dir.path / "libwhirlbench_engine_garbage.so") << "not an ELF file\n";
  std::ofstream(dir.path / "libsomething_else.so") << "ignored: wrong name\n";
  std::ofstream(dir.path / "whirlbench_engine_notes.txt") << "ignored: not .so\n";
  const Registry r = Registry::discover({dir.path.string()});
  ASSERT_EQ(r.plugins().size(), 1u);
  EXPECT_FALSE(r.plugins()[0].loaded);
  EXPECT_NE(r.plugins()[0].error.find("dlopen failed"), std::string::npos) << r.plugins()[0].error;
  EXPECT_TRUE(r.engine_names().empty());
}

TEST(Registry, FirstPluginOfANameWinsAndLaterOnesAreShadowed) {
  TempDir dir("shadow");
  fs::copy_file(fs::path(kFakeDir) / "libwhirlbench_engine_fake.so",
                dir.path / "libwhirlbench_engine_fake.so");
  const Registry r = Registry::discover({dir.path.string(), kFakeDir, dir.path.string()});
  EXPECT_EQ(r.search_path().size(), 2u);  // a directory met twice is scanned once
  int loaded = 0, shadowed = 0;
  for (const auto& p : r.plugins()) {
    if (p.name != "fake") continue;
    if (p.loaded) {
      ++loaded;
      EXPECT_EQ(fs::path(p.path).parent_path(), dir.path);
    } else {
      ++shadowed;
      EXPECT_NE(p.error.find("shadowed by"), std::string::npos) << p.error;
    }
  }
  EXPECT_EQ(loaded, 1);
  EXPECT_EQ(shadowed, 1);
}

TEST(Registry, UnknownEngineIsBadInputNamingTheLoadedOnes) {
  const Registry r = Registry::discover({kFakeDir});
  try {
    r.create("nope");
    FAIL() << "created an engine that does not exist";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("fake"), std::string::npos) << e.what();
  }
  EXPECT_THROW(r.info("nope"), InvalidParameter);
}

TEST(Registry, DefaultSearchPathOrder) {
  ASSERT_EQ(::setenv("WHIRLBENCH_ENGINE_PATH", "/first:/second", 1), 0);
  const std::vector<std::string> path = Registry::default_search_path();
  ::unsetenv("WHIRLBENCH_ENGINE_PATH");
  ASSERT_GE(path.size(), 4u);
  EXPECT_EQ(path[0], "/first");
  EXPECT_EQ(path[1], "/second");
  EXPECT_EQ(path[2], kBuildDir);
  // Then the install tree relative to this executable: <exe dir>/../lib.../whirlbench/plugins.
  EXPECT_NE(path[3].find("whirlbench/plugins"), std::string::npos) << path[3];
}

TEST(Registry, BuildTreePluginsLoadWithTheReferenceFirst) {
  const Registry r = Registry::discover({kBuildDir});
  for (const auto& p : r.plugins()) {
    EXPECT_TRUE(p.loaded) << p.path << ": " << p.error;
    if (!p.loaded) continue;
    EXPECT_FALSE(p.info.version.empty()) << p.name;
    EXPECT_TRUE(p.info.precision == "float64" || p.info.precision == "float32") << p.name;
  }
  ASSERT_FALSE(r.engine_names().empty());
  EXPECT_EQ(r.engine_names().front(), "reference");
  const EngineInfo ref = r.info("reference");
  EXPECT_TRUE(ref.thread_safe);
  EXPECT_TRUE(ref.capabilities().exact_between_steps);
  EXPECT_EQ(ref.capabilities().contact_law, ContactLaw::compliant);
  EXPECT_TRUE(ref.variant_names().empty());
  ASSERT_EQ(ref.variants.size(), 1u);  // one unnamed variant
}

// The dynamic symbols a module defines, from `nm -D --defined-only` (binutils, present wherever
// the project builds).
std::vector<std::string> defined_dynamic_symbols(const std::string& file, bool& ok) {
  std::vector<std::string> out;
  const std::string cmd = "nm -D --defined-only '" + file + "' 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(cmd.c_str(), "r"), ::pclose);
  ok = pipe != nullptr;
  if (!ok) return out;
  char line[4096];
  while (std::fgets(line, sizeof line, pipe.get()) != nullptr) {
    std::string l(line);
    while (!l.empty() && (l.back() == '\n' || l.back() == '\r')) l.pop_back();
    const auto sp = l.rfind(' ');
    out.push_back(sp == std::string::npos ? l : l.substr(sp + 1));
  }
  return out;
}

TEST(Registry, PluginsExportOnlyTheEntryPoint) {
  bool any = false;
  for (const auto& entry : fs::directory_iterator(kBuildDir)) {
    const std::string f = entry.path().string();
    if (f.find("whirlbench_engine_") == std::string::npos || entry.path().extension() != ".so") {
      continue;
    }
    any = true;
    bool ok = false;
    const auto symbols = defined_dynamic_symbols(f, ok);
    if (!ok) GTEST_SKIP() << "nm is not available to list " << f;
    EXPECT_EQ(symbols, std::vector<std::string>{kPluginEntryPoint}) << f;
  }
  EXPECT_TRUE(any) << "no plugin in " << kBuildDir;
}

}  // namespace

// Plugins that crash while loaded (a static constructor, the entry point), return a descriptor
// whose name points into unmapped memory, or hang in the entry point are each named with how
// their probe ended, and the good plugin beside them still loads.
TEST(Registry, BadPluginsAreProbedInAChildAndNamed) {
  ::setenv("WHIRLBENCH_PLUGIN_TIMEOUT", "1", 1);
  const auto t0 = std::chrono::steady_clock::now();
  const Registry r = Registry::discover({WHIRLBENCH_FAKE_BAD_PLUGIN_DIR});
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ::unsetenv("WHIRLBENCH_PLUGIN_TIMEOUT");
  const std::string crashed = "failed to load: crashed (signal 11, Segmentation fault)";
  for (const char* name : {"fake_crash_entry", "fake_crash_load", "fake_malformed"}) {
    const PluginRecord* rec = find_record(r, std::string("whirlbench_engine_") + name + ".so");
    ASSERT_NE(rec, nullptr) << name;
    EXPECT_FALSE(rec->loaded) << name;
    EXPECT_EQ(rec->error, crashed) << name;
  }
  const PluginRecord* hang = find_record(r, "whirlbench_engine_fake_hang.so");
  ASSERT_NE(hang, nullptr);
  EXPECT_EQ(hang->error, "failed to load: timed out after 1 s");
  EXPECT_TRUE(r.has("fake_good"));
  EXPECT_EQ(r.engine_names(), std::vector<std::string>{"fake_good"});
  // One time limit for the hanging plugin, the others well under it (measured: 1.0 s in all).
  EXPECT_LT(took, 3.0);
  // A second scan in this process reuses the probes (no second second of waiting).
  const auto t1 = std::chrono::steady_clock::now();
  const Registry again = Registry::discover({WHIRLBENCH_FAKE_BAD_PLUGIN_DIR});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 0.5);
  EXPECT_EQ(find_record(again, "whirlbench_engine_fake_hang.so")->error,
            "failed to load: timed out after 1 s");
}

// A registry of plugins another process has probed (a run's worker): nothing is loaded until an
// engine is asked for, then only that engine's file, without a second probe; the engines are
// listed in the given order.
TEST(Registry, AcceptedPluginsLoadOnlyWhenAskedFor) {
  const Registry probed = Registry::discover({kFakeDir});
  ASSERT_TRUE(probed.has("fake"));
  const auto accepted = probed.accepted();
  ASSERT_FALSE(accepted.empty());
  EXPECT_EQ(accepted.front().name, "fake");
  EXPECT_FALSE(accepted.front().stamp.empty());
  // The hanging plugin, as if another process had accepted it: never touched unless asked for.
  const fs::path hang =
      fs::path(WHIRLBENCH_FAKE_BAD_PLUGIN_DIR) / "libwhirlbench_engine_fake_hang.so";
  auto list = accepted;
  list.push_back({"fake_hang", hang.string(), "not its stamp"});
  const Registry r = Registry::from_accepted(list);
  EXPECT_TRUE(r.plugins().empty());  // nothing loaded yet
  EXPECT_TRUE(r.has("fake"));
  EXPECT_TRUE(r.has("fake_hang"));
  EXPECT_EQ(r.engine_names().front(), "fake");
  EXPECT_EQ(r.info("fake").version, "fake 1.0");
  ASSERT_EQ(r.plugins().size(), 1u);  // the one asked for
  EXPECT_TRUE(r.plugins().front().loaded);
  EnginePtr e = r.create("fake");
  EXPECT_NE(e, nullptr);
  EXPECT_EQ(r.plugins().size(), 1u);
  EXPECT_THROW(r.info("bogus"), InvalidParameter);
}

// A file that changed since it was probed (another size or time) is probed again before it is
// loaded: the crashing plugin is refused with the probe's verdict, and this process lives.
TEST(Registry, AnAcceptedFileThatChangedIsProbedAgain) {
  ::setenv("WHIRLBENCH_PLUGIN_TIMEOUT", "1", 1);
  const fs::path crash =
      fs::path(WHIRLBENCH_FAKE_BAD_PLUGIN_DIR) / "libwhirlbench_engine_fake_crash_load.so";
  const fs::path hang =
      fs::path(WHIRLBENCH_FAKE_BAD_PLUGIN_DIR) / "libwhirlbench_engine_fake_hang.so";
  const Registry r = Registry::from_accepted(
      {{"fake_crash_load", crash.string(), "0:0.0"}, {"fake_hang", hang.string(), ""}});
  ::unsetenv("WHIRLBENCH_PLUGIN_TIMEOUT");
  try {
    r.create("fake_crash_load");
    ADD_FAILURE() << "a crashing plugin was accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("failed to load: crashed (signal 11"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(crash.string()), std::string::npos) << e.what();
  }
  ::setenv("WHIRLBENCH_PLUGIN_TIMEOUT", "1", 1);
  EXPECT_THROW(r.info("fake_hang"), InvalidParameter);  // no stamp: probed, timed out
  ::unsetenv("WHIRLBENCH_PLUGIN_TIMEOUT");
  ASSERT_EQ(r.plugins().size(), 2u);
  EXPECT_EQ(r.plugins().back().error, "failed to load: timed out after 1 s");
}
