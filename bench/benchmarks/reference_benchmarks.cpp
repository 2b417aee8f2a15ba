// Speed of the exact reference (issue 2, "Speed"). Each case warms up, then times the steady part
// and reports items per second; what an "item" is, is said beside each case.
//   whirlbench_benchmarks --benchmark_filter=. --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

#include "whirlbench/core/flight_law.hpp"
#include "whirlbench/core/full_model.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/core/impact_map.hpp"
#include "whirlbench/core/precession.hpp"

namespace whirlbench {
namespace {

constexpr double kWarmUp = 0.2;  // seconds of untimed warm-up per case

// Inputs spread over the valid range, so that no single branch or cached value is measured.
std::vector<double> spread(double lo, double hi, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    v[i] = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1);
  }
  return v;
}

// Item: one evaluation of X(eta) (eq 7, branch-free form).
void BM_RestitutionCoefficient(benchmark::State& state) {
  const auto etas = spread(0.0, 0.95, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(restitution_coefficient(etas[i++ & 255]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RestitutionCoefficient)->MinWarmUpTime(kWarmUp);

// Item: one impact (u-, v-) -> (u+, v+), eqs 7-10, across all three regimes.
void BM_ApplyImpactLaw(benchmark::State& state) {
  const auto vs = spread(-1.0, 3.0, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(apply_impact_law(0.2, 0.1, 0.5, vs[i++ & 255]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ApplyImpactLaw)->MinWarmUpTime(kWarmUp);

// Item: one flight from just after an impact to the next impact (or to the proof that there is
// none), by the exact bracketed map or by the corrected Appendix B.
void BM_FlightMap(benchmark::State& state, FlightMethod method) {
  const auto us = spread(0.05, 1.0, 16);
  const auto vs = spread(-0.5, 1.5, 16);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 255;
    benchmark::DoNotOptimize(flight_map(0.05, 2.0, us[k & 15], vs[k >> 4], method));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_FlightMap, exact, FlightMethod::exact)->MinWarmUpTime(kWarmUp);
BENCHMARK_CAPTURE(BM_FlightMap, appendix_b, FlightMethod::appendix_b)->MinWarmUpTime(kWarmUp);

// Item: one impact of a sequence (impact law + flight map) in a run of a few hundred impacts from
// a first impact to the hand-over to continuous contact; "impacts" counts them per run (about 290:
// the restitution X(0.02) = 0.94 takes that many impacts to bring u from 1 to u_min = 1e-8).
void BM_ImpactSequence(benchmark::State& state) {
  const double mu = 0.2, eta = 0.02, xi = 0.01, omega_bar = 3.0, u0 = 1.0, v0 = 0.0;
  SequenceOptions options;
  options.keep_first = 0;
  long long impacts = 0;
  int per_run = 0;
  for (auto _ : state) {
    const SequenceResult r = impact_sequence(mu, eta, xi, omega_bar, u0, v0, options);
    per_run = r.impacts;
    impacts += r.impacts;
    benchmark::DoNotOptimize(r.tau);
  }
  state.SetItemsProcessed(impacts);
  state.counters["impacts"] = per_run;
}
BENCHMARK(BM_ImpactSequence)->MinWarmUpTime(kWarmUp)->Unit(benchmark::kMicrosecond);

// Item: one Section 4 evolution (case, phases, end) plus Omega_bar at one time, cycling through
// the cases of Fig 7.
void BM_PrecessionEvolution(benchmark::State& state) {
  const auto Omega0 = spread(1.05, 4.0, 64);
  std::size_t i = 0;
  for (auto _ : state) {
    const PrecessionEvolution e = precession_evolution(0.2, 0.1, 3.0, Omega0[i++ & 63]);
    benchmark::DoNotOptimize(e.Omega_bar_at(1.0));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PrecessionEvolution)->MinWarmUpTime(kWarmUp);

// Item: one contact of the full model (eqs 1-5) at kappa = 1e4 and rtol = 1e-10, integrated
// exactly through every event from just before a first impact to the outcome (rolling
// precession, declared as soon as the stick-phase certificate proves it); "contacts" counts them
// per run (about 57) and the time per iteration is one whole run.
void BM_Simulate(benchmark::State& state) {
  const ScaledParameters p{.mu = 0.2, .eta = 0.015, .xi = 0.01, .omega_bar = 3.0, .kappa = 1.0e4};
  IntegratorOptions options;
  options.rtol = 1.0e-10;
  const ModelState start = state_before_impact(p, 1.0, 0.0);
  long long contacts = 0;
  std::size_t per_run = 0;
  for (auto _ : state) {
    const ModelResult r = simulate(p, start, options);
    per_run = r.contacts.size();
    contacts += static_cast<long long>(r.contacts.size());
    benchmark::DoNotOptimize(r.tau_end);
  }
  state.SetItemsProcessed(contacts);
  state.counters["contacts"] = static_cast<double>(per_run);
}
BENCHMARK(BM_Simulate)->MinWarmUpTime(kWarmUp)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace whirlbench
