// Steps per second of the MuJoCo scene through the Engine interface, and through a bare loop of
// the same MuJoCo calls, for each variant. The adapter's overhead is the ratio of the two
// (interface time per step / bare time per step - 1): BM_MujocoAdapterOverhead measures it
// directly, interleaving both loops; the separate cases give each loop's steps per second.
//
// Load: the documented SI scene (Scene::from_scaled with the default ScaledParameters: mu = 0.2,
// eta = 0.1, xi = 0.1, omega_bar = 2 > omega_bar_lim = 1.618, kappa = 1e4) started in rolling
// precession at its static penetration, so every step carries the wall contact; h = T/50, matched
// mapping, exact bore (the only one MuJoCo has).
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <ctime>
#include <memory>

#include "engine_impl.hpp"
#include "whirlbench/core/precession.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/benchmark_support.hpp"

namespace {

using whirlbench::Scene;
using whirlbench::engines::ContactMapping;
using whirlbench::engines::EngineSettings;
namespace wmj = whirlbench::engines::mujoco;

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

EngineSettings settings_for(bool native) {
  EngineSettings es;
  es.mapping = ContactMapping::matched;
  es.solver_iterations = 50;
  es.variant = native ? "native" : "compensated";
  return es;
}

// The bare loop: the adapter's MuJoCo calls and nothing else (no Sample, no checks, no virtual
// call): the loads, then the compensated sequence or mj_step.
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es) : scene_(s), native_(es.variant == "native") {
    const double h = es.resolved_time_step(s);
    const auto contact = whirlbench::engines::unit_spring_damper(es.mapping, s.contact_stiffness,
                                                                 s.contact_damping, s.mass, h);
    ns_ = wmj::build_native_scene(s, h, contact, es.solver_iterations);
  }

  double step() {
    mjModel* m = ns_->model;
    mjData* d = ns_->data;
    wmj::apply_bending_and_spin(scene_, d);
    if (native_) {
      mj_step(m, d);
    } else {
      wmj::compensated_step(m, d);
    }
    return d->ncon > 0 ? d->efc_force[d->contact[0].efc_address] : 0.0;
  }

 private:
  Scene scene_;
  bool native_;
  std::unique_ptr<wmj::NativeScene> ns_;
};

constexpr int kWarmUpSteps = 1000;  // past the start, into steady rolling

void BM_MujocoInterface(benchmark::State& state) {
  const bool native = state.range(0) != 0;
  wmj::MujocoEngine concrete;
  whirlbench::engines::Engine& engine = concrete;  // every call through the interface
  engine.reset(rolling_scene(), settings_for(native));
  for (int i = 0; i < kWarmUpSteps; ++i) engine.step();
  for (auto _ : state) {
    engine.step();
    benchmark::DoNotOptimize(engine.observe());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["contacts"] = engine.observe().contact_points;
}

void BM_MujocoBare(benchmark::State& state) {
  const bool native = state.range(0) != 0;
  BareScene scene(rolling_scene(), settings_for(native));
  for (int i = 0; i < kWarmUpSteps; ++i) scene.step();
  for (auto _ : state) benchmark::DoNotOptimize(scene.step());
  state.SetItemsProcessed(state.iterations());
}

void BM_MujocoAdapterOverhead(benchmark::State& state) {
  const bool native = state.range(0) != 0;
  const Scene scene = rolling_scene();
  const EngineSettings settings = settings_for(native);
  wmj::MujocoEngine concrete;
  whirlbench::engines::Engine& engine = concrete;
  engine.reset(scene, settings);
  BareScene bare(scene, settings);
  whirlbench::engines::measure_adapter_overhead(state, engine, bare, kWarmUpSteps);
}

// Argument: variant (0 compensated, 1 native).
void variants(benchmark::internal::Benchmark* b) {
  b->ArgName("native");
  for (int v : {0, 1}) b->Arg(v);
}

BENCHMARK(BM_MujocoInterface)->Apply(variants);
BENCHMARK(BM_MujocoBare)->Apply(variants);
BENCHMARK(BM_MujocoAdapterOverhead)->Apply(variants);

}  // namespace

BENCHMARK_MAIN();
