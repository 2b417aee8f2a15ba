// The exact event-driven integrator of the full model (paper eqs 1-5) at finite contact
// stiffness. Conventions: core/conventions.hpp; the model is stated in full_model.hpp.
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
// Events of a contact phase, each the zero of a function that is positive during the phase:
//   exit            kappa delta + 2 eta sqrt(kappa) rho'   (the force returns to zero)
//   slip -> stick   sign(s) s                              (then stick if |F*| <= mu N, else the
//                                                           slip continues reversed)
//   stick -> slip   mu N - F*  and  mu N + F*              (the needed friction leaves the cone)
// A function that starts a phase at zero (to rounding) is "unarmed" until it is seen positive;
// if it is seen negative instead, the event is its return to zero after a positive excursion
// between the samples (found from the maximum on the dense output), or, without one, where it was
// last seen at zero.
//
// Flights are solved in closed form (free_flight.cpp). A flight that begins outside the wall
// after an exit at zero force re-enters contact if the Kelvin-Voigt force turns compressive again
// while rho > 1; that force is known in closed form along the flight and is scanned until rho
// comes back to 1 (or turns outward, where it certainly is compressive).
#include "whirlbench/core/full_model.hpp"

#include <algorithm>
#include <array>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "free_flight_detail.hpp"
#include "whirlbench/core/conventions.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/flight_law.hpp"

namespace whirlbench {

std::string to_string(ContactPhase phase) {
  switch (phase) {
    case ContactPhase::flight:
      return "flight";
    case ContactPhase::slip:
      return "slip";
    case ContactPhase::stick:
      return "stick";
  }
  return "unknown";
}

void validate(const IntegratorOptions& o) {
  // Below ~1e-14 the tolerance asks for more than double precision can deliver.
  require_in_range("rtol", o.rtol, 1.0e-14, 1.0, true, false);
  require_positive("atol", o.atol);
  require_positive("tau_max", o.tau_max);
  if (o.max_contacts < 1) {
    throw InvalidParameter("max_contacts", static_cast<double>(o.max_contacts), "[1, inf)");
  }
  require_in_range("trajectory_interval", o.trajectory_interval, 0.0,
                   std::numeric_limits<double>::infinity(), true, false);
  require_in_range("rolling_hold", o.rolling_hold, 0.0, std::numeric_limits<double>::infinity(),
                   true, false);
  require_positive("rolling_speed_tol", o.rolling_speed_tol);
  require_positive("grazing_speed_tol", o.grazing_speed_tol);
}

namespace {

namespace odeint = boost::numeric::odeint;
using Vec = std::array<double, 4>;  // (delta, rho', theta - theta_0, v_t)
using Dopri = odeint::runge_kutta_dopri5<Vec>;
using Dense = decltype(odeint::make_dense_output(1.0, 1.0, 1.0, Dopri()));
using Controlled = decltype(odeint::make_controlled(1.0, 1.0, 1.0, Dopri()));

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Values within this many ulps of their terms' size are zero to rounding (event arming).
constexpr double kNoise = 64.0 * kEps;
// Longest contact step (scaled time): a bound on the gap between event checks in long, smooth
// contact phases (the step is otherwise limited by the contact frequency sqrt(kappa)).
constexpr double kMaxContactStep = 0.05;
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
// The smallest first trial step (scaled time) when an observation integrates from the last
// accepted step: the controller grows it at once; it only keeps a zero step hint from stalling.
constexpr double kMinObservationStep = 1.0e-6;

enum class Event { none, exit, slip_zero, cone_plus, cone_minus };

struct Polar {
  double rho = 1.0, theta = 0.0, rho_dot = 0.0, v_t = 0.0;
};

Polar to_polar(const FreeFlightState& s) {
  Polar q;
  q.rho = std::hypot(s.x, s.y);
  q.theta = std::atan2(s.y, s.x);
  if (q.rho > 0.0) {
    q.rho_dot = (s.x * s.vx + s.y * s.vy) / q.rho;
    q.v_t = (s.x * s.vy - s.y * s.vx) / q.rho;
  }
  return q;
}

ModelState to_cartesian(const Polar& q) {
  const double c = std::cos(q.theta), s = std::sin(q.theta);
  return {q.rho * c, q.rho * s, q.rho_dot * c - q.v_t * s, q.rho_dot * s + q.v_t * c};
}

FreeFlightState to_flight(const ModelState& m) {
  return {m.x, m.y, m.vx, m.vy};
}
ModelState to_model(const FreeFlightState& f) {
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

// Whether sticking is certain to last for ever (Lyapunov certificate of the stick phase).
// While sticking (eq 5, v_t = omega_bar = w) the radial motion is a damped one-degree oscillator
//   rho'' = w^2 / rho - rho - kappa (rho - 1) - c rho',   c = 2 xi + 2 eta sqrt(kappa),
// with energy E = rho'^2 / 2 + V(rho), V = rho^2 / 2 - w^2 ln rho + kappa (rho - 1)^2 / 2, and
// dE/dtau = -c rho'^2 <= 0: the set {E <= E(now)} is never left while the contact stays pressed
// and the needed friction F* = w (2 xi + rho' / rho) stays in the cone. V is convex
// (V'' = 1 + kappa + w^2 / rho^2 >= 1 + kappa), so on that set, with D = E - V(rho_eq),
//   |rho - rho_eq| <= sqrt(2 D / (1 + kappa)),   |rho'| <= sqrt(2 D),
// rho_eq the root > 1 of (1 + kappa) rho^2 - kappa rho - w^2 = 0 (the static penetration of
// rolling). If N = kappa (rho - 1) + 2 eta sqrt(kappa) rho' > 0 and mu N - |F*| > 0 hold over the
// whole box, no stick-to-slip or exit event can ever occur: the disk rolls for ever and converges
// to steady rolling precession (Section 4). Returns the friction margin guaranteed over the box
// (> 0: certified), or a value <= 0.
double certain_rolling_margin(const ContactRhs& r, double mu, const Vec& y, double rtol,
                              double atol) {
  const double w = r.omega_bar, k = r.kappa;
  const double rho = 1.0 + y[0];
  const double rho_eq = (k + std::sqrt(k * k + 4.0 * (1.0 + k) * w * w)) / (2.0 * (1.0 + k));
  if (rho_eq <= 1.0) return -1.0;
  // D = E - V(rho_eq), formed from differences so that no O(1) terms cancel.
  const double dr = rho - rho_eq;
  const double dV = dr * (rho + rho_eq) / 2.0 - w * w * std::log1p(dr / rho_eq) +
                    k * dr * (rho + rho_eq - 2.0) / 2.0;
  // Margins on D: a factor 2, and ten times the change of D that an error of the state within
  // the integration tolerance (rtol |y| + atol per component) could make.
  const double dV_drho = rho - w * w / rho + k * y[0];
  const double state_slack =
      std::abs(y[1]) * (rtol * std::abs(y[1]) + atol) + std::abs(dV_drho) * (rtol * rho + atol);
  const double D = 2.0 * std::max(0.0, y[1] * y[1] / 2.0 + dV) + 10.0 * state_slack;
  const double rho_span = std::sqrt(2.0 * D / (1.0 + k)), speed_span = std::sqrt(2.0 * D);
  const double rho_low = rho_eq - rho_span;
  if (rho_low <= 1.0) return -1.0;
  const double N_min = k * (rho_low - 1.0) - r.damping * speed_span;
  const double F_max = w * (2.0 * r.xi + speed_span / rho_low);
  if (N_min <= 0.0) return -1.0;
  return mu * N_min - F_max;
}

// An event function's value and the size of the terms it is made of (for the rounding test).
struct EventValue {
  double value = 0.0, scale = 0.0;
};

}  // namespace

struct FullModel::Impl {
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
  };

  ScaledParameters p;
  IntegratorOptions o;
  double tau_start = 0.0;
  std::int64_t rhs_count = 0;
  std::int64_t step_count = 0;

  ContactPhase phase = ContactPhase::flight;
  // flight
  double flight_t0 = 0.0;
  detail::FreeOscillator osc;
  double flight_end = std::numeric_limits<double>::infinity();
  enum class FlightEnd { none, onset, reentry, touch } flight_end_kind = FlightEnd::none;
  // contact
  Dense dense;
  Controlled controlled;
  ContactRhs rhs;
  double theta0 = 0.0;  // azimuth at the phase start (theta is integrated from it)
  double phase_t0 = std::numeric_limits<double>::quiet_NaN();
  double dt_hint = 0.0;  // step size to start a phase with (the last accepted one)
  std::array<bool, 3> armed{};
  int zero_length_phases = 0;
  Segment previous;

  std::vector<ContactEvent> contacts;
  std::vector<TrajectorySample> trajectory;
  double next_sample = 0.0;
  double rolling_since = std::numeric_limits<double>::quiet_NaN();
  int touches = 0;

  std::optional<Outcome> outcome;
  std::string reason;
  double decided_tau = 0.0;

  // The last observation.
  double obs_tau = 0.0;
  ModelState obs_state;
  ContactPhase obs_phase = ContactPhase::flight;
  double obs_normal = 0.0, obs_friction = 0.0, obs_slip = 0.0;

  Impl(const ScaledParameters& p_, const ModelState& s, const IntegratorOptions& o_, double tau0)
      : p(p_),
        o(o_),
        tau_start(tau0),
        dense(odeint::make_dense_output(o_.atol, o_.rtol, kMaxContactStep, Dopri())),
        controlled(odeint::make_controlled(o_.atol, o_.rtol, kMaxContactStep, Dopri())) {
    rhs.xi = p.xi;
    rhs.omega_bar = p.omega_bar;
    rhs.kappa = p.kappa;
    rhs.damping = 2.0 * p.eta * std::sqrt(p.kappa);
    rhs.mu = p.mu;
    bind_counters();
    // A first step well inside the contact's period 2 pi / sqrt(kappa); the controller adapts it.
    dt_hint = 0.01 / std::sqrt(1.0 + p.kappa);
    next_sample = tau0;
    start(tau0, s);
    observe(tau0);
  }

  // ---- helpers on the contact state ----
  double frontier() const {
    return phase == ContactPhase::flight ? flight_end : dense.current_time();
  }

  Polar polar_of(const Vec& y, double th0, const ContactRhs& r) const {
    return {1.0 + y[0], th0 + y[2], y[1], r.stick ? p.omega_bar : y[3]};
  }

  EventValue event_value(Event e, const Vec& y, const ContactRhs& r) const {
    switch (e) {
      case Event::exit:
        return {r.kappa * y[0] + r.damping * y[1],
                std::abs(r.kappa * y[0]) + std::abs(r.damping * y[1])};
      case Event::slip_zero:
        return {r.sigma * (y[3] - p.omega_bar), std::abs(y[3]) + p.omega_bar};
      case Event::cone_plus:
      case Event::cone_minus: {
        const double mn = p.mu * r.normal(y), f = r.needed_friction(y);
        return {e == Event::cone_plus ? mn - f : mn + f, std::abs(mn) + std::abs(f)};
      }
      case Event::none:
        break;
    }
    return {};
  }

  std::array<Event, 3> active_events(int& count) const {
    if (rhs.stick) {
      count = 3;
      return {Event::exit, Event::cone_plus, Event::cone_minus};
    }
    // Without friction the slip direction does not matter: no slip-zero event.
    count = p.mu > 0.0 ? 2 : 1;
    return {Event::exit, Event::slip_zero, Event::none};
  }

  // ---- starting phases ----
  // The phase a state begins in: contact if rho > 1 with a compressive force, or at the wall
  // moving outward; flight otherwise.
  void start(double t, const ModelState& m) {
    const Polar q = to_polar(to_flight(m));
    const double n = p.kappa * (q.rho - 1.0) + rhs.damping * q.rho_dot;
    const bool contact = (q.rho > 1.0 && n > 0.0) || (q.rho == 1.0 && q.rho_dot > 0.0);
    if (contact) {
      begin_contact_record(t, q);
      begin_contact(t, q);
    } else {
      begin_flight(t, to_flight(m), q.rho > 1.0);
    }
  }

  void begin_contact_record(double t, const Polar& q) {
    ContactEvent c;
    c.tau_onset = t;
    c.u_minus = q.rho_dot / p.omega_bar;
    c.v_minus = q.v_t / p.omega_bar;
    c.peak_penetration = std::max(0.0, q.rho - 1.0);
    c.peak_normal_force = std::max(0.0, p.kappa * (q.rho - 1.0) + rhs.damping * q.rho_dot);
    contacts.push_back(c);
    // xi = 0 (flights conserve u and v, eq 11): an orbit that cannot press on the wall. Two
    // certain signs: (a) eta > 0, omega_bar <= 1 and |v_t| <= 1 at an onset: friction only drives
    // v_t towards omega_bar, so |v_t| stays <= 1 and the centrifugal force v_t^2 / rho never
    // exceeds the bending force rho (eq 16), while each impact takes normal energy away;
    // (b) u- has decayed below grazing_speed_tol with |v_t| <= 1.
    if (!outcome && p.xi == 0.0 && std::abs(q.v_t) <= 1.0) {
      std::ostringstream os;
      if (p.eta > 0.0 && p.omega_bar <= 1.0) {
        os << "xi = 0, eta > 0, omega_bar <= 1 and |v-| omega_bar = " << std::abs(q.v_t)
           << " <= 1 at the onset at tau = " << t
           << ": no contact can hold and the impacts decay onto an orbit grazing the wall";
        decide(Outcome::grazing_orbit, os.str(), t);
      } else if (c.u_minus < o.grazing_speed_tol) {
        os << "xi = 0: impacts decayed to u- = " << c.u_minus << " < grazing_speed_tol with |v-| "
           << "omega_bar = " << std::abs(q.v_t) << " <= 1: the orbit grazes the wall";
        decide(Outcome::grazing_orbit, os.str(), t);
      }
    }
  }

  // Contact from a polar state (at onset delta = rho - 1 >= 0).
  void begin_contact(double t, const Polar& q) {
    Vec y{q.rho - 1.0, q.rho_dot, 0.0, q.v_t};
    theta0 = q.theta;
    const double s = q.v_t - p.omega_bar;
    if (s != 0.0 || p.mu == 0.0) {
      set_slip(s >= 0.0 ? 1.0 : -1.0);
    } else if (choose_at_zero_slip(y)) {
      contacts.back().tau_first_stick = t;
    }
    start_contact_phase(t, y);
  }

  void set_slip(double sigma) {
    phase = ContactPhase::slip;
    rhs.stick = false;
    rhs.sigma = sigma;
  }

  // At s = 0: stick if the needed friction is inside the cone, else slip against it.
  // Returns true when sticking.
  bool choose_at_zero_slip(Vec& y) {
    y[3] = p.omega_bar;
    ContactRhs probe = rhs;
    probe.stick = true;
    const double f = probe.needed_friction(y), mn = p.mu * probe.normal(y);
    if (std::abs(f) <= mn) {
      phase = ContactPhase::stick;
      rhs.stick = true;
      return true;
    }
    set_slip(f > 0.0 ? -1.0 : 1.0);
    return false;
  }

  void start_contact_phase(double t, const Vec& y) {
    dense.initialize(y, t, std::min(dt_hint, kMaxContactStep));
    // Events located at a phase's very start chain phases of zero length; a handful is normal
    // (an onset exactly at s = 0 that slips at once), an endless chain would be a bug.
    if (t == phase_t0 && ++zero_length_phases > 64) {
      std::ostringstream os;
      os << "full model: contact phases of zero length repeat at tau = " << t;
      throw std::logic_error(os.str());
    }
    if (t != phase_t0) zero_length_phases = 0;
    phase_t0 = t;
    int n = 0;
    const auto ev = active_events(n);
    armed.fill(false);
    for (int i = 0; i < n; ++i) {
      const EventValue v = event_value(ev[i], y, rhs);
      armed[i] = v.value > kNoise * v.scale;
    }
    rolling_since = std::numeric_limits<double>::quiet_NaN();
  }

  // A flight from state s at time t. After an exit at zero force the disk may be outside the
  // wall: then scan for re-entry first.
  void begin_flight(double t, const FreeFlightState& s, bool outside_after_exit) {
    phase = ContactPhase::flight;
    flight_t0 = t;
    osc = detail::FreeOscillator(p.xi, s);
    flight_end = std::numeric_limits<double>::infinity();
    flight_end_kind = FlightEnd::none;
    rolling_since = std::numeric_limits<double>::quiet_NaN();
    if (outside_after_exit && p.eta > 0.0) {
      const std::optional<double> tr = reentry_time();
      if (tr) {
        flight_end = t + *tr;
        flight_end_kind = FlightEnd::reentry;
        return;
      }
    }
    const double tc = detail::next_wall_crossing_time(osc);
    if (tc < 0.0) {
      std::ostringstream os;
      os << "in flight from tau = " << t
         << ": the closed-form flight has no later maximum of |z| at the wall (it never returns)";
      decide(Outcome::loss_of_contact, os.str(), t);
      return;
    }
    flight_end = t + tc;
    const Polar q = to_polar(osc.state(tc));
    flight_end_kind = q.rho_dot > 0.0 ? FlightEnd::onset : FlightEnd::touch;
  }

  // The Kelvin-Voigt force along a flight outside the wall, as H = kappa (rho - 1) + 2 eta
  // sqrt(kappa) rho' (compressive when H > 0): the first time it turns compressive while rho > 1.
  std::optional<double> reentry_time() const {
    double t_end = detail::first_time_back_at_wall_or_turning(osc);
    if (!(t_end > 0.0)) return std::nullopt;
    if (!std::isfinite(t_end)) t_end = kPi;  // xi = 0 circle outside: compressive at once
    auto H = [this](double tt) {
      const Polar q = to_polar(osc.state(tt));
      return EventValue{p.kappa * (q.rho - 1.0) + rhs.damping * q.rho_dot,
                        std::abs(p.kappa * (q.rho - 1.0)) + std::abs(rhs.damping * q.rho_dot)};
    };
    // H is smooth on the orbit's time scale (1) and the interval is short after a genuine exit
    // (about 2 eta / sqrt(kappa)): 16 samples plus 32 per unit of time resolve it.
    const int n = 16 + static_cast<int>(std::min(1.0e4, std::ceil(32.0 * t_end)));
    double t_prev = 0.0, h_prev = 0.0;  // H(0) = 0 at the exit, to rounding
    for (int i = 1; i <= n; ++i) {
      const double tt = t_end * i / n;
      const EventValue h = H(tt);
      if (h.value > kNoise * h.scale) {
        if (!(h_prev < 0.0)) return tt;  // tangent at the exit: re-enter at the first sample
        auto f = [&H](double x) { return H(x).value; };
        std::uintmax_t it = kRootIterations;
        const auto r = boost::math::tools::toms748_solve(
            f, t_prev, tt, h_prev, h.value,
            boost::math::tools::eps_tolerance<double>(std::numeric_limits<double>::digits), it);
        return f(r.first) >= 0.0 ? r.first : r.second;
      }
      t_prev = tt;
      h_prev = h.value;
    }
    return std::nullopt;
  }

  // The right-hand sides count their evaluations into this model's counter (again after a copy,
  // whose right-hand sides would otherwise count into the original's).
  void bind_counters() {
    rhs.evaluations = &rhs_count;
    previous.rhs.evaluations = &rhs_count;
  }

  void decide(Outcome out, std::string why, double t) {
    if (outcome) return;
    outcome = out;
    reason = std::move(why);
    decided_tau = t;
  }

  // ---- advancing ----
  // One unit of progress: a whole flight (to its end event) or one accepted contact step.
  // Returns false when no progress is possible (a flight that never returns).
  bool advance_one() {
    if (phase == ContactPhase::flight) return finish_flight();
    contact_step();
    return true;
  }

  bool finish_flight() {
    if (!std::isfinite(flight_end)) return false;
    record_flight_samples(flight_end);
    const double tc = flight_end - flight_t0;
    FreeFlightState s = osc.state(tc);
    Polar q = to_polar(s);
    previous.valid = true;
    previous.contact = false;
    previous.t_begin = flight_t0;
    previous.osc = osc;
    const double t = flight_end;
    switch (flight_end_kind) {
      case FlightEnd::onset:
        q.rho = 1.0;  // on the wall (the crossing is at |z| = 1 to an ulp)
        begin_contact_record(t, q);
        begin_contact(t, q);
        break;
      case FlightEnd::reentry:
        begin_contact_record(t, q);
        begin_contact(t, q);
        break;
      case FlightEnd::touch:
        ++touches;
        if (p.xi == 0.0) {
          decide(Outcome::grazing_orbit,
                 "xi = 0: the flight touches the wall with zero normal speed and repeats", t);
        }
        begin_flight(t, s, false);
        break;
      case FlightEnd::none:
        return false;
    }
    return true;
  }

  void record_flight_samples(double t_limit) {
    if (!(o.trajectory_interval > 0.0)) return;
    while (next_sample <= t_limit) {
      const FreeFlightState s = osc.state(next_sample - flight_t0);
      TrajectorySample ts;
      ts.tau = next_sample;
      ts.state = to_model(s);
      ts.phase = ContactPhase::flight;
      const Polar q = to_polar(s);
      ts.slip = q.v_t - p.omega_bar;
      trajectory.push_back(ts);
      advance_sample_clock();
    }
  }

  void advance_sample_clock() {
    const auto k = static_cast<double>(trajectory.size());
    next_sample = tau_start + k * o.trajectory_interval;
  }

  void contact_step() {
    const std::pair<double, double> span = dense.do_step(rhs);
    ++step_count;
    dt_hint = dense.current_time_step();
    const double t0 = span.first, t1 = span.second;
    std::array<double, kSamplesPerStep + 1> ts{};
    std::array<Vec, kSamplesPerStep + 1> ys{};
    for (int k = 0; k <= kSamplesPerStep; ++k) {
      ts[k] = k == kSamplesPerStep ? t1 : t0 + (t1 - t0) * k / kSamplesPerStep;
      if (k == 0) {
        ys[k] = dense.previous_state();
      } else if (k == kSamplesPerStep) {
        ys[k] = dense.current_state();
      } else {
        dense.calc_state(ts[k], ys[k]);
      }
    }
    // Find the earliest event.
    int n = 0;
    const auto ev = active_events(n);
    Event which = Event::none;
    double t_event = t1;
    for (int k = 1; k <= kSamplesPerStep && which == Event::none; ++k) {
      for (int i = 0; i < n; ++i) {
        const EventValue v = event_value(ev[i], ys[k], rhs);
        double te = -1.0;
        if (armed[i]) {
          if (v.value <= 0.0) {
            const EventValue a = event_value(ev[i], ys[k - 1], rhs);
            te = locate(ev[i], ts[k - 1], ts[k], a.value, v.value);
          }
        } else if (v.value > kNoise * v.scale) {
          armed[i] = true;
        } else if (v.value < -kNoise * v.scale) {
          te = unarmed_event_time(ev[i], ts[k - 1], ts[k], v.value, v.scale);
        }
        if (te >= 0.0 && (which == Event::none || te < t_event)) {
          which = ev[i];
          t_event = te;
        }
      }
    }
    if (which == Event::none) {
      bookkeeping(t0, t1, ys);
      check_rolling(t1, ys[kSamplesPerStep]);
      return;
    }
    // The state at the event, by controlled steps from the last accepted one.
    Vec y = ys[0];
    if (t_event > t0) {
      controlled.reset();
      odeint::integrate_adaptive(controlled, rhs, y, t0, t_event,
                                 std::min(t_event - t0, dense.current_time_step()));
    }
    std::array<Vec, kSamplesPerStep + 1> upto{};
    for (int k = 0; k < kSamplesPerStep; ++k) {
      if (k == 0) {
        upto[k] = ys[0];
      } else {
        dense.calc_state(t0 + (t_event - t0) * k / kSamplesPerStep, upto[k]);
      }
    }
    upto[kSamplesPerStep] = y;
    bookkeeping(t0, t_event, upto);
    previous.valid = true;
    previous.contact = true;
    previous.t_begin = t0;
    previous.y_begin = ys[0];
    previous.rhs = rhs;
    previous.theta0 = theta0;
    handle_event(which, t_event, y);
  }

  // The maximum of f on [a, b] by Brent's method, returned as (t, f(t)). Brent's tolerance in
  // Boost is relative to the abscissa (and at most half the digits): it runs on s in [0, 1] so
  // that a late time tau does not coarsen it.
  template <class F>
  static std::pair<double, double> maximum_on(F f, double a, double b) {
    const double w = b - a;
    const auto r = boost::math::tools::brent_find_minima(
        [&](double s) { return -f(a + s * w); }, 0.0, 1.0, std::numeric_limits<double>::digits);
    return {a + r.first * w, -r.second};
  }

  // An unarmed function (zero to rounding at the samples so far) seen negative at tb: either it
  // rose and came back within (ta, tb) -- e.g. the slip that starts from zero against a normal
  // force growing fast enough to stop it again -- and the event is its return to zero, or it
  // left zero downward at once and the event is at ta.
  double unarmed_event_time(Event e, double ta, double tb, double fb, double scale) const {
    auto value = [&](double t) {
      Vec y;
      dense.calc_state(t, y);
      return event_value(e, y, rhs).value;
    };
    const auto [t_peak, peak] = maximum_on(value, ta, tb);
    if (peak > kNoise * scale) return locate(e, t_peak, tb, peak, fb);
    return ta;
  }

  double locate(Event e, double a, double b, double fa, double fb) const {
    if (fb == 0.0) return b;
    auto f = [&](double t) {
      Vec y;
      dense.calc_state(t, y);
      return event_value(e, y, rhs).value;
    };
    std::uintmax_t it = kRootIterations;
    const auto r = boost::math::tools::toms748_solve(
        f, a, b, fa, fb,
        boost::math::tools::eps_tolerance<double>(std::numeric_limits<double>::digits), it);
    return 0.5 * (r.first + r.second);
  }

  void handle_event(Event e, double t, Vec y) {
    ContactEvent& c = contacts.back();
    switch (e) {
      case Event::exit: {
        Polar q = polar_of(y, theta0, rhs);
        c.tau_exit = t;
        c.u_plus = -q.rho_dot / p.omega_bar;
        c.v_plus = q.v_t / p.omega_bar;
        c.ended = true;
        // Without contact damping the force vanishes with the penetration: exactly on the wall.
        if (p.eta == 0.0) q.rho = 1.0;
        begin_flight(t, to_flight(to_cartesian(q)), q.rho > 1.0);
        return;
      }
      case Event::slip_zero: {
        if (choose_at_zero_slip(y)) {
          ++c.stick_slip_transitions;
          if (std::isnan(c.tau_first_stick)) c.tau_first_stick = t;
        }
        // (otherwise the slip continues with reversed sign; choose_at_zero_slip set it)
        break;
      }
      case Event::cone_plus:
      case Event::cone_minus:
        y[3] = p.omega_bar;
        set_slip(e == Event::cone_plus ? -1.0 : 1.0);
        ++c.stick_slip_transitions;
        break;
      case Event::none:
        return;
    }
    // theta restarts from the event's azimuth (keeps the relative tolerance on the increment).
    theta0 += y[2];
    y[2] = 0.0;
    start_contact_phase(t, y);
  }

  // Peaks, sticking time and trajectory samples over [ta, tb] of the current step (dense output
  // valid there). samples: the states at ta + (tb - ta) k / kSamplesPerStep, k = 0..kSamplesPerStep
  // (the last one accurate: the step's end or the event state).
  void bookkeeping(double ta, double tb, const std::array<Vec, kSamplesPerStep + 1>& samples) {
    ContactEvent& c = contacts.back();
    if (rhs.stick) c.time_sticking += tb - ta;
    // Maxima of the penetration delta and of N: the largest sample, and the value at every zero
    // of the derivative (delta' = rho', N' = kappa rho' + 2 eta sqrt(kappa) rho'') that falls from
    // + to - between samples, located by TOMS 748 on the dense output. A sign change of a
    // derivative below 1e-9 of the quantity's rate scale sqrt(kappa) |q| is rounding on a plateau
    // (steady contact), where the samples themselves are the maximum to that accuracy.
    const double rate = 1.0e-9 * std::sqrt(p.kappa);
    auto radial_acceleration = [this](const Vec& y) {
      const double rho = 1.0 + y[0];
      const double v = rhs.stick ? p.omega_bar : y[3];
      return v * v / rho - rho - 2.0 * p.xi * y[1] - rhs.normal(y);
    };
    auto d_pen = [](const Vec& y) { return y[1]; };
    auto d_normal = [&](const Vec& y) {
      return rhs.kappa * y[1] + rhs.damping * radial_acceleration(y);
    };
    std::array<double, kSamplesPerStep + 1> ts{};
    for (int k = 0; k <= kSamplesPerStep; ++k) {
      ts[k] = k == kSamplesPerStep ? tb : ta + (tb - ta) * k / kSamplesPerStep;
      c.peak_penetration = std::max(c.peak_penetration, samples[k][0]);
      c.peak_normal_force = std::max(c.peak_normal_force, rhs.normal(samples[k]));
    }
    auto peaks = [&](auto derivative, auto value, double& peak) {
      for (int k = 1; k <= kSamplesPerStep; ++k) {
        const double da = derivative(samples[k - 1]), db = derivative(samples[k]);
        const double g = rate * std::max(std::abs(value(samples[k - 1])), 1.0e-300);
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
        d_normal, [this](const Vec& y) { return rhs.normal(y); }, c.peak_normal_force);
    if (o.trajectory_interval > 0.0) {
      while (next_sample <= tb) {
        Vec y = samples[kSamplesPerStep];
        if (next_sample < tb) dense.calc_state(next_sample, y);
        trajectory.push_back(sample_from(next_sample, y, rhs, theta0));
        advance_sample_clock();
      }
    }
  }

  TrajectorySample sample_from(double t, const Vec& y, const ContactRhs& r, double th0) const {
    TrajectorySample s;
    s.tau = t;
    const Polar q = polar_of(y, th0, r);
    s.state = to_cartesian(q);
    s.phase = r.stick ? ContactPhase::stick : ContactPhase::slip;
    s.normal_force = std::max(0.0, r.normal(y));
    s.friction_force = r.friction(y);
    s.slip = r.stick ? 0.0 : q.v_t - p.omega_bar;
    return s;
  }

  void check_rolling(double t, const Vec& y) {
    if (rhs.stick && !outcome) {
      const double margin = certain_rolling_margin(rhs, p.mu, y, o.rtol, o.atol);
      if (margin > 0.0) {
        std::ostringstream os;
        os << "sticking at tau = " << t
           << ", certain for ever: over the stick phase's energy sublevel set the friction "
              "margin mu N - |F*| stays above "
           << margin;
        decide(Outcome::rolling_precession, os.str(), t);
        return;
      }
    }
    const bool settled = rhs.stick && std::abs(y[1]) < o.rolling_speed_tol &&
                         p.mu * rhs.normal(y) - std::abs(rhs.needed_friction(y)) > 0.0;
    if (!settled) {
      rolling_since = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    if (std::isnan(rolling_since)) rolling_since = t;
    if (t - rolling_since >= o.rolling_hold && !outcome) {
      std::ostringstream os;
      os << "sticking since tau = " << rolling_since << " with friction margin mu N - |F*| = "
         << p.mu * rhs.normal(y) - std::abs(rhs.needed_friction(y))
         << " > 0 and |rho'| < rolling_speed_tol, held for rolling_hold";
      decide(Outcome::rolling_precession, os.str(), t);
    }
  }

  // ---- observing ----
  void observe(double t) {
    obs_tau = t;
    if (phase == ContactPhase::flight && t >= flight_t0) {
      record_flight_samples(t);
      set_flight_observation(osc.state(t - flight_t0));
      return;
    }
    if (phase != ContactPhase::flight && t >= phase_t0) {
      Vec y;
      if (t == dense.current_time()) {
        y = dense.current_state();
      } else {
        y = dense.previous_state();
        integrate_contact(rhs, y, dense.previous_time(), t);
      }
      set_contact_observation(y, rhs, theta0);
      return;
    }
    // Before the current phase began: in the segment that ended there.
    if (!previous.valid) throw std::logic_error("full model: observation before the start");
    if (!previous.contact) {
      set_flight_observation(previous.osc.state(t - previous.t_begin));
      return;
    }
    Vec y = previous.y_begin;
    integrate_contact(previous.rhs, y, previous.t_begin, t);
    set_contact_observation(y, previous.rhs, previous.theta0);
  }

  void integrate_contact(const ContactRhs& r, Vec& y, double ta, double tb) {
    if (!(tb > ta)) return;
    controlled.reset();
    ContactRhs counted = r;
    counted.evaluations = &rhs_count;
    odeint::integrate_adaptive(
        controlled, counted, y, ta, tb,
        std::min(tb - ta, std::max(dense.current_time_step(), kMinObservationStep)));
  }

  void set_flight_observation(const FreeFlightState& s) {
    obs_state = to_model(s);
    obs_phase = ContactPhase::flight;
    obs_normal = 0.0;
    obs_friction = 0.0;
    obs_slip = to_polar(s).v_t - p.omega_bar;
  }

  void set_contact_observation(const Vec& y, const ContactRhs& r, double th0) {
    const TrajectorySample s = sample_from(obs_tau, y, r, th0);
    obs_state = s.state;
    obs_phase = s.phase;
    obs_normal = s.normal_force;
    obs_friction = s.friction_force;
    obs_slip = s.slip;
  }

  void advance_to(double t) {
    while (frontier() < t) {
      if (!advance_one()) break;
    }
    observe(t);
  }

  ModelResult run() {
    std::optional<std::string> limit;
    bool contact_limit = false;
    while (!outcome) {
      if (frontier() >= o.tau_max) {
        limit = "time limit tau_max reached";
        break;
      }
      if (static_cast<int>(contacts.size()) >= o.max_contacts && (phase == ContactPhase::flight)) {
        limit = "contact limit max_contacts reached";
        contact_limit = true;
        break;
      }
      if (!advance_one()) {
        limit = "no further progress possible";  // not reached: a flight that never returns is
        break;                                   // decided as loss of contact when it begins
      }
    }
    ModelResult r;
    if (outcome) {
      r.outcome = *outcome;
      r.reason = reason;
      r.tau_end = decided_tau;
      observe(decided_tau);
    } else {
      // The contact limit is checked in flight, right after the last contact's exit.
      const double t_end = contact_limit ? flight_t0 : std::min(o.tau_max, frontier());
      observe(t_end);
      r.tau_end = t_end;
      classify_limit(r, *limit, contact_limit);
    }
    r.final_state = obs_state;
    r.final_phase = obs_phase;
    r.contacts = contacts;
    for (const TrajectorySample& s : trajectory) {
      if (s.tau <= r.tau_end) r.trajectory.push_back(s);
    }
    r.rhs_evaluations = rhs_count;
    r.steps = step_count;
    r.touches = touches;
    return r;
  }

  // Which limit outcome: impacts still going on (persistent_impacts) or not (undecided).
  void classify_limit(ModelResult& r, const std::string& limit, bool contact_limit) const {
    const double t_end = r.tau_end;
    const double window_begin = tau_start + 0.75 * (t_end - tau_start);
    int recent = 0;
    for (const ContactEvent& c : contacts) {
      if (c.tau_onset >= window_begin) ++recent;
    }
    std::ostringstream os;
    os << limit << " at tau = " << t_end << " after " << contacts.size() << " contacts; ";
    // xi = 0 with contact damping: impacts whose normal speed keeps falling while |v_t| <= 1
    // (no contact can hold, eq 16) converge onto the grazing orbit. At finite stiffness they do
    // so slowly (u- falls algebraically once the impacts are too weak to be short compared with
    // the net inward force), so the limit may come first.
    bool decaying = p.xi == 0.0 && p.eta > 0.0 && contacts.size() >= 4;
    for (std::size_t i = contacts.size() >= 4 ? contacts.size() - 3 : 0;
         decaying && i < contacts.size(); ++i) {
      decaying = contacts[i].u_minus < contacts[i - 1].u_minus &&
                 std::abs(contacts[i].v_minus) * p.omega_bar <= 1.0;
    }
    if (decaying) {
      r.outcome = Outcome::grazing_orbit;
      os << "xi = 0: the impacts' normal speed keeps falling (last u- = " << contacts.back().u_minus
         << ") with |v-| omega_bar <= 1: converging onto an orbit grazing the wall";
    } else if (contact_limit || recent >= 3) {
      r.outcome = Outcome::persistent_impacts;
      os << recent << " contacts began in the last quarter of the run: impacts go on";
    } else {
      r.outcome = Outcome::undecided;
      os << "only " << recent << " contacts began in the last quarter of the run; now in "
         << to_string(phase) << ": neither rolling nor loss of contact was decided";
    }
    r.reason = os.str();
  }
};

FullModel::FullModel(const ScaledParameters& p, const ModelState& initial,
                     const IntegratorOptions& options, double tau0) {
  validate(p);
  validate(options);
  require_finite("x", initial.x);
  require_finite("y", initial.y);
  require_finite("vx", initial.vx);
  require_finite("vy", initial.vy);
  require_finite("tau0", tau0);
  impl_ = std::make_unique<Impl>(p, initial, options, tau0);
}

FullModel::FullModel(const FullModel& other) : impl_(std::make_unique<Impl>(*other.impl_)) {
  impl_->bind_counters();
}
FullModel& FullModel::operator=(const FullModel& other) {
  if (this != &other) {
    impl_ = std::make_unique<Impl>(*other.impl_);
    impl_->bind_counters();
  }
  return *this;
}
FullModel::FullModel(FullModel&&) noexcept = default;
FullModel& FullModel::operator=(FullModel&&) noexcept = default;
FullModel::~FullModel() = default;

void FullModel::advance_to(double tau) {
  require_finite("tau", tau);
  if (tau < impl_->obs_tau) {
    throw InvalidParameter("tau", tau,
                           "[" + std::to_string(impl_->obs_tau) +
                               ", inf) (time "
                               "only moves forward)");
  }
  impl_->advance_to(tau);
}

ModelResult FullModel::run() {
  return impl_->run();
}
double FullModel::tau() const {
  return impl_->obs_tau;
}
const ModelState& FullModel::state() const {
  return impl_->obs_state;
}
ContactPhase FullModel::phase() const {
  return impl_->obs_phase;
}
double FullModel::normal_force() const {
  return impl_->obs_normal;
}
double FullModel::friction_force() const {
  return impl_->obs_friction;
}
double FullModel::slip() const {
  return impl_->obs_slip;
}
const std::vector<ContactEvent>& FullModel::contacts() const {
  return impl_->contacts;
}
std::int64_t FullModel::rhs_evaluations() const {
  return impl_->rhs_count;
}
std::int64_t FullModel::steps() const {
  return impl_->step_count;
}

ModelState state_before_impact(const ScaledParameters& p, double u0, double v0) {
  validate(p);
  require_in_range("u0", u0, 0.0, std::numeric_limits<double>::infinity(), true, false);
  require_finite("v0", v0);
  return {1.0, 0.0, u0 * p.omega_bar, v0 * p.omega_bar};
}

ModelState state_in_contact(const ScaledParameters& p, double Omega_bar_0) {
  validate(p);
  require_finite("Omega_bar_0", Omega_bar_0);
  if (!(std::abs(Omega_bar_0) > 1.0)) {
    throw InvalidParameter("Omega_bar_0", Omega_bar_0,
                           "|Omega_bar_0| > 1 (eq 16: contact needs the centrifugal force to "
                           "exceed the bending restoring force)");
  }
  // (1 + kappa) rho^2 - kappa rho - v^2 = 0, written for the penetration delta = rho - 1:
  // (1 + kappa) delta^2 + (2 + kappa) delta - (v^2 - 1) = 0, whose positive root, in the form
  // free of cancellation, is 2 c / (b + sqrt(b^2 + 4 a c)).
  const double a = 1.0 + p.kappa, b = 2.0 + p.kappa;
  const double c = (Omega_bar_0 - 1.0) * (Omega_bar_0 + 1.0);
  const double delta = 2.0 * c / (b + std::sqrt(b * b + 4.0 * a * c));
  return {1.0 + delta, 0.0, 0.0, Omega_bar_0};
}

ModelResult simulate(const ScaledParameters& p, const ModelState& initial,
                     const IntegratorOptions& options) {
  FullModel model(p, initial, options);
  return model.run();
}

}  // namespace whirlbench
