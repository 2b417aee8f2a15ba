// Purpose: prove the xi = 0 closed-form condition for a start to end in rolling precession
// (undamped_evolution: mu > 0, eta > 0, omega_bar > 1 and v0 + mu (1 + X) u0 / (1 - X) >
// 1 / omega_bar) against the rigid impact map iterated impact by impact (impact_sequence: eqs
// 7-10, the exact flight map, the hand-over to Section 4), over a grid of starts and on both
// sides of the boundary, and the closed-form count of impacts before the hand-over.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/core/impact_map.hpp"

namespace {

using whirlbench::Outcome;
using whirlbench::SequenceOptions;

constexpr double kUMin = 1.0e-8;  // SequenceOptions' default hand-over threshold

// After the hand-over at u+ < u_min the impacts that were not computed would still have moved v
// by at most the rest of the geometric sum, mu (1 + X) u+ / (1 - X) < mu (1 + X) u_min / (1 - X):
// the iterated map decides on v at the hand-over, the closed form on v_inf, and the two can only
// differ for starts closer to the boundary than this.
double residual_bound(double mu, double eta, double u_min) {
  const double X = whirlbench::restitution_coefficient(eta);
  return mu * (1.0 + X) * u_min / (1.0 - X);
}

std::string describe(double mu, double eta, double w, double u0, double v0) {
  return "mu=" + std::to_string(mu) + " eta=" + std::to_string(eta) +
         " omega_bar=" + std::to_string(w) + " u0=" + std::to_string(u0) +
         " v0=" + std::to_string(v0);
}

TEST(RollingCondition, AgreesWithTheIteratedImpactMapOverAGridOfStarts) {
  int rolling = 0, grazing = 0, compared = 0;
  for (double mu : {0.05, 0.2, 0.5}) {
    for (double eta : {0.002, 0.02, 0.1, 0.4, 0.8}) {
      for (double w : {0.8, 1.5, 4.348}) {
        for (double u0 : {0.1, 0.5, 2.0}) {
          for (int i = 0; i <= 16; ++i) {
            const double v0 = -3.0 + 0.375 * i;
            const auto closed = whirlbench::undamped_evolution(mu, eta, w, u0, v0);
            // A grid point closer to the boundary than the hand-over can resolve would be a
            // coincidence of the grid, not a test of the condition: none is.
            ASSERT_GT(std::abs(closed.margin), 2.0 * residual_bound(mu, eta, kUMin))
                << describe(mu, eta, w, u0, v0);
            const auto it = whirlbench::impact_sequence(mu, eta, 0.0, w, u0, v0);
            EXPECT_EQ(to_string(it.outcome), to_string(closed.outcome))
                << describe(mu, eta, w, u0, v0) << " margin " << closed.margin << ": " << it.reason;
            ++compared;
            rolling += closed.outcome == Outcome::rolling_precession;
            grazing += closed.outcome == Outcome::grazing_orbit;
          }
        }
      }
    }
  }
  // Both outcomes occur often on the grid, so the comparison tests the boundary's position.
  EXPECT_GT(rolling, compared / 5);
  EXPECT_GT(grazing, compared / 5);
  EXPECT_EQ(rolling + grazing, compared);  // at xi = 0 with mu, eta > 0 nothing else happens
}

TEST(RollingCondition, DecidesOnBothSidesOfTheBoundary) {
  for (double mu : {0.1, 0.3}) {
    for (double eta : {0.005, 0.05, 0.3}) {
      for (double w : {1.2, 2.0, 4.348}) {
        for (double u0 : {0.2, 1.0}) {
          const double X = whirlbench::restitution_coefficient(eta);
          const double Q = mu * (1.0 + X) * u0 / (1.0 - X);
          const double v_edge = 1.0 / w - Q;  // v0 + Q = 1 / omega_bar
          // 10 times the hand-over's resolution (residual_bound), plus the rounding of
          // thousands of additions of O(1) terms (1e-12, against 2e-13 measured: v at the hand-over
          // plus the rest of the sum against v_inf, reverse-sliding starts).
          const double d = 10.0 * residual_bound(mu, eta, kUMin) + 1.0e-12;
          for (double s : {-1.0, 1.0}) {
            const double v0 = v_edge + s * d;
            const auto closed = whirlbench::undamped_evolution(mu, eta, w, u0, v0);
            const auto it = whirlbench::impact_sequence(mu, eta, 0.0, w, u0, v0);
            const Outcome expected = s > 0 ? Outcome::rolling_precession : Outcome::grazing_orbit;
            EXPECT_EQ(to_string(closed.outcome), to_string(expected))
                << describe(mu, eta, w, u0, v0);
            EXPECT_EQ(to_string(it.outcome), to_string(expected))
                << describe(mu, eta, w, u0, v0) << ": " << it.reason;
            EXPECT_EQ(closed.margin > 0.0, s > 0) << describe(mu, eta, w, u0, v0);
          }
        }
      }
    }
  }
}

TEST(RollingCondition, NeedsASpinAboveTheLimitOfEq20) {
  // At xi = 0, eq 20 gives omega_bar_lim = 1: a start that sticks (v_inf = 1) rolls just above
  // it and grazes just below it, in the closed form and in the iterated map.
  for (double w : {1.0 - 1e-6, 1.0 + 1e-6}) {
    const auto closed = whirlbench::undamped_evolution(0.2, 0.1, w, 0.5, 1.0);
    const auto it = whirlbench::impact_sequence(0.2, 0.1, 0.0, w, 0.5, 1.0);
    const Outcome expected = w > 1.0 ? Outcome::rolling_precession : Outcome::grazing_orbit;
    EXPECT_EQ(to_string(closed.outcome), to_string(expected)) << w;
    EXPECT_EQ(to_string(it.outcome), to_string(expected)) << w << ": " << it.reason;
  }
  // A forward-sliding start (v_inf > 1) with omega_bar < 1 tends to |Omega_bar| = 1 (eq 22).
  const auto fwd = whirlbench::undamped_evolution(0.2, 0.1, 0.9, 0.1, 3.0);
  EXPECT_GT(fwd.v_inf * 0.9, 1.0);
  EXPECT_EQ(fwd.outcome, Outcome::grazing_orbit);
  EXPECT_EQ(whirlbench::impact_sequence(0.2, 0.1, 0.0, 0.9, 0.1, 3.0).outcome,
            Outcome::grazing_orbit);
}

TEST(RollingCondition, WithoutContactDampingOrFrictionNoStartRolls) {
  for (double v0 : {-1.0, 0.5, 1.0, 2.0}) {
    // eta = 0: the impacts persist (eq 7 gives X = 1).
    EXPECT_EQ(whirlbench::undamped_evolution(0.2, 0.0, 2.0, 0.5, v0).outcome,
              Outcome::persistent_impacts);
    EXPECT_EQ(whirlbench::impact_sequence(0.2, 0.0, 0.0, 2.0, 0.5, v0).outcome,
              Outcome::persistent_impacts);
    // mu = 0: v never changes; the iterated map agrees on grazing or endless sliding.
    const auto closed = whirlbench::undamped_evolution(0.0, 0.1, 2.0, 0.5, v0);
    EXPECT_NE(closed.outcome, Outcome::rolling_precession);
    EXPECT_EQ(to_string(whirlbench::impact_sequence(0.0, 0.1, 0.0, 2.0, 0.5, v0).outcome),
              to_string(closed.outcome))
        << v0;
  }
}

TEST(RollingCondition, FewerStartsRollAsEtaRises) {
  // Q = mu (1 + X) u0 / (1 - X) falls as eta rises, so a start that rolls at a larger eta rolls
  // at every smaller one (and, for some starts, not conversely).
  const std::vector<double> etas = {0.001, 0.01, 0.05, 0.2, 0.6};
  int lost_by_rising_eta = 0;
  for (double u0 : {0.1, 0.5, 1.5}) {
    for (int i = 0; i <= 20; ++i) {
      const double v0 = -2.0 + 0.2 * i;
      for (std::size_t k = 1; k < etas.size(); ++k) {
        const auto lo = whirlbench::undamped_evolution(0.2, etas[k - 1], 1.5, u0, v0);
        const auto hi = whirlbench::undamped_evolution(0.2, etas[k], 1.5, u0, v0);
        EXPECT_GT(lo.friction_sum, hi.friction_sum);
        if (hi.outcome == Outcome::rolling_precession) {
          EXPECT_EQ(lo.outcome, Outcome::rolling_precession) << u0 << " " << v0;
        }
        lost_by_rising_eta +=
            lo.outcome == Outcome::rolling_precession && hi.outcome != Outcome::rolling_precession;
      }
    }
  }
  EXPECT_GT(lost_by_rising_eta, 0);
}

TEST(RollingCondition, ImpactsBeforeContactFollowTheGeometricDecay) {
  for (double eta : {0.001, 0.01, 0.1, 0.5}) {
    for (double u0 : {0.1, 1.0}) {
      const long n = whirlbench::undamped_impacts_to_contact(eta, u0, kUMin);
      const auto it = whirlbench::impact_sequence(0.2, eta, 0.0, 2.0, u0, 0.5);
      // The iterated u is X^p u0 up to the rounding of p flights and multiplications: the counts
      // can differ only if ln(u_min / u0) / ln X is that close to an integer, which none of these
      // starts is (checked), so they must be equal.
      const double k = std::log(kUMin / u0) / std::log(whirlbench::restitution_coefficient(eta));
      ASSERT_GT(std::abs(k - std::round(k)), 1e-9) << eta << " " << u0;
      EXPECT_EQ(it.impacts, n) << eta << " " << u0;
    }
  }
  // Larger eta reaches contact in far fewer impacts: 5868 at eta = 0.001 and 16 at eta = 0.5
  // (u0 = 1, u_min = 1e-8).
  EXPECT_GT(whirlbench::undamped_impacts_to_contact(0.001, 1.0, kUMin),
            100 * whirlbench::undamped_impacts_to_contact(0.5, 1.0, kUMin));
}

TEST(RollingCondition, RefusesBadInput) {
  EXPECT_THROW(whirlbench::undamped_evolution(-0.1, 0.1, 2.0, 0.5, 0.0),
               whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::undamped_evolution(0.2, 1.0, 2.0, 0.5, 0.0),
               whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::undamped_evolution(0.2, 0.1, 0.0, 0.5, 0.0),
               whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::undamped_evolution(0.2, 0.1, 2.0, 0.0, 0.0),
               whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::undamped_evolution(0.2, 0.1, 2.0, 0.5, NAN),
               whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::undamped_impacts_to_contact(0.0, 1.0, kUMin),
               whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::undamped_impacts_to_contact(0.1, 1.0, 0.0),
               whirlbench::InvalidParameter);
}

}  // namespace
