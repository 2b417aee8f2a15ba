// Steps per second of the Simbody scene through the Engine interface, and through a bare loop of
// the same Simbody calls, for each variant. The adapter's overhead is the ratio of the two
// (interface time per step / bare time per step - 1): BM_SimbodyAdapterOverhead measures it
// directly, interleaving both loops; the separate cases give each loop's steps per second.
//
// Load: the documented SI scene (Scene::from_scaled with the default ScaledParameters: mu = 0.2,
// eta = 0.1, xi = 0.1, omega_bar = 2 > omega_bar_lim = 1.618, kappa = 1e4) started in rolling
// precession at its static penetration, so every step carries the wall contact; h = T/50, matched
// mapping, exact bore (Simbody has no faceted one), vt = 1e-3 m/s (the default).
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <memory>

#include "engine_impl.hpp"
#include "whirlbench/core/precession.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/benchmark_support.hpp"

namespace {

using whirlbench::Scene;
using whirlbench::engines::EngineSettings;
namespace wsb = whirlbench::engines::simbody;

Scene rolling_scene() {
  Scene s = Scene::from_scaled(whirlbench::ScaledParameters{});
  const double rho_bar = whirlbench::static_contact_radius(s.omega_bar(), s.kappa());
  s.initial.rho = rho_bar * s.gap();
  s.initial.theta = 0.0;
  s.initial.rho_dot = 0.0;
  // Rolling: rho theta_dot = r |omega| (conventions.hpp).
  s.initial.theta_dot = s.disk_radius * std::abs(s.spin) / s.initial.rho;
  return s;
}

const char* kVariants[] = {"rk_merson", "semi_explicit_euler", "error_controlled", "hertz"};

EngineSettings settings_for(int variant) {
  EngineSettings es;
  es.variant = kVariants[variant];
  return es;
}

// The bare loop: the native scene the adapter builds (the same function), stepped, with the
// contact force read as the adapter reads it; no Sample, no checks, no virtual call.
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es) {
    wsb::NativeOptions o;
    o.variant = es.variant == std::string("semi_explicit_euler") ? wsb::Variant::semi_explicit_euler
                : es.variant == std::string("error_controlled")  ? wsb::Variant::error_controlled
                : es.variant == std::string("hertz")             ? wsb::Variant::hertz
                                                                 : wsb::Variant::rk_merson;
    o.time_step = es.resolved_time_step(s);
    o.transition_speed = wsb::kDefaultTransitionSpeed;
    o.accuracy = wsb::kDefaultAccuracy;
    if (o.variant == wsb::Variant::hertz) {
      o.hertz =
          wsb::fit_hertz(s.mass, s.contact_stiffness, s.contact_damping,
                         wsb::kHertzFitSpeed * s.disk_radius * std::abs(s.spin),
                         s.disk_radius * s.bore_radius / (s.bore_radius - s.disk_radius), 0.0);
    }
    native_ = wsb::build_native_scene(s, o);
  }
  double step() {
    native_->step();
    const SimTK::State& st = native_->state();
    double fx = 0.0;
    const int n = native_->contact.getNumContactForces(st);
    for (int i = 0; i < n; ++i)
      fx += native_->contact.getContactForce(st, i).getForceOnSurface2()[1][0];
    return fx + native_->disk.getOneQ(st, 1);
  }

 private:
  std::unique_ptr<wsb::NativeScene> native_;
};

constexpr int kWarmUpSteps = 1000;  // past the start, into steady rolling

void BM_SimbodyInterface(benchmark::State& state) {
  wsb::SimbodyEngine concrete;
  whirlbench::engines::Engine& engine = concrete;  // every call through the interface
  engine.reset(rolling_scene(), settings_for(static_cast<int>(state.range(0))));
  for (int i = 0; i < kWarmUpSteps; ++i) engine.step();
  for (auto _ : state) {
    engine.step();
    benchmark::DoNotOptimize(engine.observe());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(kVariants[state.range(0)]);
}

void BM_SimbodyBare(benchmark::State& state) {
  BareScene scene(rolling_scene(), settings_for(static_cast<int>(state.range(0))));
  for (int i = 0; i < kWarmUpSteps; ++i) scene.step();
  for (auto _ : state) benchmark::DoNotOptimize(scene.step());
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(kVariants[state.range(0)]);
}

void BM_SimbodyAdapterOverhead(benchmark::State& state) {
  const Scene scene = rolling_scene();
  const EngineSettings settings = settings_for(static_cast<int>(state.range(0)));
  wsb::SimbodyEngine concrete;
  whirlbench::engines::Engine& engine = concrete;
  engine.reset(scene, settings);
  BareScene bare(scene, settings);
  const auto t = whirlbench::engines::measure_adapter_overhead(state, engine, bare, kWarmUpSteps);
  state.counters["interface_steps_per_cpu_s"] = t.steps / t.interface_s;
  state.counters["bare_steps_per_cpu_s"] = t.steps / t.bare_s;
  state.SetLabel(kVariants[state.range(0)]);
}

BENCHMARK(BM_SimbodyInterface)->DenseRange(0, 3);
BENCHMARK(BM_SimbodyBare)->DenseRange(0, 3);
BENCHMARK(BM_SimbodyAdapterOverhead)->DenseRange(0, 3)->Iterations(50);

}  // namespace

BENCHMARK_MAIN();
