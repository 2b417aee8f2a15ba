// The DART plugin's one exported symbol (engines/include/whirlbench/engines/plugin.hpp).
#include "whirlbench/engines/plugin.hpp"

#include "engine_impl.hpp"

namespace {

whirlbench::engines::Engine* create_engine() {
  return new whirlbench::engines::dart_engine::DartEngine();
}

void destroy_engine(whirlbench::engines::Engine* engine) {
  delete engine;
}

const whirlbench::engines::PluginDescriptor kDescriptor{whirlbench::engines::kPluginAbiVersion,
                                                        "dart", &create_engine, &destroy_engine};

}  // namespace

WHIRLBENCH_PLUGIN_EXPORT const whirlbench::engines::PluginDescriptor* whirlbench_engine_plugin() {
  return &kDescriptor;
}
