// Bullet's micro-benchmark (engines/include/whirlbench/engines/benchmark_support.hpp): steps per
// second through the Engine interface (BM_InterfaceStepObserve, and BM_InterfaceStep with no
// observe()) and through a bare loop of the same Bullet calls on the same world (BM_BareLoop), and
// the adapter's overhead from both loops interleaved in blocks of 500 steps (BM_AdapterOverhead),
// for each bore, on the documented scene rolling on the wall (rho = R - r), 50 solver iterations.
// Rates are per CPU second (Google Benchmark's default), which a loaded machine disturbs least.
//   whirlbench_benchmark_bullet --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include "engine_impl.hpp"
#include "whirlbench/engines/benchmark_support.hpp"

namespace whirlbench::engines::bullet {
namespace {

// The same calls BulletEngine::step() makes, written out against the native world the adapter
// builds (its own instance, stepped only here).
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es) : scene_(s) {
    builder_.reset(s, es);
    disk_ = builder_.native().disk.get();
    world_ = builder_.native().world.get();
    h_ = static_cast<btScalar>(builder_.time_step());
  }
  double step() {
    const btVector3& p = disk_->getCenterOfMassPosition();
    const btVector3& v = disk_->getLinearVelocity();
    const whirlbench::PlanarForce f = scene_.bending_force(p.x(), p.y(), v.x(), v.y());
    disk_->applyCentralForce(btVector3(static_cast<btScalar>(f.x), static_cast<btScalar>(f.y), 0));
    disk_->setAngularVelocity(btVector3(0, 0, static_cast<btScalar>(scene_.spin)));
    world_->stepSimulation(h_, 0, h_);
    return disk_->getCenterOfMassPosition().x();
  }

 private:
  Scene scene_;
  BulletEngine builder_;
  btRigidBody* disk_ = nullptr;
  btDiscreteDynamicsWorld* world_ = nullptr;
  btScalar h_ = 0;
};

// The exact bore: as many steps as the timer needs. The faceted bore costs hundreds of times more
// per step and its cost varies with the (chattering) motion, so every case times the same first
// kFacetedSteps steps after the warm-up.
constexpr long kFacetedSteps = 2000;
constexpr int kBlock = 500;

}  // namespace

// The variants (benchmark_support.hpp registers their cases).
void register_benchmarks() {
  EngineBenchmarks b("Bullet");
  b.start = RollingStart::on_wall;
  b.warm_up_steps = 200;
  b.overhead_block = kBlock;
  b.interface_name = "BM_InterfaceStepObserve";
  b.bare_name = "BM_BareLoop";
  b.overhead_name = "BM_AdapterOverhead";
  b.step_only_name = "BM_InterfaceStep";
  b.variants.emplace_back(std::vector<std::int64_t>{0}, benchmark_settings(BoreKind::exact),
                          "exact bore");
  b.variants.emplace_back(std::vector<std::int64_t>{1}, benchmark_settings(BoreKind::faceted),
                          "faceted bore, 360 facets");
  b.variants.back().iterations = kFacetedSteps;
  b.variants.back().overhead_iterations = kFacetedSteps / kBlock;
  register_engine_benchmarks<BulletEngine, BareScene>(b);
}

}  // namespace whirlbench::engines::bullet

int main(int argc, char** argv) {
  whirlbench::engines::bullet::register_benchmarks();
  return whirlbench::engines::run_benchmarks(argc, argv);
}
