// The plugin ABI. A plugin is a shared module exporting exactly one symbol,
// `whirlbench_engine_plugin`, returning a PluginDescriptor whose abi_version must equal
// kPluginAbiVersion. Build plugins with hidden visibility (WHIRLBENCH_PLUGIN_EXPORT marks the
// entry point); they are loaded with RTLD_LOCAL so engines that export the same symbol names
// (Bullet's float32 and float64 builds) can live in one process.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "whirlbench/engines/engine.hpp"

#define WHIRLBENCH_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

namespace whirlbench::engines {

// Bump whenever Engine, EngineSettings, Sample, EngineInfo or Scene change layout.
// 6: capabilities per variant (VariantInfo), ContactLaw, Engine::recipe.
// 7: Recipe gained its derived quantities and RecipeMeasurement (`whirlbench recipe`).
// 8: Sample::slip_velocity and Sample::in_contact dropped (the observer derives both).
inline constexpr int kPluginAbiVersion = 8;

struct PluginDescriptor {
  int abi_version;
  const char* name;
  Engine* (*create)();
  void (*destroy)(Engine*);
};

using PluginEntryPoint = const PluginDescriptor* (*)();
inline constexpr const char* kPluginEntryPoint = "whirlbench_engine_plugin";

}  // namespace whirlbench::engines
