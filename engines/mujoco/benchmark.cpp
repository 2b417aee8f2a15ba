// MuJoCo's micro-benchmark (engines/include/whirlbench/engines/benchmark_support.hpp): steps per
// second through the Engine interface and through a bare loop of the same MuJoCo calls, and the
// adapter's overhead from both loops interleaved, for each variant (compensated, native), on the
// documented scene rolling at its static penetration, exact bore (the only one MuJoCo has).
#include <mujoco/mujoco.h>

#include <memory>

#include "engine_impl.hpp"
#include "whirlbench/engines/benchmark_support.hpp"

namespace {

using whirlbench::Scene;
using whirlbench::engines::EngineSettings;
namespace wb = whirlbench::engines;
namespace wmj = whirlbench::engines::mujoco;

// The bare loop: the adapter's MuJoCo calls and nothing else (no Sample, no checks, no virtual
// call): the loads, then the compensated sequence or mj_step.
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es) : scene_(s), native_(es.variant == "native") {
    const double h = es.resolved_time_step(s);
    const auto contact = whirlbench::engines::unit_spring_damper(es.mapping, s.contact_stiffness,
                                                                 s.contact_damping, s.mass, h);
    ns_ = wmj::build_native_scene(s, h, contact, es.solver_iterations);
  }

  double step() {
    mjModel* m = ns_->model;
    mjData* d = ns_->data;
    wmj::apply_bending_and_spin(scene_, d);
    if (native_) {
      mj_step(m, d);
    } else {
      wmj::compensated_step(m, d);
    }
    return d->ncon > 0 ? d->efc_force[d->contact[0].efc_address] : 0.0;
  }

 private:
  Scene scene_;
  bool native_;
  std::unique_ptr<wmj::NativeScene> ns_;
};

}  // namespace

int main(int argc, char** argv) {
  wb::EngineBenchmarks b("Mujoco", {"native"});
  for (int native : {0, 1}) {
    b.variants.emplace_back(
        std::vector<std::int64_t>{native},
        wb::benchmark_settings(wb::BoreKind::exact, native ? "native" : "compensated"));
  }
  wb::register_engine_benchmarks<wmj::MujocoEngine, BareScene>(b);
  return wb::run_benchmarks(argc, argv);
}
