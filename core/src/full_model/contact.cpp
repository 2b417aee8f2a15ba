// Contact phases of the full model: the onset record, one accepted Runge-Kutta step at a time
// (Dormand-Prince 5(4) with dense output, dopri5.hpp), the event search over each step, the peaks
// and samples, and the exact state at an event by controlled steps from the last accepted step.
#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "model.hpp"

namespace whirlbench {

using namespace full_model_detail;

void FullModel::Impl::begin_contact_record(double t, const Polar& q) {
  ContactEvent c;
  c.tau_onset = t;
  c.u_minus = q.rho_dot / params.omega_bar;
  c.v_minus = q.v_t / params.omega_bar;
  c.peak_penetration = std::max(0.0, q.rho - 1.0);
  c.peak_normal_force =
      std::max(0.0, params.kappa * (q.rho - 1.0) + contact.rhs.damping * q.rho_dot);
  contacts.push_back(c);
  // xi = 0 (flights conserve u and v, eq 11): an orbit that cannot press on the wall. Two
  // certain signs: (a) eta > 0, omega_bar <= 1 and |v_t| <= 1 at an onset: friction only drives
  // v_t towards omega_bar, so |v_t| stays <= 1 and the centrifugal force v_t^2 / rho never
  // exceeds the bending force rho (eq 16), while each impact takes normal energy away;
  // (b) u- has decayed below grazing_speed_tol with |v_t| <= 1.
  if (!outcome && params.xi == 0.0 && std::abs(q.v_t) <= 1.0) {
    std::ostringstream os;
    if (params.eta > 0.0 && params.omega_bar <= 1.0) {
      os << "xi = 0, eta > 0, omega_bar <= 1 and |v-| omega_bar = " << std::abs(q.v_t)
         << " <= 1 at the onset at tau = " << t
         << ": no contact can hold and the impacts decay onto an orbit grazing the wall";
      decide(Outcome::grazing_orbit, os.str(), t);
    } else if (c.u_minus < options.grazing_speed_tol) {
      os << "xi = 0: impacts decayed to u- = " << c.u_minus << " < grazing_speed_tol with |v-| "
         << "omega_bar = " << std::abs(q.v_t) << " <= 1: the orbit grazes the wall";
      decide(Outcome::grazing_orbit, os.str(), t);
    }
  }
}

// Contact from a polar state (at onset delta = rho - 1 >= 0).
void FullModel::Impl::begin_contact(double t, const Polar& q) {
  Vec y{q.rho - 1.0, q.rho_dot, 0.0, q.v_t};
  contact.theta0 = q.theta;
  const double s = q.v_t - params.omega_bar;
  if (s != 0.0 || params.mu == 0.0) {
    set_slip(s >= 0.0 ? 1.0 : -1.0);
  } else if (choose_at_zero_slip(y)) {
    contacts.back().tau_first_stick = t;
  }
  start_contact_phase(t, y);
}

void FullModel::Impl::start_contact_phase(double t, const Vec& y) {
  contact.dense.initialize(y, t, std::min(contact.dt_hint, kMaxContactStep));
  if (t == contact.phase_t0 && ++contact.zero_length_phases > kMaxZeroLengthPhases) {
    std::ostringstream os;
    os << "full model: contact phases of zero length repeat at tau = " << t;
    throw std::logic_error(os.str());
  }
  if (t != contact.phase_t0) contact.zero_length_phases = 0;
  contact.phase_t0 = t;
  int n = 0;
  const auto ev = active_events(n);
  contact.armed.fill(false);
  for (int i = 0; i < n; ++i) {
    const EventValue v = event_value(ev[i], y, contact.rhs);
    contact.armed[i] = v.value > kNoise * v.scale;
  }
  rolling_since = std::numeric_limits<double>::quiet_NaN();
}

namespace {

// The sample times of a step [t0, t1]: t0 + (t1 - t0) k / kSamplesPerStep, the last exactly t1.
SampleTimes sample_times(double t0, double t1) {
  SampleTimes ts{};
  for (int k = 0; k <= kSamplesPerStep; ++k) {
    ts[k] = k == kSamplesPerStep ? t1 : t0 + (t1 - t0) * k / kSamplesPerStep;
  }
  return ts;
}

}  // namespace

// One accepted step of the current contact phase, then the earliest event inside it (if any):
// the step is cut there and the event handled.
void FullModel::Impl::contact_step() {
  Dense& dense = contact.dense;
  const std::pair<double, double> span = dense.do_step(contact.rhs);
  ++step_count;
  contact.dt_hint = dense.current_time_step();
  const double t0 = span.first, t1 = span.second;
  const SampleTimes ts = sample_times(t0, t1);
  StepSamples ys{};
  ys[0] = dense.previous_state();
  for (int k = 1; k < kSamples; ++k) dense.calc_state(ts[k], ys[k]);
  ys[kSamples] = dense.current_state();
  const auto [which, t_event] = earliest_event(ts, ys);
  if (which == Event::none) {
    bookkeeping(t0, t1, ys);
    check_rolling(t1, ys[kSamples]);
    return;
  }
  cut_step_at_event(which, t_event, ys[0]);
}

// The earliest event over a step's samples: an armed function that reaches zero, or an unarmed
// one seen negative; a function seen positive is armed. (Event::none, t_end) when none occurs.
std::pair<FullModel::Impl::Event, double> FullModel::Impl::earliest_event(const SampleTimes& ts,
                                                                          const StepSamples& ys) {
  int n = 0;
  const auto ev = active_events(n);
  Event which = Event::none;
  double t_event = ts[kSamples];
  for (int k = 1; k <= kSamples && which == Event::none; ++k) {
    for (int i = 0; i < n; ++i) {
      const EventValue v = event_value(ev[i], ys[k], contact.rhs);
      double te = -1.0;
      if (contact.armed[i]) {
        if (v.value <= 0.0) {
          const EventValue a = event_value(ev[i], ys[k - 1], contact.rhs);
          te = locate(ev[i], ts[k - 1], ts[k], a.value, v.value);
        }
      } else if (v.value > kNoise * v.scale) {
        contact.armed[i] = true;
      } else if (v.value < -kNoise * v.scale) {
        te = unarmed_event_time(ev[i], ts[k - 1], ts[k], v.value, v.scale);
      }
      if (te >= 0.0 && (which == Event::none || te < t_event)) {
        which = ev[i];
        t_event = te;
      }
    }
  }
  return {which, t_event};
}

// The step that just ended, cut at an event at t_event: the exact state there by controlled steps
// from the step's start y0, the bookkeeping up to it, and the event.
void FullModel::Impl::cut_step_at_event(Event which, double t_event, const Vec& y0) {
  const Dense& dense = contact.dense;
  const double t0 = dense.previous_time();
  Vec y = y0;
  if (t_event > t0) {
    integrate_controlled(dense.tolerance(), contact.rhs, y, t0, t_event,
                         std::min(t_event - t0, dense.current_time_step()));
  }
  StepSamples upto{};
  upto[0] = y0;
  for (int k = 1; k < kSamples; ++k) {
    dense.calc_state(t0 + (t_event - t0) * k / kSamples, upto[k]);
  }
  upto[kSamples] = y;
  bookkeeping(t0, t_event, upto);
  previous.valid = true;
  previous.contact = true;
  previous.t_begin = t0;
  previous.y_begin = y0;
  previous.rhs = contact.rhs;
  previous.theta0 = contact.theta0;
  handle_event(which, t_event, y);
}

// Peaks, sticking time and trajectory samples over [ta, tb] of the current step (dense output
// valid there). samples: the states at ta + (tb - ta) k / kSamplesPerStep, k = 0..kSamplesPerStep
// (the last one accurate: the step's end or the event state).
void FullModel::Impl::bookkeeping(double ta, double tb, const StepSamples& samples) {
  const Dense& dense = contact.dense;
  const ContactRhs& rhs = contact.rhs;
  ContactEvent& c = contacts.back();
  if (rhs.stick) c.time_sticking += tb - ta;
  // Maxima of the penetration delta and of N: the largest sample, and the value at every zero
  // of the derivative (delta' = rho', N' = kappa rho' + 2 eta sqrt(kappa) rho'') that falls from
  // + to - between samples, located by TOMS 748 on the dense output (kPlateauRate: rounding).
  const double rate = kPlateauRate * std::sqrt(params.kappa);
  auto d_pen = [](const Vec& y) { return y[1]; };
  auto d_normal = [&rhs](const Vec& y) {
    return rhs.kappa * y[1] + rhs.damping * rhs.radial_acceleration(y);
  };
  const auto ts = sample_times(ta, tb);
  for (int k = 0; k <= kSamples; ++k) {
    c.peak_penetration = std::max(c.peak_penetration, samples[k][0]);
    c.peak_normal_force = std::max(c.peak_normal_force, rhs.normal(samples[k]));
  }
  auto peaks = [&](auto derivative, auto value, double& peak) {
    for (int k = 1; k <= kSamples; ++k) {
      const double da = derivative(samples[k - 1]), db = derivative(samples[k]);
      const double g = rate * std::max(std::abs(value(samples[k - 1])), kTinyPeakScale);
      if (!(da > g && db < -g)) continue;
      auto f = [&](double t) {
        Vec y;
        dense.calc_state(t, y);
        return derivative(y);
      };
      std::uintmax_t it = kPeakIterations;
      const auto r = boost::math::tools::toms748_solve(
          f, ts[k - 1], ts[k], da, db, boost::math::tools::eps_tolerance<double>(kPeakTimeBits),
          it);
      Vec y;
      dense.calc_state(0.5 * (r.first + r.second), y);
      peak = std::max(peak, value(y));
    }
  };
  peaks(
      d_pen, [](const Vec& y) { return y[0]; }, c.peak_penetration);
  peaks(
      d_normal, [&rhs](const Vec& y) { return rhs.normal(y); }, c.peak_normal_force);
  if (options.trajectory_interval > 0.0) {
    while (next_sample <= tb) {
      Vec y = samples[kSamples];
      if (next_sample < tb) dense.calc_state(next_sample, y);
      trajectory.push_back(sample_from(next_sample, y, rhs, contact.theta0));
      advance_sample_clock();
    }
  }
}

// The exact state at tb from y at ta under r, by controlled steps (observations: they never
// change the integration itself).
void FullModel::Impl::integrate_contact(const ContactRhs& r, Vec& y, double ta, double tb) {
  if (!(tb > ta)) return;
  ContactRhs counted = r;
  counted.evaluations = &rhs_count;
  integrate_controlled(
      contact.dense.tolerance(), counted, y, ta, tb,
      std::min(tb - ta, std::max(contact.dense.current_time_step(), kMinObservationStep)));
}

FullModel::Impl::Polar FullModel::Impl::polar_of(const Vec& y, double th0,
                                                 const ContactRhs& r) const {
  return {1.0 + y[0], th0 + y[2], y[1], r.stick ? params.omega_bar : y[3]};
}

TrajectorySample FullModel::Impl::sample_from(double t, const Vec& y, const ContactRhs& r,
                                              double th0) const {
  TrajectorySample s;
  s.tau = t;
  const Polar q = polar_of(y, th0, r);
  s.state = to_cartesian(q);
  s.phase = r.stick ? ContactPhase::stick : ContactPhase::slip;
  s.normal_force = std::max(0.0, r.normal(y));
  s.friction_force = r.friction(y);
  s.slip = r.stick ? 0.0 : q.v_t - params.omega_bar;
  return s;
}

}  // namespace whirlbench
