#include "engine_impl.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <string>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"

namespace whirlbench::engines::simbody {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr const char* kVariantNames =
    "\"rk_merson\" (the default), \"semi_explicit_euler\", \"error_controlled\" or \"hertz\"";

Variant parse_variant(const std::string& name) {
  if (name.empty() || name == "rk_merson") return Variant::rk_merson;
  if (name == "semi_explicit_euler") return Variant::semi_explicit_euler;
  if (name == "error_controlled") return Variant::error_controlled;
  if (name == "hertz") return Variant::hertz;
  throw InvalidParameter("variant", name, kVariantNames);
}

const char* to_text(Variant v) {
  switch (v) {
    case Variant::rk_merson:
      return "rk_merson";
    case Variant::semi_explicit_euler:
      return "semi_explicit_euler";
    case Variant::error_controlled:
      return "error_controlled";
    case Variant::hertz:
      return "hertz";
  }
  return "unknown";
}

const char* integrator_name(Variant v) {
  return v == Variant::semi_explicit_euler ? "SemiExplicitEuler2Integrator"
                                           : "RungeKuttaMersonIntegrator";
}

double effective_radius(const Scene& scene) {
  return scene.disk_radius * scene.bore_radius / (scene.bore_radius - scene.disk_radius);
}

// The textbook mapping's refusal (engine_impl.hpp, "The contact mappings").
constexpr const char* kNoTextbook =
    "simbody: the textbook mapping does not apply. It is the backward-Euler ERP/CFM form of a "
    "constraint solver's contact row; Simbody integrates the continuous Kelvin-Voigt law, whose "
    "matched mapping is the identity (K and c unchanged). Use the matched mapping";

}  // namespace

std::string simbody_version() {
  int major = 0, minor = 0, build = 0;
  SimTK_version_simbody(&major, &minor, &build);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build);
}

// ---- The hertz variant's fit -------------------------------------------------------------

namespace {

// The restitution of a one-dimensional impact at speed v > 0 on a wall whose force per unit mass
// is force(x, xdot) >= 0, with a constant load acceleration `load` (m/s^2) pushing into the wall:
// x'' = load - force(x, x'), from x = 0 until x returns to 0 (RK4, about 4000 steps a contact of
// length x_scale / v).
template <class Force>
double restitution_1d(double v, double load, double x_scale, const Force& force) {
  const double dt = (x_scale / v) / 1000.0;
  auto accel = [&](double x, double xd) { return load - force(std::max(x, 0.0), xd); };
  double x = 0.0, xd = v;
  for (int i = 0; i < 1000000; ++i) {
    const double k1x = xd, k1v = accel(x, xd);
    const double k2x = xd + 0.5 * dt * k1v, k2v = accel(x + 0.5 * dt * k1x, xd + 0.5 * dt * k1v);
    const double k3x = xd + 0.5 * dt * k2v, k3v = accel(x + 0.5 * dt * k2x, xd + 0.5 * dt * k2v);
    const double k4x = xd + dt * k3v, k4v = accel(x + dt * k3x, xd + dt * k3v);
    const double x1 = x + dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double xd1 = xd + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (x1 <= 0.0 && i > 0) {
      const double s = x / (x - x1);  // the exit within this step, linear in x
      return -(xd + s * (xd1 - xd)) / v;
    }
    x = x1;
    xd = xd1;
  }
  return kNaN;
}

}  // namespace

double hunt_crossley_restitution(double mass, double k, double c, double v, double load) {
  const double x_max = std::pow(1.25 * mass * v * v / k, 0.4);  // undamped maximum (m)
  return restitution_1d(v, load, x_max, [&](double x, double xd) {
    return (k / mass) * x * std::sqrt(x) * std::max(0.0, 1.0 + 1.5 * c * xd);
  });
}

double kelvin_voigt_restitution(double mass, double K, double c, double v, double load) {
  return restitution_1d(v, load, v * std::sqrt(mass / K), [&](double x, double xd) {
    return std::max(0.0, (K * x + c * xd) / mass);  // released at zero force (eq 3)
  });
}

HertzFit fit_hertz(double mass, double stiffness, double eta, double fit_speed,
                   double effective_radius_m, double load) {
  HertzFit f;
  f.fit_speed = fit_speed;
  // The same maximum penetration as the undamped linear wall at fit_speed: (1/2) M v^2 =
  // (2/5) k_H x^2.5 with x = v sqrt(M/K).
  const double x_max = fit_speed * std::sqrt(mass / stiffness);
  f.stiffness = 1.25 * mass * fit_speed * fit_speed / std::pow(x_max, 2.5);
  // The target: the Kelvin-Voigt wall's restitution in the same one-dimensional impact under the
  // same load (X(eta) without it).
  const double c_kv = 2.0 * eta * std::sqrt(mass * stiffness);
  f.restitution_target = kelvin_voigt_restitution(mass, stiffness, c_kv, fit_speed, load);
  auto e = [&](double c) {
    return hunt_crossley_restitution(mass, f.stiffness, c, fit_speed, load);
  };
  double lo = 0.0, hi = 1.0 / fit_speed;
  if (eta > 0.0) {
    while (e(hi) > f.restitution_target) hi *= 2.0;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (e(mid) > f.restitution_target ? lo : hi) = mid;
    }
  }
  f.dissipation = eta > 0.0 ? 0.5 * (lo + hi) : 0.0;
  f.restitution_fit = e(f.dissipation);
  // Simbody's HertzCircular with two equal materials of modulus E: k = E^(2/3) / 2 and
  // F = (4/3) k^1.5 sqrt(R) x^1.5, so k_H = (4/3) sqrt(R) E / 2^1.5.
  f.youngs_modulus = f.stiffness * 3.0 * std::pow(2.0, 1.5) / (4.0 * std::sqrt(effective_radius_m));
  return f;
}

// ---- The native scene --------------------------------------------------------------------

void NativeScene::step() {
  ++steps;
  integrator->stepTo(static_cast<double>(steps) * time_step);
}

std::unique_ptr<NativeScene> build_native_scene(const Scene& scene, const NativeOptions& o) {
  using namespace SimTK;
  auto ns = std::make_unique<NativeScene>();
  ns->time_step = o.time_step;
  const double M = scene.mass, r = scene.disk_radius, R = scene.bore_radius;
  const double wB = scene.bending_frequency, xi = scene.bending_damping;

  // The materials: read by the hertz variant's HertzCircular only (both equal, so Simbody's
  // stiffness-share combining gives E and c unchanged); the Kelvin-Voigt generator has its own.
  const bool hertz = o.variant == Variant::hertz;
  const ContactMaterial material(hertz ? o.hertz.youngs_modulus : 1.0,
                                 hertz ? o.hertz.dissipation : 0.0, scene.friction, scene.friction,
                                 0.0);

  Body::Rigid body(MassProperties(M, Vec3(0), M * UnitInertia::sphere(r)));
  body.addContactSurface(Transform(), ContactSurface(ContactGeometry::Sphere(r), material));
  ns->disk = MobilizedBody::Planar(ns->matter.updGround(), Transform(), body, Transform());
  ns->matter.updGround().updBody().addContactSurface(
      Transform(), ContactSurface(ContactGeometry::Cylinder(R), material));

  // Spin imposed: the rotation's speed (u0) held at omega.
  Constraint::ConstantSpeed(ns->disk, MobilizerUIndex(0), scene.spin);
  // Bending mode (paper eqs 1-2) on x (q1, u1) and y (q2, u2).
  for (int i = 1; i <= 2; ++i) {
    Force::MobilityLinearSpring(ns->forces, ns->disk, MobilizerQIndex(i), M * wB * wB, 0.0);
    Force::MobilityLinearDamper(ns->forces, ns->disk, MobilizerUIndex(i), 2.0 * xi * wB * M);
  }

  ns->tracker.adoptContactTracker(new ExactBoreTracker());
  ns->contact.setTransitionVelocity(o.transition_speed);
  if (!hertz) {
    const double c = 2.0 * scene.contact_damping * std::sqrt(M * scene.contact_stiffness);
    ns->contact.adoptForceGenerator(
        new KelvinVoigtGenerator(scene.contact_stiffness, c, scene.friction, o.transition_speed));
  }

  State state = ns->system.realizeTopology();
  const InitialState& s0 = scene.initial;
  const double cs = std::cos(s0.theta), sn = std::sin(s0.theta);
  const double v_theta = s0.rho * s0.theta_dot;
  ns->disk.setOneQ(state, 0, 0.0);
  ns->disk.setOneQ(state, 1, s0.rho * cs);
  ns->disk.setOneQ(state, 2, s0.rho * sn);
  ns->disk.setOneU(state, 0, scene.spin);
  ns->disk.setOneU(state, 1, s0.rho_dot * cs - v_theta * sn);
  ns->disk.setOneU(state, 2, s0.rho_dot * sn + v_theta * cs);

  if (o.variant == Variant::semi_explicit_euler) {
    ns->integrator = std::make_unique<SemiExplicitEuler2Integrator>(ns->system);
  } else {
    ns->integrator = std::make_unique<RungeKuttaMersonIntegrator>(ns->system);
  }
  if (o.variant == Variant::error_controlled) {
    ns->integrator->setAccuracy(o.accuracy);
  } else {
    ns->integrator->setFixedStepSize(o.time_step);
    // Each stepTo((n + 1) h) then ends on a step, not on an interpolated state: with
    // interpolation allowed, the step's end t_n + h lands an ulp past (n + 1) h and Simbody built
    // an interpolated state (a State copy and a realization) for every sample, half of the step's
    // time (perf, whirlbench_benchmark_simbody).
    ns->integrator->setAllowInterpolation(false);
  }
  ns->integrator->initialize(state);
  return ns;
}

// ---- The engine --------------------------------------------------------------------------

SimbodyEngine::~SimbodyEngine() = default;

namespace {

// The engine's description, fixed for the adapter's life (EngineAdapter::info()).
EngineInfo engine_info() {
  EngineInfo i;
  i.name = "simbody";
  i.version = simbody_version();
  i.precision = sizeof(SimTK::Real) == sizeof(double) ? "float64" : "float32";
  // Regularised friction in every variant: no true stick (engine_impl.hpp).
  Capabilities kv;
  kv.coulomb_friction = false;
  Capabilities hertz = kv;
  hertz.engine_defaults = true;  // Simbody's own law, measured beside the others
  i.variants = {
      {"rk_merson",
       "RungeKuttaMersonIntegrator at the fixed step h (Simbody's default integrator, error "
       "control off), Kelvin-Voigt force generator",
       kv},
      {"semi_explicit_euler",
       "SemiExplicitEuler2Integrator at the fixed step h (two semi-explicit Euler half steps), "
       "Kelvin-Voigt force generator",
       kv},
      {"error_controlled",
       "RungeKuttaMersonIntegrator under its error control (integrator_accuracy, default 1e-5; "
       "Simbody's own 1e-3 misses restitution by up to 1.1 %); "
       "h is the sampling interval only",
       kv},
      {"hertz",
       "Simbody's native Hertz / Hunt-Crossley law and Stribeck friction, restitution fitted at "
       "one impact speed (0.5 r|omega|), fixed-step RK-Merson",
       hertz},
  };
  i.limitations = {
      "friction regularised (every variant): below the transition speed vt "
      "(friction_transition_speed, default 1e-3 m/s; Simbody's own default is 0.01 m/s) the "
      "friction "
      "ramps linearly from "
      "0 to mu N, so there is no true stick; a sticking disk keeps a slip of a fraction of vt",
      "no textbook mapping: Simbody integrates the continuous Kelvin-Voigt law (matched = K and c "
      "unchanged); the backward-Euler ERP/CFM form has no counterpart (UnsupportedFeature)",
      "no faceted bore: Simbody's mesh contact is served by its elastic foundation generator "
      "only (a pressure law over the faces, not a Kelvin-Voigt point contact), and its "
      "sphere-mesh tracker treats the mesh as a solid's surface; only the exact bore (a "
      "ContactTracker for a sphere inside a ContactGeometry::Cylinder)",
      "explicit integrators: the contact is stiff (w h = pi/50 at h = T/50) and the friction "
      "ramp stiffer still (mu N / (M vt) per second); steps beyond the integrators' stability "
      "limits blow up (reported as not finite)",
      "hertz variant: Hunt-Crossley restitution depends on the impact speed; fitted at one speed "
      "it drifts at the others (measured by the conformance suite); its Stribeck friction has "
      "zero slope at zero slip (simbody/simbody#245)",
      "spin imposed by Constraint::ConstantSpeed on the Planar mobiliser's rotation",
  };
  i.thread_safe = true;  // one system per instance; the tracker and generator hold no shared state
  // whirlbench_benchmark_simbody: about 100 us of CPU a step (RK-Merson at fixed h, 125-154 us on
  // busy cores), 20 times DART's. The default suite's cases for the default variant (exact bore,
  // matched: the plan DART kv runs there, 6.4 million steps, 4.8 million of them onset's) would
  // take about 640 s of CPU against an engine's 30 s; within it a step would have to cost 5 us.
  i.suite_exclusion =
      "its steps cost about 100 us of CPU each (RK-Merson, whirlbench_benchmark_simbody): its "
      "default-suite cases (6.4 million steps) would take about 640 s of CPU, over the 30 s an "
      "engine may add to the default suite";
  return i;
}

}  // namespace

SimbodyEngine::SimbodyEngine() : EngineAdapter(engine_info()) {}

void SimbodyEngine::reset(const Scene& scene, const EngineSettings& settings) {
  validate(scene);
  const Variant variant = parse_variant(settings.variant);
  const double h = checked_time_step(scene, settings);
  const double vt = settings.friction_transition_speed == 0.0 ? kDefaultTransitionSpeed
                                                              : settings.friction_transition_speed;
  if (!std::isfinite(vt) || vt <= 0.0) {
    throw InvalidParameter("friction_transition_speed", settings.friction_transition_speed,
                           "(0, inf) m/s, or 0 for the default 1e-3 m/s");
  }
  const double accuracy =
      settings.integrator_accuracy == 0.0 ? kDefaultAccuracy : settings.integrator_accuracy;
  if (!std::isfinite(accuracy) || accuracy <= 0.0 || accuracy >= 1.0) {
    throw InvalidParameter("integrator_accuracy", settings.integrator_accuracy,
                           "(0, 1), or 0 for the variant's default 1e-5");
  }
  if (settings.bore == BoreKind::faceted) {
    throw UnsupportedFeature(
        "simbody: no faceted bore. Simbody's mesh contact is served by its elastic foundation "
        "generator only, a pressure law over the mesh faces rather than a Kelvin-Voigt point "
        "contact, and its sphere-mesh tracker treats the mesh as the surface of a solid; use the "
        "exact bore");
  }
  if (settings.mapping == ContactMapping::textbook) throw UnsupportedFeature(kNoTextbook);

  NativeOptions o;
  o.variant = variant;
  o.time_step = h;
  o.transition_speed = vt;
  o.accuracy = accuracy;
  if (variant == Variant::hertz) {
    o.hertz = fit_hertz(scene.mass, scene.contact_stiffness, scene.contact_damping,
                        kHertzFitSpeed * scene.disk_radius * std::abs(scene.spin),
                        effective_radius(scene), /*load=*/0.0);  // a free drop (engine_impl.hpp)
  }
  native_.reset();
  native_ = build_native_scene(scene, o);
  start_run(scene, settings, h);
  options_ = o;
  failure_.clear();
  update_sample();
}

void SimbodyEngine::step() {
  if (!native_) throw std::logic_error("simbody: step() before reset()");
  if (!count_step()) return;
  // The state at the step's start is the last sample's.
  if (!within_guard(sample_.x, sample_.y, 0.0, sample_.vx, sample_.vy, 0.0)) return;
  try {
    native_->step();
  } catch (const std::exception& e) {
    finite_ = false;
    failure_ = e.what();
  }
  update_sample();
}

// Observation after a step: the state at its end, and the contact force of the law at that
// state (a force law of the state: what acts at the end of the step, not an average over it).
// The wall force on the disk F is split along the radial direction e_rho of the end state:
// N = -F.e_rho (the normal force's magnitude) and F_theta = F.e_theta (+theta, rolling).
void SimbodyEngine::update_sample() {
  Sample s = new_sample();
  if (!keep_finite(true)) return;  // blown up at an earlier step, or the step failed
  const SimTK::State& st = native_->state();
  const SimTK::MobilizedBody::Planar& disk = native_->disk;
  s.x = disk.getOneQ(st, 1);
  s.y = disk.getOneQ(st, 2);
  s.vx = disk.getOneU(st, 1);
  s.vy = disk.getOneU(st, 2);
  s.spin = disk.getOneU(st, 0);
  const double rho = std::hypot(s.x, s.y);
  const double nx = rho > 0.0 ? s.x / rho : 1.0, ny = rho > 0.0 ? s.y / rho : 0.0;
  double fx = 0.0, fy = 0.0;
  try {
    const int n = native_->contact.getNumContactForces(st);
    for (int i = 0; i < n; ++i) {
      const SimTK::Vec3& f_wall = native_->contact.getContactForce(st, i).getForceOnSurface2()[1];
      // The force on the disk is the opposite of the force on the wall.
      fx -= f_wall[0];
      fy -= f_wall[1];
    }
    s.contact_points = native_->tracker.getActiveContacts(st).getNumContacts();
  } catch (const std::exception& e) {
    failure_ = e.what();
    keep_finite(false);
    return;
  }
  if (!keep_finite(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.vx) &&
                   std::isfinite(s.vy) && std::isfinite(s.spin) && std::isfinite(fx) &&
                   std::isfinite(fy))) {
    return;
  }
  s.penetration = exact_penetration(s.x, s.y, scene_.disk_radius, scene_.bore_radius);
  s.normal_force = -(fx * nx + fy * ny);
  s.friction_force = -fx * ny + fy * nx;
  sample_ = s;
}

std::map<std::string, std::string> SimbodyEngine::settings_used() const {
  std::map<std::string, std::string> m;
  m["engine"] = "simbody";
  m["simbody_version"] = simbody_version();
  m["precision"] = sizeof(SimTK::Real) == sizeof(double) ? "float64" : "float32";
  m["variant"] = to_text(options_.variant);
  m["integrator"] = integrator_name(options_.variant);
  m["time_step"] = exact_text(options_.time_step);
  if (options_.variant == Variant::error_controlled) {
    m["integrator_accuracy"] = exact_text(options_.accuracy);
    m["step_control"] = "error-controlled (h is the sampling interval)";
  } else {
    m["step_control"] = "fixed step h (Integrator::setFixedStepSize)";
  }
  m["mapping"] = to_string(settings_.mapping) + " (continuous law: K and c unchanged)";
  m["bore"] = to_string(settings_.bore);
  m["bore_geometry"] =
      "ContactGeometry::Cylinder(R = " + exact_text(scene_.bore_radius) +
      " m) on Ground, exact-bore ContactTracker for (Sphere, Cylinder): depth rho + r - R";
  m["disk_geometry"] = "ContactGeometry::Sphere(r = " + exact_text(scene_.disk_radius) + " m)";
  m["friction_mu"] = exact_text(scene_.friction);
  m["friction_transition_speed"] = exact_text(options_.transition_speed);
  if (options_.variant == Variant::hertz) {
    m["contact_law"] = "HertzCircular (Hunt-Crossley): F = k_H x^1.5 (1 + 1.5 c xdot)";
    m["friction_law"] = "Simbody Stribeck, us = ud = mu, uv = 0, transition speed vt";
    m["hertz_stiffness"] = exact_text(options_.hertz.stiffness);
    m["hertz_dissipation"] = exact_text(options_.hertz.dissipation);
    m["hertz_youngs_modulus"] = exact_text(options_.hertz.youngs_modulus);
    m["restitution_fit_speed"] = exact_text(options_.hertz.fit_speed);
    m["hertz_restitution_at_fit_speed"] = exact_text(options_.hertz.restitution_fit);
    m["hertz_restitution_target"] = exact_text(options_.hertz.restitution_target);
    m["hertz_fit"] = "free one-dimensional impact (no load) at restitution_fit_speed";
    m["hertz_effective_radius"] = exact_text(effective_radius(scene_));
  } else {
    m["contact_law"] = "Kelvin-Voigt ContactForceGenerator: N = K x + c xdot, released at N <= 0";
    m["friction_law"] = "regularised Coulomb: mu N v_t / max(|v_t|, vt)";
    m["contact_stiffness"] = exact_text(scene_.contact_stiffness);
    m["contact_damping"] = exact_text(2.0 * scene_.contact_damping *
                                      std::sqrt(scene_.mass * scene_.contact_stiffness));
  }
  m["spin_constraint"] = "Constraint::ConstantSpeed on MobilizedBody::Planar u0";
  m["bending"] = "Force::MobilityLinearSpring k = " +
                 exact_text(scene_.mass * scene_.bending_frequency * scene_.bending_frequency) +
                 " N/m, Force::MobilityLinearDamper c = " +
                 exact_text(2.0 * scene_.bending_damping * scene_.bending_frequency * scene_.mass) +
                 " N s/m, on x and y";
  m["gravity"] = "none";
  m["blow_up_bound"] = guard_.text();
  m["steps"] = std::to_string(steps_);
  if (native_) {
    m["integrator_steps_taken"] = std::to_string(native_->integrator->getNumStepsTaken());
    m["integrator_steps_attempted"] = std::to_string(native_->integrator->getNumStepsAttempted());
    m["integrator_realizations"] = std::to_string(native_->integrator->getNumRealizations());
  }
  if (!failure_.empty()) m["simbody_failure"] = failure_;
  return m;
}

Recipe SimbodyEngine::recipe(const RecipeRequest& q) const {
  require_positive("stiffness", q.stiffness);
  require_positive("effective_mass", q.effective_mass);
  require_positive("time_step", q.time_step);
  require_in_range("damping_ratio", q.damping_ratio, 0.0, 1.0, true, false);
  if (!std::isfinite(q.friction) || q.friction < 0.0) {
    throw InvalidParameter("friction", q.friction, "[0, inf)");
  }
  const Variant v = parse_variant(q.variant);
  if (v == Variant::hertz) {
    throw UnsupportedFeature(
        "simbody hertz: the Hunt-Crossley law's restitution depends on the impact speed, so no "
        "speed-independent recipe makes it a Kelvin-Voigt wall; use the default variant");
  }
  if (q.mapping == ContactMapping::textbook) throw UnsupportedFeature(kNoTextbook);
  Recipe r;
  r.engine = "simbody";
  r.variant = to_text(v);
  r.mapping = q.mapping;
  const double c = 2.0 * q.damping_ratio * std::sqrt(q.stiffness * q.effective_mass);
  const std::string generator =
      "a ContactForceGenerator subclass for CircularPointContact (N = K x + c xdot, released at "
      "N <= 0), adopted with CompliantContactSubsystem::adoptForceGenerator";
  r.parameters = {
      {"stiffness", q.stiffness, "N/m", "K of " + generator},
      {"dissipation", c, "N s/m", "c = 2 eta sqrt(K M_eff) of the same generator"},
      {"friction", q.friction, "-",
       "mu of the generator's friction mu N v_t / max(|v_t|, vt) (ContactMaterial's static and "
       "dynamic friction when Simbody's own friction is used)"},
      {"transition_velocity", kDefaultTransitionSpeed, "m/s",
       "vt: CompliantContactSubsystem::setTransitionVelocity, and the generator's ramp"},
  };
  if (v == Variant::error_controlled) {
    r.parameters.push_back({"accuracy", kDefaultAccuracy, "-", "Integrator::setAccuracy"});
  } else {
    r.parameters.push_back({"fixed_step_size", q.time_step, "s",
                            std::string(integrator_name(v)) + "::setFixedStepSize"});
  }
  r.notes = {
      "the continuous law: K and c are not remapped for the step (the matched mapping of an "
      "integrator of the continuous law is the identity); the integrator's error is its own",
      "replace the Hertz generator for CircularPointContact (adoptForceGenerator), and give the "
      "pair of surfaces a ContactTracker that reports the contact depth and normal of your "
      "geometry",
      "friction is regularised: choose vt well below the slip speeds that matter; a smaller vt "
      "is a stiffer ramp (rate mu N / (M_eff vt)) and needs a smaller fixed step",
      "no gravity or other defaults to disable: Simbody adds no forces of its own",
  };
  return r;
}

}  // namespace whirlbench::engines::simbody
