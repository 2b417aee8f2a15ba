// The engine-neutral observer: turns any engine's Samples into the paper's quantities with the
// reference's definitions (core/conventions.hpp), and checks the run's health.
//
// Definitions (SI samples, bore frame; rho, theta from the disk centre; d = rho - (R - r) the
// geometric penetration of the disk's surface into the exact bore):
//   - A contact lasts while the engine reports a wall force (normal_force > 0); it ends at the
//     first sample without one (the Kelvin-Voigt force has returned to zero).
//   - Onset: the moment d crosses zero, found within the step from the last free sample with
//     d < 0: d_f + vr dt + a_r dt^2 / 2 = 0 with its radial velocity and free radial acceleration
//     (bending, its damping, the centrifugal v_t^2 / rho), clamped to the step. An engine may
//     apply its first wall force a step after the crossing (its collision detection sees the
//     penetration at the start of a step): the crossing is still taken from the last free sample
//     outside the wall. (u-, v-) is that sample's velocity carried to the onset by the free
//     bending acceleration, in the radial/tangential frame at onset, divided by r |omega|:
//     u- > 0 outward, v- positive in the rolling direction.
//   - Exit: the moment the normal force returns to zero, extrapolated from the last three forces
//     of the contact by a parabola (two: a line), clamped to the step (its midpoint when the
//     force was not decreasing). (u+, v+) is the first free sample's velocity carried back to the
//     exit likewise: u+ > 0 inward.
//   - Slip = rho theta_dot - r |omega| = v_t - r |omega| from the disk centre's kinematics (the
//     contact point on the disk's surface, core/conventions.hpp), whatever point an engine uses.
//     A sample reports the velocity at the end of a step and the friction that acted during it;
//     the frame in which that friction acted is the radial frame somewhere within the step: at
//     its start for an engine that finds its contacts before it solves (Bullet, ODE, MuJoCo), at
//     its end for one that samples an exact solution (the reference). The step's slip is
//     therefore the end velocity's slip over the frames the step swept, from the azimuth of the
//     previous sample to that of this one: slip_a = v.e_theta(theta_a) - r |omega| at either end
//     (the range between them bounds every frame of the step: v.e_theta varies monotonically
//     over the step's small turn unless v is radial within it, where the variation is second
//     order). At the exit of a hard impact the frame turns by dtheta = v_t h / rho a step, and
//     the two ends differ by v_r dtheta: 0.028 m/s against a stick threshold of 4.3e-4 m/s at
//     the default scene, so the end frame alone would turn a stuck contact into a slipping one.
//     The disk sticks (rolls) when the step's slip comes within stick_slip_threshold r |omega| of
//     zero in some frame of the step (min |slip_a|, or a sign change between the two ends).
//   - Continuous contact: Omega_bar = theta_dot / omegaB averaged over a window (from the
//     unwrapped azimuth), rolling or sliding from the slip of the last sample.
//
// Health, checked at every sample (the first issue found is kept; see ObserverOptions):
//   - not_finite: a NaN or infinity in any field.
//   - energy_gain: across an impact (a contact with an observed onset and lasting at most
//     impact_duration_factor times the Kelvin-Voigt contact duration, eq 25 corrected), the
//     normal speed at exit exceeds sqrt(1 + energy_gain_tolerance) times that at onset plus what
//     the external radial acceleration (centrifugal, bending) can add over the contact. For an
//     engine without Coulomb friction it is a health check on frictionless scenes (mu = 0) only:
//     with friction such an engine's normal force carries a friction term (MuJoCo's), and the
//     gain is measured instead (ModelDeviations::restitution_excess_max).
//
// Model deviations, measured on every run and never a health issue (ModelDeviations): the
// largest friction power along the slip relative to N r |omega|, the largest slip while the
// friction force is inside the Coulomb cone (|F| < mu N: a Coulomb contact sticks there), the
// normal force against the Kelvin-Voigt force of the sample's own penetration, and the largest
// normal-speed excess across an impact. They describe an engine's contact model; they gate
// health only where a declared Coulomb engine must not show them (above).
//
// Contact points: per sample with a wall force, the engine's Sample::contact_points; their
// maximum and mean over those samples (ContactPointStats).
//   - friction_positive_work: friction along the slip in every frame of the step,
//     friction_force * slip_a > friction_work_tolerance * N * r |omega| at both ends a, while the
//     disk slips (friction accelerating the slip instead of opposing it). Only for an engine that
//     declares Coulomb friction (ObserverOptions::coulomb_friction); otherwise it is measured.
//   - tunnelling: max(penetration, d) above penetration_bound_factor times the largest physical
//     penetration: v sqrt(M/K) (the undamped rigid-limit peak for the fastest speed v seen) plus
//     M v^2 / (L K) (the static penetration of steady contact at that speed). For a variant that
//     keeps the engine's own contact law (ObserverOptions::engine_contact_law) K is not the
//     scene's, so the bound is the disk radius r: the centre through the wall's surface.
//   - spin_drift: |spin - Scene::spin| > spin_tolerance |Scene::spin|.
//   - non_planar: |z|, |vz| or r * tilt_rate above planar_tolerance.
//   - bending_unstable: during a flight (no wall force), the free oscillator's energy
//     E = (1/2) M (|v|^2 + omegaB^2 |x|^2), which the bending damping can only decrease, rises
//     above (1 + bending_energy_tolerance) (1 + a) / (1 - a) times its value at the flight's first
//     sample, a = min(omegaB dt / 2, 1/2) with dt the sample interval: the bounded swing of a
//     stable explicit (symplectic Euler) spring is allowed, growth is not.
//   - engine_failure: the engine threw while stepping or observing (recorded by the caller).
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "whirlbench/core/outcome.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines {

struct ObservedContact {
  double onset_time = 0.0, exit_time = 0.0;  // s
  double u_minus = 0.0, v_minus = 0.0;       // at onset, / (r |omega|)
  double u_plus = 0.0, v_plus = 0.0;         // at exit, / (r |omega|)
  double peak_penetration = 0.0;             // m (engine-reported)
  double peak_normal_force = 0.0;            // N
  double time_sticking = 0.0;                // s with |slip| below the stick threshold
  bool ended = false;
  // false: the run started in contact, or the force came back without the disk leaving the
  // wall (no crossing of d = 0 in the flight before): u-, v- are then the last free sample's.
  bool onset_observed = false;
  int samples = 0;  // samples with a wall force in this contact
};

enum class HealthIssue {
  none,
  not_finite,              // NaN or infinity in a sample
  energy_gain,             // normal-direction energy rose across an impact
  friction_positive_work,  // friction did positive work on the slip
  tunnelling,              // penetration beyond the physical bound
  spin_drift,              // spin left the imposed value
  non_planar,              // out-of-plane motion or tilt
  bending_unstable,        // the explicit bending spring gained energy during a flight
  engine_failure,          // the engine threw while stepping or observing
};
std::string to_string(HealthIssue h);

struct Health {
  HealthIssue issue = HealthIssue::none;
  std::string reason;  // human-readable, with the numbers that tripped the check
  double time = 0.0;   // s, when it was detected
  bool ok() const { return issue == HealthIssue::none; }
};

struct ObserverOptions {
  // Relative gain of the normal kinetic energy (1/2) M vn^2 across one impact that counts as
  // unhealthy (dimensionless): restitution above sqrt(1 + tolerance). Restitution X <= 1 means no
  // gain; 0.05 leaves room for phase-dependent discretisation scatter of a few per cent.
  double energy_gain_tolerance = 0.05;
  // Contacts longer than this many Kelvin-Voigt contact durations are sustained contact, not
  // impacts: the external forces then dominate the normal energy and no gain check applies.
  double impact_duration_factor = 3.0;
  // Penetration bound as a multiple of the largest physical penetration (see the file comment).
  double penetration_bound_factor = 5.0;
  // Relative drift of the spin from Scene::spin. Every engine imposes the spin, so only rounding
  // moves it: measured at most 3.8e-15 (Conformance.InvariantsHoldAlongARun, every engine); a spin
  // left free would be changed by the friction torque mu N r over each contact, by far more.
  // 1e-6 is well above rounding, even in float32 (6e-8), and far below such a change.
  double spin_tolerance = 1.0e-6;
  // m and m/s out of plane. Every engine holds the disk in the plane (z and vz exactly 0):
  // measured 0 for every engine, float32 included (Conformance.InvariantsHoldAlongARun). 1e-9 m
  // is 1e-8 of the gap R - r and 1e-4 of a contact's penetration (1e-5 m): any out-of-plane
  // motion an engine let in would exceed it long before it mattered physically.
  double planar_tolerance = 1.0e-9;
  // |slip| / (r |omega|) below which the disk sticks. Engines whose contact point is not on the
  // disk's surface see a slip of about penetration / r while sticking (1e-5 at the default scene).
  double stick_slip_threshold = 1.0e-4;
  // Friction power on the slip, relative to N r |omega|, tolerated while slipping.
  double friction_work_tolerance = 1.0e-3;
  // Relative rise of the free oscillator's energy within one flight, beyond the bounded swing of
  // a stable explicit spring (see the file comment), that counts as unstable.
  double bending_energy_tolerance = 0.1;
  // In flight the closed-form free flight (core next_wall_crossing) is re-evaluated every so much
  // time (s) to decide whether the disk ever returns to the wall.
  double flight_recheck_interval = 1.0e-3;
  // The current contact's azimuth is kept this long (s) for Omega_bar(window <= omega_history).
  double omega_history = 10.0;
  // The engine's friction obeys Coulomb's law (EngineInfo::coulomb_friction; run_engine sets it
  // from the engine's info). false: friction along the slip, and normal-energy gain across an
  // impact with friction, are measured (ModelDeviations), not health failures.
  bool coulomb_friction = true;
  // The engine keeps its own contact law (Capabilities::engine_defaults; run_engine sets it): its
  // wall is not the scene's Kelvin-Voigt wall (MuJoCo's default solref is 400 times softer), so
  // the penetration bound from the scene's K does not apply and tunnelling means a penetration
  // beyond the disk radius.
  bool engine_contact_law = false;
};

// The engine's contact points per step, over the samples with a wall force (normal_force > 0).
struct ContactPointStats {
  long steps_in_contact = 0;  // samples with a wall force
  long points_sum = 0;        // sum of Sample::contact_points over them
  int points_max = 0;         // the most points in one sample
  // Mean points per sample in contact; NaN when there was no contact.
  double mean() const;
  void merge(const ContactPointStats& other);
};

// Measured differences between the engine's contact model and the paper's (Kelvin-Voigt wall,
// Coulomb friction), over the samples in contact. Each is NaN when nothing was measured.
struct ModelDeviations {
  // max over slipping samples of min over the step's frames of friction_force * slip / (N r
  // |omega|) (1): > 0 when friction pushed along the slip; a Coulomb contact gives <= 0.
  double friction_power_ratio_max = std::numeric_limits<double>::quiet_NaN();
  // max |slip| / (r |omega|) (1), the step's frame nearest to stick, over samples whose friction
  // is inside the cone (|F| < (1 - 1e-3) mu N): a Coulomb contact sticks there, so this is the
  // observer's stick threshold or less.
  double slip_in_cone_max = std::numeric_limits<double>::quiet_NaN();
  // The normal force against the Kelvin-Voigt force N_kv = max(0, K d + c d') of the sample's
  // own penetration d (Sample::penetration) and its rate d' (the radial velocity), eq 3 with
  // c = 2 eta sqrt(M K): sums over the samples in contact (N), for normal_force_error().
  double normal_force_abs_error_sum = 0.0;  // sum |N - N_kv| (N)
  double normal_force_kv_sum = 0.0;         // sum N_kv (N)
  // max over impacts of (u+ - allowed) / u- (1), allowed the energy-gain check's bound: > 0
  // when the normal speed at exit exceeds it (a health failure where that check applies).
  double restitution_excess_max = std::numeric_limits<double>::quiet_NaN();
  // sum |N - N_kv| / sum N_kv (1): the relative L1 error of the normal force; NaN without contact.
  double normal_force_error() const;
  void merge(const ModelDeviations& other);
};

class Observer {
 public:
  explicit Observer(const Scene& scene, const ObserverOptions& options = {});
  Observer(const Observer& other);
  Observer& operator=(const Observer& other);
  Observer(Observer&&) noexcept;
  Observer& operator=(Observer&&) noexcept;
  ~Observer();

  // Feed samples in time order (one per step, starting with the sample after reset; feeding the
  // state at reset first is allowed too).
  void add(const Sample& s);
  // Records an issue found outside the samples (e.g. the engine threw); the first issue is kept.
  void fail(HealthIssue issue, const std::string& reason, double time);

  const std::vector<ObservedContact>& contacts() const;  // the last one may be ongoing
  const Health& health() const;                          // the first issue found
  bool in_contact() const;                               // the last sample had a wall force
  ContactPointStats contact_points() const;              // over the samples with a wall force
  ModelDeviations deviations() const;                    // measured so far

  // Continuous contact: the orbital rate Omega_bar = theta_dot / omegaB averaged over the last
  // window (s) of the current contact (std::nullopt when not in contact or the contact is
  // shorter than the window), and whether the disk rolls (|slip| below the threshold) or slides.
  std::optional<double> Omega_bar(double window) const;
  bool rolling() const;
  double time_in_contact() const;  // s, current uninterrupted contact (0 when in flight)
  double time_rolling() const;     // s, current uninterrupted rolling in contact (0 otherwise)
  // In flight: whether the closed-form free flight from the latest check never reaches the wall
  // again (core next_wall_crossing, the sample scaled by R - r and (R - r) omegaB). A disk that
  // overlaps the wall and moves outward without a reported force is about to be pushed back (an
  // engine reports the force from its next solve): that is never a loss.
  bool flight_never_returns() const;

  // The outcome in core's vocabulary, from what has been seen:
  //   unhealthy if health failed; rolling_precession after `hold` s of continuous rolling
  //   contact; loss_of_contact when in flight, at least `flight_limit` s after the last contact
  //   (or with no contact yet), and the free flight never returns; undecided otherwise.
  Outcome outcome(double hold, double flight_limit = 0.0) const;

  const Scene& scene() const;
  const ObserverOptions& options() const;
  double time() const;         // time of the last sample (s)
  long samples() const;        // samples fed
  const Sample& last() const;  // the last sample (a default Sample before the first)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace whirlbench::engines
