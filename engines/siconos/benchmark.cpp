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
#include "native_scene.hpp"
#include "whirlbench/engines/benchmark_support.hpp"

namespace whirlbench::engines::siconos {
namespace {

// The bare loop: the native scene the adapter builds (the same function), stepped with the
// adapter's Siconos calls and nothing else (no Sample, no checks, no virtual call).
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es) : spin_(s.spin) {
    use_one_blas_thread();  // as the adapter's reset() does: the same native calls
    native_ = build_native_scene(s, es, es.resolved_time_step(s));
  }

  double step() {
    native_->simulation->computeOneStep();
    const double lambda_n = native_->wall->lambda(1)->getValue(0);
    native_->velocity->setValue(2, spin_);
    native_->simulation->nextStep();
    return lambda_n;
  }

 private:
  double spin_;
  std::unique_ptr<NativeScene> native_;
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
