// Independent numerical checks for the closed forms: Boost.Odeint's dense-output Dormand-Prince
// 5(4) with located events. Shared by the core test suites; no closed form of core/ is used here.
#pragma once

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstddef>

namespace whirlbench::testing {

template <std::size_t N>
using OdeState = std::array<double, N>;

template <std::size_t N>
struct EventHit {
  bool found = false;
  double t = 0.0;
  OdeState<N> x{};
};

struct OdeSettings {
  double rtol = 1.0e-12;
  double atol = 1.0e-14;
  double dt_initial = 1.0e-6;  // small, so that the first step cannot jump over a short event
  double dt_max = 0.02;        // bounds the step so that sampling inside it resolves excursions
  int samples_per_step = 8;    // interior dense-output samples searched for a sign change
};

// The forward case of integrate_to_event below (t_end >= t0).
template <std::size_t N, class System, class Event>
EventHit<N> integrate_forward_to_event(System sys, OdeState<N> x0, double t0, double t_end,
                                       Event event, int direction, const OdeSettings& s) {
  using namespace boost::numeric::odeint;
  using State = OdeState<N>;
  auto stepper = make_dense_output(s.atol, s.rtol, s.dt_max, runge_kutta_dopri5<State>());
  stepper.initialize(x0, t0, s.dt_initial);
  auto crossed = [direction](double g0, double g1) {
    return direction > 0 ? (g0 < 0.0 && g1 >= 0.0) : (g0 > 0.0 && g1 <= 0.0);
  };
  double t_prev = t0;
  double g_prev = event(x0, t0);
  State x{};
  EventHit<N> hit;
  while (stepper.current_time() < t_end) {
    const auto span = stepper.do_step(sys);
    const double ta = span.first, tb = span.second;
    for (int k = 1; k <= s.samples_per_step + 1; ++k) {
      double t = ta + (tb - ta) * k / (s.samples_per_step + 1);
      if (t > t_end) t = t_end;
      stepper.calc_state(t, x);
      const double g = event(x, t);
      if (crossed(g_prev, g)) {
        double lo = t_prev, hi = t;
        for (int it = 0; it < 200; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (mid == lo || mid == hi) break;
          stepper.calc_state(mid, x);
          (crossed(g_prev, event(x, mid)) ? hi : lo) = mid;
        }
        hit.found = true;
        hit.t = hi;
        stepper.calc_state(hi, hit.x);
        return hit;
      }
      t_prev = t;
      g_prev = g;
      if (t == t_end) break;
    }
  }
  hit.t = t_end;
  stepper.calc_state(t_end, hit.x);
  return hit;
}

// Integrates x' = sys(x, t) from (x0, t0) towards t_end and returns the first time at which
// event(x, t) changes sign in the given direction (+1: from < 0 to >= 0; -1: from > 0 to <= 0)
// as time runs from t0 to t_end, located by bisection on the dense output to the last bit. The
// sign is checked at the step's ends and at samples_per_step interior points, so that an event
// whose excursion lasts longer than dt_max / samples_per_step cannot be stepped over. t_end < t0
// integrates backward in time (by integrating the time-reversed system forward). Without an
// event, found is false and (t, x) is the state at t_end.
template <std::size_t N, class System, class Event>
EventHit<N> integrate_to_event(System sys, OdeState<N> x0, double t0, double t_end, Event event,
                               int direction, const OdeSettings& s = {}) {
  if (t_end >= t0) return integrate_forward_to_event<N>(sys, x0, t0, t_end, event, direction, s);
  // Backward: s = t0 - t runs forward; dx/ds = -sys(x, t0 - s).
  auto reversed = [&sys, t0](const OdeState<N>& x, OdeState<N>& d, double sr) {
    sys(x, d, t0 - sr);
    for (auto& di : d) di = -di;
  };
  auto reversed_event = [&event, t0](const OdeState<N>& x, double sr) { return event(x, t0 - sr); };
  EventHit<N> hit =
      integrate_forward_to_event<N>(reversed, x0, 0.0, t0 - t_end, reversed_event, direction, s);
  hit.t = t0 - hit.t;
  return hit;
}

// Samples g(x, t) on the dense output over [t0, t_end] (step ends plus interior points) and
// returns its largest value: used to measure how close a flight comes to the wall.
template <std::size_t N, class System, class G>
double max_along(System sys, OdeState<N> x0, double t0, double t_end, G g,
                 const OdeSettings& s = {}) {
  using namespace boost::numeric::odeint;
  using State = OdeState<N>;
  auto stepper = make_dense_output(s.atol, s.rtol, s.dt_max, runge_kutta_dopri5<State>());
  stepper.initialize(x0, t0, s.dt_initial);
  double best = g(x0, t0);
  State x{};
  while (stepper.current_time() < t_end) {
    const auto span = stepper.do_step(sys);
    for (int k = 1; k <= s.samples_per_step + 1; ++k) {
      const double t = span.first + (span.second - span.first) * k / (s.samples_per_step + 1);
      if (t > t_end) break;
      stepper.calc_state(t, x);
      best = std::fmax(best, g(x, t));
    }
  }
  return best;
}

}  // namespace whirlbench::testing
