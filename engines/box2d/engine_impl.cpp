#include "engine_impl.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/bore_polygon.hpp"

#ifndef WHIRLBENCH_BOX2D_VERSION
#define WHIRLBENCH_BOX2D_VERSION "unknown"
#endif

namespace whirlbench::engines::box2d {

namespace {

// b2Contact fills its shape-pair registry on the first contact it creates, unguarded: do that
// once per process before any engine steps, so that two engines in two threads never race on it.
void ensure_box2d_initialised() {
  static std::once_flag once;
  std::call_once(once, [] {
    b2World world(b2Vec2(0.0f, 0.0f));
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    b2Body* a = world.CreateBody(&bd);
    b2CircleShape c;
    c.m_radius = 1.0f;
    a->CreateFixture(&c, 1.0f);
    bd.type = b2_staticBody;
    world.CreateBody(&bd)->CreateFixture(&c, 0.0f);
    world.Step(1.0f, 1, 1);
  });
}

const VariantInfo kVariant{
    "", "b2World::Step: sequential impulses, restitution X(eta), Coulomb friction (float32)",
    Capabilities{.contact_law = ContactLaw::rigid}};

}  // namespace

std::string box2d_version() {
  return std::to_string(b2_version.major) + "." + std::to_string(b2_version.minor) + "." +
         std::to_string(b2_version.revision);
}

void build_world(Box2dWorld& w, const Scene& scene, const EngineSettings& settings, double X) {
  ensure_box2d_initialised();
  w.world.reset();
  w.disk = nullptr;
  w.disk_fixture = nullptr;
  w.bore = nullptr;
  w.world = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
  b2World& world = *w.world;
  world.SetAllowSleeping(false);
  world.SetWarmStarting(false);
  world.SetContinuousPhysics(false);
  world.SetSubStepping(false);
  world.SetContactListener(&w.contacts);

  w.bore = build_bore(world, settings.bore, scene.bore_radius, settings.facets);

  const InitialState& s0 = scene.initial;
  const double c = std::cos(s0.theta), s = std::sin(s0.theta);
  const double v_theta = s0.rho * s0.theta_dot;
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.allowSleep = false;
  bd.awake = true;
  bd.bullet = false;
  bd.linearDamping = 0.0f;
  bd.angularDamping = 0.0f;
  bd.position.Set(static_cast<float>(s0.rho * c), static_cast<float>(s0.rho * s));
  // v = rho_dot e_rho + rho theta_dot e_theta, e_rho = (c, s), e_theta = (-s, c).
  bd.linearVelocity.Set(static_cast<float>(s0.rho_dot * c - v_theta * s),
                        static_cast<float>(s0.rho_dot * s + v_theta * c));
  bd.angularVelocity = static_cast<float>(scene.spin);
  w.disk = world.CreateBody(&bd);
  b2CircleShape disk;
  disk.m_p.Set(0.0f, 0.0f);
  disk.m_radius = static_cast<float>(scene.disk_radius);
  b2FixtureDef fd;
  fd.shape = &disk;
  fd.density = 1.0f;  // replaced by SetMassData below
  fd.friction = static_cast<float>(scene.friction * scene.friction);  // sqrt(mu^2 * 1) = mu
  fd.restitution = static_cast<float>(X);                             // max(X, 0) = X
  fd.restitutionThreshold = 0.0f;
  w.disk_fixture = w.disk->CreateFixture(&fd);
  b2MassData md;
  md.mass = static_cast<float>(scene.mass);
  md.center.Set(0.0f, 0.0f);
  md.I =
      static_cast<float>(kSpinInertiaFactor * scene.mass * scene.disk_radius * scene.disk_radius);
  w.disk->SetMassData(&md);
  w.contacts.configure(w.disk_fixture, settings.bore, scene.bore_radius, scene.disk_radius);
}

Box2dEngine::~Box2dEngine() = default;

namespace {

// The engine's description, fixed for the adapter's life (EngineAdapter::info()).
EngineInfo engine_info() {
  EngineInfo i;
  i.name = "box2d";
  i.version = WHIRLBENCH_BOX2D_VERSION;
  i.precision = "float32";
  i.thread_safe = true;
  i.variants = {kVariant};
  i.limitations = {
      "float32 only (Debian's build): positions near 0.1 m resolve to 7.5e-9 m, velocities "
      "near 1 m/s to 6e-8 m/s",
      "rigid (impulsive) contact: no stiffness or damping; restitution X(eta) (eq 7) handed to "
      "the solver, restitutionThreshold set to 0 (its 1 m/s default removes every bounce at or "
      "below 1 m/s); the contact mappings do not apply",
      "exact bore through a manifold rewrite of a static proxy circle in b2ContactListener::"
      "PreSolve (no custom shapes in Box2D 2.4), placed so that Box2D's position solver removes "
      "the true penetration (not only what exceeds its 5 mm b2_linearSlop) and the contact "
      "point is the disk's surface point (bore.hpp)",
      "faceted bore: a clockwise b2ChainShape loop; its 0.01 m skin (b2_polygonRadius) is "
      "compensated by building the loop kSkin outside the shared polygon's facets; the corners "
      "are rounded by the skin; at most max_loop_facets(R) facets (CreateLoop asserts corners "
      "closer than 5 mm: 766 at R = 0.6 m, 1024 refused), larger counts refused",
      "restitution against X(eta), exact bore, 8 onset phases (engines_test_rigid_conformance): "
      "-8.7e-4, -7.7e-4, -3.3e-4 at eta 0.01, 0.1, 0.4 and h = T/50; -2.2e-4, -1.9e-4, -8.2e-5 "
      "at T/200: first order in h (the step's bending acceleration beside the impulse)",
      "tangential v+ against eqs 8-10 at its own restitution, exact bore, eta 0.01 to 0.4: up "
      "to 5.9e-4 (reverse slip), 8.5e-4 (stick), -1.9e-3 (forward slip) r|omega| at h = T/50, a "
      "quarter of that at T/200: the impulse acts in the radial frame at the start of its step",
      "faceted bore at mu 0.2 (impacts at u- 0.5, v- 1): 64 facets keep up to 1.6 % more normal "
      "speed than X and friction does positive work at a facet corner (unhealthy in 2 of 8 onset "
      "phases); 256 facets 5.3 % more on average, up to 11 % (normal energy up to 23 % above eq "
      "7's); frictionless 0.51 % (64) and 0.04 % (256)",
      "restitution threshold 0: each step's approach in sustained contact is bounced with X "
      "(micro-impacts of X a h); on the exact bore the accumulation still settles into rolling "
      "(the quick suite's evolution base case rolls after 92 contacts, tau 26.6)",
      "faceted bore: rolling is never held (whirlbench run onset --engines box2d --set "
      "onset.bores=faceted: 360 "
      "facets, h = T/5, mu 0.1-0.4, xi 0.05-0.2: none of the 74 trials is kept, 62 leave the "
      "wall within 2 to 8 steps and 12 end flagged energy_gain; 12 of 18 cases unhealthy, 6 "
      "never bracket). Inside a polygon every "
      "corner is a rigid impact on the next facet at u- = V sin(2 pi / N), and restitution "
      "threshold 0 bounces it: from a rolling start at V = 2 m/s (engines_test_rigid_conformance "
      "FacetedBoreRollingStartIsStated) the next facet is approached at 0.035 m/s and left at "
      "0.021 m/s (0.82 X), the disk is in contact in 18 % of the steps of 0.1 s, and the kinetic "
      "plus bending energy falls (-1.1e-4 J/kg over the first step). The energy_gain verdict is "
      "the observer's exact-bore radial frame, which near a corner carries V sin(pi / N) of the "
      "tangential speed (onset 0.011 m/s, exit 0.023 m/s in the onset cases). The rigid law on "
      "a polygon, not the chain's skin, winding or ghost vertices",
      "spin imposed by an inertia of 1e12 M r^2 reset to omega before every step",
      "bending force explicit: evaluated from the state at the start of each step",
      "continuous collision (time of impact), warm starting and sleeping off",
  };
  return i;
}

}  // namespace

Box2dEngine::Box2dEngine() : EngineAdapter(engine_info()) {}

void Box2dEngine::reset(const Scene& scene, const EngineSettings& settings) {
  validate(scene);
  (void)info().variant(settings.variant);  // InvalidParameter for an unknown variant
  const double h = checked_time_step(scene, settings);
  require_solver_iterations(settings, ": Box2D's velocity iterations");
  if (settings.mapping != ContactMapping::matched) {
    throw UnsupportedFeature("box2d: rigid contact (restitution X(eta)): the " +
                             to_string(settings.mapping) + " mapping of K and c does not apply");
  }
  if (settings.bore == BoreKind::faceted) {
    (void)faceted_loop(scene.bore_radius, settings.facets);  // refuses what CreateLoop asserts
  }
  const double X = restitution_coefficient(scene.contact_damping);  // eq 7 (corrected)

  start_run(scene, settings, h);
  restitution_ = X;
  build_world(w_, scene, settings, X);
  // The sample at reset: the state, no wall impulse yet (a rigid contact has no force law of
  // the state to report).
  const b2Vec2 p = w_.disk->GetPosition();
  const double rho = std::hypot(static_cast<double>(p.x), static_cast<double>(p.y));
  update_sample(0.0, 0.0, 0, rho > 0.0 ? p.x / rho : 1.0, rho > 0.0 ? p.y / rho : 0.0);
}

double Box2dEngine::penetration(double x, double y) const {
  if (settings_.bore == BoreKind::faceted) {
    return BorePolygon(scene_.bore_radius, settings_.facets).penetration(x, y, scene_.disk_radius);
  }
  return std::max(0.0, std::hypot(x, y) + scene_.disk_radius - scene_.bore_radius);
}

void Box2dEngine::step() {
  if (!w_.world) throw std::logic_error("box2d: step() before reset()");
  if (!count_step()) return;
  const b2Vec2 pf = w_.disk->GetPosition();
  const b2Vec2 vf = w_.disk->GetLinearVelocity();
  const double px = pf.x, py = pf.y, vx = vf.x, vy = vf.y;
  if (!within_guard(px, py, 0.0, vx, vy, 0.0)) return;
  // Bending mode, paper eqs 1-2 in Cartesian form (Scene::bending_force).
  const PlanarForce f = scene_.bending_force(px, py, vx, vy);
  w_.disk->ApplyForceToCenter(b2Vec2(static_cast<float>(f.x), static_cast<float>(f.y)), true);
  w_.disk->SetAngularVelocity(static_cast<float>(scene_.spin));
  const double rho = std::hypot(px, py);
  const double nx = rho > 0.0 ? px / rho : 1.0, ny = rho > 0.0 ? py / rho : 0.0;
  w_.contacts.begin_step();
  w_.world->Step(static_cast<float>(time_step_), settings_.solver_iterations, kPositionIterations);
  const double fx = w_.contacts.impulse_x() / time_step_, fy = w_.contacts.impulse_y() / time_step_;
  update_sample(fx, fy, w_.contacts.points(), nx, ny);
}

// The state at the end of the step, and the wall force of the step: the solver's impulse over h,
// split along the radial direction (nx, ny) at the start of the step, where the contact was
// found: N = -F.e_rho and F_theta = F.e_theta, e_theta = z x e_rho (the rolling direction).
void Box2dEngine::update_sample(double fx, double fy, int points, double nx, double ny) {
  Sample s = new_sample();
  const b2Vec2 p = w_.disk->GetPosition();
  const b2Vec2 v = w_.disk->GetLinearVelocity();
  const double w = w_.disk->GetAngularVelocity();
  if (!keep_finite(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(v.x) &&
                   std::isfinite(v.y) && std::isfinite(w) && std::isfinite(fx) &&
                   std::isfinite(fy))) {
    return;
  }
  s.x = p.x;
  s.y = p.y;
  s.vx = v.x;
  s.vy = v.y;
  s.spin = w;
  const double normal = -(fx * nx + fy * ny);
  const bool touching = points > 0 && normal > 0.0;
  s.contact_points = touching ? points : 0;
  s.normal_force = touching ? normal : 0.0;
  s.friction_force = touching ? -fx * ny + fy * nx : 0.0;
  s.penetration = penetration(s.x, s.y);
  sample_ = s;
}

std::map<std::string, std::string> Box2dEngine::settings_used() const {
  std::map<std::string, std::string> m;
  m["engine"] = "box2d";
  m["box2d_version"] = WHIRLBENCH_BOX2D_VERSION;
  m["box2d_b2_version"] = box2d_version();
  m["precision"] = "float32";
  m["contact_law"] = "rigid";
  m["time_step"] = exact_text(time_step_);
  m["mapping"] = "not applicable (rigid contact)";
  m["bore"] = to_string(settings_.bore);
  m["restitution"] = exact_text(restitution_);
  m["restitution_source"] = "restitution_coefficient(eta), eq 7 corrected";
  m["restitution_mix"] = "max(disk X, wall 0)";
  m["restitution_threshold"] = "0 (disk and wall; Box2D default 1 m/s)";
  m["friction_mu"] = exact_text(scene_.friction);
  m["friction_mix"] = "sqrt(disk mu^2 * wall 1)";
  m["velocity_iterations"] = std::to_string(settings_.solver_iterations);
  m["position_iterations"] = std::to_string(kPositionIterations);
  m["gravity"] = "0 0";
  m["sleeping"] = "off";
  m["warm_starting"] = "off";
  m["continuous_collision"] = "off";
  m["spin_inertia"] = exact_text(static_cast<float>(kSpinInertiaFactor * scene_.mass *
                                                    scene_.disk_radius * scene_.disk_radius));
  m["linear_slop"] = exact_text(b2_linearSlop);
  m["polygon_radius_skin"] = exact_text(b2_polygonRadius);
  m["blow_up_bound"] = guard_.text();
  m["steps"] = std::to_string(steps_);
  if (settings_.bore == BoreKind::exact) {
    m["bore_geometry"] = "static proxy circle of radius " +
                         exact_text(kExactProxyRadiusFactor * scene_.bore_radius) +
                         " m, manifold rewritten in PreSolve to the exact bore";
    m["exact_bore_manifolds_rewritten"] = std::to_string(w_.contacts.rewritten());
    m["exact_bore_steps_disabled"] = std::to_string(w_.contacts.disabled());
  } else {
    m["facets"] = std::to_string(settings_.facets);
    m["bore_geometry"] =
        "clockwise b2ChainShape loop, facet planes kSkin outside the shared "
        "polygon's (skin compensated)";
    m["max_loop_facets"] = std::to_string(max_loop_facets(scene_.bore_radius));
  }
  return m;
}

Recipe Box2dEngine::recipe(const RecipeRequest& request) const {
  require_positive("stiffness", request.stiffness);
  require_positive("effective_mass", request.effective_mass);
  require_positive("time_step", request.time_step);
  if (!(request.damping_ratio >= 0.0 && request.damping_ratio < 1.0)) {
    throw InvalidParameter("damping_ratio", request.damping_ratio, "[0, 1)");
  }
  if (!(request.friction >= 0.0 && std::isfinite(request.friction))) {
    throw InvalidParameter("friction", request.friction, "[0, inf)");
  }
  (void)info().variant(request.variant);
  const double X = restitution_coefficient(request.damping_ratio);
  Recipe r;
  r.engine = "box2d";
  r.variant = request.variant;
  r.mapping = request.mapping;
  r.parameters = {
      {"restitution", X, "-", "b2FixtureDef::restitution of the moving body (mixed by max)"},
      {"restitution", 0.0, "-", "b2FixtureDef::restitution of the wall"},
      {"restitutionThreshold", 0.0, "m/s", "b2FixtureDef::restitutionThreshold of both (min)"},
      {"friction", request.friction * request.friction, "-",
       "b2FixtureDef::friction of the moving body (mixed by sqrt with the wall's 1)"},
      {"friction", 1.0, "-", "b2FixtureDef::friction of the wall"},
  };
  r.notes = {
      "Box2D 2.4 contact is rigid: K and c cannot be set; the Kelvin-Voigt wall's rigid limit is "
      "its restitution X(eta) (eq 7), the same for the textbook and matched mappings, which do "
      "not apply",
      "the 1 m/s default restitutionThreshold removes every bounce at or below 1 m/s: set it to 0",
      "edges and chains carry a 0.01 m skin (b2_polygonRadius): build walls 0.01 m beyond the "
      "intended surface; chains collide on one side only (wind them clockwise around an "
      "enclosed body)",
      "turn sleeping off (b2BodyDef::allowSleep, b2World::SetAllowSleeping) for a body that must "
      "keep bouncing",
  };
  return r;
}

}  // namespace whirlbench::engines::box2d
