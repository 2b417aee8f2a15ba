// Purpose: an independent check of the full-model integrator (core/src/full_model/) at finite
// contact stiffness: eqs 1-5 integrated here in Cartesian coordinates by a different method
// (Boost.Odeint's Bulirsch-Stoer extrapolation with dense output; the integrator uses polar
// contact variables, Dormand-Prince 5(4) and closed-form flights), with the Kelvin-Voigt force as a
// smooth function of the state, sliding friction (no stick: the cases are chosen so that the slip
// never reaches zero, and the reference stops if it does) and the contact exit found where the
// force returns to zero on the dense output. Sliding contacts and impact sequences at kappa 1e3
// and 1e4 are compared: the contact count, the onset and exit times, and the state at each onset
// and exit, to bounds derived from both methods' tolerances.
//
// Scaled Cartesian equations (eqs 1-2 divided by M omegaB^2 (R - r), tau = omegaB t; z = (x, y)):
//   z'' + 2 xi z' + z = -N n + F_t t,  n = z / |z|,  t = (-n_y, n_x) (the rolling direction),
//   N = kappa (|z| - 1) + 2 eta sqrt(kappa) rho',  rho' = z' . n   (eq 3; contact while N > 0),
//   F_t = -mu N sign(s),  s = z' . t - omega_bar                      (eq 4, sliding).
// No formula of core/ is used: only the integrator's public interface (FullModel, its inputs and
// its records).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "whirlbench/core/full_model.hpp"

namespace whirlbench {
namespace {

namespace odeint = boost::numeric::odeint;
using S4 = std::array<double, 4>;  // x, y, vx, vy (scaled)

struct Params {
  double mu, eta, xi, omega_bar, kappa;
};

// Contact (N as written, unclipped: it is the event function) or flight.
struct CartesianRhs {
  Params p;
  bool contact = false;
  double sigma = 1.0;  // sign of the slip, fixed for a sliding contact
  double damping() const { return 2.0 * p.eta * std::sqrt(p.kappa); }
  void operator()(const S4& s, S4& d, double /*tau*/) const {
    d[0] = s[2];
    d[1] = s[3];
    double fx = -2.0 * p.xi * s[2] - s[0], fy = -2.0 * p.xi * s[3] - s[1];
    if (contact) {
      const double rho = std::hypot(s[0], s[1]);
      const double nx = s[0] / rho, ny = s[1] / rho;
      const double rho_dot = s[2] * nx + s[3] * ny;
      const double N = p.kappa * (rho - 1.0) + damping() * rho_dot;
      const double Ft = -sigma * p.mu * N;
      fx += -N * nx - Ft * ny;
      fy += -N * ny + Ft * nx;
    }
    d[2] = fx;
    d[3] = fy;
  }
};

struct Polar {
  double rho, rho_dot, v_t;
};
Polar polar(const S4& s) {
  const double rho = std::hypot(s[0], s[1]);
  return {rho, (s[0] * s[2] + s[1] * s[3]) / rho, (s[0] * s[3] - s[1] * s[2]) / rho};
}
double normal_force(const Params& p, const S4& s) {
  const Polar q = polar(s);
  return p.kappa * (q.rho - 1.0) + 2.0 * p.eta * std::sqrt(p.kappa) * q.rho_dot;
}

// dN/dtau = kappa rho' + 2 eta sqrt(kappa) rho'',  rho'' = z'' . n + v_t^2 / rho.
double normal_force_rate(const CartesianRhs& rhs, const S4& s) {
  S4 d{};
  rhs(s, d, 0.0);
  const Polar q = polar(s);
  const double rho_dd = (d[2] * s[0] + d[3] * s[1]) / q.rho + q.v_t * q.v_t / q.rho;
  return rhs.p.kappa * q.rho_dot + rhs.damping() * rho_dd;
}

struct RefContact {
  double tau_onset = 0.0, tau_exit = 0.0;
  S4 at_onset{}, at_exit{};
  bool ended = false;
  double dN_onset = 0.0, dN_exit = 0.0;  // dN/dtau at the onset and exit (for the time bounds)
};

struct RefRun {
  std::vector<RefContact> contacts;
  double tau_end = 0.0;            // where the comparison window ends
  bool slip_reached_zero = false;  // the reference stopped at a zero of the slip (not compared)
  std::int64_t steps = 0;
};

// Reference settings: rtol 1e-12 (100 times tighter than the integrator's default), steps of at
// most a tenth of the contact duration pi / sqrt(kappa), each searched at 16 interior points for
// a sign change of the event function (contacts last ~pi / sqrt(kappa); flights ~1).
constexpr double kRefRtol = 1.0e-12;
constexpr double kRefAtol = 1.0e-14;
constexpr int kSamples = 16;

// Integrates from (t0, s0) in the given phase until event(state) changes sign downward (from
// > 0 to <= 0) or t_end; returns true at an event, with (t, s) the located state.
template <class Event>
bool integrate_phase(const CartesianRhs& rhs, double& t, S4& s, double t_end, Event event,
                     std::int64_t& steps) {
  const double dt_max = 0.1 * 3.14159265358979 / std::sqrt(rhs.p.kappa);
  odeint::bulirsch_stoer_dense_out<S4> st(kRefAtol, kRefRtol, 1.0, 1.0, dt_max, true);
  st.initialize(s, t, 1.0e-3 * dt_max);
  double t_prev = t, g_prev = event(s);
  S4 x{};
  while (st.current_time() < t_end) {
    const auto span = st.do_step(rhs);
    ++steps;
    for (int k = 1; k <= kSamples + 1; ++k) {
      const double tk =
          std::min(t_end, span.first + (span.second - span.first) * k / (kSamples + 1));
      st.calc_state(tk, x);
      const double g = event(x);
      if (g_prev > 0.0 && g <= 0.0) {
        double lo = t_prev, hi = tk;
        for (int it = 0; it < 200; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (mid == lo || mid == hi) break;
          st.calc_state(mid, x);
          (event(x) > 0.0 ? lo : hi) = mid;
        }
        t = hi;
        st.calc_state(hi, s);
        return true;
      }
      t_prev = tk;
      g_prev = g;
      if (tk == t_end) break;
    }
  }
  t = t_end;
  st.calc_state(t_end, s);
  return false;
}

// Runs the reference from s0 at tau 0 to tau_end (or to the first zero of the slip).
RefRun reference_run(const Params& p, S4 s, double tau_end) {
  RefRun run;
  double t = 0.0;
  bool contact = normal_force(p, s) > 0.0 && polar(s).rho >= 1.0;
  while (t < tau_end) {
    CartesianRhs rhs{p, contact, 1.0};
    if (!contact) {
      // Flight: the contact begins where rho >= 1 with a compressive force, i.e. where
      // min(rho - 1, N) turns from negative to >= 0 (onset at the wall, or re-entry outside it).
      auto g = [&p](const S4& x) { return -std::min(polar(x).rho - 1.0, normal_force(p, x)); };
      if (!integrate_phase(rhs, t, s, tau_end, g, run.steps)) break;
      contact = true;
      continue;
    }
    RefContact c;
    c.tau_onset = t;
    c.at_onset = s;
    c.dN_onset = normal_force_rate(CartesianRhs{p, false, 1.0}, s);
    rhs.sigma = polar(s).v_t - p.omega_bar >= 0.0 ? 1.0 : -1.0;
    // Contact: ends where N returns to zero; the slip must keep its sign (no stick modelled).
    const double sigma = rhs.sigma;
    auto g = [&p, sigma](const S4& x) {
      return std::min(normal_force(p, x), sigma * (polar(x).v_t - p.omega_bar));
    };
    const bool hit = integrate_phase(rhs, t, s, tau_end, g, run.steps);
    if (hit && sigma * (polar(s).v_t - p.omega_bar) <= 0.0 && normal_force(p, s) > 0.0) {
      // Outside this check's model: the window ends in the flight before this contact, halfway
      // from the last exit (so that neither integrator's onset of it lies near the window's end).
      run.slip_reached_zero = true;
      const double last_exit = run.contacts.empty() ? 0.0 : run.contacts.back().tau_exit;
      run.tau_end = 0.5 * (last_exit + c.tau_onset);
      return run;
    }
    if (hit) {
      c.tau_exit = t;
      c.at_exit = s;
      c.ended = true;
      c.dN_exit = normal_force_rate(rhs, s);
    }
    run.contacts.push_back(c);
    contact = false;
  }
  run.tau_end = tau_end;
  return run;
}

ScaledParameters model_params(const Params& p) {
  ScaledParameters m;
  m.mu = p.mu;
  m.eta = p.eta;
  m.xi = p.xi;
  m.omega_bar = p.omega_bar;
  m.kappa = p.kappa;
  return m;
}

S4 to_s4(const ModelState& m) {
  return {m.x, m.y, m.vx, m.vy};
}

// Compares the integrator (default options: rtol 1e-10) with the reference over [0, tau_end].
// Bounds: each accepted step of either method commits a local error of at most its rtol relative
// to the state's scale; the contact oscillator is neutrally stable and the flights are linear and
// damped, so errors add at worst linearly: |state error| <= (1e-10 steps_integrator + 1e-12
// steps_reference) x scale, scale = max(1, largest |state component|). Times of zero-force
// exits: the state error moves N by at most (kappa + 2 eta sqrt(kappa)) x that bound, and N
// crosses zero with slope dN/dtau, so |tau error| <= (kappa + 2 eta sqrt(kappa)) e / |dN/dtau|.
// Onsets are crossings of |z| = 1 with radial speed rho' (|tau error| <= e / rho'), or re-entries
// outside the wall where N turns compressive (bounded as the exits).
struct Compared {
  int contacts = 0;
  double worst_state_ratio = 0.0, worst_time_ratio = 0.0;  // error / bound, worst over contacts
};

Compared compare(const Params& pr, const ModelState& s0, double tau_end, int min_contacts) {
  Compared out;
  const RefRun ref = reference_run(pr, to_s4(s0), tau_end);
  const ScaledParameters p = model_params(pr);
  IntegratorOptions o;  // the integrator's defaults (rtol 1e-10, atol 1e-13)
  o.tau_max = 2.0 * tau_end;
  FullModel m(p, s0, o);
  m.advance_to(ref.tau_end);
  const std::vector<ContactEvent> cs = m.contacts();
  const double steps_model = static_cast<double>(m.steps());
  // Contacts begun inside the window (an onset within rounding of the window's end is not
  // counted by either: the window ends a contact duration away from any onset in these cases).
  std::size_t n_model = 0;
  for (const ContactEvent& c : cs) n_model += c.tau_onset < ref.tau_end ? 1 : 0;
  EXPECT_EQ(n_model, ref.contacts.size()) << "contact count over [0, " << ref.tau_end << "]";
  EXPECT_GE(static_cast<int>(ref.contacts.size()), min_contacts)
      << "the case no longer exercises what it is for"
      << (ref.slip_reached_zero ? " (the slip reached zero)" : "");
  const std::size_t n = std::min(n_model, ref.contacts.size());
  double scale = 1.0;
  for (const RefContact& c : ref.contacts) {
    for (double v : c.at_onset) scale = std::max(scale, std::abs(v));
    for (double v : c.at_exit) scale = std::max(scale, std::abs(v));
  }
  const double e = (1.0e-10 * steps_model + kRefRtol * static_cast<double>(ref.steps)) * scale;
  const double force_scale = pr.kappa + 2.0 * pr.eta * std::sqrt(pr.kappa);
  for (std::size_t i = 0; i < n; ++i) {
    const RefContact& r = ref.contacts[i];
    const ContactEvent& c = cs[i];
    const Polar qo = polar(r.at_onset);
    const bool at_wall = std::abs(qo.rho - 1.0) <= 1.0e-12;
    const double t_on_bound =
        (at_wall ? e / qo.rho_dot : force_scale * e / std::abs(r.dN_onset)) + e;
    EXPECT_NEAR(c.tau_onset, r.tau_onset, t_on_bound) << "contact " << i << " onset";
    out.worst_time_ratio =
        std::max(out.worst_time_ratio, std::abs(c.tau_onset - r.tau_onset) / t_on_bound);
    // u-, v- are rho', v_t divided by omega_bar.
    const double ev = e / pr.omega_bar;
    EXPECT_NEAR(c.u_minus, qo.rho_dot / pr.omega_bar, ev) << "contact " << i << " u-";
    EXPECT_NEAR(c.v_minus, qo.v_t / pr.omega_bar, ev) << "contact " << i << " v-";
    out.worst_state_ratio =
        std::max({out.worst_state_ratio, std::abs(c.u_minus - qo.rho_dot / pr.omega_bar) / ev,
                  std::abs(c.v_minus - qo.v_t / pr.omega_bar) / ev});
    EXPECT_EQ(c.time_sticking, 0.0) << "contact " << i << ": the case must slide throughout";
    EXPECT_EQ(c.stick_slip_transitions, 0) << "contact " << i;
    EXPECT_EQ(c.ended, r.ended) << "contact " << i;
    if (!r.ended || !c.ended) continue;
    const double t_ex_bound = force_scale * e / std::abs(r.dN_exit) + e;
    EXPECT_NEAR(c.tau_exit, r.tau_exit, t_ex_bound) << "contact " << i << " exit";
    out.worst_time_ratio =
        std::max(out.worst_time_ratio, std::abs(c.tau_exit - r.tau_exit) / t_ex_bound);
    const Polar qe = polar(r.at_exit);
    EXPECT_NEAR(c.u_plus, -qe.rho_dot / pr.omega_bar, ev) << "contact " << i << " u+";
    EXPECT_NEAR(c.v_plus, qe.v_t / pr.omega_bar, ev) << "contact " << i << " v+";
    out.worst_state_ratio =
        std::max({out.worst_state_ratio, std::abs(c.u_plus + qe.rho_dot / pr.omega_bar) / ev,
                  std::abs(c.v_plus - qe.v_t / pr.omega_bar) / ev});
    // The full Cartesian state at the exit: a fresh run observed at the reference's exit time.
    // Between the two exit times the state moves by |z'| dt, part of the bound.
    FullModel at(p, s0, o);
    at.advance_to(r.tau_exit);
    const S4 sm = to_s4(at.state());
    // At a zero-force exit the acceleration is the flight's on both sides.
    S4 d{};
    CartesianRhs{pr, false, 1.0}(r.at_exit, d, 0.0);
    for (int k = 0; k < 4; ++k) {
      const double bound = e + std::abs(d[k]) * std::abs(c.tau_exit - r.tau_exit);
      EXPECT_NEAR(sm[k], r.at_exit[k], bound) << "contact " << i << " exit state component " << k;
      out.worst_state_ratio =
          std::max(out.worst_state_ratio, std::abs(sm[k] - r.at_exit[k]) / bound);
    }
  }
  out.contacts = static_cast<int>(n);
  std::ostringstream os;
  os << std::scientific << "contacts " << n << ", state error bound " << e
     << ", worst state error/bound " << out.worst_state_ratio << ", worst time error/bound "
     << out.worst_time_ratio << ", integrator steps " << m.steps() << ", reference steps "
     << ref.steps << ", window [0, " << ref.tau_end << "]"
     << (ref.slip_reached_zero ? " (ends before the contact whose slip reaches zero)" : "");
  ::testing::Test::RecordProperty("comparison", os.str());
  std::cout << "[measured] " << os.str() << "\n";
  return out;
}

Params case_params(double mu, double eta, double xi, double omega_bar, double kappa) {
  return {mu, eta, xi, omega_bar, kappa};
}

class FullModelCartesian : public ::testing::TestWithParam<double> {};

// A long sliding contact, forward slip: omega_bar = 0.5 < 1, so the disk sliding at
// Omega_0 = 2 decelerates (friction and bending damping) down to Omega ~ 1, where the contact
// ends (the paper's case b with omega_bar < 1), without reaching the rolling speed; the flights
// and impacts that follow slide too.
TEST_P(FullModelCartesian, SlidingContactForwardSlip) {
  const Params p = case_params(0.2, 0.1, 0.1, 0.5, GetParam());
  const auto c = compare(p, state_in_contact(model_params(p), 2.0), 12.0, 1);
  EXPECT_GE(c.contacts, 1);
}

// A long sliding contact, reverse slip: omega_bar = 1.5 is below eq 20's threshold (1.618 for
// mu = 0.2, xi = 0.1), so from Omega_0 = 1.3 < omega_bar the bending damping outweighs the
// friction and the disk slows down to Omega ~ 1 and leaves the wall, slipping backward all along.
TEST_P(FullModelCartesian, SlidingContactReverseSlip) {
  const Params p = case_params(0.2, 0.1, 0.1, 1.5, GetParam());
  const auto c = compare(p, state_in_contact(model_params(p), 1.3), 12.0, 1);
  EXPECT_GE(c.contacts, 1);
}

// An impact sequence with reverse slip in every impact (v- well below the plateau of eq 9),
// ending in loss of contact (10 contacts by tau = 15.7 at kappa 1e4).
TEST_P(FullModelCartesian, ImpactSequenceToLossOfContact) {
  const Params p = case_params(0.1, 0.05, 0.01, 2.0, GetParam());
  const auto c = compare(p, state_before_impact(model_params(p), 1.0, -0.5), 20.0, 8);
  EXPECT_GE(c.contacts, 8);
}

// Impacts in forward and reverse slip that end in rolling: compared up to the first zero of the
// slip (the reference does not model sticking), where the window ends.
TEST_P(FullModelCartesian, ImpactSequenceUpToTheFirstStick) {
  const Params p = case_params(0.1, 0.05, 0.01, 2.0, GetParam());
  const auto c = compare(p, state_before_impact(model_params(p), 1.0, 0.2), 60.0, 3);
  EXPECT_GE(c.contacts, 3);
}

INSTANTIATE_TEST_SUITE_P(Kappa, FullModelCartesian, ::testing::Values(1.0e3, 1.0e4),
                         [](const ::testing::TestParamInfo<double>& i) {
                           return i.param < 5.0e3 ? std::string("kappa1e3")
                                                  : std::string("kappa1e4");
                         });

}  // namespace
}  // namespace whirlbench
