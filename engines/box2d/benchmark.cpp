// Steps per second of the Box2D scene through the Engine interface, and through a bare loop of
// the same Box2D calls (the bending force, the spin, b2World::Step, the listener's impulse), for
// each bore. The adapter's overhead is the ratio of the two (interface time per step / bare time
// per step - 1): BM_Box2dAdapterOverhead measures it directly, interleaving both loops; the
// separate cases give each loop's steps per second.
//
// Load: the documented SI scene (Scene::from_scaled with the default ScaledParameters: mu = 0.2,
// eta = 0.1, xi = 0.1, omega_bar = 2 > omega_bar_lim = 1.618, kappa = 1e4) started rolling at
// its static penetration, so the wall contact is live (the rigid contact bounces at the step
// scale: most steps carry an impulse); h = T/50, 50 velocity iterations. The faceted bore has 360
// facets.
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>

#include "engine_impl.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/core/precession.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/benchmark_support.hpp"

namespace {

using whirlbench::Scene;
using whirlbench::engines::BoreKind;
using whirlbench::engines::EngineSettings;
namespace wb2 = whirlbench::engines::box2d;

Scene rolling_scene() {
  Scene s = Scene::from_scaled(whirlbench::ScaledParameters{});
  const double rho_bar = whirlbench::static_contact_radius(s.omega_bar(), s.kappa());
  s.initial.rho = rho_bar * s.gap();
  s.initial.theta = 0.0;
  s.initial.rho_dot = 0.0;
  s.initial.theta_dot = s.disk_radius * std::abs(s.spin) / s.initial.rho;  // rolling
  return s;
}

EngineSettings settings_for(BoreKind bore) {
  EngineSettings es;
  es.bore = bore;
  es.facets = 360;
  es.solver_iterations = 50;
  return es;
}

// The bare loop: the adapter's Box2D calls and nothing else (no Sample, no checks, no virtual
// call).
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es)
      : scene_(s), iterations_(es.solver_iterations) {
    h_ = es.resolved_time_step(s);
    wb2::build_world(w_, s, es, whirlbench::restitution_coefficient(s.contact_damping));
  }
  double step() {
    const b2Vec2 p = w_.disk->GetPosition();
    const b2Vec2 v = w_.disk->GetLinearVelocity();
    const auto f = scene_.bending_force(p.x, p.y, v.x, v.y);
    w_.disk->ApplyForceToCenter(b2Vec2(static_cast<float>(f.x), static_cast<float>(f.y)), true);
    w_.disk->SetAngularVelocity(static_cast<float>(scene_.spin));
    w_.contacts.begin_step();
    w_.world->Step(static_cast<float>(h_), iterations_, wb2::kPositionIterations);
    return w_.contacts.impulse_x();
  }

 private:
  Scene scene_;
  int iterations_;
  double h_ = 0.0;
  wb2::Box2dWorld w_;
};

constexpr int kWarmUpSteps = 1000;  // past the start

void BM_Box2dInterface(benchmark::State& state) {
  const auto bore = state.range(0) == 0 ? BoreKind::exact : BoreKind::faceted;
  wb2::Box2dEngine concrete;
  whirlbench::engines::Engine& engine = concrete;  // every call through the interface
  engine.reset(rolling_scene(), settings_for(bore));
  for (int i = 0; i < kWarmUpSteps; ++i) engine.step();
  for (auto _ : state) {
    engine.step();
    benchmark::DoNotOptimize(engine.observe());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Box2dBare(benchmark::State& state) {
  const auto bore = state.range(0) == 0 ? BoreKind::exact : BoreKind::faceted;
  BareScene scene(rolling_scene(), settings_for(bore));
  for (int i = 0; i < kWarmUpSteps; ++i) scene.step();
  for (auto _ : state) benchmark::DoNotOptimize(scene.step());
  state.SetItemsProcessed(state.iterations());
}

void BM_Box2dAdapterOverhead(benchmark::State& state) {
  const auto bore = state.range(0) == 0 ? BoreKind::exact : BoreKind::faceted;
  const Scene scene = rolling_scene();
  const EngineSettings settings = settings_for(bore);
  wb2::Box2dEngine concrete;
  whirlbench::engines::Engine& engine = concrete;
  engine.reset(scene, settings);
  BareScene bare(scene, settings);
  whirlbench::engines::measure_adapter_overhead(state, engine, bare, kWarmUpSteps);
  state.counters["contact_points"] = engine.observe().contact_points;
}

// Argument: bore (0 exact, 1 faceted).
void bores(benchmark::internal::Benchmark* b) {
  b->ArgNames({"faceted"});
  b->Arg(0);
  b->Arg(1);
}

BENCHMARK(BM_Box2dInterface)->Apply(bores);
BENCHMARK(BM_Box2dBare)->Apply(bores);
BENCHMARK(BM_Box2dAdapterOverhead)->Apply(bores);

}  // namespace

BENCHMARK_MAIN();
