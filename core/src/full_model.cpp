// The exact event-driven integrator of the full model (paper eqs 1-5) at finite contact
// stiffness: the public class, observation, run() and its limit outcomes. Conventions:
// core/conventions.hpp; the model is stated in full_model.hpp, the contact-phase equations in
// full_model/model.hpp, the phases in full_model/flight.cpp, contact.cpp, stick.cpp and
// events.cpp.
#include "whirlbench/core/full_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "full_model/model.hpp"
#include "whirlbench/core/errors.hpp"

namespace whirlbench {

using namespace full_model_detail;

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

FullModel::Impl::Impl(const ScaledParameters& p, const ModelState& s, const IntegratorOptions& o,
                      double tau0)
    : params(p), options(o), tau_start(tau0) {
  contact.dense = Dense(DopriTolerance{o.atol, o.rtol, kMaxContactStep});
  ContactRhs& rhs = contact.rhs;
  rhs.xi = params.xi;
  rhs.omega_bar = params.omega_bar;
  rhs.kappa = params.kappa;
  rhs.damping = 2.0 * params.eta * std::sqrt(params.kappa);
  rhs.mu = params.mu;
  certificate = rolling_certificate(rhs);
  bind_counters();
  contact.dt_hint = kFirstStepFraction / std::sqrt(1.0 + params.kappa);
  next_sample = tau0;
  start(tau0, s);
  observe(tau0);
}

double FullModel::Impl::frontier() const {
  return phase == ContactPhase::flight ? flight.end : contact.dense.current_time();
}

void FullModel::Impl::bind_counters() {
  contact.rhs.evaluations = &rhs_count;
  previous.rhs.evaluations = &rhs_count;
}

void FullModel::Impl::decide(Outcome out, std::string why, double t) {
  if (outcome) return;
  outcome = out;
  reason = std::move(why);
  decided_tau = t;
}

void FullModel::Impl::advance_sample_clock() {
  const auto k = static_cast<double>(trajectory.size());
  next_sample = tau_start + k * options.trajectory_interval;
}

// One unit of progress: a whole flight (to its end event) or one accepted contact step.
// Returns false when no progress is possible (a flight that never returns).
bool FullModel::Impl::advance_one() {
  if (phase == ContactPhase::flight) return finish_flight();
  contact_step();
  return true;
}

void FullModel::Impl::advance_to(double t) {
  while (frontier() < t) {
    if (!advance_one()) break;
  }
  observe(t);
}

// ---- observing ----
void FullModel::Impl::observe(double t) {
  obs.tau = t;
  if (phase == ContactPhase::flight && t >= flight.t0) {
    record_flight_samples(t);
    set_flight_observation(flight.osc.state(t - flight.t0));
    return;
  }
  if (phase != ContactPhase::flight && t >= contact.phase_t0) {
    const Dense& dense = contact.dense;
    Vec y;
    if (t == dense.current_time()) {
      y = dense.current_state();
    } else {
      y = dense.previous_state();
      integrate_contact(contact.rhs, y, dense.previous_time(), t);
    }
    set_contact_observation(y, contact.rhs, contact.theta0);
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

void FullModel::Impl::set_flight_observation(const FreeFlightState& s) {
  obs.state = to_model(s);
  obs.phase = ContactPhase::flight;
  obs.normal = 0.0;
  obs.friction = 0.0;
  obs.slip = to_polar(s).v_t - params.omega_bar;
}

void FullModel::Impl::set_contact_observation(const Vec& y, const ContactRhs& r, double th0) {
  const TrajectorySample s = sample_from(obs.tau, y, r, th0);
  obs.state = s.state;
  obs.phase = s.phase;
  obs.normal = s.normal_force;
  obs.friction = s.friction_force;
  obs.slip = s.slip;
}

// ---- running ----
ModelResult FullModel::Impl::run() {
  std::optional<std::string> limit;
  bool contact_limit = false;
  while (!outcome) {
    if (frontier() >= options.tau_max) {
      limit = "time limit tau_max reached";
      break;
    }
    if (static_cast<int>(contacts.size()) >= options.max_contacts &&
        (phase == ContactPhase::flight)) {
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
    const double t_end = contact_limit ? flight.t0 : std::min(options.tau_max, frontier());
    observe(t_end);
    r.tau_end = t_end;
    classify_limit(r, *limit, contact_limit);
  }
  r.final_state = obs.state;
  r.final_phase = obs.phase;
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
void FullModel::Impl::classify_limit(ModelResult& r, const std::string& limit,
                                     bool contact_limit) const {
  const double t_end = r.tau_end;
  const double window_begin = tau_start + (1.0 - kRecentWindow) * (t_end - tau_start);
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
  const std::size_t last = kDecayingContacts - 1;  // the decreases checked
  bool decaying = params.xi == 0.0 && params.eta > 0.0 && contacts.size() >= kDecayingContacts;
  for (std::size_t i = contacts.size() >= kDecayingContacts ? contacts.size() - last : 0;
       decaying && i < contacts.size(); ++i) {
    decaying = contacts[i].u_minus < contacts[i - 1].u_minus &&
               std::abs(contacts[i].v_minus) * params.omega_bar <= 1.0;
  }
  if (decaying) {
    r.outcome = Outcome::grazing_orbit;
    os << "xi = 0: the impacts' normal speed keeps falling (last u- = " << contacts.back().u_minus
       << ") with |v-| omega_bar <= 1: converging onto an orbit grazing the wall";
  } else if (contact_limit || recent >= kRecentContacts) {
    r.outcome = Outcome::persistent_impacts;
    os << recent << " contacts began in the last quarter of the run: impacts go on";
  } else {
    r.outcome = Outcome::undecided;
    os << "only " << recent << " contacts began in the last quarter of the run; now in "
       << to_string(phase) << ": neither rolling nor loss of contact was decided";
  }
  r.reason = os.str();
}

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
  if (tau < impl_->obs.tau) {
    throw InvalidParameter("tau", tau,
                           "[" + std::to_string(impl_->obs.tau) +
                               ", inf) (time "
                               "only moves forward)");
  }
  impl_->advance_to(tau);
}

ModelResult FullModel::run() {
  return impl_->run();
}
double FullModel::tau() const {
  return impl_->obs.tau;
}
const ModelState& FullModel::state() const {
  return impl_->obs.state;
}
ContactPhase FullModel::phase() const {
  return impl_->obs.phase;
}
double FullModel::normal_force() const {
  return impl_->obs.normal;
}
double FullModel::friction_force() const {
  return impl_->obs.friction;
}
double FullModel::slip() const {
  return impl_->obs.slip;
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
