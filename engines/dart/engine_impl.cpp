#include "engine_impl.hpp"

#include <algorithm>
#include <cmath>
#include <dart/config.hpp>
#include <dart/constraint/ConstraintSolver.hpp>
#include <dart/dynamics/PlanarJoint.hpp>
#include <dart/dynamics/SphereShape.hpp>
#include <dart/dynamics/WeldJoint.hpp>
#include <limits>
#include <sstream>
#include <string>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"

namespace whirlbench::engines::dart_engine {

namespace {

namespace dd = ::dart::dynamics;
using ::dart::constraint::ContactConstraint;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The default is "soft", DART's own soft contact through ContactConstraint's ERP and CFM: it is
// what a DART user who wants a compliant wall of given K and c sets up with DART's public API
// (kv needs a subclass of DART's internals, rigid drops K). kv is the one with Coulomb friction
// and runs in the default suite beside it.
Variant parse_variant(const std::string& name) {
  if (name.empty() || name == "soft") return Variant::soft;
  if (name == "kv") return Variant::kv;
  if (name == "rigid") return Variant::rigid;
  throw InvalidParameter("variant", name,
                         "\"soft\" (DART's global ERP/CFM, the default), \"kv\" or \"rigid\"");
}

const char* to_text(Variant v) {
  switch (v) {
    case Variant::soft:
      return "soft";
    case Variant::kv:
      return "kv";
    case Variant::rigid:
      return "rigid";
  }
  return "?";
}

// DART's setters warn on ERP > 1 (and keep it) each time they are called: write only changes.
void set_erp(double v) {
  if (ContactConstraint::getErrorReductionParameter() != v)
    ContactConstraint::setErrorReductionParameter(v);
}
void set_cfm(double v) {
  if (ContactConstraint::getConstraintForceMixing() != v)
    ContactConstraint::setConstraintForceMixing(v);
}

}  // namespace

std::string dart_version() {
  return DART_VERSION;
}

NormalCompliantContactConstraint::NormalCompliantContactConstraint(
    ::dart::collision::Contact& contact, double time_step, double cfm_normal, double cfm_friction)
    : ContactConstraint(contact, time_step), cfm_normal_(cfm_normal), cfm_friction_(cfm_friction) {}

void NormalCompliantContactConstraint::applyUnitImpulse(std::size_t index) {
  row_ = index;
  ContactConstraint::applyUnitImpulse(index);
}

void NormalCompliantContactConstraint::getVelocityChange(double* vel, bool withCfm) {
  ContactConstraint::getVelocityChange(vel, false);
  // The diagonal of the row whose unit impulse was applied, as DART's own CFM does (relative).
  if (withCfm) vel[row_] *= 1.0 + (row_ == 0 ? cfm_normal_ : cfm_friction_);
}

DartEngine::~DartEngine() {
  bore_.reset();
}

namespace {

// The engine's description, fixed for the adapter's life (EngineAdapter::info()).
EngineInfo engine_info() {
  EngineInfo i;
  i.name = "dart";
  i.version = dart_version();
  i.precision = "float64";
  Capabilities soft;
  soft.coulomb_friction = false;  // the global CFM softens the friction rows too: no sticking
  // kv is not in the default suite (it runs with --engines dart:kv or dart:*, like every other
  // engine's further variants): DART's share of the default suite must stay within an engine's
  // budget, and the default variant's cases alone exceed it (measured with `whirlbench run
  // --engines reference,dart:soft,dart:kv`: 114 s of engine CPU for soft, 70 s for kv, two thirds
  // of each in the onset experiment).
  Capabilities kv;
  Capabilities rigid;
  rigid.contact_law = ContactLaw::rigid;
  i.variants = {
      {"soft",
       "DART's ContactConstraint with its global ERP/CFM from the mapping (the same CFM softens "
       "the friction rows: no sticking)",
       soft},
      {"kv",
       "a ContactConstraint subclass with the mapping's CFM on the normal row only: Coulomb "
       "friction",
       kv},
      {"rigid",
       "DART's impulsive contact: restitution X(eta), ERP 0.01 (DART's default), CFM 1e-9; no "
       "bounce below "
       "X u- = 0.1 m/s (DART's compile-time threshold)",
       rigid},
  };
  i.limitations = {
      "not thread-safe: ERP, CFM, error allowance and maximum error-reduction velocity are "
      "process-wide statics of DART's ContactConstraint (written before every step); never step "
      "two instances at once",
      "soft: the global CFM softens the friction rows as well: a sticking contact creeps, so "
      "sticking is lost (measured in the conformance suite's variant check)",
      "rigid: no bounce when X u- <= 0.1 m/s (DART_BOUNCING_VELOCITY_THRESHOLD, compile-time): "
      "an impact sequence ends in a plastic contact once the approach speed falls below "
      "0.1 m/s / X",
      "rigid: the normal row holds the velocity along the step's start normal, so rolling on the "
      "bore drifts outward by h^2 V^2 / (2 (R - r)) a step; ERP 0.01 (DART's default) holds the "
      "penetration at that over 0.01: 7.8e-4 m at h = T/5, V = 2 m/s (engines_test_rigid_"
      "conformance RollingContactDepthDoesNotDrift; with ERP 0 it grew by 1.1e-2 m a second)",
      "spin imposed by an inertia of 1e12 M r^2 reset to omega before every step: the friction "
      "row's effective mass is M (1 + 1e-12)",
      "bending force explicit: evaluated from the state at the start of each step",
      "faceted bore: contacts from DART's FCL sphere-mesh collision; K' and c' shared among the "
      "step's contact points (K'/n, c'/n each)",
  };
  i.thread_safe = false;
  return i;
}

}  // namespace

DartEngine::DartEngine() : EngineAdapter(engine_info()) {}

void DartEngine::reset(const Scene& scene, const EngineSettings& settings) {
  validate(scene);
  const Variant variant = parse_variant(settings.variant);
  const double h = checked_time_step(scene, settings);
  require_facets(settings);
  SpringDamper sd{};
  ErpCfm ec{};
  double X = 0.0;
  if (variant == Variant::rigid) {
    X = restitution_coefficient(scene.contact_damping);  // eq 7 (corrected)
  } else {
    sd = effective_spring_damper(settings.mapping, scene.contact_stiffness, scene.contact_damping,
                                 scene.mass, h);
    ec = erp_cfm(sd, h);
  }

  bore_.reset();
  world_.reset();
  disk_.reset();
  wall_.reset();

  start_run(scene, settings, h);
  variant_ = variant;
  spring_damper_ = sd;
  erp_cfm_ = ec;
  restitution_ = X;
  max_contacts_ = 0;

  world_ = ::dart::simulation::World::create("whirlbench");
  world_->setGravity(Eigen::Vector3d::Zero());
  world_->setTimeStep(h);

  // The disk.
  disk_ = dd::Skeleton::create("disk");
  dd::PlanarJoint::Properties joint;
  joint.mName = "planar";
  auto pair = disk_->createJointAndBodyNodePair<dd::PlanarJoint>(nullptr, joint);
  auto* planar = pair.first;
  planar->setXYPlane();
  disk_body_ = pair.second;
  const double r = scene.disk_radius;
  const double I = kSpinInertiaFactor * scene.mass * r * r;
  disk_body_->setInertia(
      dd::Inertia(scene.mass, Eigen::Vector3d::Zero(), (Eigen::Vector3d(I, I, I)).asDiagonal()));
  disk_shape_ = disk_body_->createShapeNodeWith<dd::CollisionAspect, dd::DynamicsAspect>(
      std::make_shared<dd::SphereShape>(r));
  auto* dyn = disk_shape_->getDynamicsAspect();
  dyn->setPrimaryFrictionCoeff(0.0);               // along -z (no such motion)
  dyn->setSecondaryFrictionCoeff(scene.friction);  // along n x z, the in-plane tangent
  dyn->setRestitutionCoeff(X);
  world_->addSkeleton(disk_);

  // The wall: immobile, kept out of the world (its contacts come from the bore, bore.hpp).
  wall_ = dd::Skeleton::create("wall");
  auto wall_body = wall_->createJointAndBodyNodePair<dd::WeldJoint>().second;
  wall_->setMobile(false);
  std::unique_ptr<FacetedBore> faceted;
  std::shared_ptr<dd::Shape> wall_geometry;
  if (settings.bore == BoreKind::faceted) {
    faceted =
        std::make_unique<FacetedBore>(scene.bore_radius, settings.facets, kWallHeightFactor * r);
    wall_geometry = faceted->mesh();
  } else {
    // A stand-in for the shape node's friction and restitution; the exact bore's geometry is
    // analytic (bore.hpp) and never collided.
    wall_geometry = std::make_shared<dd::SphereShape>(scene.bore_radius);
  }
  wall_shape_ =
      wall_body->createShapeNodeWith<dd::CollisionAspect, dd::DynamicsAspect>(wall_geometry);
  auto* wall_dyn = wall_shape_->getDynamicsAspect();
  wall_dyn->setPrimaryFrictionCoeff(scene.friction);
  wall_dyn->setSecondaryFrictionCoeff(scene.friction);
  wall_dyn->setRestitutionCoeff(1.0);  // DART multiplies the two: the disk's X alone
  if (faceted) {
    faceted->attach(disk_shape_, wall_shape_);
    bore_ = std::move(faceted);
  } else {
    bore_ = std::make_unique<ExactBore>(scene.bore_radius, disk_shape_, wall_shape_);
  }

  const InitialState& s0 = scene.initial;
  const double c = std::cos(s0.theta), s = std::sin(s0.theta);
  // v = rho_dot e_rho + rho theta_dot e_theta, e_rho = (c, s), e_theta = (-s, c).
  const double v_theta = s0.rho * s0.theta_dot;
  disk_->setPositions(Eigen::Vector3d(s0.rho * c, s0.rho * s, 0.0));
  disk_->setVelocities(
      Eigen::Vector3d(s0.rho_dot * c - v_theta * s, s0.rho_dot * s + v_theta * c, scene.spin));
  observe_initial_contacts();
}

// The relative CFM of a compliant variant's normal row with n contacts sharing K' and c'
// (K'/n, c'/n each, so CFM_ode = n / (h K' + c')): cfm = M CFM_ode / h (engine_impl.hpp).
double DartEngine::relative_cfm(std::size_t contacts) const {
  const double n = static_cast<double>(std::max<std::size_t>(contacts, 1));
  return scene_.mass * n * erp_cfm_.cfm / time_step_;
}

void DartEngine::apply_globals(std::size_t contacts) const {
  ContactConstraint::setErrorAllowance(0.0);
  ContactConstraint::setMaxErrorReductionVelocity(kInfinity);
  switch (variant_) {
    case Variant::soft:
      set_erp(erp_cfm_.erp);
      set_cfm(relative_cfm(contacts));
      break;
    case Variant::kv:
      set_erp(erp_cfm_.erp);
      set_cfm(kTinyCfm);  // unused by the subclass, which sets its rows itself
      break;
    case Variant::rigid:
      set_erp(kRigidErp);  // the rolling drift's correction (engine_impl.hpp)
      set_cfm(kTinyCfm);
      break;
  }
}

// The sample at reset: the compliant law at the initial state (as ODE's adapter reports it), so
// that a run started in contact is seen in contact from its first sample. The rigid variant has
// no force law of the state: 0 until the solver has acted.
void DartEngine::observe_initial_contacts() {
  const Eigen::Vector3d p = disk_body_->getWorldTransform().translation();
  const Eigen::Vector3d v = disk_body_->getLinearVelocity();
  bore_->contacts(p.x(), p.y(), scene_.disk_radius, contacts_);
  double fx = 0.0, fy = 0.0;
  if (variant_ != Variant::rigid) {
    for (const auto& c : contacts_) {
      // The row's separation rate J v, the disk's contact-point velocity along the normal
      // into the disk.
      const Eigen::Vector3d arm = c.point - p;
      const Eigen::Vector3d w(0.0, 0.0, scene_.spin);
      const double separation = c.normal.dot(v + w.cross(arm));
      const double f = std::max(0.0, spring_damper_.stiffness * c.penetrationDepth -
                                         spring_damper_.damping * separation) /
                       static_cast<double>(contacts_.size());
      fx += f * c.normal.x();
      fy += f * c.normal.y();
    }
  }
  const double rho = std::hypot(p.x(), p.y());
  update_sample(contacts_.size(), fx, fy, rho > 0.0 ? p.x() / rho : 1.0,
                rho > 0.0 ? p.y() / rho : 0.0);
}

void DartEngine::step_native() {
  const Eigen::Vector3d p = disk_body_->getWorldTransform().translation();
  const Eigen::Vector3d v = disk_body_->getLinearVelocity();
  // Bending mode, paper eqs 1-2 in Cartesian form (Scene::bending_force).
  const PlanarForce f = scene_.bending_force(p.x(), p.y(), v.x(), v.y());
  disk_body_->addExtForce(Eigen::Vector3d(f.x, f.y, 0.0));
  disk_->setVelocity(2, scene_.spin);
  bore_->contacts(p.x(), p.y(), scene_.disk_radius, contacts_);
  apply_globals(contacts_.size());
  auto solver = world_->getConstraintSolver();
  constraints_.clear();
  for (auto& c : contacts_) {
    std::shared_ptr<ContactConstraint> cc;
    if (variant_ == Variant::kv) {
      cc = std::make_shared<NormalCompliantContactConstraint>(
          c, time_step_, relative_cfm(contacts_.size()), kTinyCfm);
    } else {
      cc = std::make_shared<ContactConstraint>(c, time_step_);
    }
    solver->addConstraint(cc);
    constraints_.push_back(std::move(cc));
  }
  world_->step();
  for (const auto& cc : constraints_) solver->removeConstraint(cc);
  constraints_.clear();  // the contacts (and the forces DART wrote into them) stay
}

void DartEngine::step() {
  if (world_ == nullptr) throw std::logic_error("dart: step() before reset()");
  if (!count_step()) return;
  const Eigen::Vector3d p = disk_body_->getWorldTransform().translation();
  const Eigen::Vector3d v = disk_body_->getLinearVelocity();
  if (!within_guard(p.x(), p.y(), p.z(), v.x(), v.y(), v.z())) return;
  // The radial direction at the start of the step, where the contact force acts.
  const double rho = std::hypot(p.x(), p.y());
  const double nx = rho > 0.0 ? p.x() / rho : 1.0, ny = rho > 0.0 ? p.y() / rho : 0.0;
  step_native();
  double fx = 0.0, fy = 0.0;
  for (const auto& c : contacts_) {
    fx += c.force.x();
    fy += c.force.y();
  }
  max_contacts_ = std::max(max_contacts_, contacts_.size());
  update_sample(contacts_.size(), fx, fy, nx, ny);
}

// Observation after a step: the state at its end, the contacts and forces that acted during it.
// DART stores each contact's impulse / h in Contact::force (world frame, the force on object 1,
// the disk: bore.hpp).
// The wall force on the disk (fx, fy) is split along the radial direction (nx, ny) at the start
// of the step: N = -F.e_rho, F_theta = F.e_theta with e_theta = z x e_rho.
void DartEngine::update_sample(std::size_t contacts, double fx, double fy, double nx, double ny) {
  Sample s = new_sample();
  const Eigen::Vector3d p = disk_body_->getWorldTransform().translation();
  const Eigen::Vector3d v = disk_body_->getLinearVelocity();
  const Eigen::Vector3d w = disk_body_->getAngularVelocity();
  if (!keep_finite(p.allFinite() && v.allFinite() && w.allFinite() && std::isfinite(fx) &&
                   std::isfinite(fy))) {
    return;
  }
  set_motion(s, {p.x(), p.y(), p.z()}, {v.x(), v.y(), v.z()}, {w.x(), w.y(), w.z()});
  s.contact_points = static_cast<int>(contacts);
  s.penetration = bore_->penetration(s.x, s.y, scene_.disk_radius);
  s.normal_force = -(fx * nx + fy * ny);
  s.friction_force = -fx * ny + fy * nx;
  sample_ = s;
}

std::map<std::string, std::string> DartEngine::settings_used() const {
  std::map<std::string, std::string> m =
      common_settings_used("dart", "float64", to_text(variant_), time_step_, settings_);
  m["dart_version"] = dart_version();
  m["effective_mass"] = exact_text(scene_.mass);
  m["friction_mu"] = exact_text(scene_.friction);
  m["friction_rows"] = "primary (-z) mu 0, secondary (n x z) mu: Coulomb box";
  m["spin_inertia"] =
      exact_text(kSpinInertiaFactor * scene_.mass * scene_.disk_radius * scene_.disk_radius);
  m["disk_shape"] = "SphereShape r";
  m["planar_constraint"] = "PlanarJoint (xy plane)";
  m["stepper"] = "World::step (semi-implicit Euler, boxed LCP (Dantzig) constraint solver)";
  m["error_allowance"] = "0";
  m["max_error_reduction_velocity"] = "inf";
  m["steps"] = std::to_string(steps_);
  m["max_contact_points"] = std::to_string(max_contacts_);
  if (variant_ == Variant::rigid) {
    m["mapping"] = "none (rigid: restitution X(eta))";
    m["restitution"] = exact_text(restitution_);
    m["erp"] = exact_text(kRigidErp);
    m["cfm"] = exact_text(kTinyCfm);
    m["bounce_threshold"] = exact_text(kDartBounceThreshold) + " m/s (compile-time)";
  } else {
    add_spring_damper_settings(m, spring_damper_);
    m["erp"] = exact_text(erp_cfm_.erp);
    m["cfm_ode_form"] = exact_text(erp_cfm_.cfm);
    m["cfm_relative_one_point"] = exact_text(scene_.mass * erp_cfm_.cfm / time_step_);
    m["restitution"] = "0";
    m["cfm_rows"] = variant_ == Variant::soft ? "global: normal and friction rows"
                                              : "normal row only (friction rows 1e-9)";
  }
  if (settings_.bore == BoreKind::faceted) {
    m["facets"] = std::to_string(settings_.facets);
    m["wall_height"] = exact_text(kWallHeightFactor * scene_.disk_radius);
    if (const auto* f = dynamic_cast<const FacetedBore*>(bore_.get())) {
      m["facet_sagitta"] = exact_text(f->sagitta());
    }
  }
  if (bore_) m["bore_geometry"] = bore_->description();
  return m;
}

Recipe DartEngine::recipe(const RecipeRequest& q) const {
  const Variant v = parse_variant(q.variant);
  require_positive("stiffness", q.stiffness);
  require_positive("effective_mass", q.effective_mass);
  require_positive("time_step", q.time_step);
  if (!(q.damping_ratio >= 0.0 && q.damping_ratio < 1.0)) {
    throw InvalidParameter("damping_ratio", q.damping_ratio, "[0, 1)");
  }
  if (!(q.friction >= 0.0)) throw InvalidParameter("friction", q.friction, "[0, inf)");
  Recipe r;
  r.engine = "dart";
  r.variant = to_text(v);
  r.mapping = q.mapping;
  const std::string cc = "dart::constraint::ContactConstraint::";
  r.parameters.push_back({"friction_coeff", q.friction, "-",
                          "ShapeNode DynamicsAspect::setFrictionCoeff (DART takes the minimum "
                          "of the two shapes')"});
  if (v == Variant::rigid) {
    r.parameters.push_back({"restitution_coeff", restitution_coefficient(q.damping_ratio), "-",
                            "DynamicsAspect::setRestitutionCoeff (eq 7; DART multiplies the two "
                            "shapes': 1 on the other)"});
    r.parameters.push_back({"erp", kRigidErp, "-",
                            cc + "setErrorReductionParameter (global; DART's default: corrects "
                                 "the penetration a rolling contact drifts into)"});
    r.parameters.push_back({"cfm", kTinyCfm, "-", cc + "setConstraintForceMixing (global)"});
    r.parameters.push_back({"max_error_reduction_velocity", kInfinity, "m/s",
                            cc + "setMaxErrorReductionVelocity (DART's default 1e-3 m/s is "
                                 "below the rolling drift's h V^2 / (2 (R - r)))"});
    r.notes = {"the textbook and matched mappings do not apply: the wall is rigid, K is not used",
               "no bounce when restitution x approach speed <= 0.1 m/s "
               "(DART_BOUNCING_VELOCITY_THRESHOLD, compile-time)"};
    return r;
  }
  const SpringDamper sd = effective_spring_damper(q.mapping, q.stiffness, q.damping_ratio,
                                                  q.effective_mass, q.time_step);
  const ErpCfm ec = erp_cfm(sd, q.time_step);
  const double cfm_rel = q.effective_mass * ec.cfm / q.time_step;
  r.parameters.push_back({"erp", ec.erp, "-",
                          cc + "setErrorReductionParameter (global; values above 1 print a "
                               "warning and are kept)"});
  if (v == Variant::soft) {
    r.parameters.push_back(
        {"cfm", cfm_rel, "-", cc + "setConstraintForceMixing (global, relative: A_ii *= 1 + cfm)"});
    r.notes.push_back("the global CFM softens the friction rows as well: no sticking");
  } else {
    r.parameters.push_back({"cfm_normal", cfm_rel, "-",
                            "a ContactConstraint subclass: getVelocityChange scales the normal "
                            "row's diagonal by 1 + cfm_normal (row recorded in applyUnitImpulse)"});
    r.parameters.push_back({"cfm", kTinyCfm, "-", cc + "setConstraintForceMixing (global)"});
    r.notes.push_back(
        "create the constraint each step just before World::step, add it with "
        "ConstraintSolver::addConstraint, remove it after; keep its Contact alive");
  }
  r.parameters.push_back(
      {"max_error_reduction_velocity", kInfinity, "m/s", cc + "setMaxErrorReductionVelocity"});
  r.parameters.push_back({"error_allowance", 0.0, "m", cc + "setErrorAllowance"});
  r.parameters.push_back(
      {"restitution_coeff", 0.0, "-", "DynamicsAspect::setRestitutionCoeff (no bounce)"});
  r.notes.push_back("K' = " + exact_text(sd.stiffness) + " N/m, c' = " + exact_text(sd.damping) +
                    " N s/m (" + to_string(q.mapping) + " mapping)");
  return r;
}

}  // namespace whirlbench::engines::dart_engine
