// Siconos' micro-benchmark (engines/include/whirlbench/engines/benchmark_support.hpp): steps per
// second through the Engine interface and through a bare loop of the same Siconos calls, and the
// adapter's overhead from both loops interleaved, for each one-step solver (Lemke, NSGS), on the
// documented scene rolling on the wall (rho = R - r: the rigid limit has no static penetration);
// h = T/50, T = pi sqrt(M/K).
#include <SolverOptions.h>

#include <SiconosKernel.hpp>
#include <memory>

#include "blas_threads.hpp"
#include "bore.hpp"
#include "engine_impl.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/benchmark_support.hpp"

namespace whirlbench::engines::siconos {
namespace {

// The bare loop: the adapter's Siconos calls and nothing else (no Sample, no checks, no virtual
// call).
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es) : spin_(s.spin) {
    use_one_blas_thread();  // as the adapter's reset() does: the same native calls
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
    mass->setValue(2, 2, kSpinInertiaFactor * M * r * r);
    auto K = std::make_shared<SimpleMatrix>(3, 3);
    K->zero();
    K->setValue(0, 0, M * wB * wB);
    K->setValue(1, 1, M * wB * wB);
    auto C = std::make_shared<SimpleMatrix>(3, 3);
    C->zero();
    C->setValue(0, 0, 2.0 * xi * wB * M);
    C->setValue(1, 1, 2.0 * xi * wB * M);
    disk_ = std::make_shared<LagrangianLinearTIDS>(q0, v0, mass, K, C);
    auto relation = std::make_shared<ExactBoreRelation>(s.bore_radius, r);
    auto law = std::make_shared<NewtonImpactFrictionNSL>(
        whirlbench::restitution_coefficient(s.contact_damping), 0.0, s.friction, 2);
    wall_ = std::make_shared<Interaction>(law, relation);
    auto system = std::make_shared<NonSmoothDynamicalSystem>(0.0, kHorizon);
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

}  // namespace

// The variants (benchmark_support.hpp registers their cases).
void register_benchmarks() {
  EngineBenchmarks b("Siconos", {"nsgs"});
  b.start = RollingStart::on_wall;
  for (int nsgs : {0, 1}) {
    b.variants.emplace_back(std::vector<std::int64_t>{nsgs},
                            benchmark_settings(BoreKind::exact, nsgs ? "nsgs" : "lemke"));
  }
  register_engine_benchmarks<SiconosEngine, BareScene>(b);
}

}  // namespace whirlbench::engines::siconos

int main(int argc, char** argv) {
  whirlbench::engines::siconos::register_benchmarks();
  return whirlbench::engines::run_benchmarks(argc, argv);
}
