// The scenarios shared by the cross-engine conformance suite (tests/engines) and the bench
// experiments: one normal or oblique impact at a chosen onset phase within the step, impacts
// averaged over onset phases, and runs from continuous (rolling or sliding) contact; each with
// the exact integrator's answer (core FullModel) for the same initial state. SI units unless the
// name carries the paper's bar; conventions in core/conventions.hpp.
#pragma once

#include <vector>

#include "whirlbench/core/full_model.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/engine.hpp"
#include "whirlbench/engines/observer.hpp"
#include "whirlbench/engines/run.hpp"

namespace whirlbench::engines {

// The project's documented SI scene for scaled parameters: Scene::from_scaled with the default
// SiReference (M = 1 kg, R - r = 0.1 m, omegaB = 10 rad/s), so r = radius_ratio * 0.1 m.
Scene default_si_scene(const ScaledParameters& p);

// The free flight (exact closed form, bending spring and damping) that reaches the wall
// (rho = R - r, theta = 0) `arrival_time` s after the start with outward normal speed
// u0 r |omega| and tangential velocity v0 r |omega|: core's state_before_impact, run backwards.
InitialState state_arriving_at_wall(const Scene& scene, double u0, double v0, double arrival_time);

struct ImpactObservation {
  bool observed = false;      // an impact began and ended within the run
  ObservedContact contact;    // onset of its first engine contact, exit of its last
  int contacts = 0;           // engine contacts merged into this impact (1 on the exact bore)
  double restitution = 0.0;   // u+ / u-
  double arrival_time = 0.0;  // s, when the exact free flight reaches the wall
  RunSummary run;
};

// One impact with onset phase `phase` in [0, 1): the flight reaches the wall at
// (steps_before + phase) h. Engine contacts that begin within impact_duration_factor Kelvin-Voigt
// contact durations of the first onset are merged into one impact (a faceted wall may report
// several); the run stops once the disk is free after that window.
ImpactObservation run_impact(Engine& engine, const Scene& scene, const EngineSettings& settings,
                             double u0, double v0, double phase, int steps_before = 3,
                             const ObserverOptions& observer = {});

struct ImpactStatistics {
  int phases = 0;
  bool all_observed = false;
  double restitution_mean = 0.0, restitution_min = 0.0, restitution_max = 0.0;
  double v_plus_mean = 0.0, v_plus_min = 0.0, v_plus_max = 0.0;
  double time_sticking_mean = 0.0;  // s
  int max_contacts = 0;             // most engine contacts merged into one impact
  Health health;                    // the first unhealthy phase's, else ok
  std::vector<ImpactObservation> per_phase;
};

// run_impact at the onset phases (k + 1/2) / phases, k = 0 .. phases - 1. The restitution of a
// time-stepped contact varies with the onset phase like a sawtooth (onset and release fall on the
// step grid); the midpoint rule averages a linear stretch of it exactly, where phases k / phases
// would leave a bias of half the spread divided by the number of phases.
ImpactStatistics measure_impact(Engine& engine, const Scene& scene, const EngineSettings& settings,
                                double u0, double v0, int phases = 8,
                                const ObserverOptions& observer = {});

// The exact integrator's first contact from core's state_before_impact(u0, v0) for the scene.
ContactEvent reference_impact(const Scene& scene, double u0, double v0, double rtol = 1.0e-10);

// Continuous contact from core's state_in_contact (sliding at the static penetration with
// rho theta' = Omega_bar_0 scaled; rolling when Omega_bar_0 = omega_bar), in SI.
InitialState state_in_contact_si(const Scene& scene, double Omega_bar_0);
// The same start on the engine's wall: for a faceted bore (settings.bore) the disk centre moves
// radially inward by the polygon's radial error at the start azimuth, R - a / cos(phi)
// (bore_polygon.hpp; the sagitta R (1 - cos(pi/N)) at the facet centre on theta = 0), so that its
// penetration beyond the facet is the exact bore's static penetration; rho theta_dot (and so the
// slip) is kept. Without the shift the disk would start R (1 - cos(pi/N)) deeper in the facet
// than in equilibrium: 7.2e-4 m against a static 1.9e-5 m at 64 facets (R = 0.6 m, kappa 1e4),
// a wall force 39 times the centripetal load that throws the disk off the wall at once. The exact
// bore's start is state_in_contact_si(scene, Omega_bar_0).
InitialState state_in_contact_si(const Scene& scene, double Omega_bar_0,
                                 const EngineSettings& settings);

struct SteadyContact {
  int samples = 0;                 // in-contact samples averaged
  double normal_force_mean = 0.0;  // N
  double centripetal_mean = 0.0;   // M (v_t^2 / rho - omegaB^2 rho) from the same samples (N):
                                   // eq 14, N = M rho (Omega^2 - omegaB^2) in steady contact
  double Omega_bar_mean = 0.0;     // theta_dot / omegaB
  double rho_mean = 0.0;           // m
};

struct ContactRunResult {
  RunSummary run;
  SteadyContact steady;  // averaged over the samples after `average_after` s
};

// Runs from continuous contact for up to `duration` s; rolling_precession after `hold` s of
// continuous rolling, loss_of_contact when the free flight never returns.
ContactRunResult run_from_contact(Engine& engine, const Scene& scene,
                                  const EngineSettings& settings, double Omega_bar_0,
                                  double duration, double hold, double average_after,
                                  const ObserverOptions& observer = {});

// The exact integrator from the same state with the same limits (tau_max = omegaB duration,
// rolling_hold = omegaB hold).
ModelResult reference_from_contact(const Scene& scene, double Omega_bar_0, double duration,
                                   double hold, double rtol = 1.0e-10);

}  // namespace whirlbench::engines
