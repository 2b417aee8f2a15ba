#include "whirlbench/engines/observer.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>

#include "whirlbench/core/flight_law.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/scaling.hpp"

namespace whirlbench::engines {

std::string to_string(HealthIssue h) {
  switch (h) {
    case HealthIssue::none:
      return "none";
    case HealthIssue::not_finite:
      return "not_finite";
    case HealthIssue::energy_gain:
      return "energy_gain";
    case HealthIssue::friction_positive_work:
      return "friction_positive_work";
    case HealthIssue::tunnelling:
      return "tunnelling";
    case HealthIssue::spin_drift:
      return "spin_drift";
    case HealthIssue::non_planar:
      return "non_planar";
    case HealthIssue::bending_unstable:
      return "bending_unstable";
    case HealthIssue::engine_failure:
      return "engine_failure";
  }
  return "unknown";
}

namespace {

bool all_finite(const Sample& s) {
  const double v[] = {s.time, s.x,    s.y,         s.z,           s.vx,           s.vy,
                      s.vz,   s.spin, s.tilt_rate, s.penetration, s.normal_force, s.friction_force};
  return std::all_of(std::begin(v), std::end(v), [](double x) { return std::isfinite(x); });
}

std::string num(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

}  // namespace

struct Observer::Impl {
  Scene scene;
  ObserverOptions opt;
  // Derived scene quantities (SI).
  double L = 0.0;           // R - r (m)
  double spin_speed = 0.0;  // r |omega| (m/s)
  double wB = 0.0, xi = 0.0, M = 0.0, K = 0.0;
  double impact_duration = 0.0;  // Kelvin-Voigt contact duration (s), eq 25 corrected

  std::vector<ObservedContact> contacts;
  Health health;
  long n = 0;
  Sample last{};
  bool have_last = false;
  bool in_contact = false;

  // Flight bookkeeping.
  bool have_outside = false;  // a free sample with d < 0 in the current flight
  Sample last_outside{};
  double flight_energy0 = 0.0;  // free-oscillator energy at the flight's first sample (J)
  bool never_returns = false;
  double last_flight_check = -1.0e300;
  double last_exit_time = 0.0;

  // Contact bookkeeping.
  double force_t1 = 0.0, force_n1 = 0.0;  // last in-contact sample (time, N)
  double force_t2 = 0.0, force_n2 = 0.0;  // the one before
  double force_t3 = 0.0, force_n3 = 0.0;  // and the one before that
  double external_accel_max = 0.0;        // max |radial external acceleration| in the contact
  std::deque<std::pair<double, double>> theta_history;  // (t, unwrapped theta) in the contact
  double theta_unwrapped = 0.0, theta_raw = 0.0;
  bool rolling = false;
  double rolling_since = 0.0;

  double speed_max = 0.0;  // fastest |v| seen (m/s)
  double c_kv = 0.0;       // Kelvin-Voigt damping 2 eta sqrt(M K) (N s/m), eq 3

  ContactPointStats points;
  ModelDeviations deviations;

  Impl(const Scene& s, const ObserverOptions& o) : scene(s), opt(o) {
    L = s.gap();
    spin_speed = s.disk_radius * std::abs(s.spin);
    wB = s.bending_frequency;
    xi = s.bending_damping;
    M = s.mass;
    K = s.contact_stiffness;
    impact_duration = s.contact_duration();  // eq 25 corrected, in s
    c_kv = 2.0 * s.contact_damping * std::sqrt(M * K);
  }

  void fail(HealthIssue issue, const std::string& reason, double time) {
    if (!health.ok()) return;
    health.issue = issue;
    health.reason = reason;
    health.time = time;
  }

  double oscillator_energy(const Sample& s) const {
    return 0.5 * M * (s.vx * s.vx + s.vy * s.vy + wB * wB * (s.x * s.x + s.y * s.y));
  }

  void check_flight_return(const Sample& s) {
    last_flight_check = s.time;
    // Overlapping the wall and moving outward: the wall force is due (an engine reports it from
    // its next solve, e.g. the sample taken at reset), not a flight.
    const PolarKinematics p = polar(s.x, s.y, s.vx, s.vy);
    if (p.rho - L > 0.0 && p.radial_velocity >= 0.0) {
      never_returns = false;
      return;
    }
    never_returns = !next_wall_crossing(xi, free_flight_state(scene, s)).has_value();
  }

  void start_flight(const Sample& s, double d) {
    flight_energy0 = oscillator_energy(s);
    have_outside = d < 0.0;
    if (have_outside) last_outside = s;
    check_flight_return(s);
  }

  void begin_contact(const Sample& s);
  void end_contact(const Sample& s);
  void add(const Sample& s);
};

void Observer::Impl::begin_contact(const Sample& s) {
  ObservedContact c;
  double t_on = have_last ? last.time : s.time;
  double x = s.x, y = s.y, vx = s.vx, vy = s.vy;
  if (have_outside) {
    // The crossing of d = 0 after the last free sample outside the wall, carried by its velocity.
    const Sample& f = last_outside;
    const PolarKinematics pf = polar(f.x, f.y, f.vx, f.vy);
    const double d_f = pf.rho - L;  // < 0
    double ax = 0.0, ay = 0.0;
    free_acceleration(scene, f.x, f.y, f.vx, f.vy, ax, ay);
    // d(t_f + dt) = d_f + vr dt + a_r dt^2 / 2 with the free radial acceleration (bending,
    // damping and the centrifugal v_t^2 / rho): its first root, error O(dt^3).
    const double vr = pf.radial_velocity;
    const double a_r =
        (ax * f.x + ay * f.y) / pf.rho + pf.tangential_velocity * pf.tangential_velocity / pf.rho;
    double dt = s.time - f.time;
    const double disc = vr * vr - 2.0 * a_r * d_f;
    if (vr > 0.0 && disc >= 0.0) {
      dt = -2.0 * d_f / (vr + std::sqrt(disc));  // the smaller positive root, without cancellation
    } else if (vr > 0.0) {
      dt = -d_f / vr;
    }
    dt = std::clamp(dt, 0.0, s.time - f.time);
    t_on = f.time + dt;
    // Taylor to second order in velocity (jerk j = -omegaB^2 v - 2 xi omegaB a), first in a.
    const double jx = -wB * wB * f.vx - 2.0 * xi * wB * ax;
    const double jy = -wB * wB * f.vy - 2.0 * xi * wB * ay;
    x = f.x + f.vx * dt + 0.5 * ax * dt * dt;
    y = f.y + f.vy * dt + 0.5 * ay * dt * dt;
    vx = f.vx + ax * dt + 0.5 * jx * dt * dt;
    vy = f.vy + ay * dt + 0.5 * jy * dt * dt;
    c.onset_observed = true;
  } else if (have_last) {
    x = last.x;
    y = last.y;
    vx = last.vx;
    vy = last.vy;
  }
  const PolarKinematics p = polar(x, y, vx, vy);
  c.onset_time = t_on;
  c.u_minus = p.radial_velocity / spin_speed;
  c.v_minus = p.tangential_velocity / spin_speed;
  contacts.push_back(c);
  force_n1 = force_n2 = force_n3 = 0.0;
  force_t1 = force_t2 = force_t3 = t_on;
  external_accel_max = 0.0;
  theta_history.clear();
}

void Observer::Impl::end_contact(const Sample& s) {
  ObservedContact& c = contacts.back();
  // The force returns to zero: extrapolate the last three forces of the contact by a parabola
  // (error O(h^3)), or the last two linearly when there are only two; the midpoint of the step
  // when the force was not decreasing.
  const double t_last = force_t1;
  double t_exit = 0.5 * (t_last + s.time);
  if (c.samples >= 2 && force_n2 > force_n1 && force_t1 > force_t2) {
    const double b = (force_n1 - force_n2) / (force_t1 - force_t2);  // slope (< 0)
    t_exit = t_last - force_n1 / b;
    if (c.samples >= 3 && force_t2 > force_t3) {
      // N(t1 + x) = N1 + (b + q (t1 - t2)) x + q x^2, the Newton form through the three points.
      const double q = (b - (force_n2 - force_n3) / (force_t2 - force_t3)) / (force_t1 - force_t3);
      const double B = b + q * (force_t1 - force_t2);
      const double disc = B * B - 4.0 * q * force_n1;
      if (B < 0.0 && disc >= 0.0) {
        const double x = 2.0 * force_n1 / (-B + std::sqrt(disc));  // the root nearest t1
        if (x >= 0.0 && t_last + x <= s.time) t_exit = t_last + x;
      }
    }
  }
  t_exit = std::clamp(t_exit, t_last, s.time);
  const double dt = s.time - t_exit;  // carry the first free sample back to the exit
  double ax = 0.0, ay = 0.0;
  free_acceleration(scene, s.x, s.y, s.vx, s.vy, ax, ay);
  const double jx = -wB * wB * s.vx - 2.0 * xi * wB * ax;
  const double jy = -wB * wB * s.vy - 2.0 * xi * wB * ay;
  const double vx = s.vx - ax * dt + 0.5 * jx * dt * dt;
  const double vy = s.vy - ay * dt + 0.5 * jy * dt * dt;
  const double x = s.x - s.vx * dt + 0.5 * ax * dt * dt;
  const double y = s.y - s.vy * dt + 0.5 * ay * dt * dt;
  const PolarKinematics p = polar(x, y, vx, vy);
  c.exit_time = t_exit;
  c.u_plus = -p.radial_velocity / spin_speed;
  c.v_plus = p.tangential_velocity / spin_speed;
  c.ended = true;
  last_exit_time = t_exit;

  // Normal-direction energy across an impact.
  const double duration = c.exit_time - c.onset_time;
  if (c.onset_observed && c.u_minus > 0.0 &&
      duration <= opt.impact_duration_factor * impact_duration) {
    const double vn_minus = c.u_minus * spin_speed, vn_plus = c.u_plus * spin_speed;
    const double external = external_accel_max * duration;
    const double allowed = std::sqrt(1.0 + opt.energy_gain_tolerance) * vn_minus + external;
    deviations.restitution_excess_max =
        std::fmax(deviations.restitution_excess_max, (vn_plus - allowed) / vn_minus);
    // A non-Coulomb engine's normal force may carry its friction (see the file comment): the
    // gain is a health failure there only without friction.
    const bool gated = opt.coulomb_friction || !(scene.friction > 0.0);
    if (gated && vn_plus > allowed) {
      fail(HealthIssue::energy_gain,
           "normal speed " + num(vn_plus) + " m/s at exit exceeds " + num(vn_minus) +
               " m/s at onset (restitution " + num(vn_plus / vn_minus) + "; allowed " +
               num(allowed) + " m/s with tolerance " + num(opt.energy_gain_tolerance) +
               " on the energy and " + num(external) + " m/s from external forces)",
           s.time);
    }
  }
}

void Observer::Impl::add(const Sample& s) {
  ++n;
  if (!all_finite(s)) {
    fail(HealthIssue::not_finite, "a sample field is NaN or infinite", s.time);
    last = s;
    have_last = true;
    return;
  }
  const PolarKinematics p = polar(s.x, s.y, s.vx, s.vy);
  const double d = p.rho - L;
  // The step's slip: the end velocity's slip in the radial frames at the step's two ends (the
  // previous sample's azimuth and this one's; see the file comment). slip_near is the value of
  // that range nearest to zero (0 when the range spans it).
  const double slip_end = p.tangential_velocity - spin_speed;
  double slip_start = slip_end;
  if (have_last) {
    const double rho_last = std::hypot(last.x, last.y);
    if (rho_last > 0.0) slip_start = (s.vy * last.x - s.vx * last.y) / rho_last - spin_speed;
  }
  const double slip_near = slip_start * slip_end <= 0.0                ? 0.0
                           : std::abs(slip_start) < std::abs(slip_end) ? slip_start
                                                                       : slip_end;
  const double stick_slip = opt.stick_slip_threshold * spin_speed;
  const bool stuck = std::abs(slip_near) < stick_slip;
  const double dt = have_last ? s.time - last.time : 0.0;

  // Checks that do not depend on the contact state.
  if (std::abs(s.spin - scene.spin) > opt.spin_tolerance * std::abs(scene.spin)) {
    fail(HealthIssue::spin_drift,
         "spin " + num(s.spin) + " rad/s, imposed " + num(scene.spin) + " rad/s", s.time);
  }
  const double tilt = s.tilt_rate * scene.disk_radius;
  if (std::abs(s.z) > opt.planar_tolerance || std::abs(s.vz) > opt.planar_tolerance ||
      tilt > opt.planar_tolerance) {
    fail(HealthIssue::non_planar,
         "out of plane: z = " + num(s.z) + " m, vz = " + num(s.vz) + " m/s, r * tilt rate = " +
             num(tilt) + " m/s (tolerance " + num(opt.planar_tolerance) + ")",
         s.time);
  }
  speed_max = std::max(speed_max, std::hypot(s.vx, s.vy));
  const double penetration = std::max(s.penetration, d);
  if (opt.engine_contact_law) {
    if (penetration > scene.disk_radius) {
      fail(HealthIssue::tunnelling,
           "penetration " + num(penetration) + " m beyond the disk radius " +
               num(scene.disk_radius) +
               " m (the engine's own contact law: the disk's centre went through the wall)",
           s.time);
    }
  } else {
    const double bound = opt.penetration_bound_factor *
                         (speed_max * std::sqrt(M / K) + M * speed_max * speed_max / (L * K));
    if (penetration > bound) {
      fail(HealthIssue::tunnelling,
           "penetration " + num(penetration) + " m beyond the physical bound " + num(bound) +
               " m (" + num(opt.penetration_bound_factor) + " x the rigid-limit peak plus static " +
               "penetration at the fastest speed seen, " + num(speed_max) + " m/s)",
           s.time);
    }
  }

  // Unwrapped azimuth.
  if (n == 1) {
    theta_raw = theta_unwrapped = p.theta;
  } else {
    theta_unwrapped += std::remainder(p.theta - theta_raw, 2.0 * kPi);
    theta_raw = p.theta;
  }

  const bool force = s.normal_force > 0.0;
  if (force) {
    if (!in_contact) begin_contact(s);
    ObservedContact& c = contacts.back();
    c.samples += 1;
    c.peak_penetration = std::max(c.peak_penetration, s.penetration);
    c.peak_normal_force = std::max(c.peak_normal_force, s.normal_force);
    if (stuck && c.samples > 1) c.time_sticking += dt;
    points.steps_in_contact += 1;
    points.points_sum += s.contact_points;
    points.points_max = std::max(points.points_max, s.contact_points);
    force_t3 = force_t2;
    force_n3 = force_n2;
    force_t2 = force_t1;
    force_n2 = force_n1;
    force_t1 = s.time;
    force_n1 = s.normal_force;
    if (p.rho > 0.0) {
      const double a = p.tangential_velocity * p.tangential_velocity / p.rho - wB * wB * p.rho -
                       2.0 * xi * wB * p.radial_velocity;
      external_accel_max = std::max(external_accel_max, std::abs(a));
    }
    theta_history.emplace_back(s.time, theta_unwrapped);
    while (theta_history.size() > 2 && theta_history.front().first < s.time - opt.omega_history) {
      theta_history.pop_front();
    }
    // Friction must oppose the slip (or hold the stick); power along the slip in every frame of
    // the step is unphysical for a Coulomb contact.
    const double power = std::min(s.friction_force * slip_start, s.friction_force * slip_end);
    const double power_scale = s.normal_force * spin_speed;
    if (!stuck) {
      deviations.friction_power_ratio_max =
          std::fmax(deviations.friction_power_ratio_max, power / power_scale);
    }
    if (opt.coulomb_friction && !stuck && power > opt.friction_work_tolerance * power_scale) {
      fail(HealthIssue::friction_positive_work,
           "friction " + num(s.friction_force) + " N along the slip " + num(slip_start) + " to " +
               num(slip_end) + " m/s over the step's frames (power at least " + num(power) +
               " W, normal force " + num(s.normal_force) + " N)",
           s.time);
    }
    // Inside the friction cone a Coulomb contact sticks: the slip there is a model deviation.
    if (std::abs(s.friction_force) < (1.0 - 1.0e-3) * scene.friction * s.normal_force) {
      deviations.slip_in_cone_max =
          std::fmax(deviations.slip_in_cone_max, std::abs(slip_near) / spin_speed);
    }
    // The normal force against the Kelvin-Voigt force of the sample's own penetration (eq 3).
    const double n_kv = std::max(0.0, K * s.penetration + c_kv * p.radial_velocity);
    deviations.normal_force_abs_error_sum += std::abs(s.normal_force - n_kv);
    deviations.normal_force_kv_sum += n_kv;
    if (stuck) {
      if (!rolling) rolling_since = s.time;
      rolling = true;
    } else {
      rolling = false;
    }
  } else {
    rolling = false;
    if (in_contact) {
      end_contact(s);
      start_flight(s, d);
    } else if (n == 1) {
      start_flight(s, d);
    } else {
      if (d < 0.0) {
        have_outside = true;
        last_outside = s;
      }
      // A stable explicit (symplectic Euler) spring keeps a modified energy E' with
      // |E - E'| <= (omegaB dt / 2) E, so E / E0 <= (1 + a) / (1 - a), a = omegaB dt / 2 (capped
      // at 1/2: a step that resolves the bending period with fewer than 2 pi steps is allowed a 3x
      // swing, no more). Growth beyond that and the tolerance is instability.
      const double energy = oscillator_energy(s);
      const double a = std::min(0.5 * wB * dt, 0.5);
      const double swing = (1.0 + a) / (1.0 - a);
      const double floor = 0.5 * M * std::pow(1.0e-9 * L * wB, 2);
      if (energy > (1.0 + opt.bending_energy_tolerance) * swing * flight_energy0 + floor) {
        fail(HealthIssue::bending_unstable,
             "free-oscillator energy rose from " + num(flight_energy0) + " J to " + num(energy) +
                 " J during a flight (tolerance " + num(opt.bending_energy_tolerance) +
                 "): the explicit bending spring is unstable at this step",
             s.time);
      }
      if (s.time - last_flight_check >= opt.flight_recheck_interval) check_flight_return(s);
    }
  }
  in_contact = force;
  last = s;
  have_last = true;
}

Observer::Observer(const Scene& scene, const ObserverOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {}
Observer::Observer(const Observer& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
Observer& Observer::operator=(const Observer& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
Observer::Observer(Observer&&) noexcept = default;
Observer& Observer::operator=(Observer&&) noexcept = default;
Observer::~Observer() = default;

void Observer::add(const Sample& s) {
  impl_->add(s);
}
void Observer::fail(HealthIssue issue, const std::string& reason, double time) {
  impl_->fail(issue, reason, time);
}
const std::vector<ObservedContact>& Observer::contacts() const {
  return impl_->contacts;
}
const Health& Observer::health() const {
  return impl_->health;
}
bool Observer::in_contact() const {
  return impl_->in_contact;
}
ContactPointStats Observer::contact_points() const {
  return impl_->points;
}
ModelDeviations Observer::deviations() const {
  return impl_->deviations;
}

double ContactPointStats::mean() const {
  return steps_in_contact > 0
             ? static_cast<double>(points_sum) / static_cast<double>(steps_in_contact)
             : std::numeric_limits<double>::quiet_NaN();
}
void ContactPointStats::merge(const ContactPointStats& o) {
  steps_in_contact += o.steps_in_contact;
  points_sum += o.points_sum;
  points_max = std::max(points_max, o.points_max);
}

double ModelDeviations::normal_force_error() const {
  return normal_force_kv_sum > 0.0 ? normal_force_abs_error_sum / normal_force_kv_sum
                                   : std::numeric_limits<double>::quiet_NaN();
}
void ModelDeviations::merge(const ModelDeviations& o) {
  // fmax ignores a NaN (nothing measured) on either side.
  friction_power_ratio_max = std::fmax(friction_power_ratio_max, o.friction_power_ratio_max);
  slip_in_cone_max = std::fmax(slip_in_cone_max, o.slip_in_cone_max);
  normal_force_abs_error_sum += o.normal_force_abs_error_sum;
  normal_force_kv_sum += o.normal_force_kv_sum;
  restitution_excess_max = std::fmax(restitution_excess_max, o.restitution_excess_max);
}

std::optional<double> Observer::Omega_bar(double window) const {
  const auto& h = impl_->theta_history;
  if (!impl_->in_contact || h.size() < 2 || !(window > 0.0)) return std::nullopt;
  const double t1 = h.back().first;
  const double t0 = t1 - window;
  if (h.front().first > t0) return std::nullopt;
  // The azimuth at t0, interpolated linearly between the samples around it.
  auto it =
      std::lower_bound(h.begin(), h.end(), t0,
                       [](const std::pair<double, double>& e, double t) { return e.first < t; });
  double theta0 = it->second;
  if (it != h.begin() && it->first > t0) {
    const auto& b = *(it - 1);
    const double f = (t0 - b.first) / (it->first - b.first);
    theta0 = b.second + f * (it->second - b.second);
  }
  return (h.back().second - theta0) / window / impl_->wB;
}

bool Observer::rolling() const {
  return impl_->in_contact && impl_->rolling;
}
double Observer::time_in_contact() const {
  if (!impl_->in_contact || impl_->contacts.empty()) return 0.0;
  return impl_->last.time - impl_->contacts.back().onset_time;
}
double Observer::time_rolling() const {
  return rolling() ? impl_->last.time - impl_->rolling_since : 0.0;
}
bool Observer::flight_never_returns() const {
  return !impl_->in_contact && impl_->never_returns;
}

Outcome Observer::outcome(double hold, double flight_limit) const {
  if (!impl_->health.ok()) return Outcome::unhealthy;
  if (rolling() && time_rolling() >= hold) return Outcome::rolling_precession;
  if (impl_->have_last && flight_never_returns()) {
    const bool long_enough =
        impl_->contacts.empty() || impl_->last.time - impl_->last_exit_time >= flight_limit;
    if (long_enough) return Outcome::loss_of_contact;
  }
  return Outcome::undecided;
}

const Scene& Observer::scene() const {
  return impl_->scene;
}
const ObserverOptions& Observer::options() const {
  return impl_->opt;
}
double Observer::time() const {
  return impl_->last.time;
}
long Observer::samples() const {
  return impl_->n;
}
const Sample& Observer::last() const {
  return impl_->last;
}

}  // namespace whirlbench::engines
