// A fake engine for the plugin-loading tests: the disk in free flight (the exact closed form of the
// bending oscillator, no wall), built as a plugin outside engines/. Its reset() throws
// whirlbench's own exception types so the tests can check that they cross the module boundary.
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdint>
#include <map>
#include <string>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/engines/engine.hpp"
#include "whirlbench/engines/plugin.hpp"
#include "whirlbench/engines/scaling.hpp"

#ifndef FAKE_ENGINE_NAME
#define FAKE_ENGINE_NAME "fake"
#endif
#ifndef FAKE_ABI_OFFSET
#define FAKE_ABI_OFFSET 0
#endif

namespace {

using whirlbench::InitialState;
using whirlbench::Scene;
using namespace whirlbench::engines;

class FakeEngine final : public Engine {
 public:
  EngineInfo info() const override {
    EngineInfo i;
    i.name = FAKE_ENGINE_NAME;
    i.version = "fake 1.0";
    i.precision = "float64";
    i.variants = {{"plain", "the only one", Capabilities{}}};
    i.limitations = {"no wall: free flight only"};
    return i;
  }
  void reset(const Scene& scene, const EngineSettings& settings) override {
    if (settings.variant != "" && settings.variant != "plain") {
      throw whirlbench::InvalidParameter("variant", settings.variant, "\"\" | plain");
    }
    if (settings.bore == BoreKind::faceted) throw UnsupportedFeature("fake: no faceted bore");
    scene_ = scene;
    h_ = settings.resolved_time_step(scene);
    steps_ = 0;
  }
  void step() override { ++steps_; }
  Sample observe() const override {
    const double t = static_cast<double>(steps_) * h_;
    const InitialState s = propagate_free_si(scene_, scene_.initial, t);
    Sample out;
    out.time = t;
    const double c = std::cos(s.theta), sn = std::sin(s.theta);
    out.x = s.rho * c;
    out.y = s.rho * sn;
    out.vx = s.rho_dot * c - s.rho * s.theta_dot * sn;
    out.vy = s.rho_dot * sn + s.rho * s.theta_dot * c;
    out.spin = scene_.spin;
    return out;
  }
  std::map<std::string, std::string> settings_used() const override {
    return {{"time_step", std::to_string(h_)}};
  }

 private:
  Scene scene_{};
  double h_ = 0.0;
  long steps_ = 0;
};

Engine* create_engine() {
  return new FakeEngine();
}
void destroy_engine(Engine* e) {
  delete e;
}

const PluginDescriptor kDescriptor{kPluginAbiVersion + FAKE_ABI_OFFSET, FAKE_ENGINE_NAME,
                                   &create_engine, &destroy_engine};

}  // namespace

#if defined(FAKE_CRASH_IN_CONSTRUCTOR)
// A static constructor that crashes while the module is loaded (dlopen).
__attribute__((constructor)) static void fake_crash_on_load() {
  std::raise(SIGSEGV);
}
#endif

#if defined(FAKE_MALFORMED_DESCRIPTOR)
// The right ABI version, then a name pointer into unmapped memory: reading it faults.
const PluginDescriptor kMalformed{
    kPluginAbiVersion, reinterpret_cast<const char*>(std::uintptr_t{8}), nullptr, nullptr};
#endif

#ifndef FAKE_NO_ENTRY_POINT
WHIRLBENCH_PLUGIN_EXPORT const PluginDescriptor* whirlbench_engine_plugin() {
#if defined(FAKE_CRASH_IN_ENTRY)
  std::raise(SIGSEGV);
#endif
#if defined(FAKE_HANG_IN_ENTRY)
  for (;;) ::pause();
#endif
#if defined(FAKE_MALFORMED_DESCRIPTOR)
  return &kMalformed;
#endif
  return &kDescriptor;
}
#else
// Something exported, but not the entry point.
WHIRLBENCH_PLUGIN_EXPORT const PluginDescriptor* whirlbench_engine_plugin_misspelt() {
  return &kDescriptor;
}
#endif
