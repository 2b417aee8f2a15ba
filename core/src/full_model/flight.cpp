// Flights of the full model: solved in closed form (free_flight.cpp). A flight that begins outside
// the wall after an exit at zero force re-enters contact if the Kelvin-Voigt force turns
// compressive again while rho > 1; that force is known in closed form along the flight and is
// scanned until rho comes back to 1 (or turns outward, where it certainly is compressive). A
// flight that ends on the wall with zero radial speed is a touch (no contact).
#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <sstream>

#include "model.hpp"
#include "whirlbench/core/conventions.hpp"

namespace whirlbench {

using namespace full_model_detail;

// The phase a state begins in: contact if rho > 1 with a compressive force, or at the wall
// moving outward; flight otherwise.
void FullModel::Impl::start(double t, const ModelState& m) {
  const Polar q = to_polar(to_flight(m));
  const double n = params.kappa * (q.rho - 1.0) + contact.rhs.damping * q.rho_dot;
  const bool in_contact = (q.rho > 1.0 && n > 0.0) || (q.rho == 1.0 && q.rho_dot > 0.0);
  if (in_contact) {
    begin_contact_record(t, q);
    begin_contact(t, q);
  } else {
    begin_flight(t, to_flight(m), q.rho > 1.0);
  }
}

// A flight from state s at time t. After an exit at zero force the disk may be outside the
// wall: then scan for re-entry first.
void FullModel::Impl::begin_flight(double t, const FreeFlightState& s, bool outside_after_exit) {
  phase = ContactPhase::flight;
  flight.t0 = t;
  flight.osc = detail::FreeOscillator(params.xi, s);
  flight.end = std::numeric_limits<double>::infinity();
  flight.end_kind = Flight::End::none;
  rolling_since = std::numeric_limits<double>::quiet_NaN();
  if (outside_after_exit && params.eta > 0.0) {
    const std::optional<double> tr = reentry_time();
    if (tr) {
      flight.end = t + *tr;
      flight.end_kind = Flight::End::reentry;
      return;
    }
  }
  const double tc = detail::next_wall_crossing_time(flight.osc);
  if (tc < 0.0) {
    std::ostringstream os;
    os << "in flight from tau = " << t
       << ": the closed-form flight has no later maximum of |z| at the wall (it never returns)";
    decide(Outcome::loss_of_contact, os.str(), t);
    return;
  }
  flight.end = t + tc;
  const Polar q = to_polar(flight.osc.state(tc));
  flight.end_kind = q.rho_dot > 0.0 ? Flight::End::onset : Flight::End::touch;
}

// The Kelvin-Voigt force along a flight outside the wall, as H = kappa (rho - 1) + 2 eta
// sqrt(kappa) rho' (compressive when H > 0): the first time it turns compressive while rho > 1.
std::optional<double> FullModel::Impl::reentry_time() const {
  double t_end = detail::first_time_back_at_wall_or_turning(flight.osc);
  if (!(t_end > 0.0)) return std::nullopt;
  if (!std::isfinite(t_end)) t_end = kPi;  // xi = 0 circle outside: compressive at once
  auto H = [this](double tt) {
    const Polar q = to_polar(flight.osc.state(tt));
    return EventValue{
        params.kappa * (q.rho - 1.0) + contact.rhs.damping * q.rho_dot,
        std::abs(params.kappa * (q.rho - 1.0)) + std::abs(contact.rhs.damping * q.rho_dot)};
  };
  const int n =
      kReentryBaseSamples +
      static_cast<int>(std::min(kReentryMaxSamples, std::ceil(kReentrySamplesPerTime * t_end)));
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

// The whole flight, to its end event. Returns false for a flight that never returns.
bool FullModel::Impl::finish_flight() {
  if (!std::isfinite(flight.end)) return false;
  record_flight_samples(flight.end);
  const double tc = flight.end - flight.t0;
  FreeFlightState s = flight.osc.state(tc);
  Polar q = to_polar(s);
  previous.valid = true;
  previous.contact = false;
  previous.t_begin = flight.t0;
  previous.osc = flight.osc;
  const double t = flight.end;
  switch (flight.end_kind) {
    case Flight::End::onset:
      q.rho = 1.0;  // on the wall (the crossing is at |z| = 1 to an ulp)
      begin_contact_record(t, q);
      begin_contact(t, q);
      break;
    case Flight::End::reentry:
      begin_contact_record(t, q);
      begin_contact(t, q);
      break;
    case Flight::End::touch:
      ++touches;
      if (params.xi == 0.0) {
        decide(Outcome::grazing_orbit,
               "xi = 0: the flight touches the wall with zero normal speed and repeats", t);
      }
      begin_flight(t, s, false);
      break;
    case Flight::End::none:
      return false;
  }
  return true;
}

void FullModel::Impl::record_flight_samples(double t_limit) {
  if (!(options.trajectory_interval > 0.0)) return;
  while (next_sample <= t_limit) {
    const FreeFlightState s = flight.osc.state(next_sample - flight.t0);
    TrajectorySample ts;
    ts.tau = next_sample;
    ts.state = to_model(s);
    ts.phase = ContactPhase::flight;
    const Polar q = to_polar(s);
    ts.slip = q.v_t - params.omega_bar;
    trajectory.push_back(ts);
    advance_sample_clock();
  }
}

}  // namespace whirlbench
