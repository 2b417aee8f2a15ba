// Purpose: the conformance checks of rigid (impulsive) engines against the paper's rigid closed
// forms, written once through the Engine interface and instantiated for every engine plugin
// variant whose capabilities say ContactLaw::rigid (the default or any named variant). A rigid
// engine is handed the restitution X(eta) (core's corrected eq 7) and mu, so it should reproduce
// eq 7 and the tangential map of eqs 8-10 directly, with no finite-kappa reference: what it does
// at the step sizes T/50 and T/200, on the exact and the faceted bore, is what these measure.
// The compliant-reference checks of test_conformance.cpp skip for such variants by capability.
//
// The scene is test_conformance's: the documented SI scene (M = 1 kg, r = 0.5 m, R = 0.6 m,
// omegaB = 10 rad/s) at kappa = 1e4, whose T = pi sqrt(M/K) = 3.14 ms only sets the step size
// here. Measured numbers are printed as "[measured] ..." lines and recorded as test properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/plugins.hpp"
#include "support/scenes.hpp"
#include "whirlbench/core/conventions.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/bore_polygon.hpp"
#include "whirlbench/engines/registry.hpp"
#include "whirlbench/engines/run.hpp"
#include "whirlbench/engines/scenarios.hpp"

namespace {

using namespace whirlbench;
using namespace whirlbench::engines;
using test::documented_parameters;
using test::fmt;

// ---- Tolerances, each with its reason -------------------------------------------------------

// Restitution against X(eta), exact bore, per onset phase. A rigid engine applies vn+ = -X vn- at
// the contact, to the velocity of a step that also carries the free acceleration (bending at the
// wall, a = omegaB^2 (R - r) = 10 m/s^2; centrifugal on oblique impacts), and the observer
// reconstructs u- and u+ at the onset and the exit from the samples around the step that carried
// the impulse. Both are first order in h: a h / (u- r |omega|) = 6.3e-4 at h = T/50 and
// u- r |omega| = 1 m/s. Measured for Box2D (float32, exact bore): mean -8.7e-4 at T/50 and
// -2.2e-4 at T/200 at eta 0.01 (a quarter: first order), every phase within -1.2e-3 at T/50.
// The bound is kRigidStepFactor times the step's share, 3 a h / (u- r |omega|): 1.9e-3 at T/50.
constexpr double kRigidStepFactor = 3.0;
double rigid_restitution_tolerance(const Scene& scene, double h, double u0) {
  const double a = scene.bending_frequency * scene.bending_frequency * scene.gap();  // m/s^2
  return kRigidStepFactor * a * h / (u0 * scene.disk_radius * std::abs(scene.spin));
}
// v+ against eqs 8-10 evaluated at the engine's own restitution and the observed (u-, v-), in
// units of r |omega|, per onset phase. The engine applies the impulse in the radial frame at the
// start of its step; the observer reads v- in the frame at the onset and v+ in the frame at the
// exit, each within one step of the impulse's frame. The frame turns by v_t h / rho a step, and a
// turn delta moves u delta of a normal velocity u into the tangent: at most (1 + X) u- times
// two steps' turn, kRigidFrameFactor = 2. That is 3.3e-3 in forward slip at h = T/50 and eta 0.1
// (v_t = 3 m/s). Measured for Box2D (8 phases, eta 0.01 / 0.1 / 0.4, h = T/50): forward slip
// -1.1e-3 / -1.4e-3 / -1.9e-3 (0.75 of the bound at eta 0.4), stick +8.5e-4 / +6.3e-4 /
// +2.7e-4, reverse slip +5.9e-4 / +4.1e-4 / -2.0e-4; a quarter of each at T/200 (first order).
constexpr double kRigidFrameFactor = 2.0;
double rigid_tangential_tolerance(const Scene& scene, double h, double X, double u0, double v0) {
  const double speed = scene.disk_radius * std::abs(scene.spin);  // r |omega| (m/s)
  const double turn = std::abs(v0) * speed * h / scene.gap();     // rad over one step
  return kRigidFrameFactor * (1.0 + X) * u0 * turn;
}

// ---- The rigid variants -------------------------------------------------------------------

using RigidCase = test::VariantCase;

// Regression bands of the findings that have no acceptance level (the faceted bore's): each
// engine's (and variant's) measured value, held to |value - measured| <= kBandFraction |measured|
// (measured 2026-12-18 in Release, this suite's "[measured] ..." lines). An engine without a band
// is measured and reported only.
constexpr double kBandFraction = 0.5;
struct RigidBand {
  const char* engine;  // "<engine>" or "<engine>:<variant>"
  const char* key;
  double measured;
};
const RigidBand kBands[] = {
    {"box2d", "rigid_faceted_restitution_error_vs_X.N=64.mu=0", 0.00506},
    {"box2d", "rigid_faceted_restitution_error_vs_X.N=256.mu=0", 0.000439},
    {"box2d", "rigid_faceted_restitution_max_vs_X.N=64.mu=0", 0.00573},
    {"box2d", "rigid_faceted_restitution_max_vs_X.N=256.mu=0", 0.00104},
    {"box2d", "rigid_faceted_restitution_max_vs_X.N=64.mu=0.2", 0.0161},
    {"box2d", "rigid_faceted_restitution_error_vs_X.N=256.mu=0.2", 0.0528},
    {"box2d", "rigid_faceted_restitution_max_vs_X.N=256.mu=0.2", 0.110},
    // FacetedBoreRollingStartIsStated (360 facets, h = T/5).
    {"box2d", "rigid_faceted_rolling_contact_share", 0.182},
    {"box2d", "rigid_faceted_rolling_corner_restitution_vs_X", -0.181},
    {"dart:rigid", "rigid_faceted_rolling_contact_share", 0.899},
    {"dart:rigid", "rigid_faceted_rolling_corner_restitution_vs_X", -0.724},
};

// The build tree's engine plugins (support/plugins.hpp).
const Registry& registry() {
  return test::plugin_registry();
}

// The variants whose capabilities say ContactLaw::rigid.
std::vector<RigidCase> rigid_cases() {
  return test::variant_cases(
      [](const Capabilities& c) { return c.contact_law == ContactLaw::rigid; });
}

class RigidConformance : public ::testing::TestWithParam<RigidCase> {
 protected:
  EnginePtr make() const { return registry().create(GetParam().engine); }
  std::string key() const { return GetParam().label(); }
  EngineSettings settings_at(const Scene& scene, double h_over_T) const {
    EngineSettings s;
    s.time_step = h_over_T * scene.contact_time_scale();
    s.variant = GetParam().variant;
    return s;
  }
  void band(const std::string& k, double value) {
    for (const RigidBand& b : kBands) {
      if (key() != b.engine || k != b.key) continue;
      EXPECT_LE(std::abs(value - b.measured), kBandFraction * std::abs(b.measured))
          << "regression band " << key() << " " << k << ": " << value << " against the "
          << b.measured << " measured on 2026-12-18";
      return;
    }
    std::cout << "[no regression band] engine=" << key() << " " << k << "\n";
  }
  void report(const std::string& k, double value, const std::string& note = "") {
    RecordProperty(k, fmt(value, 8));
    std::cout << "[measured] engine=" << key() << " " << k << "=" << fmt(value, 8)
              << (note.empty() ? "" : " (" + note + ")") << "\n";
  }
};

// ---- Eq 7: the restitution is X(eta) -------------------------------------------------------

TEST_P(RigidConformance, RestitutionIsXOfEta) {
  auto e = make();
  for (double h_over_T : {1.0 / 50.0, 1.0 / 200.0}) {
    for (double eta : {0.01, 0.1, 0.4}) {
      ScaledParameters p = documented_parameters();
      p.eta = eta;
      const Scene scene = default_si_scene(p);
      const EngineSettings st = settings_at(scene, h_over_T);
      const ImpactStatistics stats = measure_impact(*e, scene, st, 0.5, 0.0, 8);
      const double X = restitution_coefficient(eta);
      const std::string tag = "eta=" + fmt(eta) + ".h=T/" + fmt(1.0 / h_over_T) + ".exact_bore";
      SCOPED_TRACE(tag);
      ASSERT_TRUE(stats.all_observed) << "an impact was not seen to end";
      EXPECT_TRUE(stats.health.ok()) << stats.health.reason;
      const double error = stats.restitution_mean / X - 1.0;
      report("rigid_restitution_error_vs_X." + tag, error,
             "u+/u- " + fmt(stats.restitution_min) + " to " + fmt(stats.restitution_max) +
                 " over 8 onset phases, X = " + fmt(X));
      const double tol = rigid_restitution_tolerance(scene, st.resolved_time_step(scene), 0.5);
      EXPECT_NEAR(error, 0.0, tol);
      // Every phase, not only the mean.
      EXPECT_NEAR(stats.restitution_min / X - 1.0, 0.0, tol);
      EXPECT_NEAR(stats.restitution_max / X - 1.0, 0.0, tol);
    }
  }
}

// Slow and fast impacts bounce alike: the rigid law has no velocity threshold. u- r |omega| =
// 0.02, 0.2, 1 and 3 m/s (Box2D's default restitutionThreshold of 1 m/s would remove the first
// three bounces: its test is strict).
TEST_P(RigidConformance, RestitutionHasNoSpeedThreshold) {
  auto e = make();
  const Scene scene = default_si_scene(documented_parameters());
  const double X = restitution_coefficient(scene.contact_damping);
  // An engine that states a bounce threshold in settings_used() ("bounce_threshold", m/s: DART's
  // compile-time 0.1 m/s) has it measured as its finding below that speed, not asserted.
  e->reset(scene, settings_at(scene, 1.0 / 50.0));
  const auto used = e->settings_used();
  const double threshold =
      used.count("bounce_threshold") ? std::stod(used.at("bounce_threshold")) : 0.0;  // m/s
  const double speed_unit = scene.disk_radius * std::abs(scene.spin);                 // m/s
  for (double u0 : {0.01, 0.1, 0.5, 1.5}) {
    SCOPED_TRACE("u0 = " + fmt(u0));
    const ImpactStatistics stats =
        measure_impact(*e, scene, settings_at(scene, 1.0 / 50.0), u0, 0.0, 4);
    if (X * u0 * speed_unit < threshold) {
      std::cout << "[expected finding] engine=" << key() << " u0=" << fmt(u0)
                << ": below the stated bounce threshold " << threshold
                << " m/s, restitution measured " << fmt(stats.restitution_mean) << " against X "
                << fmt(X) << "\n";
      RecordProperty("finding.below_bounce_threshold.u0=" + fmt(u0),
                     fmt(stats.restitution_mean / X - 1.0));
      continue;
    }
    ASSERT_TRUE(stats.all_observed);
    report("rigid_restitution_error_vs_X.u0=" + fmt(u0), stats.restitution_mean / X - 1.0);
    // The free acceleration's share grows as 1/u0 (rigid_restitution_tolerance): at u0 = 0.01 it
    // is 50 times that at u0 = 0.5. Measured for Box2D: -2.5e-2 at u0 = 0.01 against 9.4e-2.
    const double h = settings_at(scene, 1.0 / 50.0).resolved_time_step(scene);
    EXPECT_NEAR(stats.restitution_mean / X - 1.0, 0.0, rigid_restitution_tolerance(scene, h, u0));
  }
}

// ---- Eqs 8-10 at the engine's own restitution -------------------------------------------------

TEST_P(RigidConformance, TangentialMapFollowsEqs8To10) {
  auto e = make();
  struct Case {
    const char* regime;
    ImpactRegime expected;
    double v0;
  };
  // v- < 1 - q: reverse slip; |v- - 1| <= q: stick; v- > 1 + q: forward slip (eqs 8-10), and the
  // plateau's inner edges (v0 = 1 -/+ 0.9 q) where the slip just reaches zero.
  for (double eta : {0.01, 0.1, 0.4}) {
    ScaledParameters p = documented_parameters();
    p.mu = 0.2;
    p.eta = eta;
    const Scene scene = default_si_scene(p);
    const double u0 = 0.5;
    const double q = p.mu * (1.0 + restitution_coefficient(p.eta)) * u0;  // 0.197, 0.174, 0.136
    for (double h_over_T : {1.0 / 50.0, 1.0 / 200.0}) {
      for (const Case& k : {Case{"reverse_slip", ImpactRegime::reverse_slip, 0.5},
                            Case{"stick", ImpactRegime::stick, 1.05},
                            Case{"stick_low_edge", ImpactRegime::stick, 1.0 - 0.9 * q},
                            Case{"stick_high_edge", ImpactRegime::stick, 1.0 + 0.9 * q},
                            Case{"forward_slip", ImpactRegime::forward_slip, 1.5}}) {
        const std::string tag =
            "eta=" + fmt(eta) + "." + std::string(k.regime) + ".h=T/" + fmt(1.0 / h_over_T);
        SCOPED_TRACE(tag);
        const ImpactStatistics st =
            measure_impact(*e, scene, settings_at(scene, h_over_T), u0, k.v0, 8);
        ASSERT_TRUE(st.all_observed);
        EXPECT_TRUE(st.health.ok()) << st.health.reason;
        double worst = 0.0;
        for (const ImpactObservation& ph : st.per_phase) {
          const ObservedContact& c = ph.contact;
          const double X_engine = c.u_plus / c.u_minus;
          const ImpactOutcome law = apply_impact_law_with_restitution(
              p.mu, std::clamp(X_engine, 0.0, 1.0), c.u_minus, c.v_minus);
          EXPECT_EQ(law.regime, k.expected) << "v- " << c.v_minus << ", q " << law.q;
          const double dv = c.v_plus - law.v_plus;
          if (std::abs(dv) > std::abs(worst)) worst = dv;
        }
        report("rigid_tangential_v_plus_error." + tag, worst,
               "largest over 8 phases; v+ mean " + fmt(st.v_plus_mean) + ", rigid law " +
                   fmt(apply_impact_law(p.mu, p.eta, u0, k.v0).v_plus));
        EXPECT_NEAR(worst, 0.0,
                    rigid_tangential_tolerance(
                        scene, settings_at(scene, h_over_T).resolved_time_step(scene),
                        restitution_coefficient(p.eta), u0, k.v0));
      }
    }
  }
}

// ---- Where the wall is ------------------------------------------------------------------------

// The first contact begins where the disk's surface crosses the wall: the exact circle, or the
// shared polygon's facet plane (bore_polygon.hpp) on a faceted bore, not a skin or margin before
// it. The disk starts 5 mm clear of the wall at theta = 0 (a facet centre) moving outward at
// 0.5 m/s (the bending spring decelerates it by about 10 m/s^2: it arrives at about 0.4 m/s) and
// its first contact step must find it at a signed penetration in [0, v h]: the step's travel.
TEST_P(RigidConformance, FirstContactIsAtTheWall) {
  auto e = make();
  for (BoreKind bore : {BoreKind::exact, BoreKind::faceted}) {
    SCOPED_TRACE(to_string(bore));
    Scene scene = default_si_scene(documented_parameters());
    EngineSettings st = settings_at(scene, 1.0 / 50.0);
    st.bore = bore;
    st.facets = 64;
    const BorePolygon poly(scene.bore_radius, st.facets);
    const double wall =
        bore == BoreKind::exact ? scene.bore_radius : poly.apothem();  // m, at theta = 0
    const double clearance = 5.0e-3;                                   // m
    scene.initial = InitialState{wall - scene.disk_radius - clearance, 0.0, 0.5, 0.0};
    try {
      e->reset(scene, st);
    } catch (const UnsupportedFeature& u) {
      GTEST_SKIP() << key() << " has no " << to_string(bore) << " bore: " << u.what();
    }
    const double h = st.resolved_time_step(scene);
    Sample before = e->observe();
    EXPECT_EQ(before.contact_points, 0) << "in contact " << clearance << " m from the wall";
    bool found = false;
    for (int i = 0; i < 100000 && !found; ++i) {
      e->step();
      const Sample s = e->observe();
      if (s.contact_points > 0) {
        found = true;
        // Signed: the disk's surface beyond the wall at the start of the contact step (its
        // collision sees the start-of-step state), for the disk near theta = 0.
        const double signed_penetration = before.x + scene.disk_radius - wall;
        report("rigid_first_contact_penetration." + to_string(bore), signed_penetration,
               "step travel " + fmt(std::abs(before.vx) * h) + " m");
        EXPECT_GE(signed_penetration, -1.0e-7) << "contact before the wall (float32 rounds "
                                                  "0.1 m positions to 7.5e-9 m)";
        EXPECT_LE(signed_penetration, std::abs(before.vx) * h + 1.0e-7);
      }
      before = s;
    }
    EXPECT_TRUE(found) << "no contact";
  }
}

// ---- Continuous contact: the depth of a rolling contact does not drift -----------------------

// From a rolling start on the exact bore (omega_bar 2, above eq 20's 1.62 at mu 0.2, xi 0.1: the
// rolling is held) at h = T/5, the onset experiment's step for rigid engines, for 2 s. A contact
// row that holds the normal velocity along the step's start normal lets the disk move along the
// tangent of its circle, h^2 V^2 / (2 rho) outward a step (rho = R - r, V = rho theta_dot): the
// penetration then grows at the drift rate h V^2 / (2 rho), 1.26e-2 m/s here (DART's rigid
// variant with ERP 0 did: past the observer's bound after 1 s of the onset experiment). An
// engine that corrects penetration holds a steady depth. The check: the largest penetration in
// the run's last quarter exceeds that in its second by at most kDriftFraction of what the drift
// rate adds over that second: 5 %, where the measured growth is 0 (DART rigid, ERP 0.01: held at
// 7.8e-4 m, the h^2 V^2 / (2 rho ERP) of engine_impl.hpp), 1.5e-8 m (Box2D, 1.9e-5 m) and
// 5.7e-7 m (Siconos, 3.1e-5 m: 4.5e-5 of the drift) against 1.26e-2 m without correction.
constexpr double kDriftFraction = 0.05;
TEST_P(RigidConformance, RollingContactDepthDoesNotDrift) {
  auto e = make();
  ScaledParameters p = documented_parameters();
  p.mu = 0.2;
  const Scene base = default_si_scene(p);
  const EngineSettings st = settings_at(base, 1.0 / 5.0);
  Scene scene = base;
  scene.initial = state_in_contact_si(scene, p.omega_bar, st);
  e->reset(scene, st);
  const double h = st.resolved_time_step(scene);
  const double duration = 2.0;  // s
  const int steps = static_cast<int>(std::lround(duration / h));
  double quarter_max[4] = {0.0, 0.0, 0.0, 0.0};  // m
  int free_steps = 0;
  for (int i = 0; i < steps; ++i) {
    e->step();
    const Sample s = e->observe();
    const double depth = std::max(s.penetration, std::hypot(s.x, s.y) - scene.gap());
    double& m = quarter_max[std::min(3, 4 * i / steps)];
    m = std::max(m, depth);
    if (s.contact_points == 0) ++free_steps;
  }
  const double V = scene.initial.rho * scene.initial.theta_dot;  // m/s
  const double drift_rate = h * V * V / (2.0 * scene.gap());     // m/s
  const double growth = quarter_max[3] - quarter_max[1];         // m, over duration / 2
  report("rigid_rolling_penetration_last_quarter_max", quarter_max[3],
         "second quarter " + fmt(quarter_max[1]) + " m, " + std::to_string(free_steps) + " of " +
             std::to_string(steps) + " steps without contact");
  report("rigid_rolling_penetration_growth_vs_drift", growth / (drift_rate * duration / 2.0),
         "growth " + fmt(growth) + " m against the unstabilised drift's " +
             fmt(drift_rate * duration / 2.0) + " m");
  EXPECT_LE(growth, kDriftFraction * drift_rate * duration / 2.0)
      << "the rolling contact's depth drifts outward: " << quarter_max[1] << " m -> "
      << quarter_max[3] << " m";
}

// ---- The faceted bore -------------------------------------------------------------------------

// Its restitution and energy against X, at 64 and 256 facets, frictionless and at mu 0.2 (a
// rolling-speed impact, v0 = 1): measured and reported, with the observer's verdict; asserted
// only to run, to be seen to end and to stay finite (a faceted wall's deviation is the engine's
// finding, its size the regression gate below).
TEST_P(RigidConformance, FacetedBoreRestitutionAndEnergyAreStated) {
  auto e = make();
  for (int N : {64, 256}) {
    for (double mu : {0.0, 0.2}) {
      ScaledParameters p = documented_parameters();
      p.mu = mu;
      const Scene scene = default_si_scene(p);
      EngineSettings st = settings_at(scene, 1.0 / 50.0);
      st.bore = BoreKind::faceted;
      st.facets = N;
      try {
        e->reset(scene, st);
      } catch (const UnsupportedFeature& u) {
        GTEST_SKIP() << key() << " has no faceted bore: " << u.what();
      }
      const double v0 = mu > 0.0 ? 1.0 : 0.0;
      const ImpactStatistics stats = measure_impact(*e, scene, st, 0.5, v0, 8);
      const std::string tag = "N=" + std::to_string(N) + ".mu=" + fmt(mu);
      SCOPED_TRACE(tag);
      int observed = 0;
      for (const auto& ph : stats.per_phase) observed += ph.observed ? 1 : 0;
      EXPECT_GE(observed, 1) << "no impact on the faceted bore was seen to end";
      EXPECT_NE(stats.health.issue, HealthIssue::not_finite) << stats.health.reason;
      EXPECT_NE(stats.health.issue, HealthIssue::engine_failure) << stats.health.reason;
      const double X = restitution_coefficient(scene.contact_damping);
      // Energy: the disk's translational kinetic energy after the impact over before it (u, v in
      // r |omega|); with friction the imposed spin may feed it, frictionless it cannot.
      double gain_max = -1.0;
      for (const auto& ph : stats.per_phase) {
        if (!ph.observed) continue;
        const ObservedContact& c = ph.contact;
        const double before = c.u_minus * c.u_minus + c.v_minus * c.v_minus;
        const double after = c.u_plus * c.u_plus + c.v_plus * c.v_plus;
        gain_max = std::max(gain_max, after / before - 1.0);
      }
      const double err_mean = stats.restitution_mean / X - 1.0;
      report("rigid_faceted_restitution_error_vs_X." + tag, err_mean,
             "u+/u- " + fmt(stats.restitution_min) + " to " + fmt(stats.restitution_max) +
                 " over " + std::to_string(observed) + " of 8 phases seen to end, X = " + fmt(X) +
                 ", up to " + std::to_string(stats.max_contacts) + " contacts per impact, health " +
                 to_string(stats.health.issue) + " " + stats.health.reason);
      report("rigid_faceted_restitution_max_vs_X." + tag, stats.restitution_max / X - 1.0);
      if (stats.all_observed) band("rigid_faceted_restitution_error_vs_X." + tag, err_mean);
      band("rigid_faceted_restitution_max_vs_X." + tag, stats.restitution_max / X - 1.0);
      report("rigid_faceted_normal_energy_vs_rigid_law_max." + tag,
             stats.restitution_max * stats.restitution_max / (X * X) - 1.0,
             "(u+/u-)^2 / X^2 - 1: > 0 more normal energy kept than eq 7 allows");
      report("rigid_faceted_unhealthy." + tag, stats.health.ok() ? 0.0 : 1.0,
             to_string(stats.health.issue) + " " + stats.health.reason);
      report("rigid_faceted_kinetic_energy_ratio_max_minus_1." + tag, gain_max);
    }
  }
}

// A rolling start on the faceted bore (360 facets, omega_bar 2, mu 0.2, eta 0.1, h = T/5, the
// onset experiment's faceted case): inside a polygon each corner is an impact on the next facet,
// approached at V sin(2 pi / N) along its normal. Measured and reported: that facet-frame normal
// speed before and after the first step, their ratio against X, the kinetic plus bending energy
// over the step, and the share of steps in contact over the first 0.1 s; held to the regression
// bands above (an engine that bounces the corner leaves the wall; one with a bounce threshold
// above the corner speed, DART's 0.1 m/s, stays on it).
TEST_P(RigidConformance, FacetedBoreRollingStartIsStated) {
  auto e = make();
  ScaledParameters p = documented_parameters();
  p.mu = 0.2;
  Scene scene = default_si_scene(p);
  EngineSettings st = settings_at(scene, 1.0 / 5.0);
  st.bore = BoreKind::faceted;
  st.facets = 360;
  scene.initial = state_in_contact_si(scene, p.omega_bar, st);
  try {
    e->reset(scene, st);
  } catch (const UnsupportedFeature& u) {
    GTEST_SKIP() << key() << " has no faceted bore: " << u.what();
  }
  const double wB2 = scene.bending_frequency * scene.bending_frequency;  // 1/s^2
  const auto energy = [&](const Sample& s) {  // J/kg: kinetic plus bending
    return 0.5 * (s.vx * s.vx + s.vy * s.vy) + 0.5 * wB2 * (s.x * s.x + s.y * s.y);
  };
  const double facet_angle = 2.0 * kPi / st.facets;  // rad
  const Sample s0 = e->observe();
  // The next facet in the direction of motion (the start is at a facet centre, theta = 0).
  const double direction = (s0.vy * s0.x - s0.vx * s0.y) >= 0.0 ? 1.0 : -1.0;
  const double k0 = std::round(std::atan2(s0.y, s0.x) / facet_angle);
  const double nx = std::cos((k0 + direction) * facet_angle);
  const double ny = std::sin((k0 + direction) * facet_angle);
  e->step();
  const Sample s1 = e->observe();
  const double u_minus = s0.vx * nx + s0.vy * ny;    // m/s, toward the next facet
  const double u_plus = -(s1.vx * nx + s1.vy * ny);  // m/s, away from it
  const double X = restitution_coefficient(scene.contact_damping);
  const double V = std::hypot(s0.vx, s0.vy);
  report("rigid_faceted_rolling_corner_approach", u_minus,
         "V sin(2 pi / N) = " + fmt(V * std::sin(facet_angle)) + " m/s");
  report("rigid_faceted_rolling_corner_rebound", u_plus);
  report("rigid_faceted_rolling_corner_restitution_vs_X", u_plus / u_minus / X - 1.0);
  report("rigid_faceted_rolling_first_step_energy_change", energy(s1) - energy(s0),
         "J/kg, of " + fmt(energy(s0)));
  const int steps = static_cast<int>(std::lround(0.1 / st.resolved_time_step(scene)));
  int in_contact = s1.contact_points > 0 ? 1 : 0;
  for (int i = 1; i < steps; ++i) {
    e->step();
    in_contact += e->observe().contact_points > 0 ? 1 : 0;
  }
  const double share = static_cast<double>(in_contact) / steps;
  report("rigid_faceted_rolling_contact_share", share,
         std::to_string(in_contact) + " of " + std::to_string(steps) + " steps");
  EXPECT_GT(u_minus, 0.0) << "the start does not approach the next facet";
  band("rigid_faceted_rolling_contact_share", share);
  band("rigid_faceted_rolling_corner_restitution_vs_X", u_plus / u_minus / X - 1.0);
}

// A facet count the engine cannot build is refused with UnsupportedFeature naming the facets,
// never a crash (Box2D's CreateLoop asserts, and aborts, at 1024 facets for R = 0.6 m).
TEST_P(RigidConformance, UnbuildableFacetCountsAreRefused) {
  auto e = make();
  const Scene scene = default_si_scene(documented_parameters());
  {
    // An engine without any faceted bore refuses it at every count: nothing to bound here.
    EngineSettings st = settings_at(scene, 1.0 / 50.0);
    st.bore = BoreKind::faceted;
    st.facets = 64;
    try {
      e->reset(scene, st);
    } catch (const UnsupportedFeature& u) {
      GTEST_SKIP() << key() << " has no faceted bore: " << u.what();
    }
  }
  for (int N : {1024, 4096}) {
    EngineSettings st = settings_at(scene, 1.0 / 50.0);
    st.bore = BoreKind::faceted;
    st.facets = N;
    try {
      e->reset(scene, st);
      e->step();
      std::cout << "[measured] engine=" << key() << " builds " << N << " facets\n";
    } catch (const UnsupportedFeature& u) {
      const std::string what = u.what();
      std::cout << "[measured] engine=" << key() << " refuses " << N << " facets: " << what << "\n";
      EXPECT_NE(what.find(std::to_string(N)), std::string::npos) << what;
      EXPECT_NE(what.find("at most"), std::string::npos) << "the limit is not named: " << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Engines, RigidConformance, ::testing::ValuesIn(rigid_cases()),
                         [](const ::testing::TestParamInfo<RigidCase>& i) {
                           return test::test_identifier(
                               i.param.engine +
                               (i.param.variant.empty() ? "" : "_" + i.param.variant));
                         });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RigidConformance);

}  // namespace
