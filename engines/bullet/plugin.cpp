// The Bullet plugin's entry point (engines/include/whirlbench/engines/plugin.hpp). The same source
// builds "bullet" (float64) and "bullet-float32"; the name follows the Bullet build compiled
// against (BT_USE_DOUBLE_PRECISION) and must match the name CMake gave the module.
#include "whirlbench/engines/plugin.hpp"

#include <string_view>

#include "engine_impl.hpp"

#ifdef WHIRLBENCH_PLUGIN_NAME
static_assert(std::string_view(WHIRLBENCH_PLUGIN_NAME) == whirlbench::engines::bullet::kEngineName,
              "the plugin's CMake name and the Bullet precision it was built against disagree");
#endif

namespace {

using whirlbench::engines::Engine;

Engine* create_engine() {
  return new whirlbench::engines::bullet::BulletEngine();
}
void destroy_engine(Engine* engine) {
  delete engine;
}

// kEngineName views a string literal, so its data() is NUL-terminated.
const whirlbench::engines::PluginDescriptor kDescriptor{
    whirlbench::engines::kPluginAbiVersion, whirlbench::engines::bullet::kEngineName.data(),
    &create_engine, &destroy_engine};

}  // namespace

WHIRLBENCH_PLUGIN_EXPORT const whirlbench::engines::PluginDescriptor* whirlbench_engine_plugin() {
  return &kDescriptor;
}
