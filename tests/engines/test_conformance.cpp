// Purpose: the cross-engine conformance suite, written once and instantiated for every engine
// plugin found in the build tree's plugin folder (the reference included, which must pass every
// case). Each case builds the documented SI scene (Scene::from_scaled with the default
// SiReference: M = 1 kg, R - r = 0.1 m, omegaB = 10 rad/s, r = 0.5 m) at kappa = 1e4
// (K = 1e6 N/m, T = pi sqrt(M/K) = 3.14 ms), runs it through the Engine interface and the
// engine-neutral observer (engines/scenarios.hpp, shared with the bench experiments), and
// compares with the exact integrator (core FullModel) at the same scene and kappa. Measured
// numbers are printed as "[measured] ..." lines and recorded as test properties. An engine that
// declares friction other than Coulomb's (EngineInfo::coulomb_friction = false: MuJoCo) has the
// checks that only Coulomb sticking and sliding can pass measured, printed as "[not asserted]"
// lines and recorded, not asserted; such a case ends skipped, naming each number, after every
// other check in it has been asserted. Beside each acceptance level, a regression gate holds
// each engine (and its explicitly named variant) to about 3x the value measured for it (kGates),
// MuJoCo's declared friction differences included.
//
// Cost: impacts are a few hundred steps each; the precession holds dominate (two runs of about
// 1 s of simulated time, 16 000 steps each at h = T/50), so kappa stays at 1e4 and the hold is
// twice the closed-form escape time of the lost case (eq 24), about 1 s. Measured in Release: the
// whole suite takes 0.2 s for the reference, 1.5 s for ODE, 3 s for Bullet float32 and 6 s for
// Bullet (the faceted bore's mesh collisions dominate).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/plugins.hpp"
#include "support/scenes.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/core/impact_map.hpp"
#include "whirlbench/core/precession.hpp"
#include "whirlbench/engines/registry.hpp"
#include "whirlbench/engines/run.hpp"
#include "whirlbench/engines/scaling.hpp"
#include "whirlbench/engines/scenarios.hpp"

namespace {

using namespace whirlbench;
using namespace whirlbench::engines;
using test::documented_parameters;
using test::fmt;

// The build tree's engine plugins (support/plugins.hpp).
const Registry& registry() {
  return test::plugin_registry();
}

// ---- Tolerances, each with its reason -------------------------------------------------------

// Normal impact, matched mapping, h = T/50: the issue's requirement (0.5 %). The matched one-step
// map is exact in contact; what remains is the onset/release on the step grid (averaged over
// phases) and the engine's explicit bending spring (O(omegaB h) = 6e-4 of the bending impulse).
constexpr double kMatchedRestitutionTolerance = 5.0e-3;
// Observed order of the textbook mapping's restitution error in h, from h = T/100 and T/200. The
// leading term is O(h); the next one changes the ratio by O(h/T) (the independent simulation of
// the engines' row in test_contact_mapping measures 0.97 there).
constexpr double kTextbookOrderTolerance = 0.15;
// The reference engine against the reference integrator: its samples are exact, so what is left
// is the observer's interpolation within a step. The onset is exact to O(dt^3); the exit time
// comes from a parabola through the last three forces, off by about w^2 h^3 = 2.5e-7 s, which
// the free radial acceleration (10 m/s^2) turns into 2.5e-6 m/s: measured up to 4.7e-6 (u+/u-
// in forward slip; 1.2e-6 for the normal impacts). 1e-5 is that with a factor 2.
constexpr double kExactEngineTolerance = 1.0e-5;
// Oblique impact on the curved bore (mu = 0, v0 = 1): the centrifugal acceleration
// v_t^2 / rho = 40 m/s^2 acts on the normal motion during the contact and the wall's normal
// turns with the disk, neither of which the one-dimensional matching accounts for. The error is
// first order in h/T = 0.02 times that share: measured -0.34 % for ODE and Bullet. 1 % bounds it
// with a factor 3 and still separates it from the textbook mapping (-8 %).
constexpr double kObliqueRestitutionTolerance = 1.0e-2;
// Steady rolling: the force balance of eq 14 holds once the start-up oscillation (decay time
// 1 / (eta w) = 10 ms) has died out, to the averaging of a residual ripple: 1e-3 relative.
constexpr double kSteadyForceTolerance = 1.0e-3;
// Tangential impact map, v+ against the reference at the same kappa, in units of r |omega|:
// the friction impulse is mu times the normal impulse, whose error is the restitution's
// (kMatchedRestitutionTolerance of (1 + X) u- = 0.87) times mu = 0.2: 1e-3; doubled for the
// stick regime, where the engine's velocity-level stick lands within one step of the event.
// Measured for ODE and Bullet: 1.7e-4 (reverse slip), 6.3e-4 (stick), 4.9e-4 (forward slip).
constexpr double kTangentialTolerance = 2.0e-3;
// Time to loss of contact from rolling at 0.95 omega_bar_lim: the slow escape along eq 24 from
// near its unstable fixed point amplifies small differences at the start; measured -0.12 % for
// ODE and Bullet, -1.6 % for MuJoCo, whose soft friction cone lets the disk slide off the wall
// early and re-contact (a declared model difference, EngineInfo::coulomb_friction = false). 2 %
// is set by MuJoCo's (1.25 x its value) and still rejects an engine that lets go early or late
// by a whole phase; the regression gates hold each engine to about 3x its own value.
constexpr double kLossTimeTolerance = 2.0e-2;
// Tangential impact map, u+/u- against the reference at the same kappa: the normal law is the
// matched one (kMatchedRestitutionTolerance's 0.5 %), plus the curved bore's share at
// v0 = 0.5-1.5 (kObliqueRestitutionTolerance's reason: -0.34 % at v0 = 1) and, with friction, the
// tangential impulse's coupling into the normal through the turning normal. Measured for ODE and
// Bullet: -0.11 % (reverse slip), -0.25 % (stick), -0.42 % (forward slip). 0.5 % bounds the
// largest with a factor 1.2 (the same level as the normal impact's, for its own reason).
constexpr double kTangentialRestitutionTolerance = 5.0e-3;

// A rigid variant's normal impact u+/u- against its restitution X(eta) (eq 7), u- = 0.5: the
// explicit bending spring acts on the normal motion during the steps around the impulse, a
// first-order error in h. DART rigid measured -8.7e-4 (eta 0.01), -7.7e-4 (0.1), -3.3e-4 (0.4)
// at h = T/50 and a quarter of each at T/200; 3e-3 bounds the largest with a factor 3.5.
constexpr double kRigidRestitutionTolerance = 3.0e-3;
// The same law along an accumulating sequence, whose slower impacts make the bending spring's
// share larger: the bound on |u+ - X u-| is the spring's velocity change over this many steps at
// the wall (omegaB^2 R h each); DART rigid measured 3.8e-3 m/s at h = T/50, one step's worth
// (3.77e-3 m/s): the bound is 3 of them.
constexpr double kRigidImpactSteps = 3.0;

// ---- Regression gates --------------------------------------------------------------------

// Beside each acceptance level (what the project requires of every engine), a regression gate at
// kGateFactor times the value this suite measured for that engine, variant, mapping and step (its
// "[measured]" line), so that a change that multiplies an engine's error fails even while it
// stays under the acceptance level. Checks an engine declares outside its model (MuJoCo's
// friction, measured but not asserted against the acceptance level) are gated on their measured
// values too. Re-measure (run engines_test_conformance and read the "[measured]" lines) and update
// the table when a change is meant to move an engine's numbers.
// Two kinds: an error is gated at |value| <= kGateFactor |measured|; a quantity that is not an
// error, or an error bounded by its definition (a time that cannot fall below zero, a ratio of
// times) is held to a band, |value - measured| <= kBandFraction |measured|.
enum class GateKind { error, band };
struct RegressionGate {
  const char* engine;  // "<engine>" or "<engine>:<variant>"
  const char* key;     // the "[measured]" key
  double measured;     // the value measured on kGatesMeasured
  GateKind kind = GateKind::error;
};
constexpr double kGateFactor = 3.0;
// Below this a measured value is rounding (averages over up to ~1e4 samples: 1e4 eps = 2e-12,
// times 5), and the gate is this floor rather than 3x the rounding.
constexpr double kGateFloor = 1.0e-11;
constexpr double kBandFraction = 0.5;
constexpr const char* kGatesMeasured = "2026-12-18";

// The variant each engine's gates were measured with, named explicitly so that a change of an
// engine's default variant does not move them (engines not listed run their default, "").
std::string gated_variant(const std::string& engine) {
  if (engine == "mujoco") return "compensated";
  if (engine == "ode") return "step";
  // DART's default "soft" has no Coulomb friction (its global CFM softens the friction rows):
  // the suite holds "kv", the variant with the compliance on the normal row only; "soft" is
  // measured beside it in EveryVariantMatchesTheReferenceAndRepeats.
  if (engine == "dart") return "kv";
  return "";
}

// Measured on 2026-12-18 (kGatesMeasured) in Release on x86-64 (engines_test_conformance, its
// "[measured]" lines; MuJoCo's variant "compensated", ODE's "step", named explicitly:
// gated_variant).
// clang-format off
const RegressionGate kGates[] = {
    // box2d (rigid: its restitution and tangential checks are test_rigid_conformance's)
    {"box2d", "invariants.max_out_of_plane", 0},
    {"box2d", "invariants.max_relative_spin_error", 0},
    // bullet
    {"bullet", "invariants.max_out_of_plane", 0},
    {"bullet", "invariants.max_relative_spin_error", 0},
    {"bullet", "precession.omega_bar=0.95_lim.first_contact_end_vs_reference_loss_minus_1", -0.00117},
    {"bullet", "precession.omega_bar=0.95_lim.loss_time_error", -0.00117},
    {"bullet", "restitution_error_order_minus_1.eta=0.01.textbook", -0.0248},
    {"bullet", "restitution_error_order_minus_1.eta=0.1.textbook", -0.0243},
    {"bullet", "restitution_error_order_minus_1.eta=0.4.textbook", -0.0248},
    {"bullet", "restitution_error_vs_reference.eta=0.01.h=T/100.textbook.exact_bore", -0.0468},
    {"bullet", "restitution_error_vs_reference.eta=0.01.h=T/200.textbook.exact_bore", -0.0238},
    {"bullet", "restitution_error_vs_reference.eta=0.01.h=T/25.textbook.exact_bore", -0.169},
    {"bullet", "restitution_error_vs_reference.eta=0.01.h=T/50.matched.exact_bore", -0.000116},
    {"bullet", "restitution_error_vs_reference.eta=0.01.h=T/50.textbook.exact_bore", -0.0904},
    {"bullet", "restitution_error_vs_reference.eta=0.1.h=T/100.textbook.exact_bore", -0.0415},
    {"bullet", "restitution_error_vs_reference.eta=0.1.h=T/200.textbook.exact_bore", -0.0211},
    {"bullet", "restitution_error_vs_reference.eta=0.1.h=T/25.textbook.exact_bore", -0.15},
    {"bullet", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.exact_bore", -3.15e-05},
    {"bullet", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=sequential_impulse", -3.15e-05},
    {"bullet", "restitution_error_vs_reference.eta=0.1.h=T/50.textbook.exact_bore", -0.0803},
    {"bullet", "restitution_error_vs_reference.eta=0.4.h=T/100.textbook.exact_bore", -0.0258},
    {"bullet", "restitution_error_vs_reference.eta=0.4.h=T/200.textbook.exact_bore", -0.0131},
    {"bullet", "restitution_error_vs_reference.eta=0.4.h=T/25.textbook.exact_bore", -0.0934},
    {"bullet", "restitution_error_vs_reference.eta=0.4.h=T/50.matched.exact_bore", 0.000379},
    {"bullet", "restitution_error_vs_reference.eta=0.4.h=T/50.textbook.exact_bore", -0.05},
    {"bullet", "restitution_error_vs_reference.oblique_v0=1.eta=0.1.h=T/50.matched", -0.00337},
    {"bullet", "rolling_normal_force_vs_eq14.h=T/50.matched", -8.33e-05},
    {"bullet", "rolling_normal_force_vs_exact.h=T/50.matched", -8.44e-05},
    {"bullet", "tangential_restitution_error.forward_slip", -0.00421},
    {"bullet", "tangential_restitution_error.reverse_slip", -0.00115},
    {"bullet", "tangential_restitution_error.stick", -0.00255},
    {"bullet", "tangential_v_plus_error.forward_slip", 0.000494},
    {"bullet", "tangential_v_plus_error.reverse_slip", 0.000169},
    {"bullet", "tangential_v_plus_error.stick", 0.000631},
    {"bullet", "tangential_time_sticking_s.stick", 0.00222, GateKind::band},  // re-measured after the observer took the slip over the step's frames (was 3.77e-4 s)
    // bullet-float32
    {"bullet-float32", "invariants.max_out_of_plane", 0},
    {"bullet-float32", "invariants.max_relative_spin_error", 0},
    {"bullet-float32", "precession.omega_bar=0.95_lim.first_contact_end_vs_reference_loss_minus_1", -0.00298},
    {"bullet-float32", "precession.omega_bar=0.95_lim.loss_time_error", 4.26e-05},
    {"bullet-float32", "restitution_error_order_minus_1.eta=0.01.textbook", -0.0243},
    {"bullet-float32", "restitution_error_order_minus_1.eta=0.1.textbook", -0.0233},
    {"bullet-float32", "restitution_error_order_minus_1.eta=0.4.textbook", -0.0252},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.01.h=T/100.textbook.exact_bore", -0.0468},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.01.h=T/200.textbook.exact_bore", -0.0238},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.01.h=T/25.textbook.exact_bore", -0.169},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.01.h=T/50.matched.exact_bore", -0.000118},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.01.h=T/50.textbook.exact_bore", -0.0904},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.1.h=T/100.textbook.exact_bore", -0.0415},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.1.h=T/200.textbook.exact_bore", -0.0211},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.1.h=T/25.textbook.exact_bore", -0.15},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.exact_bore", -4.88e-05},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=sequential_impulse", -4.88e-05},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.1.h=T/50.textbook.exact_bore", -0.0803},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.4.h=T/100.textbook.exact_bore", -0.0259},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.4.h=T/200.textbook.exact_bore", -0.0132},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.4.h=T/25.textbook.exact_bore", -0.0934},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.4.h=T/50.matched.exact_bore", 0.000352},
    {"bullet-float32", "restitution_error_vs_reference.eta=0.4.h=T/50.textbook.exact_bore", -0.05},
    {"bullet-float32", "restitution_error_vs_reference.oblique_v0=1.eta=0.1.h=T/50.matched", -0.00337},
    {"bullet-float32", "rolling_normal_force_vs_eq14.h=T/50.matched", -9.52e-05},
    {"bullet-float32", "rolling_normal_force_vs_exact.h=T/50.matched", -9.64e-05},
    {"bullet-float32", "tangential_restitution_error.forward_slip", -0.00421},
    {"bullet-float32", "tangential_restitution_error.reverse_slip", -0.00114},
    {"bullet-float32", "tangential_restitution_error.stick", -0.00255},
    {"bullet-float32", "tangential_v_plus_error.forward_slip", 0.000494},
    {"bullet-float32", "tangential_v_plus_error.reverse_slip", 0.000169},
    {"bullet-float32", "tangential_v_plus_error.stick", 0.000637},
    {"bullet-float32", "tangential_time_sticking_s.stick", 0.00222, GateKind::band},  // likewise (was 3.69e-4 s)
    // dart:kv (the same row equations as ODE's dWorldStep: the same numbers to 3 digits)
    {"dart:kv", "invariants.max_out_of_plane", 0},
    {"dart:kv", "invariants.max_relative_spin_error", 3.77e-15},
    {"dart:kv", "precession.omega_bar=0.95_lim.first_contact_end_vs_reference_loss_minus_1", -0.00117},
    {"dart:kv", "precession.omega_bar=0.95_lim.loss_time_error", -0.00117},
    {"dart:kv", "restitution_error_order_minus_1.eta=0.01.textbook", -0.0248},
    {"dart:kv", "restitution_error_order_minus_1.eta=0.1.textbook", -0.0243},
    {"dart:kv", "restitution_error_order_minus_1.eta=0.4.textbook", -0.0248},
    {"dart:kv", "restitution_error_vs_reference.eta=0.01.h=T/100.textbook.exact_bore", -0.0468},
    {"dart:kv", "restitution_error_vs_reference.eta=0.01.h=T/200.textbook.exact_bore", -0.0238},
    {"dart:kv", "restitution_error_vs_reference.eta=0.01.h=T/25.textbook.exact_bore", -0.169},
    {"dart:kv", "restitution_error_vs_reference.eta=0.01.h=T/50.matched.exact_bore", -0.000116},
    {"dart:kv", "restitution_error_vs_reference.eta=0.01.h=T/50.textbook.exact_bore", -0.0904},
    {"dart:kv", "restitution_error_vs_reference.eta=0.1.h=T/100.textbook.exact_bore", -0.0415},
    {"dart:kv", "restitution_error_vs_reference.eta=0.1.h=T/200.textbook.exact_bore", -0.0211},
    {"dart:kv", "restitution_error_vs_reference.eta=0.1.h=T/25.textbook.exact_bore", -0.15},
    {"dart:kv", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.exact_bore", -3.15e-05},
    {"dart:kv", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=kv", -3.15e-05},
    {"dart:kv", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=soft", -3.15e-05},
    {"dart:kv", "restitution_error_vs_reference.eta=0.1.h=T/50.textbook.exact_bore", -0.0803},
    {"dart:kv", "restitution_error_vs_reference.eta=0.4.h=T/100.textbook.exact_bore", -0.0258},
    {"dart:kv", "restitution_error_vs_reference.eta=0.4.h=T/200.textbook.exact_bore", -0.0131},
    {"dart:kv", "restitution_error_vs_reference.eta=0.4.h=T/25.textbook.exact_bore", -0.0934},
    {"dart:kv", "restitution_error_vs_reference.eta=0.4.h=T/50.matched.exact_bore", 0.000379},
    {"dart:kv", "restitution_error_vs_reference.eta=0.4.h=T/50.textbook.exact_bore", -0.05},
    {"dart:kv", "restitution_error_vs_reference.oblique_v0=1.eta=0.1.h=T/50.matched", -0.00337},
    {"dart:kv", "rolling_normal_force_vs_eq14.h=T/50.matched", -8.33e-05},
    {"dart:kv", "rolling_normal_force_vs_exact.h=T/50.matched", -8.44e-05},
    {"dart:kv", "tangential_restitution_error.forward_slip", -0.00421},
    {"dart:kv", "tangential_restitution_error.reverse_slip", -0.00115},
    {"dart:kv", "tangential_restitution_error.stick", -0.00255},
    {"dart:kv", "tangential_time_sticking_s.stick", 0.00222, GateKind::band},
    {"dart:kv", "tangential_v_plus_error.forward_slip", 0.000494},
    {"dart:kv", "tangential_v_plus_error.reverse_slip", 0.000169},
    {"dart:kv", "tangential_v_plus_error.stick", 0.000631},
    // mujoco:compensated
    {"mujoco:compensated", "invariants.max_out_of_plane", 0},
    {"mujoco:compensated", "invariants.max_relative_spin_error", 1.33e-15},
    {"mujoco:compensated", "precession.omega_bar=0.95_lim.first_contact_end_vs_reference_loss_minus_1", -0.432, GateKind::band},
    {"mujoco:compensated", "precession.omega_bar=0.95_lim.loss_time_error", -0.016},
    {"mujoco:compensated", "restitution_error_order_minus_1.eta=0.01.textbook", 0.0133},
    {"mujoco:compensated", "restitution_error_order_minus_1.eta=0.1.textbook", -0.0121},
    {"mujoco:compensated", "restitution_error_order_minus_1.eta=0.4.textbook", -0.00265},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.01.h=T/100.textbook.exact_bore", -6.36e-05},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.01.h=T/200.textbook.exact_bore", -3.15e-05},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.01.h=T/25.textbook.exact_bore", -0.000245},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.01.h=T/50.matched.exact_bore", -0.00012},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.01.h=T/50.textbook.exact_bore", -0.000126},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.1.h=T/100.textbook.exact_bore", -0.000439},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.1.h=T/200.textbook.exact_bore", -0.000221},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.1.h=T/25.textbook.exact_bore", -0.00165},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.exact_bore", -3.91e-05},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=compensated", -3.91e-05},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=native", 0.000679},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.1.h=T/50.textbook.exact_bore", -0.000858},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.4.h=T/100.textbook.exact_bore", -0.00486},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.4.h=T/200.textbook.exact_bore", -0.00244},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.4.h=T/25.textbook.exact_bore", -0.0192},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.4.h=T/50.matched.exact_bore", 0.000682},
    {"mujoco:compensated", "restitution_error_vs_reference.eta=0.4.h=T/50.textbook.exact_bore", -0.00968},
    {"mujoco:compensated", "restitution_error_vs_reference.oblique_v0=1.eta=0.1.h=T/50.matched", -0.00338},
    {"mujoco:compensated", "rolling_normal_force_vs_eq14.h=T/50.matched", -8.33e-05},
    {"mujoco:compensated", "rolling_normal_force_vs_exact.h=T/50.matched", -8.5e-05},
    {"mujoco:compensated", "tangential_restitution_error.forward_slip", -0.00731},
    {"mujoco:compensated", "tangential_restitution_error.reverse_slip", 0.000132},
    {"mujoco:compensated", "tangential_restitution_error.stick", -0.00359},
    {"mujoco:compensated", "tangential_v_plus_error.forward_slip", 0.0169},
    {"mujoco:compensated", "tangential_v_plus_error.reverse_slip", -0.000396},
    {"mujoco:compensated", "tangential_v_plus_error.stick", 0.0287},
    {"mujoco:compensated", "tangential_time_sticking_s.stick", 0, GateKind::band},
    // ode:step
    {"ode:step", "invariants.max_out_of_plane", 0},
    {"ode:step", "invariants.max_relative_spin_error", 3.77e-15},
    {"ode:step", "precession.omega_bar=0.95_lim.first_contact_end_vs_reference_loss_minus_1", -0.00117},
    {"ode:step", "precession.omega_bar=0.95_lim.loss_time_error", -0.00117},
    {"ode:step", "restitution_error_order_minus_1.eta=0.01.textbook", -0.0248},
    {"ode:step", "restitution_error_order_minus_1.eta=0.1.textbook", -0.0243},
    {"ode:step", "restitution_error_order_minus_1.eta=0.4.textbook", -0.0248},
    {"ode:step", "restitution_error_vs_reference.eta=0.01.h=T/100.textbook.exact_bore", -0.0468},
    {"ode:step", "restitution_error_vs_reference.eta=0.01.h=T/200.textbook.exact_bore", -0.0238},
    {"ode:step", "restitution_error_vs_reference.eta=0.01.h=T/25.textbook.exact_bore", -0.169},
    {"ode:step", "restitution_error_vs_reference.eta=0.01.h=T/50.matched.exact_bore", -0.000116},
    {"ode:step", "restitution_error_vs_reference.eta=0.01.h=T/50.textbook.exact_bore", -0.0904},
    {"ode:step", "restitution_error_vs_reference.eta=0.1.h=T/100.textbook.exact_bore", -0.0415},
    {"ode:step", "restitution_error_vs_reference.eta=0.1.h=T/200.textbook.exact_bore", -0.0211},
    {"ode:step", "restitution_error_vs_reference.eta=0.1.h=T/25.textbook.exact_bore", -0.15},
    {"ode:step", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.exact_bore", -3.15e-05},
    {"ode:step", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=quickstep", -3.15e-05},
    {"ode:step", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=step", -3.15e-05},
    {"ode:step", "restitution_error_vs_reference.eta=0.1.h=T/50.textbook.exact_bore", -0.0803},
    {"ode:step", "restitution_error_vs_reference.eta=0.4.h=T/100.textbook.exact_bore", -0.0258},
    {"ode:step", "restitution_error_vs_reference.eta=0.4.h=T/200.textbook.exact_bore", -0.0131},
    {"ode:step", "restitution_error_vs_reference.eta=0.4.h=T/25.textbook.exact_bore", -0.0934},
    {"ode:step", "restitution_error_vs_reference.eta=0.4.h=T/50.matched.exact_bore", 0.000379},
    {"ode:step", "restitution_error_vs_reference.eta=0.4.h=T/50.textbook.exact_bore", -0.05},
    {"ode:step", "restitution_error_vs_reference.oblique_v0=1.eta=0.1.h=T/50.matched", -0.00337},
    {"ode:step", "rolling_normal_force_vs_eq14.h=T/50.matched", -8.33e-05},
    {"ode:step", "rolling_normal_force_vs_exact.h=T/50.matched", -8.44e-05},
    {"ode:step", "tangential_restitution_error.forward_slip", -0.00421},
    {"ode:step", "tangential_restitution_error.reverse_slip", -0.00115},
    {"ode:step", "tangential_restitution_error.stick", -0.00255},
    {"ode:step", "tangential_v_plus_error.forward_slip", 0.000494},
    {"ode:step", "tangential_v_plus_error.reverse_slip", 0.000169},
    {"ode:step", "tangential_v_plus_error.stick", 0.000631},
    {"ode:step", "tangential_time_sticking_s.stick", 0.00222, GateKind::band},  // likewise (was 3.77e-4 s)
    // simbody (its default variant rk_merson; vt = 1e-3 m/s)
    {"simbody", "restitution_error_vs_reference.eta=0.01.h=T/50.matched.exact_bore", -1.3e-06},
    {"simbody", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.exact_bore", -6.3e-06},
    {"simbody", "restitution_error_vs_reference.eta=0.4.h=T/50.matched.exact_bore", -7.66e-06},
    {"simbody", "restitution_error_vs_reference.oblique_v0=1.eta=0.1.h=T/50.matched", 3.96e-06},
    {"simbody", "rolling_normal_force_vs_eq14.h=T/50.matched", -4.98e-10},
    {"simbody", "rolling_normal_force_vs_exact.h=T/50.matched", -0.000889},
    {"simbody", "tangential_v_plus_error.reverse_slip", -4.28e-07},
    {"simbody", "tangential_restitution_error.reverse_slip", -5.31e-07},
    {"simbody", "tangential_v_plus_error.stick", 0.000357},
    {"simbody", "tangential_restitution_error.stick", 9.81e-06},
    {"simbody", "tangential_time_sticking_s.stick", 0.000644, GateKind::band},
    {"simbody", "tangential_v_plus_error.forward_slip", -1.8e-07},
    {"simbody", "tangential_restitution_error.forward_slip", 8.37e-07},
    {"simbody", "stick_plateau_v_plus_error.vt=0.001", 0.000357},
    {"simbody", "stick_plateau_v_plus_error.vt=0.003", 0.000753},
    {"simbody", "stick_plateau_v_plus_error.vt=0.01", 0.00149},
    {"simbody", "stick_plateau_v_plus_error.vt=0.03", 0.00247},
    {"simbody", "precession.omega_bar=0.95_lim.first_contact_end_vs_reference_loss_minus_1", -0.00396},
    {"simbody", "precession.omega_bar=0.95_lim.loss_time_error", -0.00396},
    {"simbody", "invariants.max_out_of_plane", 0},
    {"simbody", "invariants.max_relative_spin_error", 0},
    {"simbody", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=rk_merson", -6.3e-06},
    {"simbody", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=semi_explicit_euler", -0.000804},
    {"simbody", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=error_controlled", 5.25e-05},  // accuracy 1e-5 (was -1.28e-3 at Simbody's 1e-3)
    {"simbody", "defaults_restitution_error_vs_reference.variant=hertz.u-=0.25.h=T/50", 0.152},
    {"simbody", "defaults_restitution_error_vs_reference.variant=hertz.u-=0.5.h=T/50", 0.00529},
    {"simbody", "defaults_restitution_error_vs_reference.variant=hertz.u-=1.h=T/50", -0.205},
    {"simbody", "defaults_restitution_error_vs_reference.variant=hertz.u-=0.25.h=T/200", 0.153},
    {"simbody", "defaults_restitution_error_vs_reference.variant=hertz.u-=0.5.h=T/200", 0.00538},
    {"simbody", "defaults_restitution_error_vs_reference.variant=hertz.u-=1.h=T/200", -0.205},
    // reference
    {"reference", "invariants.max_out_of_plane", 0},
    {"reference", "invariants.max_relative_spin_error", 0},
    {"reference", "precession.omega_bar=0.95_lim.first_contact_end_vs_reference_loss_minus_1", -5.29e-13},
    {"reference", "precession.omega_bar=0.95_lim.loss_time_error", -5.29e-13},
    {"reference", "restitution_error_vs_reference.eta=0.01.h=T/50.matched.exact_bore", -7.36e-07},
    {"reference", "restitution_error_vs_reference.eta=0.1.h=T/50.matched.exact_bore", -1.2e-06},
    {"reference", "restitution_error_vs_reference.eta=0.4.h=T/50.matched.exact_bore", -1.28e-06},
    {"reference", "restitution_error_vs_reference.oblique_v0=1.eta=0.1.h=T/50.matched", 3.91e-06},
    {"reference", "rolling_normal_force_vs_eq14.h=T/50.matched", -1.5e-13},
    {"reference", "rolling_normal_force_vs_exact.h=T/50.matched", 1.51e-13},
    {"reference", "tangential_restitution_error.forward_slip", 4.68e-06},
    {"reference", "tangential_restitution_error.reverse_slip", 7.86e-07},
    {"reference", "tangential_restitution_error.stick", 3.24e-06},
    {"reference", "tangential_v_plus_error.forward_slip", -5.66e-07},
    {"reference", "tangential_v_plus_error.reverse_slip", -2.99e-07},
    {"reference", "tangential_v_plus_error.stick", -5.54e-07},
    {"reference", "tangential_time_sticking_s.stick", 0.00222, GateKind::band},
};
// clang-format on

// ---- The engines --------------------------------------------------------------------------

EngineSettings base_settings_at(const Scene& scene, double h_over_T,
                                ContactMapping mapping = ContactMapping::matched) {
  EngineSettings s;
  s.time_step = h_over_T * scene.contact_time_scale();
  s.mapping = mapping;
  return s;
}

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  EnginePtr make() const { return registry().create(GetParam()); }
  EngineInfo info() const { return registry().info(GetParam()); }
  // The capabilities of the variant the cases run (gated_variant).
  Capabilities capabilities() const { return info().capabilities(gated_variant(GetParam())); }
  bool exact() const { return capabilities().exact_between_steps; }
  // The gated variant's contact is rigid (ContactLaw::rigid): the checks against the
  // finite-kappa reference integrator and the contact mappings do not apply to it; its checks
  // against the rigid closed forms are test_rigid_conformance.cpp.
  bool rigid() const {
    return info().capabilities(gated_variant(GetParam())).contact_law == ContactLaw::rigid;
  }
  std::string rigid_skip(const std::string& what) const {
    return GetParam() + " has rigid contact (ContactLaw::rigid): " + what +
           " is scored against the finite-kappa reference integrator, which does not apply "
           "(its rigid closed-form checks: test_rigid_conformance)";
  }
  // The variant for the contact-mapping checks: one named "compensated" when the engine has it
  // (MuJoCo's native step weights the external load along the contact normal by 1 - d, a declared
  // limitation that shifts restitution by up to 0.5 % at eta = 0.4 and, at eta = 0.01, outweighs
  // the textbook mapping's numerical damping; its compensated variant removes that weighting so
  // the mapping alone is measured), else the gated variant (gated_variant). The default is measured
  // against the reference in EveryVariantMatchesTheReferenceAndRepeats and by the bench.
  std::string mapping_variant() const {
    for (const auto& v : info().variant_names()) {
      if (v == "compensated") return v;
    }
    return gated_variant(GetParam());
  }

  // The settings of every case: the step h = h_over_T T, the mapping, the exact bore and the
  // variant the regression gates were measured with (kGatedVariant).
  EngineSettings settings_at(const Scene& scene, double h_over_T,
                             ContactMapping mapping = ContactMapping::matched) const {
    EngineSettings s = base_settings_at(scene, h_over_T, mapping);
    s.variant = gated_variant(GetParam());
    return s;
  }
  // "<engine>" or "<engine>:<variant>": the key of this engine's regression gates.
  std::string gate_engine() const {
    const std::string v = gated_variant(GetParam());
    return v.empty() ? GetParam() : GetParam() + ":" + v;
  }
  // The regression gate beside an acceptance level: |value| <= kGateFactor |measured| for this
  // engine and variant (kGates). A quantity without a gate for this engine (an engine added since)
  // is printed as such and checked by its acceptance level alone.
  void gate(const std::string& key, double value) {
    const std::string engine = gate_engine();
    for (const RegressionGate& g : kGates) {
      if (engine != g.engine || key != g.key) continue;
      if (g.kind == GateKind::band) {
        EXPECT_LE(std::abs(value - g.measured), kBandFraction * std::abs(g.measured) + kGateFloor)
            << "regression band " << engine << " " << key << ": " << value << " against the "
            << g.measured << " measured on " << kGatesMeasured << " +- " << kBandFraction * 100.0
            << " %";
        return;
      }
      const double bound = std::max(kGateFactor * std::abs(g.measured), kGateFloor);
      EXPECT_LE(std::abs(value), bound)
          << "regression gate " << engine << " " << key << ": " << value << " against "
          << kGateFactor << " x the " << g.measured << " measured on " << kGatesMeasured;
      return;
    }
    RecordProperty("no_regression_gate." + key, fmt(value, 8));
    std::cout << "[no regression gate] engine=" << engine << " " << key << "=" << fmt(value, 8)
              << "\n";
  }

  // A check that holds only for Coulomb friction (true sticking inside the cone, sliding at
  // mu N). For an engine that declares other friction (EngineInfo::coulomb_friction = false) the
  // number is still measured, recorded and printed, but not asserted; the case then ends in
  // skip_unasserted(), after every check that does not depend on the friction law has been
  // asserted. Returns true when the caller should assert.
  bool coulomb_check(const std::string& key, const std::string& what, double measured,
                     const std::string& bound) {
    if (capabilities().coulomb_friction) return true;
    const std::string note = "measured " + what + " " + fmt(measured, 3) + " against " + bound +
                             ": not asserted, " + GetParam() + " declares non-Coulomb friction";
    RecordProperty("not_asserted." + key, note);
    std::cout << "[not asserted] engine=" << GetParam() << " " << key << ": " << note << "\n";
    unasserted_.push_back(key + ": " + note);
    return false;
  }
  // Ends the case as skipped, naming every number coulomb_check() did not assert. A failure of
  // an asserted check still fails the case.
  void skip_unasserted() {
    if (unasserted_.empty()) return;
    std::string all;
    for (const std::string& n : unasserted_) all += (all.empty() ? "" : "; ") + n;
    GTEST_SKIP() << all;
  }

  // The engine regularises its friction by a transition speed vt (it reports
  // "friction_transition_speed" in settings_used(), Simbody): it never rolls within the observer's
  // stick threshold, so the checks of exact rolling go through coulomb_check() for it. Other
  // engines, MuJoCo's gradual stick included, keep them asserted.
  static bool regularised_by_transition_speed(const Engine& e) {
    return e.settings_used().count("friction_transition_speed") == 1;
  }

  void report(const std::string& key, double value, const std::string& note = "") {
    RecordProperty(key, fmt(value, 8));
    std::cout << "[measured] engine=" << GetParam() << " " << key << "=" << fmt(value, 8)
              << (note.empty() ? "" : " (" + note + ")") << "\n";
  }

  // Restitution of the engine (mean over 8 onset phases) against the reference integrator.
  struct RestitutionCase {
    double engine_mean = 0.0, spread = 0.0, reference = 0.0, error = 0.0, vs_X = 0.0;
    Health health;
  };
  RestitutionCase restitution(Engine& e, const Scene& scene, const EngineSettings& st, double u0,
                              double v0) {
    const ImpactStatistics stats = measure_impact(e, scene, st, u0, v0, 8);
    EXPECT_TRUE(stats.all_observed) << "an impact was not seen to end";
    const ContactEvent ref = reference_impact(scene, u0, v0);
    RestitutionCase c;
    c.engine_mean = stats.restitution_mean;
    c.spread = stats.restitution_max - stats.restitution_min;
    c.reference = ref.u_plus / ref.u_minus;
    c.error = c.engine_mean / c.reference - 1.0;
    c.vs_X = c.engine_mean / restitution_coefficient(scene.contact_damping) - 1.0;
    c.health = stats.health;
    return c;
  }

 private:
  std::vector<std::string> unasserted_;
};

// ---- Normal impact ------------------------------------------------------------------------

TEST_P(Conformance, NormalImpactMatchedRestitution) {
  if (rigid()) GTEST_SKIP() << rigid_skip("the matched restitution");
  auto e = make();
  for (double eta : {0.01, 0.1, 0.4}) {
    ScaledParameters p = documented_parameters();
    p.eta = eta;
    const Scene scene = default_si_scene(p);
    EngineSettings st = settings_at(scene, 1.0 / 50.0);
    st.variant = mapping_variant();
    const RestitutionCase c = restitution(*e, scene, st, /*u0=*/0.5, /*v0=*/0.0);
    const std::string tag = "eta=" + fmt(eta) + ".h=T/50.matched.exact_bore";
    report("restitution_error_vs_reference." + tag, c.error);
    report("restitution_error_vs_X." + tag, c.vs_X, "finite kappa moves the reference too");
    report("restitution_phase_spread." + tag, c.spread);
    EXPECT_TRUE(c.health.ok()) << c.health.reason;
    gate("restitution_error_vs_reference." + tag, c.error);
    EXPECT_NEAR(c.error, 0.0, exact() ? kExactEngineTolerance : kMatchedRestitutionTolerance)
        << "eta = " << eta << ": engine " << c.engine_mean << ", reference " << c.reference;
  }
}

TEST_P(Conformance, NormalImpactTextbookErrorSignAndOrder) {
  if (rigid()) GTEST_SKIP() << rigid_skip("the textbook mapping's error order");
  if (exact()) {
    GTEST_SKIP() << GetParam()
                 << " integrates exactly between samples: it has no contact mapping and no "
                    "step-size error to measure";
  }
  if (rigid()) {
    GTEST_SKIP() << GetParam()
                 << " has rigid contact handed X(eta): the textbook mapping does not apply";
  }
  auto e = make();
  {
    // An engine that integrates the continuous law (Simbody) has no textbook (backward-Euler
    // ERP/CFM) form and refuses it with UnsupportedFeature: nothing to measure, the reason named.
    const Scene scene = default_si_scene(documented_parameters());
    EngineSettings st = settings_at(scene, 1.0 / 50.0, ContactMapping::textbook);
    st.variant = mapping_variant();
    try {
      e->reset(scene, st);
    } catch (const UnsupportedFeature& u) {
      GTEST_SKIP() << GetParam() << " has no textbook mapping: " << u.what();
    }
  }
  for (double eta : {0.01, 0.1, 0.4}) {
    ScaledParameters p = documented_parameters();
    p.eta = eta;
    const Scene scene = default_si_scene(p);
    const std::vector<double> hs = {1.0 / 25.0, 1.0 / 50.0, 1.0 / 100.0, 1.0 / 200.0};
    std::vector<double> err;
    for (double hT : hs) {
      EngineSettings st = settings_at(scene, hT, ContactMapping::textbook);
      st.variant = mapping_variant();
      const RestitutionCase c = restitution(*e, scene, st, 0.5, 0.0);
      EXPECT_TRUE(c.health.ok()) << c.health.reason;
      err.push_back(c.error);
      const std::string tag = "eta=" + fmt(eta) + ".h=T/" + fmt(1.0 / hT) + ".textbook.exact_bore";
      report("restitution_error_vs_reference." + tag, c.error);
      report("restitution_error_vs_X." + tag, c.vs_X);
      report("restitution_phase_spread." + tag, c.spread);
      gate("restitution_error_vs_reference." + tag, c.error);
      EXPECT_LT(c.error, 0.0) << "textbook mapping should fall short (numerical damping), h/T = "
                              << hT;
    }
    const double order = std::log(err[2] / err[3]) / std::log(hs[2] / hs[3]);
    report("restitution_error_order.eta=" + fmt(eta) + ".textbook", order);
    gate("restitution_error_order_minus_1.eta=" + fmt(eta) + ".textbook", order - 1.0);
    EXPECT_NEAR(order, 1.0, kTextbookOrderTolerance) << "eta = " << eta;
  }
}

TEST_P(Conformance, MatchedMappingOnObliqueImpactOnTheCurvedBore) {
  if (rigid()) GTEST_SKIP() << rigid_skip("the matched oblique restitution");
  auto e = make();
  ScaledParameters p = documented_parameters();  // mu = 0: the normal law alone, on a curved wall
  const Scene scene = default_si_scene(p);
  const RestitutionCase c = restitution(*e, scene, settings_at(scene, 1.0 / 50.0), 0.5, 1.0);
  report("restitution_error_vs_reference.oblique_v0=1.eta=0.1.h=T/50.matched", c.error);
  report("restitution_phase_spread.oblique_v0=1.eta=0.1.h=T/50.matched", c.spread);
  report("reference_restitution_vs_X.oblique_v0=1",
         c.reference / restitution_coefficient(p.eta) - 1.0, "the curvature's share");
  EXPECT_TRUE(c.health.ok()) << c.health.reason;
  gate("restitution_error_vs_reference.oblique_v0=1.eta=0.1.h=T/50.matched", c.error);
  EXPECT_NEAR(c.error, 0.0, exact() ? kExactEngineTolerance : kObliqueRestitutionTolerance);
}

// ---- Sustained rolling contact -----------------------------------------------------------

TEST_P(Conformance, MatchedMappingInSustainedRolling) {
  if (rigid()) GTEST_SKIP() << rigid_skip("the steady normal force of the matched contact");
  auto e = make();
  ScaledParameters p = documented_parameters();
  p.mu = 0.2;  // omega_bar = 2 > omega_bar_lim = 1.618: rolling is stable
  const Scene scene = default_si_scene(p);
  const ContactRunResult r = run_from_contact(*e, scene, settings_at(scene, 1.0 / 50.0),
                                              p.omega_bar, /*duration=*/0.3, /*hold=*/0.0,
                                              /*average_after=*/0.15);
  ASSERT_TRUE(r.run.health.ok()) << r.run.health.reason;
  ASSERT_GT(r.steady.samples, 100);
  // Rolling (a slip within the observer's stick threshold) needs true sticking: an engine with
  // regularised friction (Simbody) transmits the rolling friction through a steady slip of about
  // vt F_t / (mu N), reported and not asserted.
  const bool regularised = regularised_by_transition_speed(*e);
  if (!regularised || coulomb_check("rolling_at_omega_bar=2", "rolling (1) or not (0)",
                                    r.run.rolling ? 1.0 : 0.0, "1")) {
    EXPECT_TRUE(r.run.rolling) << "the disk should roll at omega_bar = 2";
  }
  // Eq 14: N = M rho (Omega^2 - omegaB^2), from the engine's own samples.
  const double balance = r.steady.normal_force_mean / r.steady.centripetal_mean - 1.0;
  // The exact steady rolling state at this kappa (core): rho_bar from static_contact_radius with
  // tangential speed omega_bar, N = kappa (rho_bar - 1) in units of M omegaB^2 (R - r).
  const double rho_bar = static_contact_radius(p.omega_bar, p.kappa);
  const double force_scale =
      scene.mass * scene.bending_frequency * scene.bending_frequency * scene.gap();
  const double N_exact = p.kappa * (rho_bar - 1.0) * force_scale;
  const double vs_exact = r.steady.normal_force_mean / N_exact - 1.0;
  const double penetration = r.steady.rho_mean - scene.gap();
  const double penetration_error = penetration / ((rho_bar - 1.0) * scene.gap()) - 1.0;
  report("rolling_normal_force_vs_eq14.h=T/50.matched", balance);
  report("rolling_normal_force_vs_exact.h=T/50.matched", vs_exact);
  report("rolling_penetration_vs_exact.h=T/50.matched", penetration_error,
         "the matched K' = 1.006 K and the row's view of the turning normal show here");
  gate("rolling_normal_force_vs_eq14.h=T/50.matched", balance);
  gate("rolling_normal_force_vs_exact.h=T/50.matched", vs_exact);
  EXPECT_NEAR(balance, 0.0, kSteadyForceTolerance);
  // The exact state rolls at rho theta' = r |omega|; a steady slip s lowers N by about
  // 2 s Omega^2 / (r|omega| (Omega^2 - omegaB^2)) relative (Simbody at vt = 0.01 m/s: -0.9 %).
  if (!regularised ||
      coulomb_check("rolling_normal_force_vs_exact.h=T/50.matched", "N / N_exact - 1", vs_exact,
                    "tolerance " + fmt(kSteadyForceTolerance, 3))) {
    EXPECT_NEAR(vs_exact, 0.0, kSteadyForceTolerance);
  }
  skip_unasserted();
}

// ---- Tangential impact map ---------------------------------------------------------------

TEST_P(Conformance, TangentialMapOneCasePerRegime) {
  if (rigid()) GTEST_SKIP() << rigid_skip("the tangential map at finite kappa");
  auto e = make();
  ScaledParameters p = documented_parameters();
  p.mu = 0.2;
  const Scene scene = default_si_scene(p);
  const double u0 = 0.5;
  const double q = p.mu * (1.0 + restitution_coefficient(p.eta)) * u0;  // eqs 8-10: 0.173
  struct Case {
    const char* regime;
    double v0;
  };
  // v- < 1 - q: reverse slip; |v- - 1| < q: stick; v- > 1 + q: forward slip (eqs 8-10).
  // An engine without Coulomb friction (EngineInfo::coulomb_friction = false) is measured in all
  // three, but its stick and forward-slip checks on the friction's outcome (v+, the sticking
  // time, and in forward slip u+, which MuJoCo's soft cone couples to the slip) are reported, not
  // asserted. Reverse slip stays asserted for every engine: it slides at mu N throughout (MuJoCo:
  // v+ error -4e-4, well inside the tolerance).
  for (const Case& k :
       {Case{"reverse_slip", 0.5}, Case{"stick", 1.05}, Case{"forward_slip", 1.5}}) {
    SCOPED_TRACE(k.regime);
    const std::string regime = k.regime;
    const ImpactStatistics st =
        measure_impact(*e, scene, settings_at(scene, 1.0 / 50.0), u0, k.v0, 8);
    const ContactEvent ref = reference_impact(scene, u0, k.v0);
    EXPECT_TRUE(st.health.ok()) << st.health.reason;
    EXPECT_TRUE(st.all_observed);
    const double dv = st.v_plus_mean - ref.v_plus;
    report(std::string("tangential_v_plus_error.") + k.regime, dv,
           "engine " + fmt(st.v_plus_mean) + ", reference " + fmt(ref.v_plus) + ", rigid-limit " +
               fmt(apply_impact_law(p.mu, p.eta, u0, k.v0).v_plus) + ", q = " + fmt(q));
    report(std::string("tangential_v_plus_phase_spread.") + k.regime,
           st.v_plus_max - st.v_plus_min);
    const double dv_tolerance = exact() ? kExactEngineTolerance : kTangentialTolerance;
    gate(std::string("tangential_v_plus_error.") + k.regime, dv);
    if (regime == "reverse_slip" ||
        coulomb_check("tangential_v_plus_error." + regime, "v+ error", dv,
                      "tolerance " + fmt(dv_tolerance, 3) + " (units r|omega|)")) {
      EXPECT_NEAR(dv, 0.0, dv_tolerance);
    }
    const double du = st.restitution_mean - ref.u_plus / ref.u_minus;
    report(std::string("tangential_restitution_error.") + k.regime, du);
    gate(std::string("tangential_restitution_error.") + k.regime, du);
    const double du_tolerance = exact() ? kExactEngineTolerance : kTangentialRestitutionTolerance;
    if (regime != "forward_slip" ||
        coulomb_check("tangential_restitution_error." + regime, "u+/u- error", du,
                      "tolerance " + fmt(du_tolerance, 3))) {
      EXPECT_NEAR(du, 0.0, du_tolerance);
    }
    if (regime == "stick") {
      report("tangential_time_sticking_s.stick", st.time_sticking_mean);
      const double t_stick_ref = ref.time_sticking / scene.bending_frequency;  // s
      report("tangential_time_sticking_error.stick", st.time_sticking_mean / t_stick_ref - 1.0,
             "reference " + fmt(t_stick_ref) + " s");
      gate("tangential_time_sticking_s.stick", st.time_sticking_mean);
      if (coulomb_check("tangential_time_sticking_s.stick", "time sticking (s)",
                        st.time_sticking_mean, "the bound > 0")) {
        EXPECT_GT(st.time_sticking_mean, 0.0) << "the disk should stick during the impact";
      }
    }
  }
  skip_unasserted();
}

// ---- Regularised stick ---------------------------------------------------------------------

// An engine whose friction is regularised by a transition speed vt (it reports
// "friction_transition_speed" in settings_used() and Capabilities::coulomb_friction = false) has
// no true stick: in the stick regime of eqs 8-10 the slip settles at a fraction of vt instead of
// zero, so v+ misses the reference's plateau by an amount that shrinks with vt. Measured at four
// vt (the stick case of TangentialMapOneCasePerRegime, u- = 0.5, v- = 1.05 r|omega|, mu = 0.2,
// h = T/50, 8 onset phases) and reported; asserted: the plateau error grows with vt over the
// three largest, as a ramp of slope mu N / vt must make it (the smallest vt may instead be
// limited by the explicit integrator's stability on the ramp, mu N h / (M vt) > 2.8 at the
// impact's peak force: reported, not asserted).
TEST_P(Conformance, RegularisedStickPlateauAgainstTransitionSpeed) {
  if (info().capabilities(gated_variant(GetParam())).coulomb_friction) {
    GTEST_SKIP() << GetParam() << " has Coulomb friction: its stick is exact, no vt to measure";
  }
  auto e = make();
  ScaledParameters p = documented_parameters();
  p.mu = 0.2;
  const Scene scene = default_si_scene(p);
  e->reset(scene, settings_at(scene, 1.0 / 50.0));
  if (e->settings_used().count("friction_transition_speed") == 0) {
    GTEST_SKIP() << GetParam()
                 << " does not regularise its friction by a transition speed (no "
                    "friction_transition_speed in its settings_used())";
  }
  const ContactEvent ref = reference_impact(scene, 0.5, 1.05);
  const std::vector<double> vts = {0.001, 0.003, 0.01, 0.03};  // m/s (r|omega| = 2 m/s)
  std::vector<double> errors;
  for (double vt : vts) {
    EngineSettings st = settings_at(scene, 1.0 / 50.0);
    st.friction_transition_speed = vt;
    const ImpactStatistics stats = measure_impact(*e, scene, st, 0.5, 1.05, 8);
    EXPECT_TRUE(stats.all_observed) << "vt = " << vt;
    EXPECT_NE(stats.health.issue, HealthIssue::not_finite) << stats.health.reason;
    const double error = stats.v_plus_mean - ref.v_plus;
    errors.push_back(error);
    report("stick_plateau_v_plus_error.vt=" + fmt(vt), error,
           "engine v+ " + fmt(stats.v_plus_mean) + ", reference " + fmt(ref.v_plus) +
               ", phase spread " + fmt(stats.v_plus_max - stats.v_plus_min) + ", time sticking " +
               fmt(stats.time_sticking_mean) + " s, health " + to_string(stats.health.issue));
    gate("stick_plateau_v_plus_error.vt=" + fmt(vt), error);
  }
  EXPECT_LT(std::abs(errors[1]), std::abs(errors[2])) << "plateau error should shrink with vt";
  EXPECT_LT(std::abs(errors[2]), std::abs(errors[3])) << "plateau error should shrink with vt";
}

// ---- Precession ----------------------------------------------------------------------------

TEST_P(Conformance, PrecessionKeptAboveAndLostBelowTheLimit) {
  if (rigid()) GTEST_SKIP() << rigid_skip("the loss time from rolling");
  auto e = make();
  ScaledParameters p = documented_parameters();
  p.mu = 0.2;
  p.xi = 0.1;
  const double limit = *precession_limit(p.mu, p.xi);  // eq 20: 1.618
  // The hold: twice the closed-form time (eqs 20-24, corrected) for the lost case to reach
  // Omega_bar = 1 from rolling at 0.95 omega_bar_lim, so a kept verdict means something.
  const PrecessionEvolution lost = precession_evolution(p.mu, p.xi, 0.95 * limit, 0.95 * limit);
  ASSERT_EQ(lost.end, PrecessionEnd::loss_of_contact);
  const double hold = 2.0 * lost.tau_end / 10.0;  // s (omegaB = 10 rad/s)
  report("precession_hold_s", hold);
  for (double factor : {1.05, 0.95}) {
    SCOPED_TRACE(testing::Message() << "omega_bar = " << factor << " omega_bar_lim");
    p.omega_bar = factor * limit;
    const Scene scene = default_si_scene(p);
    const ContactRunResult r = run_from_contact(*e, scene, settings_at(scene, 1.0 / 50.0),
                                                p.omega_bar, 1.5 * hold, hold, 0.0);
    const ModelResult ref = reference_from_contact(scene, p.omega_bar, 1.5 * hold, hold);
    const Outcome expected = factor > 1.0 ? Outcome::rolling_precession : Outcome::loss_of_contact;
    EXPECT_TRUE(r.run.health.ok()) << r.run.health.reason;
    EXPECT_EQ(ref.outcome, expected) << "reference: " << ref.reason;
    const std::string tag = "precession.omega_bar=" + fmt(factor) + "_lim";
    // A kept precession is rolling_precession only for a disk that rolls within the observer's
    // stick threshold; with regularised friction the disk keeps contact while slipping steadily
    // (outcome undecided): that outcome is reported, and the contact held throughout the hold
    // (below) is asserted for every engine.
    if (expected == Outcome::loss_of_contact || !regularised_by_transition_speed(*e) ||
        coulomb_check(tag + ".outcome", "outcome rolling_precession (1) or not (0)",
                      r.run.outcome == ref.outcome ? 1.0 : 0.0, "1")) {
      EXPECT_EQ(r.run.outcome, ref.outcome) << r.run.reason;
    }
    report(tag + ".outcome_matches_reference", r.run.outcome == ref.outcome ? 1.0 : 0.0,
           std::string(to_string(r.run.outcome)) + " vs reference " +
               std::string(to_string(ref.outcome)));
    // The contact is held from the start: kept, one contact that never ends; lost, a first
    // contact that lasts until close to the reference's loss (a float32 engine may chatter for a
    // few steps as the penetration vanishes: counted and reported), the last exit at its time.
    ASSERT_FALSE(r.run.contacts.empty()) << "contact should be held from the start";
    ASSERT_FALSE(ref.contacts.empty());
    if (expected == Outcome::rolling_precession) {
      EXPECT_EQ(r.run.contacts.size(), 1u);
      EXPECT_FALSE(r.run.contacts[0].ended);
      if (!regularised_by_transition_speed(*e) ||
          coulomb_check(tag + ".time_rolling_s", "time rolling (s)", r.run.time_rolling,
                        "the hold " + fmt(hold, 4) + " s")) {
        EXPECT_GE(r.run.time_rolling, hold);
      }
    } else {
      const double t_ref = ref.contacts.back().tau_exit / scene.bending_frequency;
      const double t_first = r.run.contacts.front().exit_time;
      const double t_engine = r.run.contacts.back().exit_time;
      ASSERT_TRUE(r.run.contacts.back().ended);
      report(tag + ".loss_time_s", t_engine,
             "reference " + fmt(t_ref) + " s, closed form (rigid) " +
                 fmt(lost.tau_end / scene.bending_frequency) + " s; " +
                 std::to_string(r.run.contacts.size() - 1) + " re-contacts at the release");
      report(tag + ".first_contact_end_vs_reference_loss", t_first / t_ref);
      report(tag + ".loss_time_error", t_engine / t_ref - 1.0);
      gate(tag + ".first_contact_end_vs_reference_loss_minus_1", t_first / t_ref - 1.0);
      gate(tag + ".loss_time_error", t_engine / t_ref - 1.0);
      // An engine without Coulomb friction may be pushed off the wall while sliding (MuJoCo's
      // soft elliptic cone: engines/mujoco/engine_impl.hpp): reported, not asserted. The final
      // loss time and the outcome above are still asserted for it.
      if (coulomb_check(tag + ".first_contact_end_vs_reference_loss",
                        "end of the first contact / reference loss time", t_first / t_ref,
                        "the bound > " + fmt(1.0 - kLossTimeTolerance, 3) + " (" +
                            std::to_string(r.run.contacts.size() - 1) + " re-contacts)")) {
        EXPECT_GT(t_first, (1.0 - kLossTimeTolerance) * t_ref) << "contact lost early";
      }
      EXPECT_NEAR(t_engine / t_ref, 1.0, exact() ? kExactEngineTolerance : kLossTimeTolerance);
    }
  }
  skip_unasserted();
}

// ---- Invariants, determinism, a step far too large --------------------------------------

// From a free flight with friction and damping: impacts that accumulate into contact. Every
// sample is planar and carries the imposed spin; the observer's checks hold throughout.
TEST_P(Conformance, InvariantsHoldAlongARun) {
  auto e = make();
  ScaledParameters p = documented_parameters();
  p.mu = 0.2;
  Scene scene = default_si_scene(p);
  scene.initial = state_arriving_at_wall(scene, 0.5, 1.0, 0.01);
  double max_z = 0.0, max_spin_error = 0.0;
  RunOptions opt;
  opt.duration = 0.5;
  opt.stop_on_outcome = false;
  opt.on_sample = [&](const Sample& s) {
    max_z = std::max({max_z, std::abs(s.z), std::abs(s.vz)});
    max_spin_error = std::max(max_spin_error, std::abs(s.spin / scene.spin - 1.0));
  };
  const RunSummary r = run_engine(*e, scene, settings_at(scene, 1.0 / 50.0), opt);
  report("invariants.contacts", static_cast<double>(r.contacts.size()));
  report("invariants.max_out_of_plane", max_z);
  report("invariants.max_relative_spin_error", max_spin_error);
  EXPECT_TRUE(r.health.ok()) << r.health.reason;
  EXPECT_GE(r.contacts.size(), 2u);
  gate("invariants.max_out_of_plane", max_z);
  gate("invariants.max_relative_spin_error", max_spin_error);
  EXPECT_LE(max_z, ObserverOptions{}.planar_tolerance);
  EXPECT_LE(max_spin_error, ObserverOptions{}.spin_tolerance);
}

TEST_P(Conformance, DeterministicTrajectories) {
  ScaledParameters p = documented_parameters();
  p.mu = 0.2;
  Scene scene = default_si_scene(p);
  scene.initial = state_arriving_at_wall(scene, 0.5, 1.0, 0.01);
  RunOptions opt;
  opt.duration = 0.2;
  opt.stop_on_outcome = false;
  const EngineSettings st = settings_at(scene, 1.0 / 50.0);
  auto a = make();
  auto b = make();
  const RunSummary r1 = run_engine(*a, scene, st, opt);
  const RunSummary r2 = run_engine(*b, scene, st, opt);  // a second instance
  const RunSummary r3 = run_engine(*a, scene, st, opt);  // the first one, reset again
  ASSERT_GT(r1.steps, 1000);
  EXPECT_EQ(r1.steps, r2.steps);
  EXPECT_EQ(r1.sample_hash, r2.sample_hash) << "two instances differ";
  EXPECT_EQ(r1.sample_hash, r3.sample_hash) << "a reset does not restore the engine's state";
}

// An engine that claims thread safety gives the same trajectories when two instances run at
// once in two threads as when they run one after the other.
TEST_P(Conformance, ThreadSafeClaimHolds) {
  if (!info().thread_safe) {
    GTEST_SKIP() << GetParam()
                 << " is not thread safe (EngineInfo::thread_safe = false): its runs must be "
                    "serialised, never two instances stepped at once";
  }
  ScaledParameters p = documented_parameters();
  p.mu = 0.2;
  Scene scene = default_si_scene(p);
  scene.initial = state_arriving_at_wall(scene, 0.5, 1.0, 0.01);
  Scene other = scene;
  other.initial = state_arriving_at_wall(scene, 0.4, 0.5, 0.02);
  RunOptions opt;
  opt.duration = 0.1;
  opt.stop_on_outcome = false;
  const EngineSettings st = settings_at(scene, 1.0 / 50.0);
  auto a = make();
  auto b = make();
  const std::uint64_t serial_a = run_engine(*a, scene, st, opt).sample_hash;
  const std::uint64_t serial_b = run_engine(*b, other, st, opt).sample_hash;
  std::uint64_t parallel_a = 0, parallel_b = 0;
  std::thread ta([&] { parallel_a = run_engine(*a, scene, st, opt).sample_hash; });
  std::thread tb([&] { parallel_b = run_engine(*b, other, st, opt).sample_hash; });
  ta.join();
  tb.join();
  EXPECT_EQ(parallel_a, serial_a);
  EXPECT_EQ(parallel_b, serial_b);
}

TEST_P(Conformance, FarTooLargeStepIsDetectedUnhealthy) {
  if (exact()) {
    GTEST_SKIP() << GetParam()
                 << " integrates exactly between samples: a large step only thins the samples";
  }
  if (rigid()) {
    GTEST_SKIP() << GetParam()
                 << " has rigid contact: an impact takes one step whatever h, so h = 10 T has no "
                    "contact duration to miss";
  }
  auto e = make();
  const Scene scene = default_si_scene(documented_parameters());
  // h = 10 T: a whole contact fits in one step; the disk sinks deep before the wall acts (ODE
  // and Bullet: 13.5 mm against a physical bound of 7.1 mm). Nothing here looks at h; the
  // observer's checks must find the run unhealthy.
  for (ContactMapping m : {ContactMapping::matched, ContactMapping::textbook}) {
    if (rigid() && m != ContactMapping::matched) {
      std::cout << "[skipped] engine=" << GetParam() << " large_step." << to_string(m)
                << ": rigid contact, no contact mapping\n";
      continue;
    }
    try {
      e->reset(scene, settings_at(scene, 10.0, m));
    } catch (const UnsupportedFeature& u) {
      // The engine has no such mapping (Simbody: no textbook form): recorded with the reason.
      ASSERT_NE(m, ContactMapping::matched) << "every engine takes the matched mapping";
      RecordProperty("not_applicable.large_step.h=10T." + to_string(m), u.what());
      std::cout << "[not applicable] engine=" << GetParam() << " large_step.h=10T." << to_string(m)
                << ": " << u.what() << "\n";
      continue;
    }
    const ImpactObservation obs =
        run_impact(*e, scene, settings_at(scene, 10.0, m), 0.5, 0.0, 0.25, /*steps_before=*/1);
    report("large_step.h=10T." + to_string(m) + ".unhealthy", obs.run.health.ok() ? 0.0 : 1.0,
           to_string(obs.run.health.issue) + ": " + obs.run.health.reason);
    EXPECT_FALSE(obs.run.health.ok()) << to_string(m) << " mapping at h = 10 T passed every check";
    EXPECT_EQ(obs.run.outcome, Outcome::unhealthy);
  }
}

// ---- Faceted bore ----------------------------------------------------------------------------

TEST_P(Conformance, FacetedBoreRunsAndItsDeviationIsStated) {
  auto e = make();
  ScaledParameters p = documented_parameters();
  const Scene scene = default_si_scene(p);
  EngineSettings faceted = settings_at(scene, 1.0 / 50.0);
  faceted.bore = BoreKind::faceted;
  faceted.facets = 360;
  try {
    e->reset(scene, faceted);
  } catch (const UnsupportedFeature& u) {
    GTEST_SKIP() << GetParam() << " has no faceted bore: " << u.what();
  }
  const ImpactStatistics fac = measure_impact(*e, scene, faceted, 0.5, 0.0, 8);
  const ImpactStatistics ex =
      measure_impact(*e, scene, settings_at(scene, 1.0 / 50.0), 0.5, 0.0, 8);
  EXPECT_TRUE(fac.all_observed) << "an impact on the faceted bore was not seen to end";
  EXPECT_NE(fac.health.issue, HealthIssue::not_finite) << fac.health.reason;
  EXPECT_NE(fac.health.issue, HealthIssue::engine_failure) << fac.health.reason;
  const double sagitta = scene.bore_radius * (1.0 - std::cos(kPi / faceted.facets));
  ContactPointStats points;
  for (const auto& ph : fac.per_phase) points.merge(ph.run.contact_points);
  const double deviation = fac.restitution_mean / ex.restitution_mean - 1.0;
  const double spread = (fac.restitution_max - fac.restitution_min) / ex.restitution_mean;
  report("faceted360.restitution_vs_exact_bore", deviation,
         "restitution " + fmt(fac.restitution_min) + " to " + fmt(fac.restitution_max) +
             " over 8 onset phases (exact bore " + fmt(ex.restitution_mean) + "), phase spread " +
             fmt(spread) + ", up to " + std::to_string(fac.max_contacts) +
             " engine contacts per impact, contact points per step max " +
             std::to_string(points.points_max) + " mean " + fmt(points.mean(), 4) + ", sagitta " +
             fmt(sagitta) + " m, health " + to_string(fac.health.issue));
  // The faceted bore's deviation, each engine's measured value with a band of 3 times its phase
  // spread (1.5 spreads either side): (deviation, spread) measured 2026-12-18 with this test on
  // the shared polygon (corners on R, 360 facets) and K', c' shared among the step's contact
  // points where the engine shares them (ODE). ODE: restitution 0.706 to 0.714 (up to 60 points
  // a step, mean 49); before the share each point carried the full K', c' and it was 0.333 to
  // 0.373 (-0.526). Bullet (no share, see its limitations): 0.716 to 0.746 (1-2 points a step,
  // mean 1.4). Bullet float32: 0.731 to 0.740 (1 point). An engine not listed is measured and
  // reported only. DART (variant kv, one contact per facet from FCL's sphere-triangle test, K' and
  // c' shared): 0.706 to 0.714 (up to 15 points a step, mean 12).
  struct Band {
    double deviation, spread;
  };
  const std::map<std::string, Band> measured_faceted = {
      {"ode", {-0.043051, 0.010394}},
      {"bullet", {-0.025444, 0.041117}},
      {"bullet-float32", {-0.010637, 0.010969}},
      {"dart", {-0.044655, 0.010269}},
  };
  EXPECT_TRUE(fac.health.ok()) << to_string(fac.health.issue) << ": " << fac.health.reason;
  if (const auto it = measured_faceted.find(GetParam()); it != measured_faceted.end()) {
    EXPECT_NEAR(deviation, it->second.deviation, 1.5 * it->second.spread)
        << "faceted restitution deviation left its measured band";
  }
  // Sustained rolling on the facets, against the exact bore.
  p.mu = 0.2;
  const Scene rolling = default_si_scene(p);
  EngineSettings fr = settings_at(rolling, 1.0 / 50.0);
  fr.bore = BoreKind::faceted;
  fr.facets = 360;
  const ContactRunResult rf = run_from_contact(*e, rolling, fr, p.omega_bar, 0.3, 0.0, 0.15);
  const ContactRunResult re =
      run_from_contact(*e, rolling, settings_at(rolling, 1.0 / 50.0), p.omega_bar, 0.3, 0.0, 0.15);
  EXPECT_NE(rf.run.health.issue, HealthIssue::not_finite) << rf.run.health.reason;
  EXPECT_NE(rf.run.health.issue, HealthIssue::engine_failure) << rf.run.health.reason;
  if (rf.steady.samples > 0 && re.steady.samples > 0) {
    report("faceted360.rolling_normal_force_vs_exact_bore",
           rf.steady.normal_force_mean / re.steady.normal_force_mean - 1.0,
           std::string("rolling at the end: ") + (rf.run.rolling ? "yes" : "no") + ", health " +
               to_string(rf.run.health.issue) + " " + rf.run.health.reason);
  } else {
    report("faceted360.rolling_contact_samples", rf.steady.samples,
           "contact lost on the facets: " + rf.run.reason);
  }
}

// ---- Variants and provenance -----------------------------------------------------------------

TEST_P(Conformance, EveryVariantMatchesTheReferenceAndRepeats) {
  const EngineInfo i = info();
  if (i.variant_names().empty()) GTEST_SKIP() << GetParam() << " has no named variants";
  auto e = make();
  const Scene scene = default_si_scene(documented_parameters());
  for (const std::string& v : i.variant_names()) {
    SCOPED_TRACE("variant " + v);
    EngineSettings st = settings_at(scene, 1.0 / 50.0);
    st.variant = v;
    const bool variant_rigid = i.capabilities(v).contact_law == ContactLaw::rigid;
    const bool engine_defaults = i.capabilities(v).engine_defaults;
    if (variant_rigid) {
      std::cout << "[skipped] engine=" << GetParam() << " variant " << v
                << ": rigid contact, scored against X(eta) in test_rigid_conformance\n";
    } else if (engine_defaults) {
      // Measured by the bench, not held to the matched contact: an impact on the engine's own
      // default wall need not end within the matched wall's time scale (MuJoCo's default wall is
      // 400 times softer than the scene's).
      const ImpactStatistics stats = measure_impact(*e, scene, st, 0.5, 0.0, 8);
      report("impacts_observed.eta=0.1.h=T/50.variant=" + v, stats.all_observed ? 1.0 : 0.0,
             stats.health.ok() ? "" : stats.health.reason);
      if (stats.all_observed) {
        const ContactEvent ref = reference_impact(scene, 0.5, 0.0);
        report("restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=" + v,
               stats.restitution_mean / (ref.u_plus / ref.u_minus) - 1.0);
      }
    } else {
      const RestitutionCase c = restitution(*e, scene, st, 0.5, 0.0);
      report("restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=" + v, c.error);
      gate("restitution_error_vs_reference.eta=0.1.h=T/50.matched.variant=" + v, c.error);
      EXPECT_TRUE(c.health.ok()) << c.health.reason;
      EXPECT_NEAR(c.error, 0.0, kMatchedRestitutionTolerance);
      if (!i.capabilities(v).coulomb_friction) {
        // A variant without Coulomb friction: the stick regime's v+
        // (TangentialMapOneCasePerRegime's stick case) measured and recorded as the variant's
        // finding, not asserted.
        ScaledParameters p = documented_parameters();
        p.mu = 0.2;
        const Scene tangential = default_si_scene(p);
        EngineSettings ts = settings_at(tangential, 1.0 / 50.0);
        ts.variant = v;
        const ImpactStatistics stick = measure_impact(*e, tangential, ts, 0.5, 1.05, 8);
        const ContactEvent ref = reference_impact(tangential, 0.5, 1.05);
        const std::string note = "measured v+ error " + fmt(stick.v_plus_mean - ref.v_plus, 3) +
                                 " (engine " + fmt(stick.v_plus_mean) + ", reference " +
                                 fmt(ref.v_plus) + ", units r|omega|) against tolerance " +
                                 fmt(kTangentialTolerance, 3) + ": not asserted, variant " + v +
                                 " declares non-Coulomb friction";
        RecordProperty("not_asserted.tangential_v_plus_error.stick.variant=" + v, note);
        std::cout << "[not asserted] engine=" << GetParam()
                  << " tangential_v_plus_error.stick.variant=" << v << ": " << note << "\n";
        report("tangential_v_plus_error.stick.variant=" + v, stick.v_plus_mean - ref.v_plus);
      }
    }
    Scene s2 = scene;
    s2.initial = state_arriving_at_wall(scene, 0.3, 0.2, 0.01);
    RunOptions opt;
    opt.duration = 0.05;
    opt.stop_on_outcome = false;
    EXPECT_EQ(run_engine(*e, s2, st, opt).sample_hash, run_engine(*e, s2, st, opt).sample_hash);
  }
}

// A variant that keeps the engine's own contact law (Capabilities::engine_defaults) and fits it to
// the scene's restitution at one impact speed (it reports "restitution_fit_speed", m/s, in
// settings_used(): Simbody's Hertz / Hunt-Crossley law) matches the reference there, and drifts
// at other speeds: the restitution error against the reference at u- = 0.25, 0.5 and 1 r|omega|
// (eta = 0.1, mu = 0, h = T/50 and T/200, 8 onset phases). Asserted: within
// kFittedRestitutionTolerance at the fit speed at T/200, and a drift at the other speeds of more
// than 10 times that error (the Hunt-Crossley restitution depends on the impact speed: an expected
// finding, reported); the errors at T/50 are reported beside them.
// Simbody's hertz variant is fitted in a free one-dimensional drop (engines/simbody): in the scene
// it is measured +0.54 % off the reference at the fit speed, both at T/50 and T/200 (so not the
// step), against drifts of +15 % (u- = 0.25) and -20.5 % (u- = 1). 1 % bounds the fit speed's
// error with a factor 1.85 and stays far below the drift.
constexpr double kFittedRestitutionTolerance = 1.0e-2;
TEST_P(Conformance, FittedDefaultsVariantDriftsWithImpactSpeed) {
  const EngineInfo i = info();
  auto e = make();
  const Scene scene = default_si_scene(documented_parameters());
  bool any = false;
  for (const std::string& v : i.variant_names()) {
    if (!i.capabilities(v).engine_defaults) continue;
    EngineSettings st = settings_at(scene, 1.0 / 200.0);
    st.variant = v;
    e->reset(scene, st);
    const auto used = e->settings_used();
    const auto it = used.find("restitution_fit_speed");
    if (it == used.end()) continue;
    any = true;
    SCOPED_TRACE("variant " + v);
    const double speed_scale = scene.disk_radius * std::abs(scene.spin);  // r |omega| (m/s)
    const double u_fit = std::stod(it->second) / speed_scale;
    double fit_error = 0.0, max_drift = 0.0;
    for (double hT : {1.0 / 50.0, 1.0 / 200.0}) {
      st.time_step = hT * scene.contact_time_scale();
      for (double u0 : {0.25, 0.5, 1.0}) {
        const RestitutionCase c = restitution(*e, scene, st, u0, 0.0);
        EXPECT_TRUE(c.health.ok()) << c.health.reason;
        const std::string key = "defaults_restitution_error_vs_reference.variant=" + v +
                                ".u-=" + fmt(u0) + ".h=T/" + fmt(1.0 / hT);
        report(key, c.error, "fit at u- = " + fmt(u_fit) + " r|omega|");
        gate(key, c.error);
        if (hT < 1.0 / 100.0) {
          if (std::abs(u0 - u_fit) < 1.0e-9) {
            fit_error = c.error;
          } else {
            max_drift = std::max(max_drift, std::abs(c.error));
          }
        }
      }
    }
    EXPECT_NEAR(fit_error, 0.0, kFittedRestitutionTolerance) << "no match at the fit speed";
    EXPECT_GT(max_drift, 10.0 * std::abs(fit_error)) << "no drift away from the fit speed";
  }
  if (!any) {
    GTEST_SKIP() << GetParam()
                 << " has no variant fitted at an impact speed (engine_defaults with "
                    "restitution_fit_speed in settings_used())";
  }
}

// Every variant with rigid contact (Capabilities::contact_law = rigid) is handed X(eta) (eq 7) as
// its restitution: a normal impact's u+/u- against X at two steps and three dampings, and an
// impact sequence that accumulates (mu 0.2, xi 0.1) against the rigid impact map (Section 3),
// reporting where the engine's sequence ends and at which approach speed.
TEST_P(Conformance, RigidVariantsRestitutionIsX) {
  const EngineInfo i = info();
  std::vector<std::string> rigid;
  for (const VariantInfo& v : i.variants) {
    if (v.capabilities.contact_law == ContactLaw::rigid) rigid.push_back(v.name);
  }
  if (rigid.empty()) GTEST_SKIP() << GetParam() << " has no variant with rigid contact";
  auto e = make();
  for (const std::string& v : rigid) {
    SCOPED_TRACE("variant " + v);
    for (double eta : {0.01, 0.1, 0.4}) {
      ScaledParameters p = documented_parameters();
      p.eta = eta;
      const Scene scene = default_si_scene(p);
      for (double hT : {1.0 / 50.0, 1.0 / 200.0}) {
        EngineSettings st = settings_at(scene, hT);
        st.variant = v;
        const RestitutionCase c = restitution(*e, scene, st, 0.5, 0.0);
        const std::string tag = "eta=" + fmt(eta) + ".h=T/" + fmt(1.0 / hT) + ".variant=" + v;
        report("rigid_restitution_error_vs_X." + tag, c.vs_X,
               "u+/u- " + fmt(c.engine_mean) + ", X " +
                   fmt(restitution_coefficient(scene.contact_damping)) + ", phase spread " +
                   fmt(c.spread));
        EXPECT_TRUE(c.health.ok()) << c.health.reason;
        EXPECT_NEAR(c.vs_X, 0.0, kRigidRestitutionTolerance) << tag;
      }
    }
    // The accumulation: impacts until the engine holds the contact.
    ScaledParameters p = documented_parameters();
    p.mu = 0.2;
    Scene scene = default_si_scene(p);
    const double u0 = 0.5, v0 = 1.0;
    scene.initial = state_arriving_at_wall(scene, u0, v0, 0.01);
    EngineSettings st = settings_at(scene, 1.0 / 50.0);
    st.variant = v;
    RunOptions opt;
    opt.duration = 0.3;
    opt.stop_on_outcome = false;
    const RunSummary r = run_engine(*e, scene, st, opt);
    EXPECT_TRUE(r.health.ok()) << r.health.reason;
    ASSERT_FALSE(r.contacts.empty());
    int bounces = 0;
    while (bounces < static_cast<int>(r.contacts.size()) && r.contacts[bounces].ended) ++bounces;
    const double speed_unit = scene.disk_radius * std::abs(scene.spin);  // r |omega| (m/s)
    const double X = restitution_coefficient(scene.contact_damping);
    const SequenceResult map =
        impact_sequence(p.mu, p.eta, p.xi, p.omega_bar, u0, v0, SequenceOptions{});
    const ObservedContact& last = r.contacts[static_cast<std::size_t>(
        std::min<int>(bounces, static_cast<int>(r.contacts.size()) - 1))];
    report("rigid_sequence_bounces.variant=" + v, bounces,
           "then a held contact from u- = " + fmt(last.u_minus * speed_unit) +
               " m/s (X u- = " + fmt(X * last.u_minus * speed_unit) +
               " m/s); the rigid impact map accumulates over " + std::to_string(map.impacts) +
               " impacts to u_min = " + fmt(map.u_min));
    report("rigid_sequence_end_approach_speed_m_per_s.variant=" + v, last.u_minus * speed_unit);
    // Every bounce before the engine holds the contact obeys eq 7, u+ = X u-, to the bending
    // spring's velocity change over kRigidImpactSteps steps (the impulse acts one step after
    // the penetration is found, and the observer takes u- and u+ across the steps around it).
    const double bending_dv = kRigidImpactSteps * scene.bending_frequency *
                              scene.bending_frequency * scene.bore_radius * st.time_step;  // m/s
    double max_du = 0.0;
    for (int k = 0; k < bounces; ++k) {
      const double du = (r.contacts[k].u_plus - X * r.contacts[k].u_minus) * speed_unit;  // m/s
      max_du = std::max(max_du, std::abs(du));
      EXPECT_LE(std::abs(du), bending_dv) << "impact " << k;
    }
    report("rigid_sequence_max_u_plus_error_m_per_s.variant=" + v, max_du,
           "bound " + fmt(bending_dv) + " m/s");
    EXPECT_TRUE(r.in_contact) << "the impacts should accumulate into a held contact";
  }
}

TEST_P(Conformance, ReportsWhatItIsAndWhatItUsed) {
  const EngineInfo i = info();
  EXPECT_EQ(i.name, GetParam());
  EXPECT_FALSE(i.version.empty());
  EXPECT_TRUE(i.precision == "float64" || i.precision == "float32") << i.precision;
  auto e = make();
  const Scene scene = default_si_scene(documented_parameters());
  e->reset(scene, settings_at(scene, 1.0 / 50.0));
  const auto used = e->settings_used();
  EXPECT_FALSE(used.empty());
  EXPECT_TRUE(used.count("time_step") == 1) << "settings_used() should record the time step";
  EngineSettings bad;
  bad.variant = "no-such-variant";
  EXPECT_THROW(e->reset(scene, bad), InvalidParameter);
  // An unresolved step (0, the T/50 default that EngineSettings::resolved_time_step turns into a
  // step before reset) reaching the adapter is refused, naming time_step: the adapter never
  // resolves it again.
  EngineSettings unresolved;
  ASSERT_EQ(unresolved.time_step, 0.0);
  try {
    e->reset(scene, unresolved);
    ADD_FAILURE() << "reset accepted time_step = 0";
  } catch (const InvalidParameter& x) {
    EXPECT_EQ(x.parameter(), "time_step") << x.what();
    EXPECT_EQ(x.value(), "0") << x.what();
  }
  std::cout << "[info] engine=" << i.name << " version=" << i.version
            << " precision=" << i.precision << " thread_safe=" << i.thread_safe << "\n";
}

// Every plugin target of this build loaded and is instantiated above (a plugin that fails to
// load would otherwise just have no cases).
TEST(ConformanceSetup, EveryBuiltPluginLoads) {
  std::string targets = WHIRLBENCH_TEST_PLUGIN_TARGETS;
  std::vector<std::string> missing;
  for (std::size_t start = 0; start <= targets.size();) {
    const std::size_t end = std::min(targets.find(',', start), targets.size());
    const std::string target = targets.substr(start, end - start);
    start = end + 1;
    if (target.empty()) continue;
    const std::string file = "lib" + target + ".so";
    bool loaded = false;
    for (const auto& p : registry().plugins()) {
      if (p.path.size() >= file.size() &&
          p.path.compare(p.path.size() - file.size(), file.size(), file) == 0) {
        loaded = p.loaded;
        if (!p.loaded) ADD_FAILURE() << target << ": " << p.error;
      }
    }
    if (!loaded) missing.push_back(target);
  }
  EXPECT_TRUE(missing.empty()) << missing.size() << " plugin target(s) without a loaded engine, "
                               << "first: " << (missing.empty() ? "" : missing.front());
}

INSTANTIATE_TEST_SUITE_P(Engines, Conformance, ::testing::ValuesIn(registry().engine_names()),
                         test::engine_test_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(Conformance);

}  // namespace
