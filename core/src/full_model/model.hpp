// The full-model integrator's internals (core/full_model.hpp states the model), shared by its
// phase files. Internal to the core library.
//
// Scaled equations of motion (eqs 1-2 divided by M omegaB^2 (R - r), tau = omegaB t):
//   rho'' - rho theta'^2 + 2 xi rho' + rho = F_rho,   rho theta'' + 2 rho' theta' + 2 xi rho theta'
//   = F_theta.
// During contact they are integrated in the variables
//   y = (delta, rho', theta - theta_0, v_t),  delta = rho - 1 (penetration), v_t = rho theta',
// in which
//   delta' = rho',  rho'' = v_t^2 / rho - rho - 2 xi rho' - N,  theta' = v_t / rho,
//   v_t'  = F_theta - 2 xi v_t - rho' v_t / rho,
//   N = kappa delta + 2 eta sqrt(kappa) rho'       (eq 3, scaled: F_rho = -N while N > 0),
//   sliding (eq 4):   F_theta = -mu N sign(s),  s = v_t - omega_bar (the contact point is on the
//                     disk's surface, conventions.hpp);
//   sticking (eq 5):  s = 0 held exactly (v_t = omega_bar, v_t' = 0), which needs the friction
//                     F_theta* = omega_bar (2 xi + rho' / rho), admissible while |F_theta*| <= mu
//                     N.
// Integrating the penetration delta rather than rho makes the relative tolerance act on the
// quantity the contact force is made of. N is used unclipped inside a contact phase: it stays
// positive there (its zero is the exit event), and the right-hand side stays smooth up to the
// event, which keeps the dense output accurate where the event is located.
//
// The phases live in separate files, each with the part of FullModel::Impl it owns:
//   flight.cpp    closed-form flights, re-entry after an exit outside the wall, touches;
//   contact.cpp   contact phases: onset, the accepted steps, peaks, samples, exact states;
//   stick.cpp     the slip/stick choice at zero slip and the rolling-precession decision;
//   events.cpp    the event functions of a contact phase, their location and their handling;
//   full_model.cpp  the public class, observation, run() and its limits.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "../free_flight_detail.hpp"
#include "dopri5.hpp"
#include "whirlbench/core/full_model.hpp"

namespace whirlbench::full_model_detail {

// The contact state Vec (dopri5.hpp): (delta, rho', theta - theta_0, v_t).
using Dense = DenseDopri5;

// ---- constants, each with its reason ----
constexpr double kEps = std::numeric_limits<double>::epsilon();
// Values within this many ulps of their terms' size are zero to rounding (event arming): an
// event function is a sum of at most four products, each rounded, of a state that carries the
// rounding of the steps before it; 64 ulps is well above that and far below any tolerance.
constexpr double kNoise = 64.0 * kEps;
// Longest contact step (scaled time): a bound on the gap between event checks in long, smooth
// contact phases (the step is otherwise limited by the contact frequency sqrt(kappa)).
constexpr double kMaxContactStep = 0.05;
// The first contact step, as a fraction of the contact's time scale 1 / sqrt(1 + kappa): well
// inside its period 2 pi / sqrt(kappa); the controller adapts it after the first step.
constexpr double kFirstStepFraction = 0.01;
// Samples per accepted step at which the event functions are checked (besides its ends).
constexpr int kSamplesPerStep = 4;
// TOMS 748 on a bracketed simple root converges to full precision in 10 to 20 evaluations; this
// bound never binds and only guards against an endless loop on a pathological function.
constexpr std::uintmax_t kRootIterations = 200;
// A peak (penetration, normal force) is located to 40 bits of its time: at the maximum the value
// is flat, so its error is quadratic in the time's, far below rounding. The iteration bound, as
// kRootIterations, never binds.
constexpr int kPeakTimeBits = 40;
constexpr std::uintmax_t kPeakIterations = 100;
// A sign change of a peak's derivative below this fraction of the quantity's rate scale
// sqrt(kappa) |q| is rounding on a plateau (steady contact), where the samples themselves are the
// maximum to that accuracy (the derivative's rounding is ~1e-16 of its terms; 1e-9 leaves room
// for the integration error of the state, rtol >= 1e-14, times the terms' size).
constexpr double kPlateauRate = 1.0e-9;
// A positive floor for the quantity's size in that test, so that its threshold stays > 0 where
// the quantity is zero; far below any penetration or force, it changes nothing else.
constexpr double kTinyPeakScale = 1.0e-300;
// The smallest first trial step (scaled time) when an observation integrates from the last
// accepted step: the controller grows it at once; it only keeps a zero step hint from stalling.
constexpr double kMinObservationStep = 1.0e-6;
// Events located at a phase's very start chain phases of zero length; a handful is normal (an
// onset exactly at s = 0 that slips at once: at most one per event kind), an endless chain would
// be a bug: more than this many in a row throw.
constexpr int kMaxZeroLengthPhases = 64;
// Re-entry scan of a flight outside the wall: the Kelvin-Voigt force H is smooth on the orbit's
// time scale (1) and the interval is short after a genuine exit (about 2 eta / sqrt(kappa)), so
// 16 samples plus 32 per unit of time resolve its sign changes; at most 1e4 samples (a scan of
// over 300 time units only happens on a circle outside the wall, where the first sample decides).
constexpr int kReentryBaseSamples = 16;
constexpr double kReentrySamplesPerTime = 32.0;
constexpr double kReentryMaxSamples = 1.0e4;
// The stick certificate's margins on the energy excess D: a factor 2, and ten times the change of
// D that an error of the state within the integration tolerance could make.
constexpr double kCertificateEnergyFactor = 2.0;
constexpr double kCertificateSlackFactor = 10.0;
// Bisections that bring the certificate's threshold excess to the last bit (from an upper bound
// within 2^64 of it: 64 halvings, plus room; the loop stops when the interval cannot shrink).
constexpr int kCertificateBisections = 200;
// At a limit, impacts go on (persistent_impacts) when at least kRecentContacts contacts began in
// the last quarter (kRecentWindow) of the run: a run that stopped impacting long ago has settled
// into something else.
constexpr double kRecentWindow = 0.25;
constexpr int kRecentContacts = 3;
// xi = 0 at a limit: the normal speed u- falling over the last kDecayingContacts contacts is the
// decay onto the grazing orbit (three successive decreases, not one that rounding could give).
constexpr std::size_t kDecayingContacts = 4;

enum class Event { none, exit, slip_zero, cone_plus, cone_minus };

// A step's sample times: its start, kSamplesPerStep - 1 points between, its end.
using SampleTimes = std::array<double, kSamplesPerStep + 1>;

struct Polar {
  double rho = 1.0, theta = 0.0, rho_dot = 0.0, v_t = 0.0;
};

inline Polar to_polar(const FreeFlightState& s) {
  Polar q;
  q.rho = std::hypot(s.x, s.y);
  q.theta = std::atan2(s.y, s.x);
  if (q.rho > 0.0) {
    q.rho_dot = (s.x * s.vx + s.y * s.vy) / q.rho;
    q.v_t = (s.x * s.vy - s.y * s.vx) / q.rho;
  }
  return q;
}

inline ModelState to_cartesian(const Polar& q) {
  const double c = std::cos(q.theta), s = std::sin(q.theta);
  return {q.rho * c, q.rho * s, q.rho_dot * c - q.v_t * s, q.rho_dot * s + q.v_t * c};
}

inline FreeFlightState to_flight(const ModelState& m) {
  return {m.x, m.y, m.vx, m.vy};
}
inline ModelState to_model(const FreeFlightState& f) {
  return {f.x, f.y, f.vx, f.vy};
}

// The right-hand side of a contact phase (no allocation, no indirection).
struct ContactRhs {
  double xi = 0.0, omega_bar = 1.0, kappa = 1.0, damping = 0.0, mu = 0.0;
  double sigma = 1.0;  // sign of the slip while sliding
  bool stick = false;
  std::int64_t* evaluations = nullptr;

  double normal(const Vec& y) const { return kappa * y[0] + damping * y[1]; }
  // The friction that keeps s = 0 (sticking): v_t' = F - 2 xi v_t - rho' v_t / rho = 0.
  double needed_friction(const Vec& y) const {
    return omega_bar * (2.0 * xi + y[1] / (1.0 + y[0]));
  }
  double friction(const Vec& y) const {
    return stick ? needed_friction(y) : -sigma * mu * normal(y);
  }
  double radial_acceleration(const Vec& y) const {
    const double rho = 1.0 + y[0];
    const double v = stick ? omega_bar : y[3];
    return v * v / rho - rho - 2.0 * xi * y[1] - normal(y);
  }
  void operator()(const Vec& y, Vec& d, double /*tau*/) const {
    ++*evaluations;
    const double rho = 1.0 + y[0];
    const double n = kappa * y[0] + damping * y[1];
    const double v = stick ? omega_bar : y[3];
    d[0] = y[1];
    d[1] = v * v / rho - rho - 2.0 * xi * y[1] - n;
    d[2] = v / rho;
    d[3] = stick ? 0.0 : -sigma * mu * n - 2.0 * xi * v - y[1] * v / rho;
  }
};

// An event function's value and the size of the terms it is made of (for the rounding test).
struct EventValue {
  double value = 0.0, scale = 0.0;
};

// The value of event e at contact state y under right-hand side r (the functions: events.cpp).
inline EventValue event_value(Event e, const Vec& y, const ContactRhs& r) {
  switch (e) {
    case Event::exit:
      return {r.kappa * y[0] + r.damping * y[1],
              std::abs(r.kappa * y[0]) + std::abs(r.damping * y[1])};
    case Event::slip_zero:
      return {r.sigma * (y[3] - r.omega_bar), std::abs(y[3]) + r.omega_bar};
    case Event::cone_plus:
    case Event::cone_minus: {
      const double mn = r.mu * r.normal(y), f = r.needed_friction(y);
      return {e == Event::cone_plus ? mn - f : mn + f, std::abs(mn) + std::abs(f)};
    }
    case Event::none:
      break;
  }
  return {};
}

// The run's constants of the stick certificate (stick.cpp): the static penetration of rolling,
// whether the certificate can hold at all, and an energy excess at which its margin is <= 0.
struct RollingCertificate {
  double rho_eq = 1.0;
  bool possible = false;
  double excess_limit = 0.0;
};
RollingCertificate rolling_certificate(const ContactRhs& r);
// Whether sticking is certain to last for ever: the friction margin guaranteed over the stick
// phase's energy sublevel set (> 0: certified), or a value <= 0 (stick.cpp).
double certain_rolling_margin(const ContactRhs& r, const RollingCertificate& c, const Vec& y,
                              double rtol, double atol);
// The same without the cheap lower bound that certain_rolling_margin tries first (the two agree
// in sign, and in value when > 0).
double full_rolling_margin(const ContactRhs& r, const RollingCertificate& c, const Vec& y,
                           double rtol, double atol);

}  // namespace whirlbench::full_model_detail

namespace whirlbench {

struct FullModel::Impl {
  using Vec = full_model_detail::Vec;
  using Event = full_model_detail::Event;
  using Polar = full_model_detail::Polar;
  using ContactRhs = full_model_detail::ContactRhs;
  using EventValue = full_model_detail::EventValue;
  static constexpr int kSamples = full_model_detail::kSamplesPerStep;
  using StepSamples = std::array<Vec, kSamples + 1>;  // states at a step's sample times
  using SampleTimes = full_model_detail::SampleTimes;

  // ---- fixed for the run ----
  ScaledParameters params;
  IntegratorOptions options;
  double tau_start = 0.0;

  // ---- the current phase (flight.cpp; contact.cpp, stick.cpp, events.cpp) ----
  full_model_detail::RollingCertificate certificate;

  ContactPhase phase = ContactPhase::flight;
  struct Flight {
    double t0 = 0.0;
    detail::FreeOscillator osc;
    double end = std::numeric_limits<double>::infinity();
    enum class End { none, onset, reentry, touch } end_kind = End::none;
  } flight;
  struct Contact {
    full_model_detail::Dense dense;
    ContactRhs rhs;
    double theta0 = 0.0;  // azimuth at the phase start (theta is integrated from it)
    double phase_t0 = std::numeric_limits<double>::quiet_NaN();
    double dt_hint = 0.0;  // step size to start a phase with (the last accepted one)
    std::array<bool, 3> armed{};
    int zero_length_phases = 0;
  } contact;
  // The part of the motion that ended where the current phase began, kept so that an observation
  // at an earlier time (an event can lie beyond the time asked for) is still exact.
  struct Segment {
    bool valid = false;
    bool contact = false;
    double t_begin = 0.0;
    // contact
    Vec y_begin{};
    ContactRhs rhs;
    double theta0 = 0.0;
    // flight
    detail::FreeOscillator osc;
  } previous;

  // ---- records ----
  std::vector<ContactEvent> contacts;
  std::vector<TrajectorySample> trajectory;
  double next_sample = 0.0;
  int touches = 0;
  std::int64_t rhs_count = 0;
  std::int64_t step_count = 0;

  // ---- the decision ----
  std::optional<Outcome> outcome;
  std::string reason;
  double decided_tau = 0.0;
  double rolling_since = std::numeric_limits<double>::quiet_NaN();

  // ---- the last observation ----
  struct Observation {
    double tau = 0.0;
    ModelState state;
    ContactPhase phase = ContactPhase::flight;
    double normal = 0.0, friction = 0.0, slip = 0.0;
  } obs;

  Impl(const ScaledParameters& p, const ModelState& s, const IntegratorOptions& o, double tau0);

  // full_model.cpp: observing, running, limits.
  double frontier() const;
  bool advance_one();
  void advance_to(double t);
  ModelResult run();
  void classify_limit(ModelResult& r, const std::string& limit, bool contact_limit) const;
  void observe(double t);
  void set_flight_observation(const FreeFlightState& s);
  void set_contact_observation(const Vec& y, const ContactRhs& r, double th0);
  void decide(Outcome out, std::string why, double t);
  // The right-hand sides count their evaluations into this model's counter (again after a copy,
  // whose right-hand sides would otherwise count into the original's).
  void bind_counters();
  void advance_sample_clock();

  // flight.cpp
  void start(double t, const ModelState& m);
  void begin_flight(double t, const FreeFlightState& s, bool outside_after_exit);
  std::optional<double> reentry_time() const;
  bool finish_flight();
  void record_flight_samples(double t_limit);

  // contact.cpp
  void begin_contact_record(double t, const Polar& q);
  void begin_contact(double t, const Polar& q);
  void start_contact_phase(double t, const Vec& y);
  void contact_step();
  std::pair<Event, double> earliest_event(const SampleTimes& ts, const StepSamples& ys);
  void cut_step_at_event(Event which, double t_event, const Vec& y0);
  void bookkeeping(double ta, double tb, const StepSamples& samples);
  void integrate_contact(const ContactRhs& r, Vec& y, double ta, double tb);
  Polar polar_of(const Vec& y, double th0, const ContactRhs& r) const;
  TrajectorySample sample_from(double t, const Vec& y, const ContactRhs& r, double th0) const;

  // stick.cpp
  void set_slip(double sigma);
  bool choose_at_zero_slip(Vec& y);
  void check_rolling(double t, const Vec& y);

  // events.cpp
  std::array<Event, 3> active_events(int& count) const;  // (inline, below)
  void handle_event(Event e, double t, Vec y);
  double unarmed_event_time(Event e, double ta, double tb, double fb, double scale) const;
  double locate(Event e, double a, double b, double fa, double fb) const;
};

// The event functions of the current contact phase (events.cpp), in the order of contact.armed.
inline std::array<FullModel::Impl::Event, 3> FullModel::Impl::active_events(int& count) const {
  if (contact.rhs.stick) {
    count = 3;
    return {Event::exit, Event::cone_plus, Event::cone_minus};
  }
  // Without friction the slip direction does not matter: no slip-zero event.
  count = params.mu > 0.0 ? 2 : 1;
  return {Event::exit, Event::slip_zero, Event::none};
}

}  // namespace whirlbench
