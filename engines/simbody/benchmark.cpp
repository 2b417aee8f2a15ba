// Simbody's micro-benchmark (engines/include/whirlbench/engines/benchmark_support.hpp): steps per
// second through the Engine interface and through a bare loop of the same Simbody calls, and the
// adapter's overhead from both loops interleaved (50 blocks), for each variant, on the documented
// scene rolling at its static penetration, exact bore (Simbody has no faceted one), vt = 1e-3 m/s
// (the default).
#include <cmath>
#include <memory>
#include <string>

#include "engine_impl.hpp"
#include "whirlbench/engines/benchmark_support.hpp"

namespace whirlbench::engines::simbody {
namespace {

// The bare loop: the native scene the adapter builds (the same function), stepped, with the
// contact force read as the adapter reads it; no Sample, no checks, no virtual call.
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es) {
    NativeOptions o;
    o.variant = es.variant == std::string("semi_explicit_euler") ? Variant::semi_explicit_euler
                : es.variant == std::string("error_controlled")  ? Variant::error_controlled
                : es.variant == std::string("hertz")             ? Variant::hertz
                                                                 : Variant::rk_merson;
    o.time_step = es.resolved_time_step(s);
    o.transition_speed = kDefaultTransitionSpeed;
    o.accuracy = kDefaultAccuracy;
    if (o.variant == Variant::hertz) {
      o.hertz = fit_hertz(s.mass, s.contact_stiffness, s.contact_damping,
                          kHertzFitSpeed * s.disk_radius * std::abs(s.spin),
                          s.disk_radius * s.bore_radius / (s.bore_radius - s.disk_radius), 0.0);
    }
    native_ = build_native_scene(s, o);
  }
  double step() {
    native_->step();
    const SimTK::State& st = native_->state();
    double fx = 0.0;
    const int n = native_->contact.getNumContactForces(st);
    for (int i = 0; i < n; ++i)
      fx += native_->contact.getContactForce(st, i).getForceOnSurface2()[1][0];
    return fx + native_->disk.getOneQ(st, 1);
  }

 private:
  std::unique_ptr<NativeScene> native_;
};

}  // namespace

// The variants (benchmark_support.hpp registers their cases).
void register_benchmarks() {
  EngineBenchmarks b("Simbody");
  const char* const variants[] = {"rk_merson", "semi_explicit_euler", "error_controlled", "hertz"};
  for (int v = 0; v < 4; ++v) {
    b.variants.emplace_back(std::vector<std::int64_t>{v},
                            benchmark_settings(BoreKind::exact, variants[v]), variants[v]);
    b.variants.back().overhead_iterations = 50;
  }
  register_engine_benchmarks<SimbodyEngine, BareScene>(b);
}

}  // namespace whirlbench::engines::simbody

int main(int argc, char** argv) {
  whirlbench::engines::simbody::register_benchmarks();
  return whirlbench::engines::run_benchmarks(argc, argv);
}
