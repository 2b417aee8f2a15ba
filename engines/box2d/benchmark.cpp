// Box2D's micro-benchmark (engines/include/whirlbench/engines/benchmark_support.hpp): steps per
// second through the Engine interface and through a bare loop of the same Box2D calls (the
// bending force, the spin, b2World::Step, the listener's impulse), and the adapter's overhead from
// both loops interleaved, for each bore (exact, 360 facets), on the documented scene rolling at
// its static penetration, so the wall contact is live (the rigid contact bounces at the step
// scale: most steps carry an impulse); 50 velocity iterations.
#include "engine_impl.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/benchmark_support.hpp"

namespace whirlbench::engines::box2d {
namespace {

// The bare loop: the adapter's Box2D calls and nothing else (no Sample, no checks, no virtual
// call).
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es)
      : scene_(s), iterations_(es.solver_iterations) {
    h_ = es.resolved_time_step(s);
    build_world(w_, s, es, whirlbench::restitution_coefficient(s.contact_damping));
  }
  double step() {
    const b2Vec2 p = w_.disk->GetPosition();
    const b2Vec2 v = w_.disk->GetLinearVelocity();
    const auto f = scene_.bending_force(p.x, p.y, v.x, v.y);
    w_.disk->ApplyForceToCenter(b2Vec2(static_cast<float>(f.x), static_cast<float>(f.y)), true);
    w_.disk->SetAngularVelocity(static_cast<float>(scene_.spin));
    w_.contacts.begin_step();
    w_.world->Step(static_cast<float>(h_), iterations_, kPositionIterations);
    return w_.contacts.impulse_x();
  }

 private:
  Scene scene_;
  int iterations_;
  double h_ = 0.0;
  Box2dWorld w_;
};

}  // namespace

// The variants (benchmark_support.hpp registers their cases).
void register_benchmarks() {
  EngineBenchmarks b("Box2d", {"faceted"});
  for (int faceted : {0, 1}) {
    b.variants.emplace_back(std::vector<std::int64_t>{faceted},
                            benchmark_settings(faceted ? BoreKind::faceted : BoreKind::exact));
  }
  register_engine_benchmarks<Box2dEngine, BareScene>(b);
}

}  // namespace whirlbench::engines::box2d

int main(int argc, char** argv) {
  whirlbench::engines::box2d::register_benchmarks();
  return whirlbench::engines::run_benchmarks(argc, argv);
}
