// The Simbody 3.7 adapter: the disk-in-bore scene built in Simbody and seen through the Engine
// interface.
//
// The scene (SI, core/conventions.hpp): a MultibodySystem with a SimbodyMatterSubsystem, a
// GeneralForceSubsystem, a ContactTrackerSubsystem and a CompliantContactSubsystem; no gravity.
// The disk is a MobilizedBody::Planar on Ground (generalised coordinates: the rotation about z,
// then x and y), of mass M, carrying a ContactGeometry::Sphere of radius r; the bore is a
// ContactGeometry::Cylinder of radius R on Ground, axis z (bore.hpp).
//
// - Spin: Constraint::ConstantSpeed holds the rotation's speed at omega, so contact cannot change
//   it and the friction sees the mass M alone (the constraint, not an inertia, carries the
//   friction's moment).
// - Bending mode (paper eqs 1-2): Force::MobilityLinearSpring (stiffness M omegaB^2) and
//   Force::MobilityLinearDamper (2 xi omegaB M) on the x and y coordinates. Unlike the other
//   engines' explicit force from the start of a step, Simbody integrates it with the rest of the
//   equations of motion, at every stage of the integrator.
// - Contact (paper eqs 3-5): the exact-bore tracker (bore.hpp) reports one CircularPointContact
//   with depth rho + r - R and the outward normal (from the disk, surface 1, into the wall); the
//   force on it comes from a ContactForceGenerator adopted for CircularPointContact
//   (KelvinVoigtGenerator below, replacing Simbody's Hertz generator), except in the variant
//   "hertz", which keeps Simbody's own HertzCircular law.
//
// The Kelvin-Voigt generator (all variants but "hertz"): with x the depth and xdot its rate (from
// the relative velocity of the wall's material point at the contact point, on the disk's surface
// at r along the normal),
//     N = K x + c xdot,  c = 2 eta sqrt(M K)   (paper eq 3), released while N <= 0,
//     F_t = -mu N v_t / max(|v_t|, vt)          (regularised Coulomb friction),
// v_t the disk surface's slip at the contact point. Below the transition speed vt the friction
// ramps linearly from 0 to mu N: there is no true stick, the slip of a "sticking" disk settles at
// a fraction of vt (measured by the conformance suite as the plateau error against vt). Simbody's
// own friction (Stribeck with us = ud = mu, smoothed by a quintic) has zero slope at zero slip, so
// it holds no stick at all at small slip (simbody/simbody#245); the linear ramp does.
//
// The contact mappings: Simbody integrates the continuous law. The matched mapping of a
// continuous-law engine is the identity (K' = K, c' = c: the integrator itself follows the exact
// damped oscillator, to its own error); the textbook mapping, the backward-Euler ERP/CFM row of
// the constraint engines, has no counterpart here and is refused with UnsupportedFeature.
//
// The variants (EngineInfo::variants, the first the default):
//   - rk_merson (default): RungeKuttaMersonIntegrator with the fixed step h. Runge-Kutta-Merson is
//     Simbody's and OpenSim's default integrator; fixed at h so that h means what it means for
//     every other engine of the bench.
//   - semi_explicit_euler: SemiExplicitEuler2Integrator with the fixed step h (each step two
//     semi-explicit Euler half steps, the game-engine method), first order.
//   - error_controlled: RungeKuttaMersonIntegrator under its own error control, accuracy
//     EngineSettings::integrator_accuracy (default 1e-5, kDefaultAccuracy); h is only the sampling
//     interval, so its cost per simulated second is what the work-precision figure compares.
//   - hertz: Simbody's native Hertz / Hunt-Crossley law F = k_H x^1.5 (1 + 1.5 c xdot) with its
//     native Stribeck friction (transition speed vt), fixed-step RK-Merson. k_H gives the linear
//     wall's maximum penetration at the fit speed and c is fitted (a one-dimensional impact
//     integrated at reset) so that the restitution at the fit speed is X(eta); at other speeds it
//     drifts, which is what a Simbody user of the native law gets (engine_defaults).
#pragma once

#include <Simbody.h>

#include <map>
#include <memory>
#include <string>

#include "bore.hpp"
#include "whirlbench/engines/engine_adapter.hpp"

namespace whirlbench::engines::simbody {

// The friction's transition speed vt (m/s) used when EngineSettings::friction_transition_speed is
// 0: 5e-4 r|omega| in the documented scene. Simbody's CompliantContactSubsystem defaults to
// 0.01 m/s, with which (measured by the conformance suite) the rolling disk's steady slip
// (vt F_t / (mu N), 3.3e-3 r|omega|) lowers the rolling normal force by 0.9 % and brings the loss
// of precession at 0.95 of the limit 3.7 % early; at 1e-3 m/s both are 0.09 % and 0.4 %, and the
// stick plateau's v+ error falls from 1.5e-3 to 3.6e-4 r|omega|. Smaller vt makes the ramp stiffer
// (mu N / (M vt) per second, 2e5 /s at an impact's peak force), which the fixed-step integrators
// meet as a bounded chatter between +-mu N (the ramp saturates) rather than a blow-up.
inline constexpr double kDefaultTransitionSpeed = 1.0e-3;
// The error_controlled variant's integrator accuracy (Integrator::setAccuracy) when
// EngineSettings::integrator_accuracy is 0. Not Simbody's own default, 1e-3: the Kelvin-Voigt
// force jumps by c u- at contact onset (0.8 of the peak spring force at eta 0.4), a jump an
// error-controlled step crosses unlocalised (no event trigger), where its error estimate does not
// hold; the restitution error scales with the accuracy (10 to 25 times it) and grows with eta, as
// the jump does. Measured (`whirlbench run restitution --engines
// simbody:error_controlled --set restitution.eta=0.01,0.1,0.4`, exact bore, h = T/10 to T/100):
// largest errors with 1e-3: 0.15 % (eta 0.01), 0.60 % (0.1), 1.10 % (0.4); 1e-4: 0.02 %, 0.05 %,
// 0.25 %; 1e-5: 1.3e-4, 8.1e-5, 2.5e-4, within the 0.5 % tolerance at every eta. In rolling
// contact 1e-5 costs about 8 % more per sample than 1e-3 (BM_SimbodyInterface/2, alternated runs).
inline constexpr double kDefaultAccuracy = 1.0e-5;
// The hertz variant's fit: the impact speed, in units of r |omega|, at which its stiffness and
// dissipation reproduce the linear wall's maximum penetration and restitution X(eta). 0.5 is the
// normal impact speed u- of the restitution experiment and of the conformance suite.
inline constexpr double kHertzFitSpeed = 0.5;

enum class Variant { rk_merson, semi_explicit_euler, error_controlled, hertz };

std::string simbody_version();

// The Hunt-Crossley law the hertz variant hands to Simbody.
struct HertzFit {
  double stiffness = 0.0;           // k_H (N/m^1.5): F = k_H x^1.5 (1 + 1.5 c xdot)
  double dissipation = 0.0;         // c (s/m)
  double fit_speed = 0.0;           // the impact speed of the fit (m/s)
  double youngs_modulus = 0.0;      // E (Pa) of both materials, giving k_H with Simbody's combining
  double restitution_target = 0.0;  // the Kelvin-Voigt wall's restitution in the fit's impact (-)
  double restitution_fit = 0.0;     // the fitted law's restitution at fit_speed (-)
};
// k_H from the undamped linear wall's maximum penetration v sqrt(M/K) at v = fit_speed; c by
// bisection so that a one-dimensional impact at fit_speed under the constant load acceleration
// `load` (m/s^2, into the wall: the bending spring's omegaB^2 (R - r)) has the restitution of the
// Kelvin-Voigt wall (K, eta) in the same impact. The adapter fits in a free drop (load 0), as a
// Simbody user fits a law: in the scene (the curved wall, the bending load) the fitted law's
// restitution at the fit speed is then 0.54 % above the reference's (measured, eta 0.1, by the
// conformance suite's FittedDefaultsVariantDriftsWithImpactSpeed); fitting under the constant
// load omegaB^2 (R - r) moves it to 0.82 %, so the load is not what the free fit misses.
// effective_radius is Simbody's R of the circular contact (r R / (R - r) for a sphere inside a
// cylinder).
HertzFit fit_hertz(double mass, double stiffness, double eta, double fit_speed,
                   double effective_radius, double load);
// The restitution of the one-dimensional impact at speed v (mass m, load acceleration `load`) on
// the Hunt-Crossley law F = k x^1.5 (1 + 1.5 c xdot) and on the Kelvin-Voigt law K x + c xdot,
// both released at zero force.
double hunt_crossley_restitution(double mass, double k, double c, double v, double load);
double kelvin_voigt_restitution(double mass, double K, double c, double v, double load);

// The Simbody system of one scene: the subsystems, the disk and the integrator, owned together.
struct NativeScene {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::ContactTrackerSubsystem tracker{system};
  SimTK::CompliantContactSubsystem contact{system, tracker};
  SimTK::MobilizedBody::Planar disk;
  std::unique_ptr<SimTK::Integrator> integrator;
  double time_step = 0.0;  // h (s)
  long long steps = 0;

  NativeScene() = default;
  NativeScene(const NativeScene&) = delete;
  NativeScene& operator=(const NativeScene&) = delete;
  // Advances the integrator to (steps + 1) h.
  void step();
  const SimTK::State& state() const { return integrator->getState(); }
};

struct NativeOptions {
  Variant variant = Variant::rk_merson;
  double time_step = 0.0;         // h (s)
  double transition_speed = 0.0;  // vt (m/s)
  double accuracy = 0.0;          // error_controlled only
  HertzFit hertz{};               // hertz only
};

// Builds the scene at its initial state and initialises the integrator.
std::unique_ptr<NativeScene> build_native_scene(const Scene& scene, const NativeOptions& options);

class SimbodyEngine final : public EngineAdapter {
 public:
  SimbodyEngine();
  ~SimbodyEngine() override;

  void reset(const Scene& scene, const EngineSettings& settings) override;
  void step() override;
  std::map<std::string, std::string> settings_used() const override;
  Recipe recipe(const RecipeRequest& request) const override;

 private:
  void update_sample();

  std::unique_ptr<NativeScene> native_;
  NativeOptions options_{};
  std::string failure_;  // Simbody's exception text when a step failed
};

}  // namespace whirlbench::engines::simbody
