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

// The free flight between impacts, z'' + 2 xi z' + z = 0, integrated numerically from the wall
// at theta = 0 with velocity (-u+ omega_bar, v+ omega_bar) to the next outward crossing of
// |z| = 1. State: x, y, vx, vy, the unwrapped azimuth theta (theta' = (x vy - y vx) / |z|^2) and
// q = |z|^2 - 1 integrated as its own variable (q' = 2 z . z'), so that the wall is located
// without the cancellation of 1 against |z|^2 (a shallow flight dips inside by only ~u^2).
using S6 = OdeState<6>;

struct WallOscillator {
  double xi;
  void operator()(const S6& s, S6& d, double) const {
    d[0] = s[2];
    d[1] = s[3];
    d[2] = -2.0 * xi * s[2] - s[0];
    d[3] = -2.0 * xi * s[3] - s[1];
    d[4] = (s[0] * s[3] - s[1] * s[2]) / (s[0] * s[0] + s[1] * s[1]);
    d[5] = 2.0 * (s[0] * s[2] + s[1] * s[3]);
  }
};

inline double wall(const S6& s, double) {
  return s[5];
}

struct NumericalFlight {
  bool impact = false;
  double tau = 0.0, u_minus = 0.0, v_minus = 0.0, dtheta = 0.0;
  double max_excursion = 0.0;  // largest |z|^2 - 1 seen after the first minimum (no-return case)
};

// Three half damped periods: the exact analysis says a return comes within one, so a longer
// horizon lets the integration catch a late return the closed form might have missed.
inline double flight_horizon(double xi) {
  constexpr double pi = 3.14159265358979323846;
  return 3.0 * pi / std::sqrt(1.0 - xi * xi);
}

// Steps of at most 0.01 with 8 interior samples: an excursion outside the wall lasting longer
// than ~1e-3 is seen (the shortest in the grids below lasts ~3e-3). The first step is a small
// fraction of the shortest possible flight (~u omega_bar).
inline OdeSettings flight_settings(double inward_speed = 1.0) {
  OdeSettings s;
  s.dt_max = 0.01;
  s.dt_initial = std::fmin(1e-6, 1e-3 * inward_speed);
  return s;
}

inline NumericalFlight integrate_flight(double xi, double omega_bar, double u_plus, double v_plus) {
  const S6 start{1.0, 0.0, -u_plus * omega_bar, v_plus * omega_bar, 0.0, 0.0};
  const auto settings = flight_settings(u_plus * omega_bar);
  const auto hit =
      integrate_to_event<6>(WallOscillator{xi}, start, 0.0, flight_horizon(xi), wall, +1, settings);
  NumericalFlight f;
  if (!hit.found) {
    // The largest excursion after the flight has turned inward (the start itself is at 0).
    const double t_skip = 1e-3;
    const auto later = integrate_to_event<6>(
        WallOscillator{xi}, start, 0.0, t_skip, [](const S6&, double) { return 1.0; }, +1,
        settings);
    f.max_excursion =
        max_along<6>(WallOscillator{xi}, later.x, t_skip, flight_horizon(xi), wall, settings);
    return f;
  }
  const S6& s = hit.x;
  const double r = std::hypot(s[0], s[1]);
  f.impact = true;
  f.tau = hit.t;
  f.u_minus = (s[0] * s[2] + s[1] * s[3]) / (r * omega_bar);
  f.v_minus = (s[0] * s[3] - s[1] * s[2]) / (r * omega_bar);
  f.dtheta = s[4];
  return f;
}

}  // namespace whirlbench::testing
