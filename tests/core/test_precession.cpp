// Purpose: prove the Section 4 closed forms (eqs 20-24 corrected, every case of Fig 7, times to
// rolling or loss of contact, the finite-stiffness threshold) against a numerical integration of
// eq 17 with the corrected friction law, and show that the printed eqs 22-24 and the printed
// conclusion of case (b) are wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "event_integration.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/precession.hpp"
#include "whirlbench/core/scene.hpp"

namespace {

using whirlbench::PrecessionCase;
using whirlbench::PrecessionEnd;
using whirlbench::testing::integrate_to_event;
using whirlbench::testing::OdeState;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Eq 17 with the corrected friction law, integrated numerically: dOmega/dtau = F - 2 xi Omega,
// F = +mu (Omega^2 - 1) below omega_bar, -mu (Omega^2 - 1) above; rolling is held at
// Omega = omega_bar when 2 xi omega_bar <= mu (omega_bar^2 - 1); contact is lost at |Omega| = 1.
struct Eq17Run {
  PrecessionEnd end = PrecessionEnd::none;
  double tau_end = kInf;
  std::vector<std::pair<double, double>> samples;  // (tau, Omega) while in contact
};

Eq17Run integrate_eq17(double mu, double xi, double wbar, double W0, double tau_max,
                       const std::vector<double>& sample_times) {
  Eq17Run run;
  const bool margin = 2.0 * xi * wbar <= mu * (wbar * wbar - 1.0);
  double tau = 0.0, W = W0;
  std::size_t next_sample = 0;
  if (!(std::abs(W0) > 1.0)) {
    run.end = PrecessionEnd::loss_of_contact;
    run.tau_end = 0.0;
    return run;
  }
  while (true) {
    if (W == wbar && margin) {
      run.end = PrecessionEnd::rolling;
      run.tau_end = tau;
      for (; next_sample < sample_times.size(); ++next_sample) {
        run.samples.emplace_back(sample_times[next_sample], wbar);
      }
      return run;
    }
    // The friction branch: above omega_bar F = -mu N; below it, and at omega_bar without a
    // margin (where both branches make Omega fall), F = +mu N.
    const double side = W > wbar ? 1.0 : -1.0;
    const bool at_spin = W == wbar;
    auto rhs = [=](const OdeState<1>& s, OdeState<1>& d, double) {
      d[0] = -side * mu * (s[0] * s[0] - 1.0) - 2.0 * xi * s[0];
    };
    auto to_wall = [](double w) { return std::abs(w) - 1.0; };                    // > 0 in contact
    auto to_spin = [=](double w) { return at_spin ? kInf : side * (w - wbar); };  // > 0 here
    auto event = [=](const OdeState<1>& s, double) {
      return std::fmin(to_wall(s[0]), to_spin(s[0]));
    };
    const auto hit = integrate_to_event<1>(rhs, OdeState<1>{W}, tau, tau_max, event, -1);
    // Integrate again from sample to sample to record Omega on this branch before the event.
    const double t_stop = hit.found ? hit.t : tau_max;
    double t_prev = tau;
    OdeState<1> x{W};
    for (; next_sample < sample_times.size() && sample_times[next_sample] <= t_stop;
         ++next_sample) {
      const double ts = sample_times[next_sample];
      if (ts > t_prev) {
        const auto seg = integrate_to_event<1>(
            rhs, x, t_prev, ts, [](const OdeState<1>&, double) { return 1.0; }, -1);
        x = seg.x;
        t_prev = ts;
      }
      run.samples.emplace_back(ts, x[0]);
    }
    if (!hit.found) return run;  // still in contact at tau_max
    tau = hit.t;
    if (to_wall(hit.x[0]) <= to_spin(hit.x[0])) {
      run.end = PrecessionEnd::loss_of_contact;
      run.tau_end = tau;
      return run;
    }
    W = wbar;  // reached the spin: rolling if there is a margin, else on along the other branch
  }
}

struct EvolutionCase {
  const char* name;
  double mu, xi, wbar, W0;
  PrecessionCase expected_case;
  PrecessionEnd expected_end;
  std::vector<std::string> laws;
};

std::vector<EvolutionCase> evolution_cases() {
  // mu = 0.3, xi = 0.1: omega_bar_lim = (0.1 + hypot(0.3, 0.1)) / 0.3 = 1.3874...
  return {
      {"a_rolling",
       0.3,
       0.1,
       3.0,
       3.0,
       PrecessionCase::a_rolling,
       PrecessionEnd::rolling,
       {"rolling"}},
      {"a_rolling_unstable",
       0.3,
       0.1,
       1.2,
       1.2,
       PrecessionCase::a_rolling_unstable,
       PrecessionEnd::loss_of_contact,
       {"eq24"}},
      {"b_to_rolling",
       0.3,
       0.1,
       3.0,
       5.0,
       PrecessionCase::b_above_spin,
       PrecessionEnd::rolling,
       {"eq22", "rolling"}},
      {"b_spin_below_one",
       0.3,
       0.1,
       0.8,
       3.0,
       PrecessionCase::b_above_spin,
       PrecessionEnd::loss_of_contact,
       {"eq22"}},
      {"b_spin_below_limit",
       0.3,
       0.1,
       1.2,
       3.0,
       PrecessionCase::b_above_spin,
       PrecessionEnd::loss_of_contact,
       {"eq22", "eq24"}},
      {"c_rising",
       0.3,
       0.1,
       3.0,
       2.0,
       PrecessionCase::c_rising_to_rolling,
       PrecessionEnd::rolling,
       {"eq23", "rolling"}},
      {"d_falling",
       0.3,
       0.1,
       3.0,
       1.2,
       PrecessionCase::d_falling_to_loss,
       PrecessionEnd::loss_of_contact,
       {"eq24"}},
      {"d_spin_below_limit",
       0.3,
       0.1,
       1.3,
       1.1,
       PrecessionCase::d_falling_to_loss,
       PrecessionEnd::loss_of_contact,
       {"eq24"}},
      {"backward_whirl",
       0.3,
       0.1,
       3.0,
       -3.0,
       PrecessionCase::backward_whirl,
       PrecessionEnd::loss_of_contact,
       {"eq23"}},
      {"frictionless",
       0.0,
       0.1,
       3.0,
       2.5,
       PrecessionCase::frictionless,
       PrecessionEnd::loss_of_contact,
       {"exp_decay"}},
      {"frictionless_undamped",
       0.0,
       0.0,
       3.0,
       2.5,
       PrecessionCase::frictionless,
       PrecessionEnd::none,
       {"constant"}},
      {"no_contact",
       0.3,
       0.1,
       3.0,
       0.9,
       PrecessionCase::no_contact,
       PrecessionEnd::loss_of_contact,
       {}},
      {"undamped_b_spin_below_one",
       0.3,
       0.0,
       0.8,
       2.0,
       PrecessionCase::b_above_spin,
       PrecessionEnd::none,
       {"eq22"}},
      {"undamped_c",
       0.3,
       0.0,
       2.0,
       1.5,
       PrecessionCase::c_rising_to_rolling,
       PrecessionEnd::rolling,
       {"eq23", "rolling"}},
      {"undamped_backward",
       0.3,
       0.0,
       2.0,
       -1.5,
       PrecessionCase::backward_whirl,
       PrecessionEnd::none,
       {"eq23"}},
      {"strong_friction",
       2.0,
       0.6,
       2.5,
       6.0,
       PrecessionCase::b_above_spin,
       PrecessionEnd::rolling,
       {"eq22", "rolling"}},
      // Small mu: alpha = 1000, beta = alpha + 5e-4: the closed forms must not cancel.
      {"small_mu_d",
       1.0e-4,
       0.1,
       5000.0,
       1.5,
       PrecessionCase::d_falling_to_loss,
       PrecessionEnd::loss_of_contact,
       {"eq24"}},
      {"small_mu_b",
       1.0e-4,
       0.1,
       1.5,
       3.0,
       PrecessionCase::b_above_spin,
       PrecessionEnd::loss_of_contact,
       {"eq22", "eq24"}},
  };
}

TEST(Precession, EveryCaseMatchesNumericalIntegrationOfEq17) {
  // rtol 1e-12 over times of order 10: Omega to ~1e-10, event times to ~1e-10; 1e-8 leaves
  // a factor 100.
  constexpr double tol = 1.0e-8;
  for (const auto& c : evolution_cases()) {
    SCOPED_TRACE(c.name);
    const auto ev = whirlbench::precession_evolution(c.mu, c.xi, c.wbar, c.W0);
    EXPECT_EQ(ev.precession_case, c.expected_case) << to_string(ev.precession_case);
    EXPECT_EQ(ev.end, c.expected_end) << to_string(ev.end);
    ASSERT_EQ(ev.phases.size(), c.laws.size());
    for (std::size_t i = 0; i < c.laws.size(); ++i) EXPECT_EQ(ev.phases[i].law, c.laws[i]);

    // Samples cover the contact (4/5 of them before tau_end) and some time after it.
    const double horizon = std::isfinite(ev.tau_end) && ev.tau_end > 0.0 ? ev.tau_end * 1.25 : 40.0;
    std::vector<double> times;
    for (int k = 0; k <= 40; ++k) times.push_back(horizon * k / 40.0);
    const Eq17Run num = integrate_eq17(c.mu, c.xi, c.wbar, c.W0, horizon, times);
    EXPECT_EQ(num.end, std::isfinite(ev.tau_end) ? ev.end : PrecessionEnd::none);
    if (c.expected_case != PrecessionCase::no_contact) {
      EXPECT_GE(num.samples.size(), 30u);
    }
    if (std::isfinite(ev.tau_end)) {
      EXPECT_NEAR(ev.tau_end, num.tau_end, tol * std::fmax(1.0, ev.tau_end));
    }
    for (const auto& [t, W] : num.samples) {
      const auto closed = ev.Omega_bar_at(t);
      ASSERT_TRUE(closed.has_value()) << "tau = " << t;
      EXPECT_NEAR(*closed, W, tol * std::fmax(1.0, std::abs(W))) << "tau = " << t;
    }
    // After the end: omega_bar once rolling, nothing after a loss of contact.
    if (ev.end == PrecessionEnd::rolling) {
      EXPECT_EQ(ev.Omega_bar_at(ev.tau_end + 100.0), c.wbar);
    } else if (ev.end == PrecessionEnd::loss_of_contact) {
      EXPECT_FALSE(ev.Omega_bar_at(ev.tau_end + 1e-9 * (1.0 + ev.tau_end) + 1e-12).has_value());
    }
  }
}

TEST(Precession, UnstableEquilibriumHoldsAtTheLimit) {
  const double mu = 0.3, xi = 0.1, wbar = 3.0;
  const double lim = *whirlbench::precession_limit(mu, xi);
  const auto ev = whirlbench::precession_evolution(mu, xi, wbar, lim);
  EXPECT_EQ(ev.precession_case, PrecessionCase::equilibrium);
  EXPECT_EQ(ev.end, PrecessionEnd::none);
  EXPECT_TRUE(std::isinf(ev.tau_end));
  // Numerically, eq 17 stays at the fixed point to the growth of its rounding residual
  // (~1e-16 e^{2 mu beta tau}, 1e-13 at tau = 10).
  const Eq17Run num = integrate_eq17(mu, xi, wbar, lim, 10.0, {5.0, 10.0});
  for (const auto& [t, W] : num.samples) EXPECT_NEAR(*ev.Omega_bar_at(t), W, 1e-12);
  // Just above or below, the trajectory leaves it: cases (c) and (d).
  EXPECT_EQ(whirlbench::precession_evolution(mu, xi, wbar, lim * (1 + 1e-12)).precession_case,
            PrecessionCase::c_rising_to_rolling);
  EXPECT_EQ(whirlbench::precession_evolution(mu, xi, wbar, lim * (1 - 1e-12)).precession_case,
            PrecessionCase::d_falling_to_loss);
}

TEST(Precession, ExactEqualityEdges) {
  const double mu = 0.3, xi = 0.1;
  const double lim = *whirlbench::precession_limit(mu, xi);
  // Rolling exactly at the limit has zero margin: held.
  auto ev = whirlbench::precession_evolution(mu, xi, lim, lim);
  EXPECT_EQ(ev.precession_case, PrecessionCase::a_rolling);
  EXPECT_EQ(ev.end, PrecessionEnd::rolling);
  // Sliding down to omega_bar = lim: rolls on arrival.
  ev = whirlbench::precession_evolution(mu, xi, lim, 4.0);
  EXPECT_EQ(ev.end, PrecessionEnd::rolling);
  // Sliding down from the limit to a smaller spin: passes it, loses contact.
  ev = whirlbench::precession_evolution(mu, xi, 1.2, lim);
  EXPECT_EQ(ev.precession_case, PrecessionCase::b_above_spin);
  EXPECT_EQ(ev.end, PrecessionEnd::loss_of_contact);
  // Omega_bar_0 = omega_bar = 1: no contact force.
  ev = whirlbench::precession_evolution(mu, xi, 1.0, 1.0);
  EXPECT_EQ(ev.precession_case, PrecessionCase::no_contact);
  // omega_bar = 1 exactly in case (b): contact is lost when Omega_bar reaches 1 = omega_bar.
  ev = whirlbench::precession_evolution(mu, xi, 1.0, 2.0);
  EXPECT_EQ(ev.end, PrecessionEnd::loss_of_contact);
  EXPECT_EQ(ev.precession_case, PrecessionCase::b_above_spin);
  // Omega_bar_0 = -1 exactly: no contact.
  EXPECT_EQ(whirlbench::precession_evolution(mu, xi, 3.0, -1.0).precession_case,
            PrecessionCase::no_contact);
}

TEST(Precession, PrintedEqs22To24UseBetaTauAndFailAtMuNotOne) {
  // The printed forms agree with the integration only at mu = 1 (where mu beta tau = beta tau).
  struct Law {
    int eq;
    double wbar, W0;
  };
  const std::vector<Law> laws = {{22, 3.0, 5.0}, {23, 6.0, 2.0}, {24, 6.0, 1.04}};
  for (double mu : {0.3, 1.0, 2.0}) {
    const double xi = 0.1;
    for (const auto& law : laws) {
      SCOPED_TRACE(::testing::Message() << "eq " << law.eq << " mu = " << mu);
      const auto ev = whirlbench::precession_evolution(mu, xi, law.wbar, law.W0);
      ASSERT_EQ(ev.phases.front().law, "eq" + std::to_string(law.eq));
      const double t = 0.5 * ev.phases.front().tau_end;  // inside the first phase
      const Eq17Run num = integrate_eq17(mu, xi, law.wbar, law.W0, t + 1.0, {t});
      ASSERT_EQ(num.samples.size(), 1u);
      const double W_num = num.samples[0].second;
      const double printed = whirlbench::precession_rate_printed(law.eq, mu, xi, law.W0, t);
      EXPECT_NEAR(*ev.Omega_bar_at(t), W_num, 1e-9);
      if (mu == 1.0) {
        EXPECT_NEAR(printed, W_num, 1e-9);  // the printed form is right only here
      } else {
        // Wrong by a sizeable part of the change itself, far beyond the 1e-9 integration error.
        EXPECT_GT(std::abs(printed - W_num), 0.1 * std::abs(W_num - law.W0))
            << printed << " vs " << W_num;
      }
    }
  }
}

TEST(Precession, PaperCaseBCannotEndInRollingWhenSpinAtMostOne) {
  // The paper: in case (b) Omega "decreases until it reaches omega_bar, where rolling
  // precession holds if omega_bar > omega_bar_lim". With omega_bar <= 1 contact is lost at
  // Omega = 1 first; omega_bar_lim > 1 always, so such a case never rolls.
  for (double wbar : {0.3, 0.8, 1.0}) {
    for (double W0 : {1.5, 3.0, 10.0}) {
      const auto ev = whirlbench::precession_evolution(0.4, 0.05, wbar, W0);
      EXPECT_EQ(ev.end, PrecessionEnd::loss_of_contact);
      const Eq17Run num = integrate_eq17(0.4, 0.05, wbar, W0, 1e3, {});
      EXPECT_EQ(num.end, PrecessionEnd::loss_of_contact);
      EXPECT_NEAR(num.tau_end, ev.tau_end, 1e-8 * ev.tau_end);
    }
  }
}

TEST(Precession, LimitEq20IsTheRollingMarginRoot) {
  // Independent: bisection on the rolling margin mu (w^2 - 1) - 2 xi w of eq 17 at Omega = w.
  for (double mu : {0.05, 0.2, 1.0, 3.0}) {
    for (double xi : {0.0, 0.01, 0.1, 0.5, 0.9}) {
      double lo = 1.0, hi = 1.0e4;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (mu * (mid * mid - 1.0) - 2.0 * xi * mid < 0.0 ? lo : hi) = mid;
      }
      EXPECT_NEAR(*whirlbench::precession_limit(mu, xi), hi, 1e-13 * hi);
    }
  }
  EXPECT_FALSE(whirlbench::precession_limit(0.0, 0.1).has_value());
  EXPECT_FALSE(whirlbench::precession_limit(0.0, 0.0).has_value());
}

TEST(Precession, DimensionalLimitEq21MapsToOmegaBarLim) {
  // A scene spinning at the eq 21 limit has omega_bar = omega_bar_lim.
  whirlbench::Scene s;
  s.friction = 0.25;
  s.bending_damping = 0.15;
  const double omega_lim = *whirlbench::precession_limit_si(
      s.friction, s.bending_damping, s.bending_frequency, s.bore_radius, s.disk_radius);
  s.spin = -omega_lim;
  EXPECT_NEAR(s.omega_bar(), *whirlbench::precession_limit(s.friction, s.bending_damping), 1e-14);
  EXPECT_FALSE(whirlbench::precession_limit_si(0.0, 0.1, 10.0, 0.6, 0.5).has_value());
  EXPECT_THROW(whirlbench::precession_limit_si(0.2, 0.1, 10.0, 0.5, 0.6),
               whirlbench::InvalidParameter);
}

// The static radius from the radial balance rho theta'^2 = rho + kappa (rho - 1) with
// theta' = v / rho, by bisection on rho in [1, max(v, 1) + 1] (independent of the closed form).
double static_radius_by_bisection(double v, double kappa) {
  double lo = 1.0, hi = std::abs(v) + 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (v * v / mid - mid - kappa * (mid - 1.0) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Precession, StaticContactRadius) {
  for (double kappa : {1.0, 100.0, 1.0e4, 1.0e8}) {
    for (double v : {1.0, 1.001, 1.5, 4.0, -3.0, 100.0}) {
      SCOPED_TRACE(::testing::Message() << "kappa = " << kappa << " v = " << v);
      const double delta = whirlbench::static_penetration(v, kappa);
      const double rho_bis = static_radius_by_bisection(v, kappa);
      // The bisection resolves rho to rounding (1e-16 relative); delta itself is good to ~1e-15
      // relative only through the closed form: compare rho absolutely and N = kappa delta with
      // the balance directly.
      EXPECT_NEAR(whirlbench::static_contact_radius(v, kappa), rho_bis, 4e-16 * rho_bis);
      const double rho = 1.0 + delta;
      const double N_balance = v * v / rho - rho;
      EXPECT_NEAR(kappa * delta, N_balance, 1e-12 * std::fmax(1.0, std::abs(N_balance)));
    }
  }
  EXPECT_THROW(whirlbench::static_penetration(0.5, 100.0), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::static_penetration(2.0, 0.0), whirlbench::InvalidParameter);
}

TEST(Precession, FiniteStiffnessThresholdIsTheMarginRootAndTendsToEq20AsOneOverKappa) {
  const double mu = 0.2, xi = 0.1;
  const double L = *whirlbench::precession_limit(mu, xi);
  const double alpha = xi / mu, beta = std::sqrt(1.0 + alpha * alpha);
  const double slope = alpha * L * (L * L + 1.0) / beta;  // first-order shift times kappa
  double previous_error = kInf;
  for (double kappa : {1.0e3, 1.0e4, 1.0e5, 1.0e6}) {
    SCOPED_TRACE(::testing::Message() << "kappa = " << kappa);
    const double th = *whirlbench::rolling_threshold_finite_stiffness(mu, xi, kappa);
    // Margin of steady rolling at the threshold, with rho from the independent bisection.
    auto margin = [&](double w) {
      const double rho = static_radius_by_bisection(w, kappa);
      return mu * (w * w / rho - rho) - 2.0 * xi * w;
    };
    EXPECT_NEAR(margin(th), 0.0, 1e-10);
    EXPECT_LT(margin(th * (1.0 - 1e-7)), 0.0);
    EXPECT_GT(margin(th * (1.0 + 1e-7)), 0.0);
    // O(1/kappa): kappa (th - L) approaches the first-order slope with an O(1/kappa) error.
    const double error = std::abs(kappa * (th - L) - slope) / slope;
    // Measured: error = 1.62 / kappa for kappa = 1e2 ... 1e7 (the second-order coefficient);
    // 5 / kappa bounds it with a factor 3 of margin.
    EXPECT_LT(error, 5.0 / kappa);
    EXPECT_LT(error, previous_error);
    previous_error = error;
  }
}

TEST(Precession, FiniteStiffnessThresholdSpecialCases) {
  EXPECT_FALSE(whirlbench::rolling_threshold_finite_stiffness(0.0, 0.1, 1e4).has_value());
  EXPECT_EQ(*whirlbench::rolling_threshold_finite_stiffness(0.3, 0.0, 1e4), 1.0);
  // mu kappa / sqrt(1 + kappa) <= 2 xi: no spin gives a margin. Check the margin stays negative
  // far out (independent of the criterion's derivation).
  const double mu = 0.1, xi = 0.5, kappa = 50.0;
  EXPECT_FALSE(whirlbench::rolling_threshold_finite_stiffness(mu, xi, kappa).has_value());
  for (double w : {1.5, 10.0, 1e3, 1e6}) {
    const double rho = static_radius_by_bisection(w, kappa);
    EXPECT_LT(mu * (w * w / rho - rho) - 2.0 * xi * w, 0.0) << w;
  }
}

TEST(Precession, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(whirlbench::precession_limit(-0.1, 0.1), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::precession_limit(0.1, 1.0), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::precession_evolution(0.1, 0.1, 0.0, 2.0), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::precession_evolution(0.1, 0.1, 2.0, nan), whirlbench::InvalidParameter);
  const auto ev = whirlbench::precession_evolution(0.3, 0.1, 3.0, 2.0);
  EXPECT_THROW((void)ev.Omega_bar_at(-1.0), whirlbench::InvalidParameter);
}

}  // namespace
