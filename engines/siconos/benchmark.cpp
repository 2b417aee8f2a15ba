// Steps per second of the Siconos scene through the Engine interface, and through a bare loop of
// the same Siconos calls, for each one-step solver. The adapter's overhead is the ratio of the two
// (interface time per step / bare time per step - 1): BM_SiconosAdapterOverhead measures it
// directly, interleaving both loops; the separate cases give each loop's steps per second.
//
// Load: the documented SI scene (Scene::from_scaled with the default ScaledParameters: mu = 0.2,
// eta = 0.1, xi = 0.1, omega_bar = 2 > omega_bar_lim = 1.618) started in rolling precession on
// the wall (rho = R - r: the rigid limit has no static penetration), so every step carries the
// wall contact; h = T/50, T = pi sqrt(M/K).
#include <SolverOptions.h>
#include <benchmark/benchmark.h>

#include <SiconosKernel.hpp>
#include <cmath>
#include <ctime>
#include <memory>

#include "blas_threads.hpp"
#include "bore.hpp"
#include "engine_impl.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/benchmark_support.hpp"

namespace {

using whirlbench::Scene;
using whirlbench::engines::EngineSettings;
namespace wsic = whirlbench::engines::siconos;

Scene rolling_scene() {
  Scene s = Scene::from_scaled(whirlbench::ScaledParameters{});
  s.initial.rho = s.gap();
  s.initial.theta = 0.0;
  s.initial.rho_dot = 0.0;
  // Rolling: rho theta_dot = r |omega| (conventions.hpp).
  s.initial.theta_dot = s.disk_radius * std::abs(s.spin) / s.initial.rho;
  return s;
}

EngineSettings settings_for(bool nsgs) {
  EngineSettings es;
  es.solver_iterations = 50;
  es.variant = nsgs ? "nsgs" : "lemke";
  return es;
}

// The bare loop: the adapter's Siconos calls and nothing else (no Sample, no checks, no virtual
// call).
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es) : spin_(s.spin) {
    wsic::use_one_blas_thread();  // as the adapter's reset() does: the same native calls
    const double h = es.resolved_time_step(s);
    const double M = s.mass, r = s.disk_radius, wB = s.bending_frequency, xi = s.bending_damping;
    auto q0 = std::make_shared<SiconosVector>(3);
    q0->zero();
    q0->setValue(0, s.initial.rho);
    auto v0 = std::make_shared<SiconosVector>(3);
    v0->zero();
    v0->setValue(1, s.initial.rho * s.initial.theta_dot);
    v0->setValue(2, s.spin);
    auto mass = std::make_shared<SimpleMatrix>(3, 3);
    mass->zero();
    mass->setValue(0, 0, M);
    mass->setValue(1, 1, M);
    mass->setValue(2, 2, wsic::kSpinInertiaFactor * M * r * r);
    auto K = std::make_shared<SimpleMatrix>(3, 3);
    K->zero();
    K->setValue(0, 0, M * wB * wB);
    K->setValue(1, 1, M * wB * wB);
    auto C = std::make_shared<SimpleMatrix>(3, 3);
    C->zero();
    C->setValue(0, 0, 2.0 * xi * wB * M);
    C->setValue(1, 1, 2.0 * xi * wB * M);
    disk_ = std::make_shared<LagrangianLinearTIDS>(q0, v0, mass, K, C);
    auto relation = std::make_shared<wsic::ExactBoreRelation>(s.bore_radius, r);
    auto law = std::make_shared<NewtonImpactFrictionNSL>(
        whirlbench::restitution_coefficient(s.contact_damping), 0.0, s.friction, 2);
    wall_ = std::make_shared<Interaction>(law, relation);
    auto system = std::make_shared<NonSmoothDynamicalSystem>(0.0, wsic::kHorizon);
    system->insertDynamicalSystem(disk_);
    system->link(wall_, disk_);
    auto osi = std::make_shared<MoreauJeanOSI>(0.5);
    auto td = std::make_shared<TimeDiscretisation>(0.0, h);
    auto problem = std::make_shared<FrictionContact>(
        2, es.variant == "nsgs" ? SICONOS_FRICTION_2D_NSGS : SICONOS_FRICTION_2D_LEMKE);
    if (es.variant == "nsgs") {
      problem->numericsSolverOptions()->iparam[SICONOS_IPARAM_MAX_ITER] = es.solver_iterations;
    }
    sim_ = std::make_shared<TimeStepping>(system, td, osi, problem);
    sim_->initialize();
  }

  double step() {
    sim_->computeOneStep();
    const double lambda_n = wall_->lambda(1)->getValue(0);
    disk_->velocity()->setValue(2, spin_);
    sim_->nextStep();
    return lambda_n;
  }

 private:
  double spin_;
  SP::LagrangianLinearTIDS disk_;
  SP::Interaction wall_;
  SP::TimeStepping sim_;
};

constexpr int kWarmUpSteps = 1000;  // past the start, into steady rolling

void BM_SiconosInterface(benchmark::State& state) {
  wsic::SiconosEngine concrete;
  whirlbench::engines::Engine& engine = concrete;  // every call through the interface
  engine.reset(rolling_scene(), settings_for(state.range(0) != 0));
  for (int i = 0; i < kWarmUpSteps; ++i) engine.step();
  for (auto _ : state) {
    engine.step();
    benchmark::DoNotOptimize(engine.observe());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["in_contact"] = engine.observe().contact_points > 0 ? 1 : 0;
}

void BM_SiconosBare(benchmark::State& state) {
  BareScene scene(rolling_scene(), settings_for(state.range(0) != 0));
  for (int i = 0; i < kWarmUpSteps; ++i) scene.step();
  for (auto _ : state) benchmark::DoNotOptimize(scene.step());
  state.SetItemsProcessed(state.iterations());
}

void BM_SiconosAdapterOverhead(benchmark::State& state) {
  const Scene scene = rolling_scene();
  const EngineSettings settings = settings_for(state.range(0) != 0);
  wsic::SiconosEngine concrete;
  whirlbench::engines::Engine& engine = concrete;
  engine.reset(scene, settings);
  BareScene bare(scene, settings);
  whirlbench::engines::measure_adapter_overhead(state, engine, bare, kWarmUpSteps);
}

// Argument: the one-step solver (0 Lemke, 1 NSGS).
void solvers(benchmark::internal::Benchmark* b) {
  b->ArgNames({"nsgs"});
  b->Arg(0);
  b->Arg(1);
}

BENCHMARK(BM_SiconosInterface)->Apply(solvers);
BENCHMARK(BM_SiconosBare)->Apply(solvers);
BENCHMARK(BM_SiconosAdapterOverhead)->Apply(solvers);

}  // namespace

BENCHMARK_MAIN();
