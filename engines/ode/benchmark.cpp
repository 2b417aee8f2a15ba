// ODE's micro-benchmark (engines/include/whirlbench/engines/benchmark_support.hpp): steps per
// second through the Engine interface and through a bare loop of the same ODE calls, and the
// adapter's overhead from both loops interleaved, for each bore (exact, 360 facets) and stepper
// (dWorldStep, dWorldQuickStep), on the documented scene rolling at its static penetration.
#include <ode/ode.h>

#include <array>
#include <cmath>
#include <memory>

#include "bore.hpp"
#include "engine_impl.hpp"
#include "whirlbench/engines/benchmark_support.hpp"
#include "whirlbench/engines/contact_mapping.hpp"

namespace whirlbench::engines::ode {
namespace {

// The bare loop: the native scene the adapter builds (the same function), stepped with the
// adapter's ODE calls and nothing else (no Sample, no checks, no virtual call).
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es)
      : scene_(s), quickstep_(es.variant == "quickstep") {
    h_ = es.resolved_time_step(s);
    const auto sd =
        effective_spring_damper(es.mapping, s.contact_stiffness, s.contact_damping, s.mass, h_);
    ec_ = erp_cfm(sd, h_);
    native_ = build_native_scene(s, es);
  }

  double step() {
    const dReal* p = dBodyGetPosition(native_->body);
    const dReal* v = dBodyGetLinearVel(native_->body);
    const whirlbench::PlanarForce f = scene_.bending_force(p[0], p[1], v[0], v[1]);
    dBodyAddForce(native_->body, f.x, f.y, 0.0);
    dBodySetAngularVel(native_->body, 0.0, 0.0, scene_.spin);
    const int n = dCollide(native_->disk_geom, native_->bore->geom(), kMaxContacts,
                           contacts_.data(), static_cast<int>(sizeof(dContactGeom)));
    attach_contacts(*native_, contacts_.data(), n, scene_.friction, ec_, feedback_.data());
    if (quickstep_) {
      dWorldQuickStep(native_->world, h_);
    } else {
      dWorldStep(native_->world, h_);
    }
    double fx = 0.0;
    for (int i = 0; i < n; ++i) fx += feedback_[static_cast<std::size_t>(i)].f1[0];
    dJointGroupEmpty(native_->contact_group);
    return fx;
  }

 private:
  Scene scene_;
  bool quickstep_;
  double h_ = 0.0;
  ErpCfm ec_{};
  std::unique_ptr<NativeScene> native_;
  std::array<dContactGeom, kMaxContacts> contacts_{};
  std::array<dJointFeedback, kMaxContacts> feedback_{};
};

}  // namespace

// The variants (benchmark_support.hpp registers their cases).
void register_benchmarks() {
  EngineBenchmarks b("Ode", {"faceted", "quickstep"});
  for (int faceted : {0, 1}) {
    for (int quick : {0, 1}) {
      b.variants.emplace_back(std::vector<std::int64_t>{faceted, quick},
                              benchmark_settings(faceted ? BoreKind::faceted : BoreKind::exact,
                                                 quick ? "quickstep" : "step"));
    }
  }
  register_engine_benchmarks<OdeEngine, BareScene>(b);
}

}  // namespace whirlbench::engines::ode

int main(int argc, char** argv) {
  whirlbench::engines::ode::register_benchmarks();
  return whirlbench::engines::run_benchmarks(argc, argv);
}
