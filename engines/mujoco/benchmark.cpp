// MuJoCo's micro-benchmark (engines/include/whirlbench/engines/benchmark_support.hpp): steps per
// second through the Engine interface and through a bare loop of the same MuJoCo calls, and the
// adapter's overhead from both loops interleaved, for each variant (compensated, native), on the
// documented scene rolling at its static penetration, exact bore (the only one MuJoCo has).
#include <mujoco/mujoco.h>

#include <memory>

#include "engine_impl.hpp"
#include "whirlbench/engines/benchmark_support.hpp"

namespace whirlbench::engines::mujoco {
namespace {

// The bare loop: the adapter's MuJoCo calls and nothing else (no Sample, no checks, no virtual
// call): the loads, then the compensated sequence or mj_step.
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es) : scene_(s), native_(es.variant == "native") {
    const double h = es.resolved_time_step(s);
    const auto contact =
        unit_spring_damper(es.mapping, s.contact_stiffness, s.contact_damping, s.mass, h);
    ns_ = build_native_scene(s, h, contact, es.solver_iterations);
  }

  double step() {
    mjModel* m = ns_->model;
    mjData* d = ns_->data;
    apply_bending_and_spin(scene_, d);
    if (native_) {
      mj_step(m, d);
    } else {
      compensated_step(m, d);
    }
    return d->ncon > 0 ? d->efc_force[d->contact[0].efc_address] : 0.0;
  }

 private:
  Scene scene_;
  bool native_;
  std::unique_ptr<NativeScene> ns_;
};

}  // namespace

// The variants (benchmark_support.hpp registers their cases).
void register_benchmarks() {
  EngineBenchmarks b("Mujoco", {"native"});
  for (int native : {0, 1}) {
    b.variants.emplace_back(std::vector<std::int64_t>{native},
                            benchmark_settings(BoreKind::exact, native ? "native" : "compensated"));
  }
  register_engine_benchmarks<MujocoEngine, BareScene>(b);
}

}  // namespace whirlbench::engines::mujoco

int main(int argc, char** argv) {
  whirlbench::engines::mujoco::register_benchmarks();
  return whirlbench::engines::run_benchmarks(argc, argv);
}
