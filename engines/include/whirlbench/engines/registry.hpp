// Finding and loading engine plugins at run time (dlopen with RTLD_LOCAL).
// Search order: the directories of WHIRLBENCH_ENGINE_PATH (':'-separated), the build tree's
// plugin directory, then the install tree's (lib/whirlbench/plugins). The first plugin of a given
// name wins; later ones with the same name are reported as shadowed.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines {

struct PluginRecord {
  std::string name;       // engine name from the descriptor ("" if the plugin failed to load)
  std::string path;       // file the plugin was loaded from
  bool loaded = false;
  std::string error;      // why it failed to load (dlopen error, missing entry point, ABI)
  EngineInfo info;        // valid when loaded
};

class Registry {
 public:
  // Scans the search path (see above). Never throws for a bad plugin: it is recorded instead.
  static Registry discover();
  // Scans the given directories only (tests).
  static Registry discover(const std::vector<std::string>& directories);

  const std::vector<PluginRecord>& plugins() const;  // every file tried, loaded or not
  std::vector<std::string> engine_names() const;     // loaded engines, "reference" first
  bool has(const std::string& name) const;
  // A new engine instance; throws InvalidParameter naming the engine and the loaded ones.
  std::unique_ptr<Engine, void (*)(Engine*)> create(const std::string& name) const;
  EngineInfo info(const std::string& name) const;

  std::vector<std::string> search_path() const;  // the directories that were scanned

  Registry();
  ~Registry();
  Registry(Registry&&) noexcept;
  Registry& operator=(Registry&&) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

using EnginePtr = std::unique_ptr<Engine, void (*)(Engine*)>;

}  // namespace whirlbench::engines
