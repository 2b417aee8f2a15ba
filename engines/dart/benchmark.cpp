// DART's micro-benchmark (engines/include/whirlbench/engines/benchmark_support.hpp): steps per
// second through the Engine interface and through a bare loop of the same DART calls, and the
// adapter's overhead from both loops interleaved, for each bore (exact, 360 facets) and variant
// (soft, kv, rigid), on the documented scene rolling at its static penetration.
#include <dart/constraint/ConstraintSolver.hpp>
#include <dart/dynamics/PlanarJoint.hpp>
#include <dart/dynamics/SphereShape.hpp>
#include <dart/dynamics/WeldJoint.hpp>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bore.hpp"
#include "engine_impl.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/benchmark_support.hpp"
#include "whirlbench/engines/contact_mapping.hpp"

namespace whirlbench::engines::dart_engine {
namespace {

namespace dd = ::dart::dynamics;
using ::dart::constraint::ContactConstraint;

// The bare loop: the adapter's DART calls and nothing else (no Sample, no checks, no virtual
// call): the same skeletons, bore contacts, constraints and World::step.
class BareScene {
 public:
  BareScene(const Scene& s, const EngineSettings& es) : scene_(s), variant_(es.variant) {
    h_ = es.resolved_time_step(s);
    if (variant_ != "rigid") {
      const auto sd =
          effective_spring_damper(es.mapping, s.contact_stiffness, s.contact_damping, s.mass, h_);
      const auto ec = erp_cfm(sd, h_);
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
    const double r = s.disk_radius, I = kSpinInertiaFactor * s.mass * r * r;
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
    std::unique_ptr<FacetedBore> faceted;
    std::shared_ptr<dd::Shape> geometry;
    if (es.bore == BoreKind::faceted) {
      faceted = std::make_unique<FacetedBore>(s.bore_radius, es.facets, kWallHeightFactor * r);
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
      bore_ = std::make_unique<ExactBore>(s.bore_radius, shape, wall_shape);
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
    ContactConstraint::setConstraintForceMixing(variant_ == "soft" ? n * cfm_one_ : kTinyCfm);
    auto solver = world_->getConstraintSolver();
    constraints_.clear();
    for (auto& c : contacts_) {
      std::shared_ptr<ContactConstraint> cc;
      if (variant_ == "kv") {
        cc = std::make_shared<NormalCompliantContactConstraint>(c, h_, n * cfm_one_, kTinyCfm);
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
  std::unique_ptr<Bore> bore_;
  std::vector<::dart::collision::Contact> contacts_;
  std::vector<std::shared_ptr<ContactConstraint>> constraints_;
};

}  // namespace

// The variants (benchmark_support.hpp registers their cases).
void register_benchmarks() {
  EngineBenchmarks b("Dart", {"faceted", "variant"});
  const char* const variants[] = {"soft", "kv", "rigid"};
  for (int faceted : {0, 1}) {
    for (int variant : {0, 1, 2}) {
      b.variants.emplace_back(
          std::vector<std::int64_t>{faceted, variant},
          benchmark_settings(faceted ? BoreKind::faceted : BoreKind::exact, variants[variant]));
    }
  }
  register_engine_benchmarks<DartEngine, BareScene>(b);
}

}  // namespace whirlbench::engines::dart_engine

int main(int argc, char** argv) {
  whirlbench::engines::dart_engine::register_benchmarks();
  return whirlbench::engines::run_benchmarks(argc, argv);
}
