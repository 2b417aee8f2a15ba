// Steps per second of the Bullet adapter through the Engine interface, against a bare loop of the
// same Bullet calls on the same world, so the adapter's overhead is a measured ratio:
//   overhead = (bare steps/s) / (interface steps/s) - 1,
// and BM_AdapterOverhead measures that ratio directly with the two loops interleaved.
// Scene: the documented SI scene (Scene::from_scaled with the default ScaledParameters and
// SiReference: M = 1 kg, R - r = 0.1 m, omegaB = 10 rad/s, r/(R - r) = 5, kappa = 1e4), starting in
// rolling contact, h = T/50, 50 solver iterations. Each case warms up, then times steps; the world
// is rebuilt (untimed) every kStepsPerRun steps so every case times the same stretch of motion.
// Rates are per CPU second (Google Benchmark's default), which a loaded machine disturbs least.
//   whirlbench_benchmark_bullet --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>
#include <time.h>

#include <cmath>

#include "engine_impl.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/benchmark_support.hpp"

namespace {

using whirlbench::Scene;
using whirlbench::engines::BoreKind;
using whirlbench::engines::Engine;
using whirlbench::engines::EngineSettings;
using whirlbench::engines::Sample;
using whirlbench::engines::thread_cpu_seconds;
using whirlbench::engines::bullet::BulletEngine;

constexpr long kWarmupSteps = 200;
constexpr long kStepsPerRun = 20000;

Scene rolling_scene() {
  Scene scene = Scene::from_scaled(whirlbench::ScaledParameters{});
  // In contact, rolling: rho = R - r, rho theta_dot = r |omega|.
  scene.initial.rho = scene.gap();
  scene.initial.theta_dot = scene.disk_radius * std::abs(scene.spin) / scene.gap();
  return scene;
}

EngineSettings settings_for(const benchmark::State& state) {
  EngineSettings settings;
  settings.bore = state.range(0) == 0 ? BoreKind::exact : BoreKind::faceted;
  settings.facets = 360;
  return settings;
}

void label(benchmark::State& state) {
  state.SetLabel(state.range(0) == 0 ? "exact bore" : "faceted bore, 360 facets");
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The same calls BulletEngine::step() makes, written out against the native world.
void bare_step(btRigidBody& disk, btDiscreteDynamicsWorld& world, const Scene& scene, btScalar h) {
  const btVector3& p = disk.getCenterOfMassPosition();
  const btVector3& v = disk.getLinearVelocity();
  const whirlbench::PlanarForce f = scene.bending_force(p.x(), p.y(), v.x(), v.y());
  disk.applyCentralForce(btVector3(static_cast<btScalar>(f.x), static_cast<btScalar>(f.y), 0));
  disk.setAngularVelocity(btVector3(0, 0, static_cast<btScalar>(scene.spin)));
  world.stepSimulation(h, 0, h);
}

void BM_InterfaceStep(benchmark::State& state) {
  const Scene scene = rolling_scene();
  const EngineSettings settings = settings_for(state);
  BulletEngine bullet;
  Engine& engine = bullet;
  long n = 0;
  for (auto _ : state) {
    if (n % kStepsPerRun == 0) {
      state.PauseTiming();
      engine.reset(scene, settings);
      for (long i = 0; i < kWarmupSteps; ++i) engine.step();
      state.ResumeTiming();
    }
    engine.step();
    ++n;
  }
  label(state);
}

void BM_InterfaceStepObserve(benchmark::State& state) {
  const Scene scene = rolling_scene();
  const EngineSettings settings = settings_for(state);
  BulletEngine bullet;
  Engine& engine = bullet;
  long n = 0;
  for (auto _ : state) {
    if (n % kStepsPerRun == 0) {
      state.PauseTiming();
      engine.reset(scene, settings);
      for (long i = 0; i < kWarmupSteps; ++i) engine.step();
      state.ResumeTiming();
    }
    engine.step();
    Sample s = engine.observe();
    benchmark::DoNotOptimize(s);
    ++n;
  }
  label(state);
}

void BM_BareLoop(benchmark::State& state) {
  const Scene scene = rolling_scene();
  const EngineSettings settings = settings_for(state);
  BulletEngine bullet;  // builds the world; stepping below bypasses the adapter
  long n = 0;
  btRigidBody* disk = nullptr;
  btDiscreteDynamicsWorld* world = nullptr;
  btScalar h = 0;
  for (auto _ : state) {
    if (n % kStepsPerRun == 0) {
      state.PauseTiming();
      bullet.reset(scene, settings);
      disk = bullet.native().disk.get();
      world = bullet.native().world.get();
      h = static_cast<btScalar>(bullet.time_step());
      for (long i = 0; i < kWarmupSteps; ++i) bare_step(*disk, *world, scene, h);
      state.ResumeTiming();
    }
    bare_step(*disk, *world, scene, h);
    benchmark::DoNotOptimize(disk->getCenterOfMassPosition());
    ++n;
  }
  label(state);
}

// The ratio itself, robust to a machine whose load drifts between cases: two identical worlds
// advance in alternating blocks of kBlock steps, one through the bare calls, the other through
// Engine::step() and Engine::observe(), each block timed on the thread's CPU clock. Counter
// `overhead` = (interface CPU time) / (bare CPU time) - 1 over the whole run.
constexpr long kBlock = 500;
void BM_AdapterOverhead(benchmark::State& state) {
  const Scene scene = rolling_scene();
  const EngineSettings settings = settings_for(state);
  BulletEngine bare, adapter;
  Engine& engine = adapter;
  double t_bare = 0.0, t_interface = 0.0;
  long n = 0;
  for (auto _ : state) {
    if (n % kStepsPerRun == 0) {
      state.PauseTiming();
      bare.reset(scene, settings);
      engine.reset(scene, settings);
      state.ResumeTiming();
    }
    btRigidBody& disk = *bare.native().disk;
    btDiscreteDynamicsWorld& world = *bare.native().world;
    const auto h = static_cast<btScalar>(bare.time_step());
    const double t0 = thread_cpu_seconds();
    for (long i = 0; i < kBlock; ++i) bare_step(disk, world, scene, h);
    benchmark::DoNotOptimize(disk.getCenterOfMassPosition());
    const double t1 = thread_cpu_seconds();
    for (long i = 0; i < kBlock; ++i) {
      engine.step();
      Sample s = engine.observe();
      benchmark::DoNotOptimize(s);
    }
    const double t2 = thread_cpu_seconds();
    t_bare += t1 - t0;
    t_interface += t2 - t1;
    n += kBlock;
  }
  state.SetLabel(state.range(0) == 0 ? "exact bore" : "faceted bore, 360 facets");
  state.counters["overhead"] = t_interface / t_bare - 1.0;
  state.counters["bare_steps_per_s"] = static_cast<double>(n) / t_bare;
  state.counters["interface_steps_per_s"] = static_cast<double>(n) / t_interface;
}

// The exact bore: as many steps as the timer needs. The faceted bore costs hundreds of times more
// per step and its cost varies with the (chattering) motion, so every case times the same first
// kFacetedSteps steps after the warm-up.
constexpr long kFacetedSteps = 2000;
BENCHMARK(BM_BareLoop)->Arg(0);
BENCHMARK(BM_InterfaceStep)->Arg(0);
BENCHMARK(BM_InterfaceStepObserve)->Arg(0);
BENCHMARK(BM_BareLoop)->Arg(1)->Iterations(kFacetedSteps);
BENCHMARK(BM_InterfaceStep)->Arg(1)->Iterations(kFacetedSteps);
BENCHMARK(BM_InterfaceStepObserve)->Arg(1)->Iterations(kFacetedSteps);
BENCHMARK(BM_AdapterOverhead)->Arg(0);
BENCHMARK(BM_AdapterOverhead)->Arg(1)->Iterations(kFacetedSteps / kBlock);

}  // namespace

BENCHMARK_MAIN();
