// The Bullet adapter (engine_impl.hpp describes the scene).
//
// How Bullet 3.24 solves one contact point with stiffness and damping set (read in
// btManifoldResult.cpp and btSequentialImpulseConstraintSolver.cpp, setupContactConstraint,
// solveSingleIteration, resolveSingleConstraintRowLowerLimit; checked in trials against the
// values below):
//   1. When the point is created, btManifoldResult combines the two objects' values: stiffness in
//      series, K = 1 / (1/K_disk + 1/K_wall), damping added, c = c_disk + c_wall. An object that
//      never called setContactStiffnessAndDamping contributes K = BT_LARGE_FLOAT and c = 0.1 N s/m
//      (btCollisionObject's defaults): the wall therefore sets (BT_LARGE_FLOAT, 0) explicitly, and
//      the point carries K = K' / (1 + K'/BT_LARGE_FLOAT) = K' (relative difference below 1e-20
//      in float64, below 1e-11 in float32) and c = c'. Friction combines by product: mu * 1.
//   2. The solver turns them into erp = h K / (h K + c) and cfm = 1 / (h K + c) (the textbook
//      forms), scales cfm by 1/h and sets up the row for the impulse lambda (N s) with
//      jacDiagABInv = 1 / (1/M + cfm/h) (the angular term is zero: infinite rotational inertia)
//      and rhs = jacDiagABInv (erp delta0 / h - s0), where delta0 = -distance >= 0 is the
//      penetration found at the start-of-step positions and s0 the separation speed n . v of the
//      disk, n from the wall towards the disk, with the step's applied force already folded into v.
//      Points at positive distance would enter as speculative rows; the contact processing
//      threshold 0 keeps them out.
//   3. Projected Gauss-Seidel converges (in one sweep for this single decoupled row) to
//      lambda (1/M + cfm/h) = erp delta0 / h - s0 with lambda >= 0. With s1 = s0 + lambda/M the
//      separation speed after the step, f = lambda/h and delta1 = delta0 - h s1 the penetration
//      after the step (x1 = x0 + h v1):
//          f = (h K + c)(erp delta0 / h - s1) = K (delta0 - h s1) - c s1 = K delta1 + c
//          d(delta)/dt,
//      clamped at f >= 0: a backward-Euler Kelvin-Voigt wall released when the force returns to
//      zero (the paper's contact, eq 3, with the release rule of core/conventions.hpp).
// So Bullet takes (K, c) themselves and applies ERP = hK/(hK + c), CFM = 1/(hK + c) internally,
// exactly the forms of engines/contact_mapping.hpp: the textbook mapping hands Bullet (K, c), the
// matched mapping (K', c') with Meff = M (the normal passes through the disk's centre and the
// rotational inertia is infinite, so M is the row's effective mass). m_erp2 and m_globalCfm are
// not used once stiffness and damping are set. The friction rows have no CFM and no position
// term: each drives the tangential velocity of the disk's contact point to zero within the step,
// its impulse bounded by mu * lambda (an implicit Coulomb step; no friction warm starting in
// 3.24). Their first direction is the slip's direction (or z x n when the slip is below
// sqrt(SIMD_EPSILON)), the second is along z, where the disk cannot move, and stays at zero.
#include "engine_impl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"

namespace whirlbench::engines::bullet {

namespace {

btScalar to_bt(double x) {
  return static_cast<btScalar>(x);
}

std::string format(double x) {
  return exact_text(x);
}

std::string format(int x) {
  return std::to_string(x);
}

// Visits the points the solver used in the last step, in the disk's manifolds. `f(point, sign)`
// receives sign = +1 when the disk is the manifold's body A (the impulses act on it along +normal
// and +lateral directions), -1 when it is body B.
template <class F>
void for_each_solved_point(const NativeScene& ns, F&& f) {
  const btCollisionDispatcher& dispatcher = *ns.dispatcher;
  for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(i);
    const bool disk_is_a = m->getBody0() == ns.disk.get();
    if (!disk_is_a && m->getBody1() != ns.disk.get()) continue;
    for (int j = 0; j < m->getNumContacts(); ++j) {
      const btManifoldPoint& pt = m->getContactPoint(j);
      if (pt.getDistance() > m->getContactProcessingThreshold()) continue;  // as convertContact
      f(pt, disk_is_a ? 1.0 : -1.0);
    }
  }
}

}  // namespace

std::string bullet_version() {
  const int v = btGetVersion();  // 324 for 3.24
  char buffer[24];
  std::snprintf(buffer, sizeof buffer, "%d.%02d", v / 100, v % 100);
  return buffer;
}

void build_dynamics_world(DynamicsWorld& w,
                          const std::function<void(btCollisionDispatcher&)>& on_dispatcher) {
  w.configuration = std::make_unique<btDefaultCollisionConfiguration>();
  w.dispatcher = std::make_unique<btCollisionDispatcher>(w.configuration.get());
  if (on_dispatcher) on_dispatcher(*w.dispatcher);
  w.broadphase = std::make_unique<btDbvtBroadphase>();
  w.solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  w.world = std::make_unique<btDiscreteDynamicsWorld>(w.dispatcher.get(), w.broadphase.get(),
                                                      w.solver.get(), w.configuration.get());
  w.world->setGravity(btVector3(0, 0, 0));
}

NativeScene::~NativeScene() {
  // Bodies leave the world first (their broadphase pairs, and the exact bore's algorithm and
  // manifold with them), then the world before the parts it points to.
  if (world) {
    if (disk) world->removeRigidBody(disk.get());
    if (bore) world->removeRigidBody(bore.get());
  }
  world.reset();
  solver.reset();
  broadphase.reset();
  dispatcher.reset();
  configuration.reset();
  disk.reset();
  bore.reset();
  disk_shape.reset();
  exact_bore.reset();
  faceted_bore.reset();
}

BulletEngine::BulletEngine() = default;
BulletEngine::~BulletEngine() = default;

EngineInfo BulletEngine::info() const {
  EngineInfo info;
  info.name = std::string(kEngineName);
  info.version = bullet_version();
  info.precision = std::string(kPrecision);
  info.variants = {
      {std::string(kVariant), "sequential impulse with the scene's matched Kelvin-Voigt contact",
       Capabilities{}},
      {std::string(kShippedVariant),
       "Bullet's own contact defaults (ERP, CFM, split impulse, speculative contacts)",
       Capabilities{.engine_defaults = true}},
  };
  info.limitations = {
      "the spin is imposed: the disk has infinite rotational inertia and its angular velocity is "
      "reset to the scene's spin before every step",
      "the bending spring is an explicit force from the start-of-step state (stable for "
      "omegaB h < 2)",
      "contacts are detected at the start of a step: a contact begins one step after the disk "
      "first penetrates, and the solver uses the start-of-step normal",
      "faceted bore: Bullet keeps at most 4 points in a pair's manifold (1-2 a step at 360 "
      "facets), each with the full stiffness and damping; the point it solves jumps between "
      "neighbouring facets from step to step and normals tilt out of the plane near triangle "
      "edges",
      "faceted bore: K and c are not shared among the points (K/n, c/n): measured over the "
      "restitution grid (eta 0.01-0.6, h = T/100-T/10, matched), the share lowered the error at "
      "eta >= 0.1 but made the wall's stiffness jump as the manifold alternates between 1 and 2 "
      "points within an impact, which at eta 0.01 gained energy (restitution up to 1.087, "
      "unhealthy at every step size; 1.028 at most without it) and raised the mean |error| from "
      "1.40 % to 1.67 %",
      "faceted bore: the disk nearly fills the bore, so its bounding box holds hundreds of "
      "triangles and a step costs about a hundred times a step on the exact bore",
      "no restitution coefficient: restitution comes from the contact damping alone",
  };
#ifndef BT_USE_DOUBLE_PRECISION
  info.limitations.push_back(
      "float32: positions carry about 7 significant digits, so penetrations below about 1e-7 R "
      "are lost in rounding");
#endif
  info.thread_safe = true;  // one world per instance; no shared mutable state in what we call
  return info;
}

void BulletEngine::reset(const Scene& scene, const EngineSettings& settings) {
  validate(scene);
  const double h = checked_time_step(scene, settings);
  require_solver_iterations(settings);
  if (!settings.variant.empty() && settings.variant != kVariant &&
      settings.variant != kShippedVariant) {
    throw InvalidParameter(
        "variant", settings.variant,
        "\"\", \"" + std::string(kVariant) + "\" or \"" + std::string(kShippedVariant) + "\"");
  }
  require_facets(settings);
  const double M = scene.mass;
  const SpringDamper sd =
      effective_spring_damper(settings.mapping, scene.contact_stiffness, scene.contact_damping,
                              /*effective_mass=*/M, h);
  // The matched mapping grows like exp(2 eta w h): at a time step far beyond the contact's time
  // scale it overflows (in btScalar before double). Refused here, naming the time step.
  if (!std::isfinite(static_cast<double>(to_bt(sd.stiffness))) ||
      !std::isfinite(static_cast<double>(to_bt(sd.damping)))) {
    throw InvalidParameter("time_step", h,
                           "a step for which the " + to_string(settings.mapping) +
                               " mapping's K' and c' are finite in " + std::string(kPrecision) +
                               " (here K' = " + format(sd.stiffness) + " N/m)");
  }
  const ErpCfm ec = erp_cfm(sd, h);  // refuses h K' + c' <= 0 (the matched mapping at eta = 0)

  const double r = scene.disk_radius;
  const double R = scene.bore_radius;
  const double half_thickness = 0.5 * kDiskThicknessFactor * r;
  const double margin = std::min(kDefaultDiskMargin, 0.5 * half_thickness);

  auto ns = std::make_unique<NativeScene>();
  build_dynamics_world(*ns, [&](btCollisionDispatcher& d) {
    if (settings.bore == BoreKind::exact) register_exact_bore(d, ns->exact_create);
  });
  btContactSolverInfo& si = ns->world->getSolverInfo();
  si.m_numIterations = settings.solver_iterations;
  si.m_splitImpulse = 0;  // with split impulse, deep penetration would bypass the spring
  si.m_solverMode = kSolverMode;
  si.m_timeStep = to_bt(h);

  // The disk.
  ns->disk_shape =
      std::make_unique<btCylinderShapeZ>(btVector3(to_bt(r), to_bt(r), to_bt(half_thickness)));
  ns->disk_shape->setMargin(to_bt(margin));
  btTransform start;
  start.setIdentity();
  const InitialState& s0 = scene.initial;
  const double ct = std::cos(s0.theta), st = std::sin(s0.theta);
  start.setOrigin(btVector3(to_bt(s0.rho * ct), to_bt(s0.rho * st), 0));
  {
    btRigidBody::btRigidBodyConstructionInfo ci(to_bt(M), nullptr, ns->disk_shape.get(),
                                                btVector3(0, 0, 0));  // zero: infinite inertia
    ci.m_startWorldTransform = start;
    ci.m_friction = to_bt(scene.friction);
    ci.m_restitution = 0;
    ci.m_rollingFriction = 0;
    ci.m_spinningFriction = 0;
    ci.m_linearDamping = 0;
    ci.m_angularDamping = 0;
    ns->disk = std::make_unique<btRigidBody>(ci);
  }
  btRigidBody& disk = *ns->disk;
  disk.setFlags(0);  // no gyroscopic term (identically zero with infinite inertia anyway)
  disk.setActivationState(DISABLE_DEACTIVATION);
  disk.setLinearFactor(btVector3(1, 1, 0));
  disk.setAngularFactor(btVector3(0, 0, 1));
  disk.setContactStiffnessAndDamping(to_bt(sd.stiffness), to_bt(sd.damping));
  disk.setContactProcessingThreshold(0);  // no speculative contacts
  // v0 = rho_dot e_rho + rho theta_dot e_theta, theta counter-clockwise (the rolling direction).
  const double vr = s0.rho_dot, vt = s0.rho * s0.theta_dot;
  disk.setLinearVelocity(btVector3(to_bt(vr * ct - vt * st), to_bt(vr * st + vt * ct), 0));
  disk.setAngularVelocity(btVector3(0, 0, to_bt(scene.spin)));

  // The bore.
  btCollisionShape* bore_shape = nullptr;
  const double wall_height = kWallHeightFactor * 2.0 * half_thickness;
  if (settings.bore == BoreKind::exact) {
    ns->exact_bore = std::make_unique<ExactBoreShape>(R, 0.5 * wall_height);
    bore_shape = ns->exact_bore.get();
  } else {
    ns->faceted_bore = std::make_unique<FacetedBore>(R, settings.facets, wall_height);
    bore_shape = ns->faceted_bore->shape();
  }
  {
    btRigidBody::btRigidBodyConstructionInfo ci(0, nullptr, bore_shape, btVector3(0, 0, 0));
    ci.m_friction = 1;  // the combined friction is the product: mu * 1
    ci.m_restitution = 0;
    ns->bore = std::make_unique<btRigidBody>(ci);
  }
  ns->bore->setContactStiffnessAndDamping(BT_LARGE_FLOAT, 0);  // without it: damping 0.1 added
  ns->bore->setContactProcessingThreshold(0);

  // ---- Variant "shipped" (kShippedVariant): back to Bullet's defaults, the scene's friction and
  // restitution X(eta) (eq 7) in Bullet's own parameters. ----
  const bool shipped = settings.variant == kShippedVariant;
  if (shipped) {
    const btContactSolverInfo defaults;
    si.m_splitImpulse = defaults.m_splitImpulse;
    si.m_solverMode = defaults.m_solverMode;
    for (btRigidBody* b : {ns->disk.get(), ns->bore.get()}) {
      b->setCollisionFlags(b->getCollisionFlags() &
                           ~btCollisionObject::CF_HAS_CONTACT_STIFFNESS_DAMPING);
      b->setContactProcessingThreshold(BT_LARGE_FLOAT);  // btCollisionObject's default
    }
    disk.setRestitution(to_bt(restitution_coefficient(scene.contact_damping)));
    ns->bore->setRestitution(1);  // combined by product: X * 1
  }
  // ---- end of variant "shipped" ----

  ns->world->addRigidBody(ns->bore.get());
  ns->world->addRigidBody(ns->disk.get());

  native_ = std::move(ns);
  scene_ = scene;
  settings_ = settings;
  h_ = h;
  steps_ = 0;
  spring_damper_ = sd;
  shipped_ = shipped;

  // The sample at reset. Bullet has applied no force yet, but after every step each point's force
  // obeys f = K' delta1 + c' d(delta1)/dt at the step's end state (see the top of this file). The
  // sample at reset reports the same law at the initial state, for the points Bullet's collision
  // detection finds there, so that a run started in contact is seen in contact from its first
  // sample, as the reference engine reports it. Friction is left at 0: it is an output of the
  // solve, not a law of the state. (The detection also primes the manifolds: the first step
  // detects again from the same positions.)
  native_->world->performDiscreteCollisionDetection();
  initial_points_ = 0;
  initial_normal_force_ = 0.0;
  for_each_solved_point(*native_, [&](const btManifoldPoint& pt, double sign) {
    ++initial_points_;
    const btVector3 n = pt.m_normalWorldOnB * to_bt(sign);  // from the wall towards the disk
    const btVector3& q = sign > 0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
    const btVector3 v_point = disk.getVelocityInLocalPoint(q - disk.getCenterOfMassPosition());
    const double separation = n.dot(v_point);                     // m/s, > 0 when separating
    const double depth = -static_cast<double>(pt.getDistance());  // m, > 0 when penetrating
    initial_normal_force_ += std::max(0.0, sd.stiffness * depth - sd.damping * separation);
  });

  // Provenance: every setting actually used.
  const btScalar wall_k = BT_LARGE_FLOAT;
  const double combined_k =
      static_cast<double>(btScalar(1) / (btScalar(1) / to_bt(sd.stiffness) + btScalar(1) / wall_k));
  const btCollisionShape* disk_collision_shape = native_->disk_shape.get();
  used_ = common_settings_used(std::string(kEngineName), std::string(kPrecision),
                               std::string(kVariant), h, settings);
  used_["engine_version"] = bullet_version();
  used_["time_step_over_T"] = format(h / scene.contact_time_scale());
  used_["stepping"] = "stepSimulation(h, 0, h): one internal step";
  used_["effective_mass"] = format(M);
  used_["contact_stiffness_scene"] = format(scene.contact_stiffness);
  used_["contact_damping_scene"] = format(scene.contact_damping_coefficient());
  used_["contact_stiffness_disk"] = format(sd.stiffness);
  used_["contact_damping_disk"] = format(sd.damping);
  used_["contact_stiffness_wall"] = format(static_cast<double>(wall_k));
  used_["contact_damping_wall"] = format(0.0);
  used_["contact_stiffness_combined"] = format(combined_k);
  used_["contact_damping_combined"] = format(sd.damping);
  used_["erp"] = format(ec.erp);
  used_["cfm"] = format(ec.cfm);
  used_["solver"] = "btSequentialImpulseConstraintSolver";
  used_["solver_iterations"] = format(settings.solver_iterations);
  used_["solver_mode"] = "SOLVER_USE_WARMSTARTING|SOLVER_SIMD|SOLVER_USE_2_FRICTION_DIRECTIONS";
  used_["warmstarting_factor"] = format(static_cast<double>(si.m_warmstartingFactor));
  used_["split_impulse"] = "off";
  used_["sor"] = format(static_cast<double>(si.m_sor));
  used_["linear_slop"] = format(static_cast<double>(si.m_linearSlop));
  used_["least_squares_residual_threshold"] =
      format(static_cast<double>(si.m_leastSquaresResidualThreshold));
  used_["erp2"] = format(static_cast<double>(si.m_erp2)) + " (unused: stiffness and damping set)";
  used_["contact_processing_threshold"] = format(0.0);
  used_["contact_breaking_threshold"] = format(static_cast<double>(
      std::min(disk_collision_shape->getContactBreakingThreshold(gContactBreakingThreshold),
               bore_shape->getContactBreakingThreshold(gContactBreakingThreshold))));
  used_["gravity"] = "0 0 0";
  used_["disk_radius"] = format(r);
  used_["disk_thickness"] = format(2.0 * half_thickness);
  used_["disk_margin"] = format(static_cast<double>(native_->disk_shape->getMargin()));
  used_["disk_inertia"] = "infinite (local inertia 0)";
  used_["disk_linear_factor"] = "1 1 0";
  used_["disk_angular_factor"] = "0 0 1";
  used_["disk_friction"] = format(scene.friction);
  used_["wall_friction"] = format(1.0);
  used_["combined_friction"] = format(scene.friction);
  used_["restitution"] = format(0.0);
  used_["rolling_friction"] = format(0.0);
  used_["damping_linear_angular"] = "0 0";
  used_["deactivation"] = "disabled";
  used_["spin_imposed"] = format(scene.spin);
  used_["bending_force"] = "explicit, -M omegaB^2 p - 2 xi omegaB M v at the start of each step";
  used_["bore_radius"] = format(R);
  used_["wall_height"] = format(wall_height);
  if (settings.bore == BoreKind::faceted) {
    used_["facets"] = format(settings.facets);
    used_["facet_placement"] =
        "corners on the bore circle (inscribed, shared polygon), facet 0 at theta = 0";
    used_["facet_sagitta"] = format(native_->faceted_bore->sagitta());
    used_["mesh"] = "btBvhTriangleMeshShape, 2 triangles per facet, margin " +
                    format(static_cast<double>(bore_shape->getMargin()));
  } else {
    used_["bore_collider"] = "custom btActivatingCollisionAlgorithm, one point on the disk surface";
  }
  if (shipped_) {  // variant "shipped": what differs from the tuned settings above
    used_["variant"] = std::string(kShippedVariant);
    used_["mapping"] = "not used: rigid contact (Bullet's defaults)";
    for (const char* k : {"contact_stiffness_disk", "contact_damping_disk",
                          "contact_stiffness_wall", "contact_damping_wall",
                          "contact_stiffness_combined", "contact_damping_combined", "erp", "cfm"}) {
      used_.erase(k);
    }
    used_["contact_model"] = "rigid: no contact stiffness or damping set";
    used_["erp"] = format(static_cast<double>(si.m_erp)) + " (Bullet default)";
    used_["erp2"] = format(static_cast<double>(si.m_erp2)) + " (Bullet default)";
    used_["global_cfm"] = format(static_cast<double>(si.m_globalCfm)) + " (Bullet default)";
    used_["split_impulse"] = "on (Bullet default), penetration threshold " +
                             format(static_cast<double>(si.m_splitImpulsePenetrationThreshold)) +
                             " m, turn erp " +
                             format(static_cast<double>(si.m_splitImpulseTurnErp));
    used_["solver_mode"] = format(si.m_solverMode) + " (Bullet default)";
    used_["contact_processing_threshold"] =
        format(static_cast<double>(BT_LARGE_FLOAT)) + " (Bullet default: speculative contacts on)";
    used_["restitution"] = format(static_cast<double>(disk.getRestitution())) +
                           " (X(eta), eq 7) x wall 1, velocity threshold " +
                           format(static_cast<double>(si.m_restitutionVelocityThreshold)) + " m/s";
  }
}

void BulletEngine::step() {
  if (!native_) throw std::logic_error("BulletEngine::step() before reset()");
  btRigidBody& disk = *native_->disk;
  const btVector3& p = disk.getCenterOfMassPosition();
  const btVector3& v = disk.getLinearVelocity();
  const PlanarForce f = scene_.bending_force(p.x(), p.y(), v.x(), v.y());  // paper eqs 1-2, SI
  disk.applyCentralForce(btVector3(to_bt(f.x), to_bt(f.y), 0));
  disk.setAngularVelocity(btVector3(0, 0, to_bt(scene_.spin)));
  native_->world->stepSimulation(to_bt(h_), 0, to_bt(h_));
  ++steps_;
}

Sample BulletEngine::observe() const {
  Sample s;
  if (!native_) return s;
  const btRigidBody& disk = *native_->disk;
  const btVector3& p = disk.getCenterOfMassPosition();
  const btVector3& v = disk.getLinearVelocity();
  const btVector3& w = disk.getAngularVelocity();
  s.time = static_cast<double>(steps_) * h_;
  set_motion(s, {p.x(), p.y(), p.z()}, {v.x(), v.y(), v.z()}, {w.x(), w.y(), w.z()});

  // Penetration: the geometry at the sample's time (the manifold's distances date from the start
  // of the step), into the wall actually simulated.
  const double r = scene_.disk_radius;
  s.penetration = native_->faceted_bore ? native_->faceted_bore->penetration(s.x, s.y, r)
                                        : exact_penetration(s.x, s.y, r, scene_.bore_radius);

  // Forces of the last step, from the points the solver used.
  double impulse_normal = 0.0, impulse_theta = 0.0;
  int points = 0;
  for_each_solved_point(*native_, [&](const btManifoldPoint& pt, double sign) {
    // Variant "shipped": a speculative point ahead of the wall that took no impulse is no contact.
    if (shipped_ && pt.getDistance() > 0 && pt.getAppliedImpulse() <= 0) return;
    ++points;
    impulse_normal += pt.getAppliedImpulse();
    // +theta at the point on the disk (the frame in which the solver set up the rows).
    const btVector3& q = sign > 0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
    const double qx = q.x(), qy = q.y(), q_norm = std::hypot(qx, qy);
    const btVector3 e_theta(to_bt(-qy / q_norm), to_bt(qx / q_norm), 0);
    const btVector3 lateral = pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                              pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
    impulse_theta += sign * static_cast<double>(lateral.dot(e_theta));
  });
  if (steps_ == 0) {  // the sample at reset (see reset())
    s.contact_points = initial_points_;
    s.normal_force = initial_normal_force_;
    s.friction_force = 0.0;
  } else {
    s.contact_points = points;
    s.normal_force = impulse_normal / h_;
    s.friction_force = impulse_theta / h_;
  }
  return s;
}

ContactDiagnostics BulletEngine::contact_diagnostics() const {
  ContactDiagnostics d;
  if (!native_) return d;
  const btCollisionDispatcher& dispatcher = *native_->dispatcher;
  for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(i);
    if (m->getBody0() == native_->disk.get() || m->getBody1() == native_->disk.get()) {
      d.manifold_points += m->getNumContacts();
    }
  }
  for_each_solved_point(*native_, [&](const btManifoldPoint& pt, double sign) {
    if (d.solved_points == 0) {
      d.combined_stiffness = pt.m_combinedContactStiffness1;
      d.combined_damping = pt.m_combinedContactDamping1;
      d.combined_friction = pt.m_combinedFriction;
    }
    ++d.solved_points;
    // The normal acting on the disk, and the radial frame at the point on the disk.
    const btVector3 n = pt.m_normalWorldOnB * to_bt(sign);
    const btVector3& q = sign > 0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
    const double qx = q.x(), qy = q.y(), q_norm = std::hypot(qx, qy);
    const double c = qx / q_norm, s = qy / q_norm;  // e_rho = (c, s), e_theta = (-s, c)
    const double n_rho = -(n.x() * c + n.y() * s);  // along -e_rho
    const double n_theta = -n.x() * s + n.y() * c;
    d.max_tilt = std::max(d.max_tilt, std::asin(std::min(1.0, std::abs(double(n.z())))));
    d.max_off_radial = std::max(d.max_off_radial, std::abs(std::atan2(n_theta, n_rho)));
    d.normal_tangential_force += pt.getAppliedImpulse() * n_theta / h_;
  });
  return d;
}

std::map<std::string, std::string> BulletEngine::settings_used() const {
  return used_;
}

}  // namespace whirlbench::engines::bullet
