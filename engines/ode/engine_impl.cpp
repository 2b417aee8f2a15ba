#include "engine_impl.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>

#include "whirlbench/core/errors.hpp"

#ifndef WHIRLBENCH_ODE_VERSION
#define WHIRLBENCH_ODE_VERSION "unknown"
#endif

namespace whirlbench::engines::ode {

namespace {

Variant parse_variant(const std::string& name) {
  if (name.empty() || name == "step") return Variant::step;
  if (name == "quickstep") return Variant::quickstep;
  throw InvalidParameter("variant", name, "\"step\" (dWorldStep, the default) or \"quickstep\"");
}

const char* to_text(Variant v) {
  return v == Variant::step ? "step" : "quickstep";
}

bool all_finite(const dReal* v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

std::atomic<long long> g_message_count{0};
std::mutex g_message_mutex;
std::string g_last_message;

void count_message(int errnum, const char* msg, va_list ap) {
  char buffer[512];
  std::vsnprintf(buffer, sizeof buffer, msg, ap);
  ++g_message_count;
  const std::lock_guard<std::mutex> lock(g_message_mutex);
  g_last_message = "ODE message " + std::to_string(errnum) + ": " + buffer;
}

}  // namespace

void ensure_ode_initialised() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (dInitODE2(0) == 0) throw std::runtime_error("ode: dInitODE2 failed");
    dSetMessageHandler(&count_message);
  });
  // Idempotent; needed by ODE builds with thread-local collision caches, harmless otherwise.
  dAllocateODEDataForThread(dAllocateMaskAll);
}

long long ode_message_count() {
  return g_message_count.load();
}

std::string ode_last_message() {
  const std::lock_guard<std::mutex> lock(g_message_mutex);
  return g_last_message;
}

std::string ode_version() {
  return WHIRLBENCH_ODE_VERSION;
}

std::string ode_configuration() {
  return dGetConfiguration();
}

bool ode_is_double_precision() {
  return sizeof(dReal) == sizeof(double) && dCheckConfiguration("ODE_double_precision") != 0;
}

NativeScene::~NativeScene() {
  bore.reset();
  if (disk_geom != nullptr) dGeomDestroy(disk_geom);
  if (contact_group != nullptr) dJointGroupDestroy(contact_group);
  if (world != nullptr) dWorldDestroy(world);  // also destroys the body and the Plane2D joint
}

double disk_thickness(const Scene& scene) {
  return kDiskThicknessFactor * scene.disk_radius;
}

std::unique_ptr<NativeScene> build_native_scene(const Scene& scene,
                                                const EngineSettings& settings) {
  ensure_ode_initialised();
  auto n = std::make_unique<NativeScene>();
  dRandSetSeed(kRandomSeed);
  n->world = dWorldCreate();
  dWorldSetGravity(n->world, 0.0, 0.0, 0.0);
  dWorldSetAutoDisableFlag(n->world, 0);
  dWorldSetContactMaxCorrectingVel(n->world, dInfinity);
  dWorldSetContactSurfaceLayer(n->world, 0.0);
  dWorldSetQuickStepNumIterations(n->world, settings.solver_iterations);
  n->contact_group = dJointGroupCreate(0);

  n->body = dBodyCreate(n->world);
  const double I = kSpinInertiaFactor * scene.mass * scene.disk_radius * scene.disk_radius;
  dMass mass;
  dMassSetParameters(&mass, scene.mass, 0.0, 0.0, 0.0, I, I, I, 0.0, 0.0, 0.0);
  dBodySetMass(n->body, &mass);
  dBodySetAutoDisableFlag(n->body, 0);
  dBodySetGyroscopicMode(n->body, 0);
  const double thickness = disk_thickness(scene);
  n->disk_geom = dCreateCylinder(nullptr, scene.disk_radius, thickness);
  dGeomSetBody(n->disk_geom, n->body);
  n->plane_joint = dJointCreatePlane2D(n->world, nullptr);
  dJointAttach(n->plane_joint, n->body, nullptr);

  if (settings.bore == BoreKind::exact) {
    n->bore = std::make_unique<ExactBore>(scene.bore_radius);
  } else {
    n->bore = std::make_unique<FacetedBore>(scene.bore_radius, settings.facets,
                                            kWallHeightFactor * thickness);
  }

  const InitialState& s0 = scene.initial;
  const double c = std::cos(s0.theta), s = std::sin(s0.theta);
  dBodySetPosition(n->body, s0.rho * c, s0.rho * s, 0.0);
  // v = rho_dot e_rho + rho theta_dot e_theta, e_rho = (c, s), e_theta = (-s, c).
  const double v_theta = s0.rho * s0.theta_dot;
  dBodySetLinearVel(n->body, s0.rho_dot * c - v_theta * s, s0.rho_dot * s + v_theta * c, 0.0);
  dBodySetAngularVel(n->body, 0.0, 0.0, scene.spin);
  return n;
}

void attach_contacts(NativeScene& native, const dContactGeom* geoms, int contacts, double friction,
                     const ErpCfm& ec, dJointFeedback* feedback) {
  for (int i = 0; i < contacts; ++i) {
    dContact c;
    std::memset(&c, 0, sizeof c);
    c.geom = geoms[i];
    c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1 | dContactMu2;
    c.surface.mu = friction;
    c.surface.mu2 = 0.0;  // no friction along the disk's axis
    // The matched K', c' shared among the step's n contact points (K'/n, c'/n each): ERP is
    // unchanged and CFM = 1 / (h K'/n + c'/n) = n CFM, so the rows together act as one spring
    // and damper of K', c' on the mean depth (one point on the exact bore: n = 1). Without the
    // share each of the faceted bore's 20-28 points carries the full K', c'.
    c.surface.soft_erp = ec.erp;
    c.surface.soft_cfm = ec.cfm * static_cast<double>(contacts);
    // fdir1 = z x normal: the in-plane tangent (normal is in the plane for the exact bore; for a
    // facet's rim contact it may tilt, so normalise, and fall back to ODE's choice if it is axial).
    const double tx = -c.geom.normal[1], ty = c.geom.normal[0];
    const double t = std::sqrt(tx * tx + ty * ty);
    if (t > 1.0e-9) {
      c.surface.mode |= dContactFDir1;
      c.fdir1[0] = tx / t;
      c.fdir1[1] = ty / t;
      c.fdir1[2] = 0.0;
    }
    dJointID joint = dJointCreateContact(native.world, native.contact_group, &c);
    dJointAttach(joint, native.body, nullptr);
    dJointSetFeedback(joint, &feedback[i]);
  }
}

OdeEngine::~OdeEngine() = default;

namespace {

// The engine's description, fixed for the adapter's life (EngineAdapter::info()).
EngineInfo engine_info() {
  EngineInfo i;
  i.name = "ode";
  i.version = ode_version();
  i.precision = ode_is_double_precision() ? "float64" : "float32";
  i.variants = {
      {"step", "dWorldStep: the direct (Dantzig LCP) solver", Capabilities{}},
      // the iterative solver most ODE users step with: in the default suite too
      {"quickstep", "dWorldQuickStep: projected Gauss-Seidel with solver_iterations sweeps",
       Capabilities{.in_default_suite = true}},
  };
  i.limitations = {
      "not thread-safe: ODE keeps process-wide state (no thread-local collision caches in "
      "Debian's build, one global random generator); never step two instances at once",
      "spin imposed by an inertia of 1e12 M r^2 reset to omega before every step: the friction "
      "row's effective mass is M (1 + 1e-12)",
      "bending force explicit: evaluated from the state at the start of each step",
      "faceted bore: contact points and normals come from ODE's cylinder-trimesh collider, "
      "up to 60 points a step (mean 49) at 360 facets; K' and c' are shared among them (K'/n, c'/n "
      "each): "
      "restitution over 8 onset phases at eta 0.1, h = T/50 is 4.3 % below the exact bore's "
      "(53 % below with the full K', c' on every point); MergeSphereContacts applies to "
      "spheres only",
  };
  i.thread_safe = false;
  return i;
}

}  // namespace

OdeEngine::OdeEngine() : EngineAdapter(engine_info()) {}

void OdeEngine::reset(const Scene& scene, const EngineSettings& settings) {
  validate(scene);
  const Variant variant = parse_variant(settings.variant);
  const double h = checked_time_step(scene, settings);
  if (variant == Variant::quickstep) require_solver_iterations(settings, " for quickstep");
  require_facets(settings);
  if (!ode_is_double_precision()) {
    throw UnsupportedFeature("ode: the ODE library is not double precision (" +
                             ode_configuration() + ")");
  }
  ensure_ode_initialised();
  const SpringDamper sd = effective_spring_damper(settings.mapping, scene.contact_stiffness,
                                                  scene.contact_damping, scene.mass, h);
  const ErpCfm ec = erp_cfm(sd, h);

  native_.reset();
  start_run(scene, settings, h);
  variant_ = variant;
  spring_damper_ = sd;
  erp_cfm_ = ec;
  disk_thickness_ = disk_thickness(scene);
  saturated_steps_ = 0;
  messages_at_reset_ = ode_message_count();

  native_ = build_native_scene(scene, settings);
  const double c = std::cos(scene.initial.theta), s = std::sin(scene.initial.theta);
  observe_initial_contacts(c, s);
}

// The sample at reset. ODE has applied no force yet, but after every step each contact row's force
// obeys F = K' depth - c' s at the step's end state (the law in engine_impl.hpp, with
// depth = depth0 - h s and s = J v1 the row's separation rate). The sample at reset reports the
// same law at the initial state, with the contacts ODE's collider finds there, so that a run
// started in contact is seen in contact from its first sample, as the reference engine reports it.
// The friction force is left at 0: it is an output of ODE's solve, not of a law of the state.
void OdeEngine::observe_initial_contacts(double nx, double ny) {
  const int contacts = dCollide(native_->disk_geom, native_->bore->geom(), kMaxContacts,
                                contact_geoms_.data(), static_cast<int>(sizeof(dContactGeom)));
  const dReal* p = dBodyGetPosition(native_->body);
  const dReal* v = dBodyGetLinearVel(native_->body);
  double fx = 0.0, fy = 0.0;
  for (int i = 0; i < contacts; ++i) {
    const dContactGeom& g = contact_geoms_[static_cast<std::size_t>(i)];
    // J v for the row: normal . v + ((pos - p) x normal) . omega, omega = (0, 0, spin).
    const double cx = g.pos[0] - p[0], cy = g.pos[1] - p[1];
    const double separation = g.normal[0] * v[0] + g.normal[1] * v[1] + g.normal[2] * v[2] +
                              (cx * g.normal[1] - cy * g.normal[0]) * scene_.spin;
    // K' and c' shared among the points, as step() hands them to ODE.
    const double f =
        std::max(0.0, spring_damper_.stiffness * g.depth - spring_damper_.damping * separation) /
        static_cast<double>(contacts);
    fx += f * g.normal[0];
    fy += f * g.normal[1];
  }
  update_sample(contacts, fx, fy, nx, ny);
}

void OdeEngine::step() {
  if (!native_) throw std::logic_error("ode: step() before reset()");
  if (!count_step()) return;
  const dReal* p = dBodyGetPosition(native_->body);
  const dReal* v = dBodyGetLinearVel(native_->body);
  if (!within_guard(p[0], p[1], p[2], v[0], v[1], v[2])) return;
  // Bending mode, paper eqs 1-2 in Cartesian form (Scene::bending_force).
  const PlanarForce f = scene_.bending_force(p[0], p[1], v[0], v[1]);
  dBodyAddForce(native_->body, f.x, f.y, 0.0);
  dBodySetAngularVel(native_->body, 0.0, 0.0, scene_.spin);
  // The radial direction at the start of the step, where the contact force acts.
  const double rho = std::sqrt(p[0] * p[0] + p[1] * p[1]);
  const double nx = rho > 0.0 ? p[0] / rho : 1.0, ny = rho > 0.0 ? p[1] / rho : 0.0;

  const int contacts = dCollide(native_->disk_geom, native_->bore->geom(), kMaxContacts,
                                contact_geoms_.data(), static_cast<int>(sizeof(dContactGeom)));
  if (contacts == kMaxContacts) ++saturated_steps_;
  attach_contacts(*native_, contact_geoms_.data(), contacts, scene_.friction, erp_cfm_,
                  feedback_.data());

  const int ok = variant_ == Variant::step ? dWorldStep(native_->world, time_step_)
                                           : dWorldQuickStep(native_->world, time_step_);
  double fx = 0.0, fy = 0.0;
  for (int i = 0; i < contacts; ++i) {
    fx += feedback_[static_cast<std::size_t>(i)].f1[0];
    fy += feedback_[static_cast<std::size_t>(i)].f1[1];
  }
  dJointGroupEmpty(native_->contact_group);
  if (ok == 0) finite_ = false;  // the stepper could not allocate its working memory
  update_sample(contacts, fx, fy, nx, ny);
}

// Observation after a step: the state at its end, the contacts and forces that acted during it.
// The wall force (fx, fy) is split along the radial direction (nx, ny) at the start of the step,
// where the contacts were found: N = -F.e_rho (the normal force's magnitude) and
// F_theta = F.e_theta with e_theta = z x e_rho (the rolling direction, +theta). Projecting keeps
// the friction row's force out of the normal force (dJointFeedback gives only their sum).
void OdeEngine::update_sample(int contacts, double fx, double fy, double nx, double ny) {
  Sample s = new_sample();
  const dReal* p = dBodyGetPosition(native_->body);
  const dReal* v = dBodyGetLinearVel(native_->body);
  const dReal* w = dBodyGetAngularVel(native_->body);
  if (!keep_finite(all_finite(p) && all_finite(v) && all_finite(w) && std::isfinite(fx) &&
                   std::isfinite(fy))) {
    return;
  }
  set_motion(s, {p[0], p[1], p[2]}, {v[0], v[1], v[2]}, {w[0], w[1], w[2]});
  s.contact_points = contacts;
  s.penetration = native_->bore->penetration(s.x, s.y, scene_.disk_radius);
  s.normal_force = -(fx * nx + fy * ny);
  s.friction_force = -fx * ny + fy * nx;
  sample_ = s;
}

std::map<std::string, std::string> OdeEngine::settings_used() const {
  std::map<std::string, std::string> m =
      common_settings_used("ode", ode_is_double_precision() ? "float64" : "float32",
                           to_text(variant_), time_step_, settings_);
  m["ode_version"] = ode_version();
  m["ode_configuration"] = ode_configuration();
  m["stepper"] = variant_ == Variant::step ? "dWorldStep" : "dWorldQuickStep";
  m["effective_mass"] = exact_text(scene_.mass);
  add_spring_damper_settings(m, spring_damper_);
  m["soft_erp"] = exact_text(erp_cfm_.erp);
  m["soft_cfm"] = exact_text(erp_cfm_.cfm);
  m["contact_mode"] = "SoftERP|SoftCFM|Approx1|FDir1(z x n)|Mu2(mu2=0)";
  m["friction_mu"] = exact_text(scene_.friction);
  m["bounce"] = "off";
  m["max_contacts"] = std::to_string(kMaxContacts);
  m["spin_inertia"] =
      exact_text(kSpinInertiaFactor * scene_.mass * scene_.disk_radius * scene_.disk_radius);
  m["disk_thickness"] = exact_text(disk_thickness_);
  m["planar_constraint"] = "dJointCreatePlane2D";
  m["random_seed"] = std::to_string(kRandomSeed);
  m["blow_up_bound"] = guard_.text();
  m["steps"] = std::to_string(steps_);
  m["contact_slots_filled_steps"] = std::to_string(saturated_steps_);
  m["ode_messages"] = std::to_string(ode_message_count() - messages_at_reset_);
  if (ode_message_count() > messages_at_reset_) m["ode_last_message"] = ode_last_message();
  if (native_) {
    dVector3 g;
    dWorldGetGravity(native_->world, g);
    m["gravity"] = exact_text(g[0]) + " " + exact_text(g[1]) + " " + exact_text(g[2]);
    m["world_erp"] = exact_text(dWorldGetERP(native_->world));
    m["world_cfm"] = exact_text(dWorldGetCFM(native_->world));
    m["contact_max_correcting_vel"] = exact_text(dWorldGetContactMaxCorrectingVel(native_->world));
    m["contact_surface_layer"] = exact_text(dWorldGetContactSurfaceLayer(native_->world));
    m["auto_disable"] = std::to_string(dWorldGetAutoDisableFlag(native_->world));
    m["linear_damping"] = exact_text(dWorldGetLinearDamping(native_->world));
    m["angular_damping"] = exact_text(dWorldGetAngularDamping(native_->world));
    m["max_angular_speed"] = exact_text(dWorldGetMaxAngularSpeed(native_->world));
    m["gyroscopic"] = std::to_string(dBodyGetGyroscopicMode(native_->body));
    if (variant_ == Variant::quickstep) {
      m["solver_iterations"] = std::to_string(dWorldGetQuickStepNumIterations(native_->world));
      m["quickstep_w"] = exact_text(dWorldGetQuickStepW(native_->world));
    }
  }
  if (settings_.bore == BoreKind::faceted) {
    m["facets"] = std::to_string(settings_.facets);
    m["wall_height"] = exact_text(kWallHeightFactor * disk_thickness_);
    if (const auto* f = native_ ? dynamic_cast<const FacetedBore*>(native_->bore.get()) : nullptr) {
      m["facet_sagitta"] = exact_text(f->sagitta());
    }
  }
  if (native_) m["bore_geometry"] = native_->bore->description();
  return m;
}

}  // namespace whirlbench::engines::ode
