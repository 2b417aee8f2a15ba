// Purpose: prove the paper's closed forms, as corrected in core/, against the exact integrator of
// the full model at finite contact stiffness kappa: the law of impact (restitution eq 7, contact
// duration eq 25, tangential map eqs 8-10) converging as O(kappa^-1/2), the exact flight map and
// eq 11, the precession rates of eqs 22-24 converging as O(1/kappa), and the finite-stiffness
// rolling threshold (its distance to eq 20 is O(1/kappa)). Where a printed formula is wrong, the
// test also shows that the printed form disagrees with the integrator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "support/scenes.hpp"
#include "whirlbench/core/flight_law.hpp"
#include "whirlbench/core/full_model.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/core/impact_map.hpp"
#include "whirlbench/core/outcome.hpp"
#include "whirlbench/core/precession.hpp"

namespace whirlbench {
namespace {

using test::params;
using test::simulate_from_impact;

// The first contact of a disk arriving at the wall with (u0, v0), run until it has ended.
ContactEvent first_impact(const ScaledParameters& p, double u0, double v0) {
  FullModel m(p, state_before_impact(p, u0, v0), IntegratorOptions{});
  const double dt = 1.0 / std::sqrt(p.kappa);  // a third of the contact duration
  for (int i = 1; i < 1000; ++i) {
    m.advance_to(i * dt);
    if (!m.contacts().empty() && m.contacts()[0].ended) return m.contacts()[0];
  }
  ADD_FAILURE() << "the first contact did not end";
  return {};
}

// The observed order of convergence of errors e_i ~ C kappa_i^-p: the least-squares slope of
// log|e| against log(kappa), with the local orders between neighbouring kappas and their spread.
struct OrderFit {
  double order = 0.0;
  double spread = 0.0;  // max - min of the local orders
  std::vector<double> local;
};

OrderFit observed_order(const std::vector<double>& kappa, const std::vector<double>& error) {
  OrderFit f;
  const std::size_t n = kappa.size();
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = std::log(kappa[i]), y = std::log(std::abs(error[i]));
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    if (i > 0) {
      f.local.push_back(-std::log(std::abs(error[i] / error[i - 1])) /
                        std::log(kappa[i] / kappa[i - 1]));
    }
  }
  const double dn = static_cast<double>(n);
  f.order = -(dn * sxy - sx * sy) / (dn * sxx - sx * sx);
  const auto [lo, hi] = std::minmax_element(f.local.begin(), f.local.end());
  f.spread = *hi - *lo;
  return f;
}

// The fit is near the expected order p0 when the local orders have settled: the next term of the
// expansion (relative size ~kappa^-1/2 here) makes the local orders drift towards p0 as kappa
// grows, and the fit lies within that drift. Tolerance: three times the measured spread, with a
// floor of 0.02 for a spread that rounding alone could produce.
void expect_order(const OrderFit& f, double p0, const std::string& what) {
  const double tol = std::max(0.02, 3.0 * f.spread);
  std::string locals;
  for (double l : f.local) locals += std::to_string(l) + " ";
  EXPECT_NEAR(f.order, p0, tol) << what << ": local orders " << locals;
  EXPECT_LT(f.spread, 0.2) << what << ": the errors are not yet in their asymptotic regime";
}

void expect_one_sign(const std::vector<double>& e, const std::string& what) {
  for (double x : e) {
    EXPECT_EQ(std::signbit(x), std::signbit(e.front())) << what << ": the error changes sign";
  }
}

// Stiffnesses for the impact law: the contact takes the same number of steps at every kappa
// (its duration scales as kappa^-1/2), so large kappas cost nothing extra.
const std::vector<double> kImpactKappas{1.0e5, 1.0e6, 1.0e7, 1.0e8};

// Eq 7 and eq 25 as printed (valid as printed only for eta < sqrt(2)/2; eq 25 also lacks the
// factor 1 / sqrt(1 - eta^2)).
double printed_eq7(double eta) {
  const double a = 1.0 / std::sqrt(1.0 - eta * eta);
  const double b = 1.0 / (a * (2.0 * eta * eta - 1.0));
  return std::exp(-a * eta * (std::atan(2.0 * b * eta) + 3.14159265358979323846));
}
double printed_eq25(double eta) {
  return std::atan(2.0 * eta * std::sqrt(1.0 - eta * eta) / (2.0 * eta * eta - 1.0)) +
         3.14159265358979323846;
}

TEST(FullModelVsClosedForms, RestitutionAndDurationConvergeAsInverseSqrtKappa) {
  // A frictionless normal impact: the finite-stiffness corrections (bending force, centrifugal
  // force, the wall's curvature, act over the contact time ~kappa^-1/2) vanish as kappa^-1/2.
  for (double eta : {0.1, 0.3, 0.8}) {
    SCOPED_TRACE(testing::Message() << "eta = " << eta);
    const double X = restitution_coefficient(eta);
    const double T = contact_duration(eta);  // units of sqrt(M / K)
    std::vector<double> eX, eT;
    for (double kappa : kImpactKappas) {
      const ContactEvent c = first_impact(params(0.0, eta, 0.1, 1.0, kappa), 1.0, 0.0);
      eX.push_back(c.u_plus / c.u_minus - X);
      eT.push_back((c.tau_exit - c.tau_onset) * std::sqrt(kappa) -
                   T);  // tau sqrt(kappa) = t sqrt(K/M)
    }
    expect_one_sign(eX, "restitution");
    expect_one_sign(eT, "duration");
    const OrderFit fX = observed_order(kImpactKappas, eX), fT = observed_order(kImpactKappas, eT);
    expect_order(fX, 0.5, "restitution X(eta)");
    expect_order(fT, 0.5, "contact duration");
    RecordProperty("order_restitution_eta_" + std::to_string(eta), std::to_string(fX.order));
    RecordProperty("order_duration_eta_" + std::to_string(eta), std::to_string(fT.order));
    // At the largest kappa the remaining error is the O(kappa^-1/2) term (~1e-4 to 1e-3 here),
    // far above the integration error (~1e-9, test_full_model.cpp); the printed forms must be
    // further off than that where they are wrong, and as close where they are right.
    const ContactEvent c = first_impact(params(0.0, eta, 0.1, 1.0, kImpactKappas.back()), 1.0, 0.0);
    const double X_int = c.u_plus / c.u_minus;
    const double T_int = (c.tau_exit - c.tau_onset) * std::sqrt(kImpactKappas.back());
    if (eta < std::sqrt(0.5)) {
      EXPECT_NEAR(printed_eq7(eta), X_int, 2.0 * std::abs(eX.back()))
          << "eq 7 as printed holds below sqrt(2)/2";
    } else {
      EXPECT_GT(std::abs(printed_eq7(eta) - X_int), 100.0 * std::abs(eX.back()))
          << "eq 7 as printed takes the wrong branch above sqrt(2)/2";
    }
    if (eta >= 0.3 && eta < std::sqrt(0.5)) {
      EXPECT_GT(std::abs(printed_eq25(eta) - T_int), 10.0 * std::abs(eT.back()))
          << "eq 25 as printed lacks the factor 1/sqrt(1 - eta^2)";
    }
  }
}

TEST(FullModelVsClosedForms, TangentialMapPerRegime) {
  const double mu = 0.3, eta = 0.1, xi = 0.1, omega_bar = 2.0, u0 = 1.0;
  struct Case {
    double v0;
    ImpactRegime regime;
    double order;  // expected order of the v+ error
  };
  // In the stick regime v+ = 1 is reached well before the exit and only the short final slip
  // (while N < |F*| / mu, a time ~1/kappa) moves it: the v+ error is O(1/kappa) there.
  const std::vector<Case> cases{{0.2, ImpactRegime::reverse_slip, 0.5},
                                {1.2, ImpactRegime::stick, 1.0},
                                {1.8, ImpactRegime::forward_slip, 0.5}};
  for (const Case& k : cases) {
    SCOPED_TRACE(testing::Message() << "v- = " << k.v0);
    const ImpactOutcome law = apply_impact_law(mu, eta, u0, k.v0);
    ASSERT_EQ(law.regime, k.regime);
    std::vector<double> ev;
    for (double kappa : kImpactKappas) {
      const ScaledParameters p = params(mu, eta, xi, omega_bar, kappa);
      const ContactEvent c = first_impact(p, u0, k.v0);
      ev.push_back(c.v_plus - law.v_plus);
      // The integrator sticks exactly in the stick regime and never in the others.
      if (k.regime == ImpactRegime::stick) {
        EXPECT_GT(c.time_sticking, 0.0);
        EXPECT_EQ(c.stick_slip_transitions, 2);
      } else {
        EXPECT_EQ(c.time_sticking, 0.0);
      }
      // Bound: the rigid law neglects, over the contact time T_c, the centrifugal, bending and
      // structural-damping forces on the normal impulse (friction turns them into at most
      // mu (V^2 + 1 + 2 xi U) T_c of tangential impulse), the structural damping 2 xi V T_c on
      // the tangential motion, and the wall's curvature (v_t scales by 1/rho: at most V times
      // the peak penetration). V bounds |v_t| (between v- and v+), U = u- omega_bar bounds |rho'|.
      const double V = std::max(std::abs(k.v0), std::abs(law.v_plus)) * omega_bar;
      const double U = u0 * omega_bar;
      const double Tc = c.tau_exit - c.tau_onset;
      const double bound =
          ((mu * (V * V + 1.0 + 2.0 * xi * U) + 2.0 * xi * V) * Tc + V * c.peak_penetration) /
          omega_bar;
      EXPECT_LT(std::abs(ev.back()), bound) << "kappa " << kappa;
    }
    expect_one_sign(ev, "v+");
    const OrderFit f = observed_order(kImpactKappas, ev);
    expect_order(f, k.order, "v+ of eqs 8-10");
    RecordProperty("order_v_plus_" + std::string(to_string(k.regime)), std::to_string(f.order));
  }
}

// With eta = 0 a contact ends at zero penetration, exactly on the wall: the integrator's flights
// then start where the flight map's do, and must end where it says.
TEST(FullModelVsClosedForms, ExactFlightMapMatchesTheIntegratorsFlights) {
  for (double xi : {0.05, 0.2}) {
    SCOPED_TRACE(testing::Message() << "xi = " << xi);
    const ScaledParameters p = params(0.2, 0.0, xi, 2.0, 1.0e4);
    const ModelResult r = simulate_from_impact(p, 1.0, 0.5, 30.0);
    ASSERT_GE(r.contacts.size(), 4u);
    int compared = 0;
    for (std::size_t i = 0; i + 1 < r.contacts.size(); ++i) {
      const ContactEvent& a = r.contacts[i];
      const ContactEvent& b = r.contacts[i + 1];
      if (!b.ended) break;
      // Tolerance: the exit state carries the integration error (~1e-10, test_full_model.cpp),
      // which the flight carries over with O(1) sensitivity.
      constexpr double tol = 1.0e-9;
      for (FlightMethod method : {FlightMethod::exact, FlightMethod::appendix_b}) {
        SCOPED_TRACE(to_string(method));
        const FlightOutcome f = flight_map(xi, p.omega_bar, a.u_plus, a.v_plus, method);
        ASSERT_TRUE(f.impact);
        EXPECT_NEAR(f.tau, b.tau_onset - a.tau_exit, tol);
        EXPECT_NEAR(f.u_minus, b.u_minus, tol);
        EXPECT_NEAR(f.v_minus, b.v_minus, tol);
      }
      ++compared;
    }
    EXPECT_GE(compared, 3);
  }
  // Without friction the orbit is lost: the flight map says "no impact" exactly after the last
  // contact, and "impact" after every earlier one.
  const ScaledParameters p = params(0.0, 0.0, 0.1, 1.2, 1.0e4);
  const ModelResult r = simulate(p, state_before_impact(p, 1.0, 0.5));
  ASSERT_EQ(r.outcome, Outcome::loss_of_contact) << r.reason;
  for (std::size_t i = 0; i < r.contacts.size(); ++i) {
    const ContactEvent& c = r.contacts[i];
    const FlightOutcome f = flight_map(p.xi, p.omega_bar, c.u_plus, c.v_plus);
    EXPECT_EQ(f.impact, i + 1 < r.contacts.size()) << "contact " << i;
  }
}

TEST(FullModelVsClosedForms, Eq11UndampedFlightsKeepTheImpactVelocities) {
  const ScaledParameters p = params(0.2, 0.0, 0.0, 1.5, 1.0e4);
  const ModelResult r = simulate_from_impact(p, 1.0, 0.2, 30.0);
  ASSERT_GE(r.contacts.size(), 5u);
  for (std::size_t i = 0; i + 1 < r.contacts.size(); ++i) {
    const ContactEvent& a = r.contacts[i];
    const ContactEvent& b = r.contacts[i + 1];
    // Tolerance: as for the flight map (integration error of the exit state, ~1e-10).
    EXPECT_NEAR(b.u_minus, a.u_plus, 1.0e-9) << "eq 11, contact " << i;
    EXPECT_NEAR(b.v_minus, a.v_plus, 1.0e-9) << "eq 11, contact " << i;
    const FlightOutcome f = flight_undamped(p.omega_bar, a.u_plus, a.v_plus);
    EXPECT_NEAR(f.tau, b.tau_onset - a.tau_exit, 1.0e-9);
  }
}

// The impact map of Section 3 (impacts by eqs 7-10, flights by the exact map) against the
// integrator's sequence of contacts: each impact carries the O(kappa^-1/2) error of the impact
// law, and so does the sequence of the first few.
TEST(FullModelVsClosedForms, ImpactSequenceConvergesAsInverseSqrtKappa) {
  const double mu = 0.2, eta = 0.1, xi = 0.1, omega_bar = 2.0, u0 = 1.0, v0 = 0.5;
  SequenceOptions so;
  so.keep_first = 5;
  const SequenceResult seq = impact_sequence(mu, eta, xi, omega_bar, u0, v0, so);
  ASSERT_GE(seq.first.size(), 5u);
  const std::vector<double> kappas{1.0e5, 1.0e6, 1.0e7};
  std::vector<double> err;
  for (double kappa : kappas) {
    const ScaledParameters p = params(mu, eta, xi, omega_bar, kappa);
    FullModel m(p, state_before_impact(p, u0, v0), IntegratorOptions{});
    m.advance_to(seq.first[4].tau + 0.1);
    ASSERT_GE(m.contacts().size(), 5u);
    double worst = 0.0;
    for (std::size_t i = 0; i < 5; ++i) {
      const ContactEvent& c = m.contacts()[i];
      const ImpactRecord& r = seq.first[i];
      worst = std::max({worst, std::abs(c.u_minus - r.u_minus), std::abs(c.v_minus - r.v_minus),
                        std::abs(c.tau_onset - r.tau)});
    }
    err.push_back(worst);
  }
  const OrderFit f = observed_order(kappas, err);
  expect_order(f, 0.5, "first five impacts");
  RecordProperty("order_impact_sequence", std::to_string(f.order));
}

// xi = 0: v tends to the closed-form limit of the impact map (v_inf), here below 1/omega_bar, so
// the orbit grazes the wall. At finite stiffness the impacts stop shrinking geometrically once
// they are too weak to be short against the net inward force (u- then falls like a power of the
// impact count), and the limit is reached with the impact law's error accumulated over the
// geometric part of the sequence, whose length grows like log(kappa): the observed order is a
// little below 1/2 (0.42-0.43 measured for kappa = 1e4 to 1e7).
TEST(FullModelVsClosedForms, UndampedImpactsTendToTheClosedFormLimit) {
  const double mu = 0.05, eta = 0.1, omega_bar = 1.5, u0 = 1.0, v0 = 0.0;
  const double v_inf = undamped_limit_velocity(mu, eta, u0, v0);
  ASSERT_LT(std::abs(v_inf) * omega_bar, 1.0);
  const std::vector<double> kappas{1.0e4, 1.0e5, 1.0e6};
  std::vector<double> err;
  for (double kappa : kappas) {
    const ScaledParameters p = params(mu, eta, 0.0, omega_bar, kappa);
    // ~200 impacts: v has settled to ~2e-5 (it moves by <1e-7 per impact)
    const ModelResult r = simulate_from_impact(p, u0, v0, 600.0);
    EXPECT_EQ(r.outcome, Outcome::grazing_orbit) << r.reason;
    err.push_back(r.contacts.back().v_minus - v_inf);
  }
  expect_one_sign(err, "v_inf");
  const OrderFit f = observed_order(kappas, err);
  // Converging: at least a factor 2 per decade (order > 0.3), at most the impact law's 0.5.
  EXPECT_GT(f.order, 0.3);
  EXPECT_LT(f.order, 0.5 + std::max(0.02, 3.0 * f.spread));
  EXPECT_LT(std::abs(err.back()), 1.0e-3);
  RecordProperty("order_undamped_limit", std::to_string(f.order));
}

// Sliding precession from a static start (rho' = 0, v_t = Omega_bar_0) against the corrected
// eqs 22-24 (Section 4 in the rigid limit: rho = 1, v_t = theta' = Omega_bar).
TEST(FullModelVsClosedForms, PrecessionRatesConvergeToCorrectedEqs22To24) {
  const double mu = 0.2, xi = 0.05, omega_bar = 2.0;  // omega_bar_lim = 1.2808 (eq 20)
  struct Case {
    double Omega0;
    PrecessionCase expected;
    int printed_law;
  };
  const std::vector<Case> cases{{3.0, PrecessionCase::b_above_spin, 22},
                                {1.5, PrecessionCase::c_rising_to_rolling, 23},
                                {1.2, PrecessionCase::d_falling_to_loss, 24}};
  const std::vector<double> kappas{1.0e4, 1.0e5, 1.0e6};
  for (const Case& k : cases) {
    SCOPED_TRACE(testing::Message() << "Omega_bar_0 = " << k.Omega0);
    const PrecessionEvolution ev = precession_evolution(mu, xi, omega_bar, k.Omega0);
    ASSERT_EQ(ev.precession_case, k.expected);
    ASSERT_TRUE(std::isfinite(ev.tau_end));
    std::vector<double> e_rate, e_end;
    double printed_gap = 0.0;
    for (double kappa : kappas) {
      const ScaledParameters p = params(mu, 0.1, xi, omega_bar, kappa);
      FullModel m(p, state_in_contact(p, k.Omega0), IntegratorOptions{});
      double worst = 0.0;
      // Up to just before the end (at the end Omega_bar has a kink (rolling) or contact is lost).
      for (double t = 0.02; t < 0.98 * ev.tau_end; t += 0.02) {
        m.advance_to(t);
        ASSERT_EQ(m.phase(), ContactPhase::slip) << "tau " << t;
        const ModelState& s = m.state();
        const double v_t = (s.x * s.vy - s.y * s.vx) / std::hypot(s.x, s.y);
        worst = std::max(worst, std::abs(v_t - *ev.Omega_bar_at(t)));
        if (kappa == kappas.back()) {
          const double printed = precession_rate_printed(k.printed_law, mu, xi, k.Omega0, t);
          if (std::isfinite(printed)) printed_gap = std::max(printed_gap, std::abs(printed - v_t));
        }
      }
      e_rate.push_back(worst);
      // The end: rolling (the slip reaches zero and sticks) or loss (the force reaches zero).
      if (ev.end == PrecessionEnd::rolling) {
        m.advance_to(1.2 * ev.tau_end);
        ASSERT_EQ(m.phase(), ContactPhase::stick);
        e_end.push_back(m.contacts().front().tau_first_stick - ev.tau_end);
      } else {
        const ModelResult r = m.run();
        EXPECT_EQ(r.outcome, Outcome::loss_of_contact) << r.reason;
        e_end.push_back(r.contacts.front().tau_exit - ev.tau_end);
      }
    }
    // O(1/kappa): the closed forms take rho = 1, the integrator has rho - 1 = delta ~
    // (v_t^2 - 1) / kappa, which changes N = v_t^2 / rho - rho and so the friction by
    // O(mu (v_t^2 + 1) delta).
    const OrderFit f = observed_order(kappas, e_rate);
    expect_order(f, 1.0, "Omega_bar(tau)");
    RecordProperty("order_precession_Omega0_" + std::to_string(k.Omega0), std::to_string(f.order));
    expect_one_sign(e_end, "time to rolling or to loss of contact");
    expect_order(observed_order(kappas, e_end), 1.0, "time to rolling or to loss of contact");
    // The printed eqs 22-24 (beta tau for mu beta tau) are far off at mu = 0.2.
    EXPECT_GT(printed_gap, 1000.0 * e_rate.back()) << "eq " << k.printed_law << " as printed";
  }
}

TEST(FullModelVsClosedForms, RollingThresholdAtFiniteStiffness) {
  const double mu = 0.2, xi = 0.05;
  const double rigid = *precession_limit(mu, xi);  // eq 20
  const std::vector<double> kappas{1.0e3, 1.0e4, 1.0e5};
  std::vector<double> shift;
  for (double kappa : kappas) {
    SCOPED_TRACE(testing::Message() << "kappa = " << kappa);
    const std::optional<double> threshold = rolling_threshold_finite_stiffness(mu, xi, kappa);
    ASSERT_TRUE(threshold.has_value());
    shift.push_back(*threshold - rigid);
    ASSERT_GT(shift.back(), 0.0);
    // Rolling starts a tenth of the shift above and below the finite-stiffness threshold: both
    // above eq 20, so the rigid theory predicts rolling for both; the integrator keeps rolling
    // only above the finite-stiffness threshold.
    for (double side : {+1.0, -1.0}) {
      ScaledParameters p = params(mu, 0.1, xi, *threshold + side * 0.1 * shift.back(), kappa);
      IntegratorOptions o;
      o.rolling_hold = 10.0;
      const ModelResult r = simulate(p, state_in_contact(p, p.omega_bar), o);
      EXPECT_EQ(r.outcome, side > 0.0 ? Outcome::rolling_precession : Outcome::loss_of_contact)
          << "omega_bar = threshold " << (side > 0.0 ? "+" : "-") << " shift/10: " << r.reason;
      EXPECT_GT(p.omega_bar, rigid);
    }
  }
  const OrderFit f = observed_order(kappas, shift);
  expect_order(f, 1.0, "threshold - eq 20");
  RecordProperty("order_threshold_shift", std::to_string(f.order));
}

}  // namespace
}  // namespace whirlbench
