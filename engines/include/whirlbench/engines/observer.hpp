// The engine-neutral observer: turns any engine's Samples into the paper's quantities with the
// reference's definitions (core/conventions.hpp), and checks the run's health.
//
// Definitions: a contact lasts while the engine reports a wall force (normal_force > 0). At onset
// (u-, v-) is the disk-centre velocity in the radial/tangential frame divided by r |omega|,
// interpolated linearly to the moment the penetration crosses zero within the step; at exit
// (u+, v+) likewise at the moment the normal force returns to zero. u is counted positive (outward
// before, inward after), v positive in the rolling direction.
#pragma once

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
  double peak_penetration = 0.0;             // m
  double peak_normal_force = 0.0;            // N
  double time_sticking = 0.0;                // s with |slip| below the stick threshold
  bool ended = false;
};

enum class HealthIssue {
  none,
  not_finite,             // NaN or infinity in a sample
  energy_gain,            // normal-direction energy rose across an impact
  friction_positive_work, // friction did positive work on the slip
  tunnelling,             // penetration beyond the physical bound
  spin_drift,             // spin left the imposed value
  non_planar,             // out-of-plane motion or tilt
  bending_unstable,       // the explicit bending spring grew without contact
};
std::string to_string(HealthIssue h);

struct Health {
  HealthIssue issue = HealthIssue::none;
  std::string reason;     // human-readable, with the numbers that tripped the check
  double time = 0.0;      // s, when it was detected
  bool ok() const { return issue == HealthIssue::none; }
};

struct ObserverOptions {
  // Relative energy gain across one impact that counts as unhealthy (dimensionless). Restitution
  // X <= 1 means no gain; a step-size dependent discretisation error of a few % is allowed.
  double energy_gain_tolerance = 0.05;
  // Penetration bound as a multiple of the largest physical penetration for the scene (the
  // rigid-limit peak for the fastest normal speed seen plus the static rolling penetration).
  double penetration_bound_factor = 5.0;
  double spin_tolerance = 1.0e-6;        // relative drift of the spin from Scene::spin
  double planar_tolerance = 1.0e-9;      // m and m/s out of plane
  double stick_slip_threshold = 1.0e-4;  // |slip| / (r |omega|) below which the disk sticks
};

class Observer {
 public:
  Observer(const Scene& scene, const ObserverOptions& options = {});

  // Feed samples in time order (one per step, starting with the sample after reset).
  void add(const Sample& s);

  const std::vector<ObservedContact>& contacts() const;
  const Health& health() const;  // the first issue found
  bool in_contact() const;

  // Continuous contact: the orbital rate Omega_bar = theta_dot / omegaB averaged over the last
  // window (s), and whether the disk rolls (|slip| below the threshold) or slides.
  std::optional<double> Omega_bar(double window) const;
  bool rolling() const;
  double time_in_contact() const;  // s, current uninterrupted contact (0 when in flight)

  // The outcome in core's vocabulary, deciding from what has been seen (unhealthy if health
  // failed; rolling_precession after `hold` s of continuous rolling contact; loss_of_contact when
  // in flight for longer than `flight_limit` s with rho decreasing; undecided otherwise).
  Outcome outcome(double hold, double flight_limit) const;

  const Scene& scene() const;
  double time() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace whirlbench::engines
