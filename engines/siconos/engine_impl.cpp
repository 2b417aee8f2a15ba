#include "engine_impl.hpp"

#include <SolverOptions.h>

#include <SiconosKernel.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "blas_threads.hpp"
#include "bore.hpp"
#include "native_scene.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"

#ifndef WHIRLBENCH_SICONOS_VERSION
#define WHIRLBENCH_SICONOS_VERSION "unknown"
#endif

namespace whirlbench::engines::siconos {

namespace {

Variant parse_variant(const std::string& name) {
  if (name.empty() || name == "lemke") return Variant::lemke;
  if (name == "nsgs") return Variant::nsgs;
  throw InvalidParameter("variant", name,
                         "\"lemke\" (FrictionContact 2D by Lemke's method, the default) or "
                         "\"nsgs\" (non-smooth Gauss-Seidel with solver_iterations sweeps)");
}

const char* to_text(Variant v) {
  return v == Variant::lemke ? "lemke" : "nsgs";
}

// TimeStepping's solver check: count instead of printing. One engine steps on one thread at a
// time; the counter of the engine being stepped is reached through this thread-local pointer.
thread_local long long* t_failures = nullptr;
void count_solver_failure(int info, Simulation* /*sim*/) {
  if (info != 0 && t_failures != nullptr) ++*t_failures;
}

}  // namespace

std::string siconos_version() {
  return WHIRLBENCH_SICONOS_VERSION;
}

std::unique_ptr<NativeScene> build_native_scene(const Scene& scene, const EngineSettings& settings,
                                                double time_step, CheckSolverFPtr check_solver) {
  const Variant variant = parse_variant(settings.variant);
  auto n = std::make_unique<NativeScene>();
  const double M = scene.mass, r = scene.disk_radius, wB = scene.bending_frequency;
  const double xi = scene.bending_damping;
  const InitialState& s0 = scene.initial;
  const double c = std::cos(s0.theta), s = std::sin(s0.theta);
  const double v_theta = s0.rho * s0.theta_dot;
  auto q0 = std::make_shared<SiconosVector>(3);
  q0->setValue(0, s0.rho * c);
  q0->setValue(1, s0.rho * s);
  q0->setValue(2, 0.0);
  auto v0 = std::make_shared<SiconosVector>(3);
  v0->setValue(0, s0.rho_dot * c - v_theta * s);
  v0->setValue(1, s0.rho_dot * s + v_theta * c);
  v0->setValue(2, scene.spin);
  auto mass = std::make_shared<SimpleMatrix>(3, 3);
  mass->zero();
  mass->setValue(0, 0, M);
  mass->setValue(1, 1, M);
  mass->setValue(2, 2, kSpinInertiaFactor * M * r * r);
  auto stiffness = std::make_shared<SimpleMatrix>(3, 3);
  stiffness->zero();
  stiffness->setValue(0, 0, M * wB * wB);  // eqs 1-2: M omegaB^2 (N/m)
  stiffness->setValue(1, 1, M * wB * wB);
  auto damping = std::make_shared<SimpleMatrix>(3, 3);
  damping->zero();
  damping->setValue(0, 0, 2.0 * xi * wB * M);  // eqs 1-2: 2 xi omegaB M (N s/m)
  damping->setValue(1, 1, 2.0 * xi * wB * M);
  n->disk = std::make_shared<LagrangianLinearTIDS>(q0, v0, mass, stiffness, damping);

  n->relation = std::make_shared<ExactBoreRelation>(scene.bore_radius, r);
  n->law = std::make_shared<NewtonImpactFrictionNSL>(restitution_coefficient(scene.contact_damping),
                                                     0.0, scene.friction, 2);
  n->wall = std::make_shared<Interaction>(n->law, n->relation);
  n->system = std::make_shared<NonSmoothDynamicalSystem>(0.0, kHorizon);
  n->system->insertDynamicalSystem(n->disk);
  n->system->link(n->wall, n->disk);
  n->integrator = std::make_shared<MoreauJeanOSI>(0.5);
  n->discretisation = std::make_shared<TimeDiscretisation>(0.0, time_step);
  n->problem = std::make_shared<FrictionContact>(
      2, variant == Variant::lemke ? SICONOS_FRICTION_2D_LEMKE : SICONOS_FRICTION_2D_NSGS);
  if (variant == Variant::nsgs) {
    n->problem->numericsSolverOptions()->iparam[SICONOS_IPARAM_MAX_ITER] =
        settings.solver_iterations;
  }
  n->simulation =
      std::make_shared<TimeStepping>(n->system, n->discretisation, n->integrator, n->problem);
  if (check_solver != nullptr) n->simulation->setCheckSolverFunction(check_solver);
  n->simulation->initialize();
  n->position = n->disk->q();
  n->velocity = n->disk->velocity();
  return n;
}

SiconosEngine::~SiconosEngine() = default;

namespace {

// The engine's description, fixed for the adapter's life (EngineAdapter::info()).
EngineInfo engine_info() {
  EngineInfo i;
  i.name = "siconos";
  i.version = siconos_version();
  i.precision = "float64";
  Capabilities rigid;
  rigid.contact_law = ContactLaw::rigid;  // impulsive: scored against the rigid closed forms
  rigid.exact_between_steps = false;
  rigid.coulomb_friction = true;  // the Newton impact friction law's cone, exact
  rigid.engine_defaults = false;
  rigid.in_default_suite = false;
  i.variants = {
      {"lemke",
       "Moreau-Jean (theta 0.5), Newton impact friction law, FrictionContact 2D by Lemke's method",
       rigid},
      {"nsgs", "as lemke, the 2D friction contact solved by NSGS (solver_iterations sweeps)",
       rigid},
  };
  i.limitations = {
      "rigid contact (the kappa -> infinity limit): the scene's contact stiffness only sets the "
      "default step T/50; the textbook and matched mappings do not apply",
      "restitution handed over as X(eta) (eq 7 as corrected) from the scene's contact damping "
      "ratio; no contact duration, no penetration law (the Moreau-Jean step lets the disk in by "
      "at most about |v| h)",
      "spin imposed by an inertia of 1e12 M r^2 reset to omega after every step",
      "exact bore only: no faceted bore (UnsupportedFeature)",
      "Debian's Siconos 4.4.0 package installs a CMake config that calls itself 4.5.0 (the "
      "version reported)",
  };
  i.thread_safe = true;
  // In the default suite (lemke): 305 cases, 25 s of engine CPU in all (`whirlbench run
  // --engines reference,siconos`), within the 30 s an engine may add, since one OpenBLAS thread
  // (blas_threads.hpp) made its steps four times cheaper; its onset cases were 16 s each before.
  return i;
}

}  // namespace

SiconosEngine::SiconosEngine() : EngineAdapter(engine_info()) {}

void SiconosEngine::reset(const Scene& scene, const EngineSettings& settings) {
  validate(scene);
  use_one_blas_thread();  // blas_threads.hpp: OpenBLAS's pool costs more than the step
  const Variant variant = parse_variant(settings.variant);
  const double h = checked_time_step(scene, settings);
  if (settings.bore != BoreKind::exact) {
    throw UnsupportedFeature(
        "siconos: only the exact bore (a faceted bore would need one relation per facet with "
        "its own active set; not built)");
  }
  if (variant == Variant::nsgs) require_solver_iterations(settings, " for nsgs");
  const double X = restitution_coefficient(scene.contact_damping);  // eq 7, corrected

  start_run(scene, settings, h);
  variant_ = variant;
  restitution_ = X;
  contact_steps_ = 0;
  solver_failures_ = 0;

  native_ = build_native_scene(scene, settings, h, &count_solver_failure);
  const double c = std::cos(scene.initial.theta), s = std::sin(scene.initial.theta);

  // At reset no impulse has acted: the sample reports the state and no wall force.
  update_sample(false, 0.0, 0.0, c, s);
}

void SiconosEngine::step() {
  if (!native_) throw std::logic_error("siconos: step() before reset()");
  if (!count_step()) return;
  const SiconosVector& q = *native_->position;
  const SiconosVector& v = *native_->velocity;
  const double x = q.getValue(0), y = q.getValue(1), vx = v.getValue(0), vy = v.getValue(1);
  if (!within_guard(x, y, 0.0, vx, vy, 0.0)) return;
  // The radial direction at the start of the step, where the relation's rows are taken.
  const double rho = std::hypot(x, y);
  const double nx = rho > 0.0 ? x / rho : 1.0, ny = rho > 0.0 ? y / rho : 0.0;

  t_failures = &solver_failures_;
  native_->simulation->computeOneStep();
  t_failures = nullptr;
  const SP::InteractionsGraph active = native_->simulation->indexSet(1);
  const bool in_contact = active && active->size() > 0;
  double lambda_n = 0.0, lambda_t = 0.0;
  if (in_contact) {
    ++contact_steps_;
    const SiconosVector& lambda = *native_->wall->lambda(1);
    lambda_n = lambda.getValue(0);
    lambda_t = lambda.getValue(1);
  }
  native_->velocity->setValue(2, scene_.spin);  // the imposed spin, before it enters the memory
  native_->simulation->nextStep();
  update_sample(in_contact, lambda_n, lambda_t, nx, ny);
}

// Observation after a step: the state at its end, the impulses that acted during it as mean
// forces over the step. Normal impulse lambda_n >= 0 pushes the centre along -e_r (N = lambda_n /
// h); the tangential impulse acts along e_t (+theta) on the contact point (F_theta = lambda_t / h).
void SiconosEngine::update_sample(bool in_contact, double lambda_n, double lambda_t, double /*nx*/,
                                  double /*ny*/) {
  Sample s = new_sample();
  if (finite_) {
    const SiconosVector& q = *native_->position;
    const SiconosVector& v = *native_->velocity;
    s.x = q.getValue(0);
    s.y = q.getValue(1);
    s.vx = v.getValue(0);
    s.vy = v.getValue(1);
    s.spin = v.getValue(2);
    s.normal_force = in_contact ? std::max(0.0, lambda_n) / time_step_ : 0.0;
    s.friction_force = in_contact ? lambda_t / time_step_ : 0.0;
  }
  if (!keep_finite(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.vx) &&
                   std::isfinite(s.vy) && std::isfinite(s.spin) && std::isfinite(s.normal_force) &&
                   std::isfinite(s.friction_force))) {
    return;
  }
  // An active interaction with a zero impulse exerts no force: not a wall contact.
  s.contact_points = s.normal_force > 0.0 ? 1 : 0;
  const double rho = std::hypot(s.x, s.y);
  s.penetration = std::max(0.0, rho - scene_.gap());
  sample_ = s;
}

std::map<std::string, std::string> SiconosEngine::settings_used() const {
  std::map<std::string, std::string> m;
  m["engine"] = "siconos";
  m["siconos_version"] = siconos_version();
  m["precision"] = "float64";
  m["variant"] = to_text(variant_);
  m["time_step"] = exact_text(time_step_);
  m["mapping"] = "not applicable (rigid contact)";
  m["bore"] = to_string(settings_.bore);
  m["contact_law"] = "rigid";
  m["nonsmooth_law"] = "NewtonImpactFrictionNSL(en, et = 0, mu, 2)";
  m["restitution_en"] = exact_text(restitution_);
  m["restitution_source"] =
      "X(eta) of eq 7 (corrected), eta = " + exact_text(scene_.contact_damping);
  m["friction_mu"] = exact_text(scene_.friction);
  m["integrator"] = "MoreauJeanOSI(theta = 0.5)";
  m["one_step_problem"] = variant_ == Variant::lemke
                              ? "FrictionContact(2, SICONOS_FRICTION_2D_LEMKE)"
                              : "FrictionContact(2, SICONOS_FRICTION_2D_NSGS)";
  if (variant_ == Variant::nsgs)
    m["solver_iterations"] = std::to_string(settings_.solver_iterations);
  m["simulation"] = "TimeStepping";
  m["bending"] = "LagrangianLinearTIDS K = M omegaB^2, C = 2 xi omegaB M (implicit)";
  m["spin_inertia"] =
      exact_text(kSpinInertiaFactor * scene_.mass * scene_.disk_radius * scene_.disk_radius);
  m["blow_up_bound"] = guard_.text();
  m["steps"] = std::to_string(steps_);
  m["contact_steps"] = std::to_string(contact_steps_);
  m["solver_failures"] = std::to_string(solver_failures_);
  if (native_) m["bore_geometry"] = native_->relation->description();
  return m;
}

Recipe SiconosEngine::recipe(const RecipeRequest& request) const {
  if (!(request.damping_ratio >= 0.0 && request.damping_ratio < 1.0)) {
    throw InvalidParameter("damping_ratio", request.damping_ratio, "[0, 1)");
  }
  if (!(request.friction >= 0.0)) throw InvalidParameter("friction", request.friction, "[0, inf)");
  Recipe rc;
  rc.engine = "siconos";
  rc.variant = request.variant.empty() ? "lemke" : request.variant;
  rc.mapping = request.mapping;
  rc.parameters = {
      {"en", restitution_coefficient(request.damping_ratio), "-",
       "NewtonImpactFrictionNSL(en, et, mu, 2): normal restitution X(eta) of eq 7 (corrected)"},
      {"et", 0.0, "-", "NewtonImpactFrictionNSL(en, et, mu, 2): tangential restitution"},
      {"mu", request.friction, "-", "NewtonImpactFrictionNSL(en, et, mu, 2): Coulomb friction"},
      {"theta", 0.5, "-", "MoreauJeanOSI(theta)"},
      {"h", request.time_step, "s", "TimeDiscretisation(t0, h)"},
  };
  rc.notes = {
      "rigid contact: the stiffness K and the textbook/matched mappings do not apply; only "
      "eta enters, through X(eta) (the restitution of the Kelvin-Voigt contact released at zero "
      "force)",
      "the relation must give the gap as h and the tangential row with the contact point's lever "
      "arm (LagrangianScleronomousR: computeh, computeJachq)",
      "FrictionContact(2, SICONOS_FRICTION_2D_LEMKE) for the one-step problem",
  };
  return rc;
}

}  // namespace whirlbench::engines::siconos
