// Purpose: prove the impact map (Section 3, Figs 5-6) against an independent iteration whose
// flights are integrated numerically, check the xi = 0 closed-form limit v_inf against long
// iterations, reproduce the three regimes of Fig 5, and report the outcomes for the paper's Fig 6
// baseline and its variations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "event_integration.hpp"
#include "support/near.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_map.hpp"

namespace {

using whirlbench::Outcome;
using whirlbench::SequenceOptions;
using whirlbench::SequenceResult;
using whirlbench::test::Tolerance;

// Fig 6 baseline: mu = 0.2, eta = 0.005, omegaB/omega = 1.15, xi = 0.1. The paper does not give
// r/(R - r); the project's default scene takes r/(R - r) = 5, so
// omega_bar = r |omega| / ((R - r) omegaB) = 5 / 1.15.
constexpr double kRadiusRatio = 5.0;
constexpr double kBaseMu = 0.2, kBaseEta = 0.005, kBaseSpinRatio = 1.15, kBaseXi = 0.1;
const double kBaseOmegaBar = kRadiusRatio / kBaseSpinRatio;

// The reference iteration: the impact law (eqs 7-10, proven separately against the Coulomb
// plane impact) and flights integrated with odeint, until u+ < u_min or no return.
struct ReferenceSequence {
  bool lost = false, handed_over = false;
  int impacts = 0;
  double tau = 0.0, theta = 0.0, u = 0.0, v = 0.0;
};

ReferenceSequence reference_sequence(double mu, double eta, double xi, double w, double u0,
                                     double v0, double u_min, int max_impacts) {
  ReferenceSequence r;
  double u = u0, v = v0;
  for (int p = 0; p < max_impacts; ++p) {
    const auto imp = whirlbench::apply_impact_law(mu, eta, u, v);
    r.impacts = p + 1;
    r.u = imp.u_plus;
    r.v = imp.v_plus;
    if (imp.u_plus < u_min) {
      r.handed_over = true;
      return r;
    }
    const auto f = whirlbench::testing::integrate_flight(xi, w, imp.u_plus, imp.v_plus);
    if (!f.impact) {
      r.lost = true;
      return r;
    }
    r.tau += f.tau;
    r.theta += f.dtheta;
    u = f.u_minus;
    v = f.v_minus;
  }
  return r;
}

TEST(ImpactMap, MatchesIterationWithNumericalFlightsAtFig6Baseline) {
  // The reference flights are good to ~1e-11 relative (test_flight_law); along ~1000
  // contracting impacts the accumulated time and azimuth stay within ~1e-8. Tolerance 1e-7.
  SequenceOptions opt;
  opt.u_min = 1e-6;
  const std::vector<std::pair<double, double>> starts = {{0.5, 0.3},  {0.2, 1.0}, {1.0, -0.5},
                                                         {0.05, 0.5}, {2.0, 0.0}, {0.3, -0.2}};
  for (const auto& [u0, v0] : starts) {
    SCOPED_TRACE(::testing::Message() << "u0=" << u0 << " v0=" << v0);
    const SequenceResult s =
        whirlbench::impact_sequence(kBaseMu, kBaseEta, kBaseXi, kBaseOmegaBar, u0, v0, opt);
    const ReferenceSequence ref = reference_sequence(kBaseMu, kBaseEta, kBaseXi, kBaseOmegaBar, u0,
                                                     v0, opt.u_min, opt.max_impacts);
    std::printf(
        "Fig 6 baseline (omega_bar = %.4f) from u0 = %.2f, v0 = %.2f: %s after %d "
        "impacts, tau = %.6f, Omega_bar_0 = %s\n",
        kBaseOmegaBar, u0, v0, std::string(to_string(s.outcome)).c_str(), s.impacts, s.tau,
        s.Omega_bar_0 ? std::to_string(*s.Omega_bar_0).c_str() : "-");
    EXPECT_EQ(s.impacts, ref.impacts);
    EXPECT_EQ(s.Omega_bar_0.has_value(), ref.handed_over);  // set exactly at a hand-over
    EXPECT_EQ(s.outcome == Outcome::loss_of_contact && !s.Omega_bar_0, ref.lost);
    EXPECT_CLOSE(s.tau, ref.tau, (Tolerance{1e-7, 1e-7}));
    EXPECT_CLOSE(s.theta, ref.theta, (Tolerance{1e-7, 1e-7}));
    EXPECT_CLOSE(s.v, ref.v, 1e-8);
    EXPECT_CLOSE(s.u, ref.u, (Tolerance{1e-15, 1e-8}));
    if (ref.handed_over) {
      ASSERT_TRUE(s.Omega_bar_0.has_value());
      EXPECT_DOUBLE_EQ(*s.Omega_bar_0, s.v * kBaseOmegaBar);  // the hand-over rule
      ASSERT_TRUE(s.precession.has_value());
    }
  }
}

TEST(ImpactMap, Fig6BaselineAndVariations) {
  // The outcomes printed here are the project's version of Fig 6 (initial conditions are not
  // given by the paper: a small set is used). Each outcome is checked against what decided it,
  // independently where possible: a loss of contact in flight by a numerical flight
  // (event_integration.hpp) from the last impact's (u+, v+) that never comes back to the wall; an
  // outcome decided in continuous contact by Section 4's verdict and eq 20. Across the
  // variations, the paper's conclusions on the number of starts that end rolling: friction
  // favours precession (a), bending stiffness (c) and bending damping (d) oppose it.
  struct Variation {
    const char* name;
    double mu, eta, spin_ratio, xi;
  };
  const std::vector<Variation> variations = {
      {"baseline", kBaseMu, kBaseEta, kBaseSpinRatio, kBaseXi},
      {"(a) mu = 0.05", 0.05, kBaseEta, kBaseSpinRatio, kBaseXi},
      {"(a) mu = 0.5", 0.5, kBaseEta, kBaseSpinRatio, kBaseXi},
      {"(b) eta = 0.001", kBaseMu, 0.001, kBaseSpinRatio, kBaseXi},
      {"(b) eta = 0.05", kBaseMu, 0.05, kBaseSpinRatio, kBaseXi},
      {"(c) omegaB/omega = 3", kBaseMu, kBaseEta, 3.0, kBaseXi},
      {"(c) omegaB/omega = 5", kBaseMu, kBaseEta, 5.0, kBaseXi},
      {"(d) xi = 0.02", kBaseMu, kBaseEta, kBaseSpinRatio, 0.02},
      {"(d) xi = 0.4", kBaseMu, kBaseEta, kBaseSpinRatio, 0.4},
  };
  const std::vector<std::pair<double, double>> starts = {
      {0.5, 0.3}, {0.2, 1.0}, {1.0, -0.5}, {0.05, 0.5}, {2.0, 0.0}};
  std::vector<int> rolling(variations.size(), 0);
  for (std::size_t i = 0; i < variations.size(); ++i) {
    const auto& var = variations[i];
    const double w = kRadiusRatio / var.spin_ratio;
    std::printf("%-22s omega_bar = %.3f:", var.name, w);
    for (const auto& [u0, v0] : starts) {
      SCOPED_TRACE(::testing::Message() << var.name << " u0=" << u0 << " v0=" << v0);
      const SequenceResult s = whirlbench::impact_sequence(var.mu, var.eta, var.xi, w, u0, v0);
      std::printf(" %s(%d)", std::string(to_string(s.outcome)).c_str(), s.impacts);
      EXPECT_NE(s.outcome, Outcome::undecided) << s.reason;
      const std::optional<double> limit = whirlbench::precession_limit(var.mu, var.xi);
      if (s.outcome == Outcome::rolling_precession) {
        ++rolling[i];
        // Rolling needs omega_bar >= omega_bar_lim (eq 20), reached through continuous contact
        // whose Section 4 evolution ends rolling.
        ASSERT_TRUE(limit.has_value());
        EXPECT_GE(w, *limit);
        EXPECT_TRUE(s.contact_reached);
        ASSERT_TRUE(s.precession.has_value());
        EXPECT_EQ(s.precession->end, whirlbench::PrecessionEnd::rolling);
      } else if (s.outcome == Outcome::loss_of_contact && s.contact_reached) {
        // Lost from continuous contact: Section 4 says so.
        ASSERT_TRUE(s.precession.has_value());
        EXPECT_EQ(s.precession->end, whirlbench::PrecessionEnd::loss_of_contact);
      } else if (s.outcome == Outcome::loss_of_contact && s.Omega_bar_0.has_value()) {
        // Impacts accumulated with |Omega_bar_0| <= 1: no continuous contact can hold (eq 16).
        EXPECT_LE(std::abs(*s.Omega_bar_0), 1.0);
      } else if (s.outcome == Outcome::loss_of_contact) {
        // Lost in flight: the numerical flight from the last impact never returns to the wall
        // within three half periods (its largest excursion after the first minimum stays inside).
        const whirlbench::testing::NumericalFlight f =
            whirlbench::testing::integrate_flight(var.xi, w, s.u, s.v);
        EXPECT_FALSE(f.impact) << "the flight from (u+, v+) = (" << s.u << ", " << s.v
                               << ") returns at tau " << f.tau;
        EXPECT_LT(f.max_excursion, 0.0);
      }
    }
    std::printf("\n");
  }
  // The paper's conclusions on this grid (counts of the five starts that end rolling): friction
  // favours precession, (a) mu 0.05 <= baseline 0.2 <= 0.5; bending stiffness opposes it,
  // (c) omegaB/omega 5 <= 3 <= baseline 1.15; bending damping opposes it, (d) xi 0.4 <= baseline
  // 0.1 <= 0.02. The grid must show each effect at least once (a strict inequality somewhere).
  EXPECT_LE(rolling[1], rolling[0]);
  EXPECT_LE(rolling[0], rolling[2]);
  EXPECT_LT(rolling[1], rolling[2]) << "friction shows no effect on this grid";
  EXPECT_LE(rolling[6], rolling[5]);
  EXPECT_LE(rolling[5], rolling[0]);
  EXPECT_LT(rolling[6], rolling[0]) << "bending stiffness shows no effect on this grid";
  EXPECT_LE(rolling[8], rolling[0]);
  EXPECT_LE(rolling[0], rolling[7]);
  EXPECT_LT(rolling[8], rolling[7]) << "bending damping shows no effect on this grid";
}

TEST(ImpactMap, UndampedLimitMatchesLongIteration) {
  // xi = 0: u_p = X^p u0 and v moves towards 1 by q_p = mu (1 + X) X^p u0 until it sticks.
  // Iterating to u_min = 1e-13 leaves a tail of plateau widths mu (1 + X) u / (1 - X) ~ 1e-12
  // unexplored, plus rounding over ~2000 additions.
  struct Case {
    double mu, eta, w, u0, v0;
    Outcome expected;
  };
  const std::vector<Case> cases = {
      {0.2, 0.1, 2.0, 0.5, 0.0, Outcome::rolling_precession},      // v_inf < 1, |v| w > 1
      {0.2, 0.1, 2.0, 0.5, 0.6, Outcome::rolling_precession},      // sticks: v_inf = 1
      {0.2, 0.1, 2.0, 0.2, 3.0, Outcome::rolling_precession},      // v_inf > 1, slides down
      {0.2, 0.1, 2.0, 0.2, -1.0, Outcome::grazing_orbit},          // backward: |Omega| -> 1
      {0.2, 0.1, 0.8, 0.3, 0.2, Outcome::grazing_orbit},           // |v_inf| w <= 1
      {0.05, 0.005, 4.35, 0.5, 0.1, Outcome::rolling_precession},  // ~2000 impacts
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(::testing::Message() << "mu=" << c.mu << " eta=" << c.eta << " w=" << c.w
                                      << " u0=" << c.u0 << " v0=" << c.v0);
    SequenceOptions opt;
    opt.u_min = 1e-13;
    const SequenceResult s = whirlbench::impact_sequence(c.mu, c.eta, 0.0, c.w, c.u0, c.v0, opt);
    const double v_inf = whirlbench::undamped_limit_velocity(c.mu, c.eta, c.u0, c.v0);
    ASSERT_TRUE(s.v_inf.has_value());
    EXPECT_EQ(*s.v_inf, v_inf);  // the sequence reports the closed form
    // The closed form against the series it sums, written out here: each impact moves v towards
    // 1 by q_p = mu (1 + X) X^p u0 and stops at 1 (eqs 8-10 with u_p = X^p u0, flights keeping
    // u and v at xi = 0). Summed in long double until q_p < 1e-22: the difference is the closed
    // form's rounding (a few ulps of 1).
    {
      const long double X = whirlbench::restitution_coefficient(c.eta);
      long double v = c.v0, q = static_cast<long double>(c.mu) * (1.0L + X) * c.u0;
      for (int p = 0; p < 100000 && q > 1.0e-22L; ++p, q *= X) {
        if (std::abs(1.0L - v) <= q) {
          v = 1.0L;
          break;
        }
        v += v < 1.0L ? q : -q;
      }
      EXPECT_NEAR(v_inf, static_cast<double>(v), 1.0e-14);
    }
    EXPECT_NEAR(s.v, v_inf, 1e-11);
    EXPECT_EQ(s.outcome, c.expected) << s.reason;
    // u after p impacts is X^p u0 (eq 11 keeps u in flight). Each exact flight returns u- to
    // ~1e-13 relative, and to ~5e-16 absolute for flights across the bore (|v| omega_bar < 1,
    // the return phase is near 2 pi); over up to 2000 impacts: 1e-9 relative plus 1e-14.
    const double X = whirlbench::restitution_coefficient(c.eta);
    const double u_p = std::pow(X, s.impacts) * c.u0;
    EXPECT_NEAR(s.u, u_p, 1e-9 * u_p + 1e-14);
  }
}

TEST(ImpactMap, UndampedAccumulatedTimeIsFinite) {
  // xi = 0, eta > 0, |v| omega_bar > 1: flights shorten like u (tau_p ~ 2 u_p omega_bar /
  // (v^2 omega_bar^2 - 1)), a geometric series: lowering u_min from 1e-8 to 1e-12 adds at most
  // the tail 2 u_min omega_bar / ((Y^2 - 1)(1 - X)) to the hand-over time.
  const double mu = 0.0, eta = 0.1, w = 2.0, u0 = 0.4, v0 = 0.9;
  SequenceOptions a, b;
  a.u_min = 1e-8;
  b.u_min = 1e-12;
  const SequenceResult sa = whirlbench::impact_sequence(mu, eta, 0.0, w, u0, v0, a);
  const SequenceResult sb = whirlbench::impact_sequence(mu, eta, 0.0, w, u0, v0, b);
  const double X = whirlbench::restitution_coefficient(eta);
  const double Y = v0 * w;
  const double tail = 2.0 * 1e-8 * w / ((Y * Y - 1.0) * (1.0 - X));
  EXPECT_GT(sb.tau, sa.tau);
  EXPECT_LT(sb.tau - sa.tau, tail);
  EXPECT_GT(sb.impacts, sa.impacts);
}

TEST(ImpactMap, Fig5aFrictionWithoutImpactDamping) {
  // mu != 0, eta = 0, xi = 0: u is constant and v steps by q = 2 mu u towards 1 until it sticks
  // at v = 1, the rolling angle v/u = 1/u (eq 13); the impacts then persist.
  const double mu = 0.3, u0 = 0.2, v0 = -0.5, w = 2.0;
  const SequenceResult s = whirlbench::impact_sequence(mu, 0.0, 0.0, w, u0, v0);
  EXPECT_EQ(s.outcome, Outcome::persistent_impacts) << s.reason;
  ASSERT_GE(s.first.size(), 3u);
  const double q = 2.0 * mu * u0;
  for (std::size_t i = 0; i < s.first.size(); ++i) {
    const auto& rec = s.first[i];
    EXPECT_NEAR(rec.u_minus, u0, 1e-12);  // eq 11 and X = 1
    EXPECT_NEAR(rec.u_plus, u0, 1e-12);
    if (rec.regime == whirlbench::ImpactRegime::reverse_slip) {
      EXPECT_NEAR(rec.v_plus - rec.v_minus, q, 1e-12);
    }
  }
  EXPECT_EQ(s.v, 1.0);
  EXPECT_EQ(s.first.back().regime, whirlbench::ImpactRegime::stick);
  // The number of impacts to reach the plateau: v0 + k q >= 1 - q.
  const int to_plateau = static_cast<int>(std::ceil((1.0 - q - v0) / q));
  EXPECT_EQ(s.impacts, to_plateau + 2);  // the sticking impact, then one that leaves v = 1
  // Frictionless too: v never changes.
  const SequenceResult f = whirlbench::impact_sequence(0.0, 0.0, 0.0, w, u0, v0);
  EXPECT_EQ(f.outcome, Outcome::persistent_impacts);
}

TEST(ImpactMap, Fig5bImpactDampingWithoutFriction) {
  // mu = 0, eta != 0, xi = 0: v is untouched, u decays as X^p: the rebound angle v/u grows
  // to an orbit on the wall.
  const double eta = 0.1, u0 = 0.5;
  const double X = whirlbench::restitution_coefficient(eta);
  // |v| omega_bar > 1: frictionless sliding on the wall forever (Section 4, mu = 0, xi = 0),
  // which neither rolls nor is lost.
  SequenceResult s = whirlbench::impact_sequence(0.0, eta, 0.0, 2.0, u0, 0.8);
  for (std::size_t i = 0; i < s.first.size(); ++i) {
    EXPECT_NEAR(s.first[i].u_minus, u0 * std::pow(X, static_cast<double>(i)), 1e-13);
    EXPECT_NEAR(s.first[i].v_plus, 0.8, 1e-15 * static_cast<double>(i + 1));  // rounding
  }
  EXPECT_TRUE(s.contact_reached);
  EXPECT_EQ(s.outcome, Outcome::undecided) << s.reason;
  ASSERT_TRUE(s.precession.has_value());
  EXPECT_EQ(s.precession->precession_case, whirlbench::PrecessionCase::frictionless);
  EXPECT_DOUBLE_EQ(*s.Omega_bar_0, 1.6);
  // |v| omega_bar <= 1: the orbit only grazes the wall.
  s = whirlbench::impact_sequence(0.0, eta, 0.0, 2.0, u0, 0.4);
  EXPECT_EQ(s.outcome, Outcome::grazing_orbit) << s.reason;
  EXPECT_FALSE(s.contact_reached);
}

TEST(ImpactMap, Fig5cGeneralCase) {
  // mu != 0, eta != 0: the plateau moves (q shrinks with u) and the motion ends in orbital
  // motion, forward (rolling) or backward (here grazing, xi = 0).
  const double mu = 0.3, eta = 0.05, w = 3.0;
  SequenceResult s = whirlbench::impact_sequence(mu, eta, 0.0, w, 0.4, 0.0);
  EXPECT_EQ(s.outcome, Outcome::rolling_precession) << s.reason;
  EXPECT_EQ(s.v, 1.0);  // stuck on the plateau before u vanished
  s = whirlbench::impact_sequence(mu, eta, 0.0, w, 0.05, -2.0);
  EXPECT_EQ(s.outcome, Outcome::grazing_orbit) << s.reason;
  EXPECT_LT(s.v * w, -1.0);
}

TEST(ImpactMap, LossOfContactWhenAFlightNeverReturns) {
  const double mu = 0.2, eta = 0.3, xi = 0.3, w = 1.0;
  const SequenceResult s = whirlbench::impact_sequence(mu, eta, xi, w, 0.5, 0.2);
  EXPECT_EQ(s.outcome, Outcome::loss_of_contact);
  EXPECT_FALSE(s.contact_reached);
  // Independent: the last flight, integrated numerically, never comes back to the wall.
  const auto f = whirlbench::testing::integrate_flight(xi, w, s.u, s.v);
  EXPECT_FALSE(f.impact);
  // Clearly inside: far beyond the ~1e-11 resolution of the integration.
  EXPECT_LT(f.max_excursion, -1e-6);
}

TEST(ImpactMap, HandOverToContactUsesSectionFour) {
  // The baseline from (0.5, 0.3): the impacts stick on the plateau (v = 1) and accumulate;
  // omega_bar > omega_bar_lim, so case (a) rolls.
  const SequenceResult s =
      whirlbench::impact_sequence(kBaseMu, kBaseEta, kBaseXi, kBaseOmegaBar, 0.5, 0.3);
  ASSERT_EQ(s.outcome, Outcome::rolling_precession) << s.reason;
  ASSERT_TRUE(s.Omega_bar_0.has_value());
  EXPECT_EQ(s.v, 1.0);
  EXPECT_EQ(*s.Omega_bar_0, kBaseOmegaBar);
  EXPECT_EQ(s.precession->precession_case, whirlbench::PrecessionCase::a_rolling);
  EXPECT_LT(s.u, s.u_min);
  EXPECT_EQ(s.u_min, 1e-8);
  // Little friction, a fast start: the impacts accumulate before v reaches the plateau, so the
  // contact begins sliding above the spin, case (b). With omega_bar = 6 > omega_bar_lim = 5.19
  // (mu = 0.02, xi = 0.05) eq 22 ends in rolling; with omega_bar = 2 < omega_bar_lim = 10.1
  // (xi = 0.1) it passes omega_bar and eq 24 ends in loss of contact.
  SequenceResult b = whirlbench::impact_sequence(0.02, kBaseEta, 0.05, 6.0, 0.3, 2.5);
  ASSERT_TRUE(b.Omega_bar_0.has_value());
  EXPECT_GT(*b.Omega_bar_0, 6.0);
  EXPECT_EQ(b.precession->precession_case, whirlbench::PrecessionCase::b_above_spin);
  EXPECT_EQ(b.outcome, Outcome::rolling_precession);
  b = whirlbench::impact_sequence(0.02, kBaseEta, 0.1, 2.0, 0.3, 4.0);
  ASSERT_TRUE(b.Omega_bar_0.has_value());
  EXPECT_EQ(b.precession->precession_case, whirlbench::PrecessionCase::b_above_spin);
  EXPECT_EQ(b.outcome, Outcome::loss_of_contact);
  EXPECT_TRUE(b.contact_reached);
  ASSERT_EQ(b.precession->phases.size(), 2u);
  EXPECT_EQ(b.precession->phases[1].law, "eq24");
}

TEST(ImpactMap, LimitsAndMethods) {
  SequenceOptions opt;
  opt.max_impacts = 5;
  SequenceResult s =
      whirlbench::impact_sequence(kBaseMu, kBaseEta, kBaseXi, kBaseOmegaBar, 0.5, 0.3, opt);
  EXPECT_EQ(s.outcome, Outcome::undecided);
  EXPECT_EQ(s.impacts, 5);
  opt = {};
  opt.keep_first = 3;
  s = whirlbench::impact_sequence(kBaseMu, kBaseEta, kBaseXi, kBaseOmegaBar, 0.5, 0.3, opt);
  EXPECT_EQ(s.first.size(), 3u);
  // The corrected, rescaled Appendix B is the exact solution: same sequence.
  opt = {};
  opt.flight = whirlbench::FlightMethod::appendix_b;
  const SequenceResult ab =
      whirlbench::impact_sequence(kBaseMu, kBaseEta, kBaseXi, kBaseOmegaBar, 1.0, -0.5, opt);
  const SequenceResult ex =
      whirlbench::impact_sequence(kBaseMu, kBaseEta, kBaseXi, kBaseOmegaBar, 1.0, -0.5);
  EXPECT_EQ(ab.outcome, ex.outcome);
  EXPECT_EQ(ab.impacts, ex.impacts);
  EXPECT_NEAR(ab.tau, ex.tau, 1e-9);
  // As printed it stops where it cannot be evaluated (forward whirl: Z undefined).
  opt.flight = whirlbench::FlightMethod::appendix_b_printed;
  const SequenceResult pr =
      whirlbench::impact_sequence(kBaseMu, kBaseEta, kBaseXi, kBaseOmegaBar, 0.5, 0.3, opt);
  EXPECT_EQ(pr.outcome, Outcome::undecided);
  EXPECT_NE(pr.reason.find("not evaluable"), std::string::npos) << pr.reason;
}

TEST(ImpactMap, RejectsBadInput) {
  using whirlbench::InvalidParameter;
  EXPECT_THROW(whirlbench::impact_sequence(-0.1, 0.1, 0.1, 2.0, 0.5, 0.0), InvalidParameter);
  EXPECT_THROW(whirlbench::impact_sequence(0.1, 1.0, 0.1, 2.0, 0.5, 0.0), InvalidParameter);
  EXPECT_THROW(whirlbench::impact_sequence(0.1, 0.1, 1.0, 2.0, 0.5, 0.0), InvalidParameter);
  EXPECT_THROW(whirlbench::impact_sequence(0.1, 0.1, 0.1, 0.0, 0.5, 0.0), InvalidParameter);
  EXPECT_THROW(whirlbench::impact_sequence(0.1, 0.1, 0.1, 2.0, 0.0, 0.0), InvalidParameter);
  SequenceOptions opt;
  opt.max_impacts = 0;
  EXPECT_THROW(whirlbench::impact_sequence(0.1, 0.1, 0.1, 2.0, 0.5, 0.0, opt), InvalidParameter);
  EXPECT_THROW(whirlbench::undamped_limit_velocity(0.1, 0.0, 0.5, 0.0), InvalidParameter);
}

}  // namespace
