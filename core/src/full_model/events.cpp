// Events of a contact phase, each the zero of a function that is positive during the phase:
//   exit            kappa delta + 2 eta sqrt(kappa) rho'   (the force returns to zero)
//   slip -> stick   sign(s) s                              (then stick if |F*| <= mu N, else the
//                                                           slip continues reversed)
//   stick -> slip   mu N - F*  and  mu N + F*              (the needed friction leaves the cone)
// A function that starts a phase at zero (to rounding) is "unarmed" until it is seen positive;
// if it is seen negative instead, the event is its return to zero after a positive excursion
// between the samples (found from the maximum on the dense output), or, without one, where it was
// last seen at zero. Events are located on the dense output by TOMS 748.
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <utility>

#include "model.hpp"

namespace whirlbench {

namespace full_model_detail {

namespace {

// The maximum of f on [a, b] by Brent's method, returned as (t, f(t)). Brent's tolerance in
// Boost is relative to the abscissa (and at most half the digits): it runs on s in [0, 1] so
// that a late time tau does not coarsen it.
template <class F>
std::pair<double, double> maximum_on(F f, double a, double b) {
  const double w = b - a;
  const auto r = boost::math::tools::brent_find_minima([&](double s) { return -f(a + s * w); }, 0.0,
                                                       1.0, std::numeric_limits<double>::digits);
  return {a + r.first * w, -r.second};
}

}  // namespace

}  // namespace full_model_detail

using namespace full_model_detail;

// An unarmed function (zero to rounding at the samples so far) seen negative at tb: either it
// rose and came back within (ta, tb) -- e.g. the slip that starts from zero against a normal
// force growing fast enough to stop it again -- and the event is its return to zero, or it
// left zero downward at once and the event is at ta.
double FullModel::Impl::unarmed_event_time(Event e, double ta, double tb, double fb,
                                           double scale) const {
  auto value = [&](double t) {
    Vec y;
    contact.dense.calc_state(t, y);
    return event_value(e, y, contact.rhs).value;
  };
  const auto [t_peak, peak] = maximum_on(value, ta, tb);
  if (peak > kNoise * scale) return locate(e, t_peak, tb, peak, fb);
  return ta;
}

// The zero of event e in [a, b] (f(a) = fa > 0 >= fb = f(b)) on the dense output, to full
// precision.
double FullModel::Impl::locate(Event e, double a, double b, double fa, double fb) const {
  if (fb == 0.0) return b;
  auto f = [&](double t) {
    Vec y;
    contact.dense.calc_state(t, y);
    return event_value(e, y, contact.rhs).value;
  };
  std::uintmax_t it = kRootIterations;
  const auto r = boost::math::tools::toms748_solve(
      f, a, b, fa, fb,
      boost::math::tools::eps_tolerance<double>(std::numeric_limits<double>::digits), it);
  return 0.5 * (r.first + r.second);
}

// The event at t with the exact state y there: records it, and starts the next phase.
void FullModel::Impl::handle_event(Event e, double t, Vec y) {
  ContactEvent& c = contacts.back();
  const ContactRhs& rhs = contact.rhs;
  switch (e) {
    case Event::exit: {
      Polar q = polar_of(y, contact.theta0, rhs);
      c.tau_exit = t;
      c.u_plus = -q.rho_dot / params.omega_bar;
      c.v_plus = q.v_t / params.omega_bar;
      c.ended = true;
      // Without contact damping the force vanishes with the penetration: exactly on the wall.
      if (params.eta == 0.0) q.rho = 1.0;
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
      y[3] = params.omega_bar;
      set_slip(e == Event::cone_plus ? -1.0 : 1.0);
      ++c.stick_slip_transitions;
      break;
    case Event::none:
      return;
  }
  // theta restarts from the event's azimuth (keeps the relative tolerance on the increment).
  contact.theta0 += y[2];
  y[2] = 0.0;
  start_contact_phase(t, y);
}

}  // namespace whirlbench
