// What every engine's micro-benchmark (engines/<name>/benchmark.cpp) shares with no native engine
// type: this thread's CPU clock and the adapter-overhead measurement, which steps the engine
// through the Engine interface and a bare loop of the same native calls side by side.
#pragma once

#include <benchmark/benchmark.h>

#include <ctime>

#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines {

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

// Both loops in one case: `warm_up_steps` of each first, then alternating blocks of
// kOverheadBlock steps, each block timed in this thread's CPU time, so that a machine whose load
// changes during the run biases neither side. Sets the counters interface_ns and bare_ns (per
// step) and overhead = (interface time per step) / (bare time per step) - 1. `bare` is any object
// whose step() runs the same native calls as the adapter's step() and returns a value to keep.
template <class Bare>
OverheadTimes measure_adapter_overhead(benchmark::State& state, Engine& engine, Bare& bare,
                                       int warm_up_steps) {
  for (int i = 0; i < warm_up_steps; ++i) {
    engine.step();
    bare.step();
  }
  OverheadTimes t;
  for (auto _ : state) {
    const double t0 = thread_cpu_seconds();
    for (int i = 0; i < kOverheadBlock; ++i) {
      engine.step();
      benchmark::DoNotOptimize(engine.observe());
    }
    const double t1 = thread_cpu_seconds();
    for (int i = 0; i < kOverheadBlock; ++i) benchmark::DoNotOptimize(bare.step());
    const double t2 = thread_cpu_seconds();
    t.interface_s += t1 - t0;
    t.bare_s += t2 - t1;
  }
  t.steps = static_cast<double>(state.iterations()) * kOverheadBlock;
  state.SetItemsProcessed(state.iterations() * 2 * kOverheadBlock);
  state.counters["interface_ns"] = 1.0e9 * t.interface_s / t.steps;
  state.counters["bare_ns"] = 1.0e9 * t.bare_s / t.steps;
  state.counters["overhead"] = t.interface_s / t.bare_s - 1.0;
  return t;
}

}  // namespace whirlbench::engines
