// Steps per second of the DART scene through the Engine interface, and through a bare loop of the
// same DART calls, for each bore and variant. The adapter's overhead is the ratio of the two
// (interface time per step / bare time per step - 1): BM_DartAdapterOverhead measures it directly,
// interleaving both loops; the separate cases give each loop's steps per second.
//
// Load: the documented SI scene (Scene::from_scaled with the default ScaledParameters: mu = 0.2,
// eta = 0.1, xi = 0.1, omega_bar = 2 > omega_bar_lim = 1.618, kappa = 1e4) started in rolling
// precession at its static penetration, so every step carries the wall contact; h = T/50, matched
// mapping. The faceted bore has 360 facets.
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <dart/constraint/ConstraintSolver.hpp>
#include <dart/dynamics/PlanarJoint.hpp>
#include <dart/dynamics/SphereShape.hpp>
#include <dart/dynamics/WeldJoint.hpp>
#include <memory>
#include <vector>

#include "bore.hpp"
#include "engine_impl.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/core/precession.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/benchmark_support.hpp"
#include "whirlbench/engines/contact_mapping.hpp"

namespace {

using whirlbench::Scene;
using whirlbench::engines::BoreKind;
using whirlbench::engines::ContactMapping;
using whirlbench::engines::EngineSettings;
namespace wd = whirlbench::engines::dart_engine;
namespace dd = ::dart::dynamics;
using ::dart::constraint::ContactConstraint;

const char* const kVariants[] = {"soft", "kv", "rigid"};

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

EngineSettings settings_for(BoreKind bore, int variant) {
  EngineSettings es;
  es.mapping = ContactMapping::matched;
  es.bore = bore;
  es.facets = 360;
  es.variant = kVariants[variant];
  return es;
}

// The bare loop: the adapter's DART calls and nothing else (no Sample, no checks, no virtual
// call): the same skeletons, bore contacts, constraints and World::step.
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es) : scene_(s), variant_(es.variant) {
    h_ = es.resolved_time_step(s);
    if (variant_ != "rigid") {
      const auto sd = whirlbench::engines::effective_spring_damper(es.mapping, s.contact_stiffness,
                                                                   s.contact_damping, s.mass, h_);
      const auto ec = whirlbench::engines::erp_cfm(sd, h_);
      erp_ = ec.erp;
      cfm_one_ = s.mass * ec.cfm / h_;
    }
    world_ = ::dart::simulation::World::create("bare");
    world_->setGravity(Eigen::Vector3d::Zero());
    world_->setTimeStep(h_);
    disk_ = dd::Skeleton::create("disk");
    auto pair = disk_->createJointAndBodyNodePair<dd::PlanarJoint>();
    pair.first->setXYPlane();
    body_ = pair.second;
    const double r = s.disk_radius, I = wd::kSpinInertiaFactor * s.mass * r * r;
    body_->setInertia(
        dd::Inertia(s.mass, Eigen::Vector3d::Zero(), Eigen::Vector3d(I, I, I).asDiagonal()));
    auto* shape = body_->createShapeNodeWith<dd::CollisionAspect, dd::DynamicsAspect>(
        std::make_shared<dd::SphereShape>(r));
    shape->getDynamicsAspect()->setPrimaryFrictionCoeff(0.0);
    shape->getDynamicsAspect()->setSecondaryFrictionCoeff(s.friction);
    shape->getDynamicsAspect()->setRestitutionCoeff(
        variant_ == "rigid" ? whirlbench::restitution_coefficient(s.contact_damping) : 0.0);
    world_->addSkeleton(disk_);
    wall_ = dd::Skeleton::create("wall");
    auto* wall_body = wall_->createJointAndBodyNodePair<dd::WeldJoint>().second;
    wall_->setMobile(false);
    std::unique_ptr<wd::FacetedBore> faceted;
    std::shared_ptr<dd::Shape> geometry;
    if (es.bore == BoreKind::faceted) {
      faceted =
          std::make_unique<wd::FacetedBore>(s.bore_radius, es.facets, wd::kWallHeightFactor * r);
      geometry = faceted->mesh();
    } else {
      geometry = std::make_shared<dd::SphereShape>(s.bore_radius);
    }
    auto* wall_shape =
        wall_body->createShapeNodeWith<dd::CollisionAspect, dd::DynamicsAspect>(geometry);
    wall_shape->getDynamicsAspect()->setFrictionCoeff(s.friction);
    wall_shape->getDynamicsAspect()->setRestitutionCoeff(1.0);
    if (faceted) {
      faceted->attach(shape, wall_shape);
      bore_ = std::move(faceted);
    } else {
      bore_ = std::make_unique<wd::ExactBore>(s.bore_radius, shape, wall_shape);
    }
    disk_->setPositions(Eigen::Vector3d(s.initial.rho, 0.0, 0.0));
    disk_->setVelocities(Eigen::Vector3d(0.0, s.initial.rho * s.initial.theta_dot, s.spin));
  }

  double step() {
    const Eigen::Vector3d p = body_->getWorldTransform().translation();
    const Eigen::Vector3d v = body_->getLinearVelocity();
    const auto f = scene_.bending_force(p.x(), p.y(), v.x(), v.y());
    body_->addExtForce(Eigen::Vector3d(f.x, f.y, 0.0));
    disk_->setVelocity(2, scene_.spin);
    bore_->contacts(p.x(), p.y(), scene_.disk_radius, contacts_);
    const double n = static_cast<double>(contacts_.empty() ? 1 : contacts_.size());
    ContactConstraint::setErrorAllowance(0.0);
    ContactConstraint::setMaxErrorReductionVelocity(std::numeric_limits<double>::infinity());
    ContactConstraint::setErrorReductionParameter(erp_);
    ContactConstraint::setConstraintForceMixing(variant_ == "soft" ? n * cfm_one_ : wd::kTinyCfm);
    auto solver = world_->getConstraintSolver();
    constraints_.clear();
    for (auto& c : contacts_) {
      std::shared_ptr<ContactConstraint> cc;
      if (variant_ == "kv") {
        cc = std::make_shared<wd::NormalCompliantContactConstraint>(c, h_, n * cfm_one_,
                                                                    wd::kTinyCfm);
      } else {
        cc = std::make_shared<ContactConstraint>(c, h_);
      }
      solver->addConstraint(cc);
      constraints_.push_back(cc);
    }
    world_->step();
    for (const auto& cc : constraints_) solver->removeConstraint(cc);
    double fx = 0.0;
    for (const auto& c : contacts_) fx += c.force.x();
    return fx;
  }

 private:
  Scene scene_;
  std::string variant_;
  double h_ = 0.0, erp_ = 0.0, cfm_one_ = 0.0;
  std::shared_ptr<::dart::simulation::World> world_;
  std::shared_ptr<dd::Skeleton> disk_, wall_;
  dd::BodyNode* body_ = nullptr;
  std::unique_ptr<wd::Bore> bore_;
  std::vector<::dart::collision::Contact> contacts_;
  std::vector<std::shared_ptr<ContactConstraint>> constraints_;
};

constexpr int kWarmUpSteps = 1000;  // past the start, into steady rolling

void BM_DartInterface(benchmark::State& state) {
  const auto bore = state.range(0) == 0 ? BoreKind::exact : BoreKind::faceted;
  wd::DartEngine concrete;
  whirlbench::engines::Engine& engine = concrete;  // every call through the interface
  engine.reset(rolling_scene(), settings_for(bore, static_cast<int>(state.range(1))));
  for (int i = 0; i < kWarmUpSteps; ++i) engine.step();
  for (auto _ : state) {
    engine.step();
    benchmark::DoNotOptimize(engine.observe());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["contacts"] = engine.observe().contact_points;
}

void BM_DartBare(benchmark::State& state) {
  const auto bore = state.range(0) == 0 ? BoreKind::exact : BoreKind::faceted;
  BareScene scene(rolling_scene(), settings_for(bore, static_cast<int>(state.range(1))));
  for (int i = 0; i < kWarmUpSteps; ++i) scene.step();
  for (auto _ : state) benchmark::DoNotOptimize(scene.step());
  state.SetItemsProcessed(state.iterations());
}

void BM_DartAdapterOverhead(benchmark::State& state) {
  const auto bore = state.range(0) == 0 ? BoreKind::exact : BoreKind::faceted;
  const Scene scene = rolling_scene();
  const EngineSettings settings = settings_for(bore, static_cast<int>(state.range(1)));
  wd::DartEngine concrete;
  whirlbench::engines::Engine& engine = concrete;
  engine.reset(scene, settings);
  BareScene bare(scene, settings);
  whirlbench::engines::measure_adapter_overhead(state, engine, bare, kWarmUpSteps);
}

// Arguments: {bore (0 exact, 1 faceted), variant (0 soft, 1 kv, 2 rigid)}.
void bore_and_variant(benchmark::internal::Benchmark* b) {
  b->ArgNames({"faceted", "variant"});
  for (int bore : {0, 1}) {
    for (int variant : {0, 1, 2}) b->Args({bore, variant});
  }
}

BENCHMARK(BM_DartInterface)->Apply(bore_and_variant);
BENCHMARK(BM_DartBare)->Apply(bore_and_variant);
BENCHMARK(BM_DartAdapterOverhead)->Apply(bore_and_variant);

}  // namespace

BENCHMARK_MAIN();
