// What every engine's micro-benchmark (engines/<name>/benchmark.cpp) shares with no native engine
// type: the scene and its start state, the registry of cases (name, create, step), this thread's
// CPU clock, the adapter-overhead measurement and the counters. An engine's benchmark.cpp holds
// only its bare loop (a class `Bare` built from (Scene, EngineSettings) whose step() makes the
// adapter's native calls and nothing else) and the list of its variants:
//
//   namespace whirlbench::engines::ode {
//   void register_benchmarks() {
//     EngineBenchmarks b("Ode", {"faceted", "quickstep"});
//     b.variants.emplace_back(args, benchmark_settings(bore, variant));  // per variant
//     register_engine_benchmarks<OdeEngine, BareScene>(b);
//   }
//   }
//   int main(int argc, char** argv) {
//     whirlbench::engines::ode::register_benchmarks();
//     return whirlbench::engines::run_benchmarks(argc, argv);
//   }
//
// registers, per variant, BM_<family>Interface (steps through the Engine interface, each followed
// by observe()), BM_<family>Bare (the bare loop) and BM_<family>AdapterOverhead (both loops
// interleaved: overhead = interface time per step / bare time per step - 1, from one run).
//
// Load: the documented SI scene (Scene::from_scaled with the default ScaledParameters: mu = 0.2,
// eta = 0.1, xi = 0.1, omega_bar = 2 > omega_bar_lim = 1.618, kappa = 1e4) started in rolling
// precession, so every step carries the wall contact; h = T/50 and the default EngineSettings
// (matched mapping, 50 solver iterations, 360 facets on the faceted bore).
#pragma once

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <ctime>
#include <string>
#include <utility>
#include <vector>

#include "whirlbench/core/precession.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines {

// Where the rolling start puts the disk centre.
enum class RollingStart {
  static_penetration,  // rho = rho_bar (R - r), the compliant wall's static penetration
  on_wall,             // rho = R - r: the rigid limit, which has no static penetration
};

// The documented scene, rolling without slip from theta = 0: rho theta_dot = r |omega|
// (conventions.hpp), rho_dot = 0.
inline Scene rolling_scene(RollingStart start = RollingStart::static_penetration) {
  Scene s = Scene::from_scaled(ScaledParameters{});
  const double rho_bar =
      start == RollingStart::on_wall ? 1.0 : static_contact_radius(s.omega_bar(), s.kappa());
  s.initial.rho = rho_bar * s.gap();
  s.initial.theta = 0.0;
  s.initial.rho_dot = 0.0;
  s.initial.theta_dot = s.disk_radius * std::abs(s.spin) / s.initial.rho;
  return s;
}

// The default settings on the given bore and variant ("" = the engine's default), with the step
// resolved here once (h = T/50 of the documented scene, EngineSettings::resolved_time_step): an
// adapter refuses an unresolved step.
inline EngineSettings benchmark_settings(BoreKind bore, std::string variant = "") {
  EngineSettings es;
  es.time_step = es.resolved_time_step(rolling_scene());
  es.bore = bore;
  es.variant = std::move(variant);
  return es;
}

// This thread's CPU time (s).
inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1.0e-9 * static_cast<double>(t.tv_nsec);
}

// Steps of each side per timed block: long enough for the clock's resolution, short enough that a
// change of machine load falls on both sides alike.
inline constexpr int kOverheadBlock = 200;

struct OverheadTimes {
  double interface_s = 0.0;  // CPU time of the interface's steps (s)
  double bare_s = 0.0;       // CPU time of the bare loop's steps (s)
  double steps = 0.0;        // steps of each side
};

// Both loops in one case: `warm_up_steps` of each first, then alternating blocks of `block`
// steps, each block timed in this thread's CPU time, so that a machine whose load changes during
// the run biases neither side. Sets the counters interface_ns and bare_ns (per step),
// interface_steps_per_cpu_s and bare_steps_per_cpu_s, and overhead = (interface time per step) /
// (bare time per step) - 1. `bare` is any object whose step() runs the same native calls as the
// adapter's step() and returns a value to keep.
template <class Bare>
OverheadTimes measure_adapter_overhead(benchmark::State& state, Engine& engine, Bare& bare,
                                       int warm_up_steps, int block = kOverheadBlock) {
  for (int i = 0; i < warm_up_steps; ++i) {
    engine.step();
    bare.step();
  }
  OverheadTimes t;
  for (auto _ : state) {
    const double t0 = thread_cpu_seconds();
    for (int i = 0; i < block; ++i) {
      engine.step();
      benchmark::DoNotOptimize(engine.observe());
    }
    const double t1 = thread_cpu_seconds();
    for (int i = 0; i < block; ++i) benchmark::DoNotOptimize(bare.step());
    const double t2 = thread_cpu_seconds();
    t.interface_s += t1 - t0;
    t.bare_s += t2 - t1;
  }
  t.steps = static_cast<double>(state.iterations()) * block;
  state.SetItemsProcessed(state.iterations() * 2 * block);
  state.counters["interface_ns"] = 1.0e9 * t.interface_s / t.steps;
  state.counters["bare_ns"] = 1.0e9 * t.bare_s / t.steps;
  state.counters["interface_steps_per_cpu_s"] = t.steps / t.interface_s;
  state.counters["bare_steps_per_cpu_s"] = t.steps / t.bare_s;
  state.counters["overhead"] = t.interface_s / t.bare_s - 1.0;
  return t;
}

// One variant of an engine's benchmark.
struct BenchmarkVariant {
  BenchmarkVariant(std::vector<std::int64_t> a, EngineSettings s, std::string l = "")
      : args(std::move(a)), settings(std::move(s)), label(std::move(l)) {}
  std::vector<std::int64_t>
      args;  // its arguments in the cases' names (EngineBenchmarks::arg_names)
  EngineSettings settings;
  std::string label;            // shown beside each case ("" = none)
  std::int64_t iterations = 0;  // steps of the Interface and Bare cases (0 = as the timer needs)
  std::int64_t overhead_iterations = 0;  // blocks of the overhead case (0 = as the timer needs)
};

// An engine's cases: BM_<family>Interface, BM_<family>Bare and BM_<family>AdapterOverhead per
// variant, each name overridable; BM_<step_only_name> (steps through the interface with no
// observe()) only where named.
struct EngineBenchmarks {
  explicit EngineBenchmarks(std::string f, std::vector<std::string> names = {})
      : family(std::move(f)), arg_names(std::move(names)) {}
  std::string family;
  std::vector<std::string> arg_names;  // empty: the arguments are shown bare (BM_.../0)
  std::vector<BenchmarkVariant> variants;
  RollingStart start = RollingStart::static_penetration;
  int warm_up_steps = 1000;  // steps of each loop before timing: past the start, into rolling
  int overhead_block = kOverheadBlock;
  std::string interface_name, bare_name, overhead_name, step_only_name;
};

namespace detail {

inline void name_case(benchmark::internal::Benchmark* b, const EngineBenchmarks& e,
                      const BenchmarkVariant& v, std::int64_t iterations) {
  if (!e.arg_names.empty()) b->ArgNames(e.arg_names);
  if (!v.args.empty()) b->Args(v.args);
  if (iterations > 0) b->Iterations(iterations);
}

// What every case adds to its steps per CPU second (items_per_second): the contact points the
// engine reports at the end (`contacts`, cases that run the engine) and the variant's label.
inline void finish_case(benchmark::State& state, const Engine* engine, const std::string& label) {
  if (engine != nullptr) state.counters["contacts"] = engine->observe().contact_points;
  if (!label.empty()) state.SetLabel(label);
}

}  // namespace detail

// Registers the cases of `e`: EngineT is the adapter (default-constructible Engine subclass),
// Bare the bare loop (constructible from (const Scene&, const EngineSettings&), step() returning a
// value the compiler must keep).
template <class EngineT, class Bare>
void register_engine_benchmarks(const EngineBenchmarks& e) {
  const auto name = [&](const std::string& given, const char* kind) {
    return given.empty() ? "BM_" + e.family + kind : given;
  };
  for (const BenchmarkVariant& v : e.variants) {
    auto* b = benchmark::RegisterBenchmark(
        name(e.interface_name, "Interface").c_str(), [e, v](benchmark::State& state) {
          EngineT concrete;
          Engine& engine = concrete;  // every call through the interface
          engine.reset(rolling_scene(e.start), v.settings);
          for (int i = 0; i < e.warm_up_steps; ++i) engine.step();
          for (auto _ : state) {
            engine.step();
            benchmark::DoNotOptimize(engine.observe());
          }
          state.SetItemsProcessed(state.iterations());
          detail::finish_case(state, &engine, v.label);
        });
    detail::name_case(b, e, v, v.iterations);
  }
  if (!e.step_only_name.empty()) {
    for (const BenchmarkVariant& v : e.variants) {
      auto* b =
          benchmark::RegisterBenchmark(e.step_only_name.c_str(), [e, v](benchmark::State& state) {
            EngineT concrete;
            Engine& engine = concrete;
            engine.reset(rolling_scene(e.start), v.settings);
            for (int i = 0; i < e.warm_up_steps; ++i) engine.step();
            for (auto _ : state) engine.step();
            state.SetItemsProcessed(state.iterations());
            detail::finish_case(state, &engine, v.label);
          });
      detail::name_case(b, e, v, v.iterations);
    }
  }
  for (const BenchmarkVariant& v : e.variants) {
    auto* b = benchmark::RegisterBenchmark(name(e.bare_name, "Bare").c_str(),
                                           [e, v](benchmark::State& state) {
                                             Bare bare(rolling_scene(e.start), v.settings);
                                             for (int i = 0; i < e.warm_up_steps; ++i) bare.step();
                                             for (auto _ : state)
                                               benchmark::DoNotOptimize(bare.step());
                                             state.SetItemsProcessed(state.iterations());
                                             detail::finish_case(state, nullptr, v.label);
                                           });
    detail::name_case(b, e, v, v.iterations);
  }
  for (const BenchmarkVariant& v : e.variants) {
    auto* b = benchmark::RegisterBenchmark(
        name(e.overhead_name, "AdapterOverhead").c_str(), [e, v](benchmark::State& state) {
          const Scene scene = rolling_scene(e.start);
          EngineT concrete;
          Engine& engine = concrete;
          engine.reset(scene, v.settings);
          Bare bare(scene, v.settings);
          measure_adapter_overhead(state, engine, bare, e.warm_up_steps, e.overhead_block);
          detail::finish_case(state, &engine, v.label);
        });
    detail::name_case(b, e, v, v.overhead_iterations);
  }
}

// Google Benchmark's main, after the cases are registered.
inline int run_benchmarks(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace whirlbench::engines
