// ODE's micro-benchmark (engines/include/whirlbench/engines/benchmark_support.hpp): steps per
// second through the Engine interface and through a bare loop of the same ODE calls, and the
// adapter's overhead from both loops interleaved, for each bore (exact, 360 facets) and stepper
// (dWorldStep, dWorldQuickStep), on the documented scene rolling at its static penetration.
#include <ode/ode.h>

#include <array>
#include <cmath>
#include <cstring>
#include <memory>

#include "bore.hpp"
#include "engine_impl.hpp"
#include "whirlbench/engines/benchmark_support.hpp"
#include "whirlbench/engines/contact_mapping.hpp"

namespace whirlbench::engines::ode {
namespace {

// The bare loop: the adapter's ODE calls and nothing else (no Sample, no checks, no virtual call).
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es)
      : scene_(s), quickstep_(es.variant == "quickstep") {
    ensure_ode_initialised();
    h_ = es.resolved_time_step(s);
    const auto sd =
        effective_spring_damper(es.mapping, s.contact_stiffness, s.contact_damping, s.mass, h_);
    ec_ = erp_cfm(sd, h_);
    dRandSetSeed(kRandomSeed);
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0.0, 0.0, 0.0);
    dWorldSetAutoDisableFlag(world_, 0);
    dWorldSetContactMaxCorrectingVel(world_, dInfinity);
    dWorldSetContactSurfaceLayer(world_, 0.0);
    dWorldSetQuickStepNumIterations(world_, es.solver_iterations);
    group_ = dJointGroupCreate(0);
    body_ = dBodyCreate(world_);
    const double I = kSpinInertiaFactor * s.mass * s.disk_radius * s.disk_radius;
    dMass m;
    dMassSetParameters(&m, s.mass, 0.0, 0.0, 0.0, I, I, I, 0.0, 0.0, 0.0);
    dBodySetMass(body_, &m);
    dBodySetAutoDisableFlag(body_, 0);
    dBodySetGyroscopicMode(body_, 0);
    const double thickness = kDiskThicknessFactor * s.disk_radius;
    geom_ = dCreateCylinder(nullptr, s.disk_radius, thickness);
    dGeomSetBody(geom_, body_);
    dJointAttach(dJointCreatePlane2D(world_, nullptr), body_, nullptr);
    if (es.bore == BoreKind::exact) {
      bore_ = std::make_unique<ExactBore>(s.bore_radius);
    } else {
      bore_ =
          std::make_unique<FacetedBore>(s.bore_radius, es.facets, kWallHeightFactor * thickness);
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
    const int n = dCollide(geom_, bore_->geom(), kMaxContacts, contacts_.data(),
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
  ErpCfm ec_{};
  dWorldID world_ = nullptr;
  dJointGroupID group_ = nullptr;
  dBodyID body_ = nullptr;
  dGeomID geom_ = nullptr;
  std::unique_ptr<Bore> bore_;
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
