// Finding and loading engine plugins at run time (dlopen with RTLD_NOW | RTLD_LOCAL).
// Search order: the directories of WHIRLBENCH_ENGINE_PATH (':'-separated), the build tree's
// plugin directory, then the install tree's: <executable's directory>/../lib/whirlbench/plugins
// (found through /proc/self/exe) and <install prefix>/lib/whirlbench/plugins. A directory met
// twice is scanned once. In each directory, files named *whirlbench_engine_*.so are tried in name
// order. The first plugin of a given name wins; later ones with the same name are reported as
// shadowed. Modules are never unloaded (an engine may outlive every Registry).
// Each file is first probed in a child process (loaded, its descriptor read, an engine created
// and asked for its info), with a time limit of WHIRLBENCH_PLUGIN_TIMEOUT seconds (default 10): a
// plugin that crashes there is recorded as "failed to load: crashed (signal 11, Segmentation
// fault)", one that hangs as "failed to load: timed out after 10 s", and the others still load.
// Probe results are cached per process (path, size, modification time).
// A process given the plugins another one has already probed and accepted (Registry::accepted,
// Registry::from_accepted: the run's worker processes) skips the probes and loads each file only
// when its engine is first asked for; a file that changed since (size, modification time) is
// probed again first.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines {

struct PluginRecord {
  std::string name;  // engine name from the descriptor ("" if it could not be read)
  std::string path;  // file the plugin was loaded from
  bool loaded = false;
  std::string error;  // why it failed to load (dlopen error, missing entry point, ABI, ...)
  EngineInfo info;    // valid when loaded
};

// A plugin file this process has probed and loaded: its engine's name, its path and its stamp
// (size and modification time when probed).
struct AcceptedPlugin {
  std::string name;
  std::string path;
  std::string stamp;
};

using EnginePtr = std::unique_ptr<Engine, void (*)(Engine*)>;

class Registry {
 public:
  // Scans the default search path (see above). Never throws for a bad plugin: it is recorded.
  static Registry discover();
  // Scans the given directories only, in order (tests, tools).
  static Registry discover(const std::vector<std::string>& directories);
  // The plugins another process has probed and loaded (its accepted()), in its order: no file is
  // probed again unless its stamp changed, and none is loaded before its engine is asked for
  // (create, info). A file that then fails to load makes create and info throw InvalidParameter
  // with the reason.
  static Registry from_accepted(const std::vector<AcceptedPlugin>& plugins);
  // The default search path, read from the environment now.
  static std::vector<std::string> default_search_path();

  const std::vector<PluginRecord>& plugins() const;  // every file tried, loaded or not
  std::vector<std::string> engine_names() const;     // loaded engines, "reference" first
  std::vector<AcceptedPlugin> accepted() const;      // the loaded plugins, in discovery order
  bool has(const std::string& name) const;
  // A new engine instance; throws InvalidParameter naming the engine and the loaded ones.
  EnginePtr create(const std::string& name) const;
  EngineInfo info(const std::string& name) const;  // throws InvalidParameter likewise

  std::vector<std::string> search_path() const;  // the directories that were scanned

  Registry();
  ~Registry();
  Registry(Registry&&) noexcept;
  Registry& operator=(Registry&&) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace whirlbench::engines
