// What every engine adapter needs beside its engine, with no native engine type: the checks of
// the settings, the blow-up guard, the sample of a run that is no longer finite, and the exact
// text of a number for settings_used(). The contact law's engine forms (ERP/CFM, the effective
// and the unit spring-damper) are in contact_mapping.hpp.
#pragma once

#include <array>
#include <map>
#include <string>

#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines {

// A number's shortest exact text ("%.17g"): it reads back to the same double.
std::string exact_text(double x);

// The settings_used() entries every adapter writes alike: "engine", "precision", "variant",
// "time_step" (s, exact_text), and the settings' "mapping" and "bore". The adapter adds its own
// entries and overwrites one that reads otherwise for it (a rigid engine's "mapping").
std::map<std::string, std::string> common_settings_used(const std::string& engine,
                                                        const std::string& precision,
                                                        const std::string& variant,
                                                        double time_step,
                                                        const EngineSettings& settings);

// The step h = settings.time_step (s), resolved by the caller (EngineSettings::resolved_time_step:
// 0 -> T/50) before reset: positive and finite, else InvalidParameter ("time_step", its value,
// the range (0, inf) s). The scene is not read.
double checked_time_step(const Scene& scene, const EngineSettings& settings);
// solver_iterations >= 1. `where` is added to the valid range in the message (e.g. " for
// quickstep"). Throws InvalidParameter ("solver_iterations").
void require_solver_iterations(const EngineSettings& settings, const std::string& where = "");
// The most facets an adapter builds: a million, far beyond what a step can afford (360 facets
// already cost ODE 41 us and Bullet 305 us a step, README "Speed").
inline constexpr int kMaxFacets = 1000000;
// facets within [3, kMaxFacets] for a faceted bore (a triangle at least); nothing for the exact
// bore. Throws InvalidParameter ("facets").
void require_facets(const EngineSettings& settings);

// A state this far out (positions beyond kBlowUpFactor R, speeds beyond kBlowUpFactor times the
// scene's speed scale) has blown up: the adapter reports it as not_finite_sample() and no longer
// calls its engine, whose state may be NaN or infinite and whose next call may not return.
inline constexpr double kBlowUpFactor = 1.0e6;

class BlowUpGuard {
 public:
  BlowUpGuard() = default;
  // Bounds from the scene: R and max(r |omega|, R omegaB, the initial speed) (m/s).
  explicit BlowUpGuard(const Scene& scene);
  // The state (m, m/s) is inside both bounds. Squared norms: no sqrt, and NaN or an overflow
  // fail the test too.
  bool within(double px, double py, double pz, double vx, double vy, double vz) const;
  double position_bound() const { return position_bound_; }  // m
  double speed_bound() const { return speed_bound_; }        // m/s
  // "|p| < P m, |v| < V m/s", for settings_used().
  std::string text() const;

 private:
  double position_bound_ = 0.0;
  double speed_bound_ = 0.0;
};

// A rigid disk's motion into a sample: its centre's position p (m) and velocity v (m/s), and its
// angular velocity w (rad/s) as spin = w_z and tilt_rate = hypot(w_x, w_y).
void set_motion(Sample& s, const std::array<double, 3>& p, const std::array<double, 3>& v,
                const std::array<double, 3>& w);

// The sample of a run that has blown up: every observed quantity NaN at `time` (s), no contact
// points, for the observer to flag.
Sample not_finite_sample(double time);

}  // namespace whirlbench::engines
