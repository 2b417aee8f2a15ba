// Steps per second of the ODE scene through the Engine interface, and through a bare loop of the
// same ODE calls, for each bore and stepper. The adapter's overhead is the ratio of the two
// (interface time per step / bare time per step - 1): BM_OdeAdapterOverhead measures it directly,
// interleaving both loops; the separate cases give each loop's steps per second.
//
// Load: the documented SI scene (Scene::from_scaled with the default ScaledParameters: mu = 0.2,
// eta = 0.1, xi = 0.1, omega_bar = 2 > omega_bar_lim = 1.618, kappa = 1e4) started in rolling
// precession at its static penetration, so every step carries the wall contact; h = T/50, matched
// mapping. The faceted bore has 360 facets.
#include <benchmark/benchmark.h>
#include <ode/ode.h>

#include <array>
#include <cmath>
#include <cstring>
#include <ctime>
#include <memory>

#include "bore.hpp"
#include "engine_impl.hpp"
#include "whirlbench/core/precession.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/benchmark_support.hpp"
#include "whirlbench/engines/contact_mapping.hpp"

namespace {

using whirlbench::Scene;
using whirlbench::engines::BoreKind;
using whirlbench::engines::ContactMapping;
using whirlbench::engines::EngineSettings;
namespace wode = whirlbench::engines::ode;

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

EngineSettings settings_for(BoreKind bore, bool quickstep) {
  EngineSettings es;
  es.mapping = ContactMapping::matched;
  es.bore = bore;
  es.facets = 360;
  es.solver_iterations = 50;
  es.variant = quickstep ? "quickstep" : "step";
  return es;
}

// The bare loop: the adapter's ODE calls and nothing else (no Sample, no checks, no virtual call).
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es)
      : scene_(s), quickstep_(es.variant == "quickstep") {
    wode::ensure_ode_initialised();
    h_ = es.resolved_time_step(s);
    const auto sd = whirlbench::engines::effective_spring_damper(es.mapping, s.contact_stiffness,
                                                                 s.contact_damping, s.mass, h_);
    ec_ = whirlbench::engines::erp_cfm(sd, h_);
    dRandSetSeed(wode::kRandomSeed);
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0.0, 0.0, 0.0);
    dWorldSetAutoDisableFlag(world_, 0);
    dWorldSetContactMaxCorrectingVel(world_, dInfinity);
    dWorldSetContactSurfaceLayer(world_, 0.0);
    dWorldSetQuickStepNumIterations(world_, es.solver_iterations);
    group_ = dJointGroupCreate(0);
    body_ = dBodyCreate(world_);
    const double I = wode::kSpinInertiaFactor * s.mass * s.disk_radius * s.disk_radius;
    dMass m;
    dMassSetParameters(&m, s.mass, 0.0, 0.0, 0.0, I, I, I, 0.0, 0.0, 0.0);
    dBodySetMass(body_, &m);
    dBodySetAutoDisableFlag(body_, 0);
    dBodySetGyroscopicMode(body_, 0);
    const double thickness = wode::kDiskThicknessFactor * s.disk_radius;
    geom_ = dCreateCylinder(nullptr, s.disk_radius, thickness);
    dGeomSetBody(geom_, body_);
    dJointAttach(dJointCreatePlane2D(world_, nullptr), body_, nullptr);
    if (es.bore == BoreKind::exact) {
      bore_ = std::make_unique<wode::ExactBore>(s.bore_radius);
    } else {
      bore_ = std::make_unique<wode::FacetedBore>(s.bore_radius, es.facets,
                                                  wode::kWallHeightFactor * thickness);
    }
    const double v = s.initial.rho * s.initial.theta_dot;
    dBodySetPosition(body_, s.initial.rho, 0.0, 0.0);
    dBodySetLinearVel(body_, 0.0, v, 0.0);
  }
  ~BareScene() {
    bore_.reset();
    dGeomDestroy(geom_);
    dJointGroupDestroy(group_);
    dWorldDestroy(world_);
  }
  BareScene(const BareScene&) = delete;
  BareScene& operator=(const BareScene&) = delete;

  double step() {
    const dReal* p = dBodyGetPosition(body_);
    const dReal* v = dBodyGetLinearVel(body_);
    const whirlbench::PlanarForce f = scene_.bending_force(p[0], p[1], v[0], v[1]);
    dBodyAddForce(body_, f.x, f.y, 0.0);
    dBodySetAngularVel(body_, 0.0, 0.0, scene_.spin);
    const int n = dCollide(geom_, bore_->geom(), wode::kMaxContacts, contacts_.data(),
                           static_cast<int>(sizeof(dContactGeom)));
    for (int i = 0; i < n; ++i) {
      dContact c;
      std::memset(&c, 0, sizeof c);
      c.geom = contacts_[static_cast<std::size_t>(i)];
      c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1 | dContactMu2;
      c.surface.mu = scene_.friction;
      c.surface.soft_erp = ec_.erp;
      c.surface.soft_cfm = ec_.cfm * static_cast<double>(n);  // K and c shared among n points
      const double tx = -c.geom.normal[1], ty = c.geom.normal[0], t = std::hypot(tx, ty);
      if (t > 1.0e-9) {
        c.surface.mode |= dContactFDir1;
        c.fdir1[0] = tx / t;
        c.fdir1[1] = ty / t;
      }
      dJointID j = dJointCreateContact(world_, group_, &c);
      dJointAttach(j, body_, nullptr);
      dJointSetFeedback(j, &feedback_[static_cast<std::size_t>(i)]);
    }
    if (quickstep_) {
      dWorldQuickStep(world_, h_);
    } else {
      dWorldStep(world_, h_);
    }
    double fx = 0.0;
    for (int i = 0; i < n; ++i) fx += feedback_[static_cast<std::size_t>(i)].f1[0];
    dJointGroupEmpty(group_);
    return fx;
  }

 private:
  Scene scene_;
  bool quickstep_;
  double h_ = 0.0;
  whirlbench::engines::ErpCfm ec_{};
  dWorldID world_ = nullptr;
  dJointGroupID group_ = nullptr;
  dBodyID body_ = nullptr;
  dGeomID geom_ = nullptr;
  std::unique_ptr<wode::Bore> bore_;
  std::array<dContactGeom, wode::kMaxContacts> contacts_{};
  std::array<dJointFeedback, wode::kMaxContacts> feedback_{};
};

constexpr int kWarmUpSteps = 1000;  // past the start, into steady rolling

void BM_OdeInterface(benchmark::State& state) {
  const auto bore = state.range(0) == 0 ? BoreKind::exact : BoreKind::faceted;
  const bool quickstep = state.range(1) != 0;
  wode::OdeEngine concrete;
  whirlbench::engines::Engine& engine = concrete;  // every call through the interface
  engine.reset(rolling_scene(), settings_for(bore, quickstep));
  for (int i = 0; i < kWarmUpSteps; ++i) engine.step();
  for (auto _ : state) {
    engine.step();
    benchmark::DoNotOptimize(engine.observe());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["contacts"] = engine.observe().contact_points;
}

void BM_OdeBare(benchmark::State& state) {
  const auto bore = state.range(0) == 0 ? BoreKind::exact : BoreKind::faceted;
  const bool quickstep = state.range(1) != 0;
  BareScene scene(rolling_scene(), settings_for(bore, quickstep));
  for (int i = 0; i < kWarmUpSteps; ++i) scene.step();
  for (auto _ : state) benchmark::DoNotOptimize(scene.step());
  state.SetItemsProcessed(state.iterations());
}

void BM_OdeAdapterOverhead(benchmark::State& state) {
  const auto bore = state.range(0) == 0 ? BoreKind::exact : BoreKind::faceted;
  const bool quickstep = state.range(1) != 0;
  const Scene scene = rolling_scene();
  const EngineSettings settings = settings_for(bore, quickstep);
  wode::OdeEngine concrete;
  whirlbench::engines::Engine& engine = concrete;
  engine.reset(scene, settings);
  BareScene bare(scene, settings);
  whirlbench::engines::measure_adapter_overhead(state, engine, bare, kWarmUpSteps);
}

// Arguments: {bore (0 exact, 1 faceted), stepper (0 dWorldStep, 1 dWorldQuickStep)}.
void bore_and_stepper(benchmark::internal::Benchmark* b) {
  b->ArgNames({"faceted", "quickstep"});
  for (int bore : {0, 1}) {
    for (int quick : {0, 1}) b->Args({bore, quick});
  }
}

BENCHMARK(BM_OdeInterface)->Apply(bore_and_stepper);
BENCHMARK(BM_OdeBare)->Apply(bore_and_stepper);
BENCHMARK(BM_OdeAdapterOverhead)->Apply(bore_and_stepper);

}  // namespace

BENCHMARK_MAIN();
