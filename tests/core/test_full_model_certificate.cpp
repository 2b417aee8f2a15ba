// Purpose: the stick certificate's cheap pre-test (core/src/full_model/stick.cpp) must never
// change its answer. certain_rolling_margin first compares a lower bound on the stick phase's
// energy excess with the excess from which the margin is <= 0 (found once per run by bisection)
// and only then computes the full margin; the two must agree in sign on every state, and in
// value where the certificate holds, or the integrator would declare rolling precession at a
// different step than the full computation does.
// Internal: includes the integrator's private header.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../../core/src/full_model/model.hpp"
#include "support/scenes.hpp"

namespace whirlbench {
namespace {

using full_model_detail::ContactRhs;
using full_model_detail::Vec;

ContactRhs stick_rhs(const ScaledParameters& p) {
  ContactRhs r;
  r.xi = p.xi;
  r.omega_bar = p.omega_bar;
  r.kappa = p.kappa;
  r.damping = 2.0 * p.eta * std::sqrt(p.kappa);
  r.mu = p.mu;
  r.stick = true;
  return r;
}

// States around the static penetration of rolling, from far outside the certified set to a hair
// around its edge (where the pre-test's bound is closest to the threshold), for the scenes of
// BM_Simulate, the CLI's rolling case and a stiffer, a softer and a nearly frictionless one.
TEST(FullModelCertificate, PreTestNeverChangesTheAnswer) {
  const ScaledParameters scenes[] = {test::params(0.2, 0.015, 0.01, 3.0, 1.0e4),
                                     test::params(0.2, 0.005, 0.1, 1.7391304347826089, 1.0e4),
                                     test::params(0.5, 0.1, 0.05, 2.0, 1.0e6),
                                     test::params(0.3, 0.2, 0.0, 1.2, 1.0e2),
                                     test::params(1.0e-3, 0.01, 0.01, 3.0, 1.0e4)};
  std::mt19937_64 gen(20261218);
  int certified = 0, refused = 0, refused_near_edge = 0;
  for (const ScaledParameters& p : scenes) {
    const ContactRhs r = stick_rhs(p);
    const full_model_detail::RollingCertificate c = full_model_detail::rolling_certificate(r);
    if (!c.possible) continue;
    const double delta_eq = c.rho_eq - 1.0;
    // The radial scale of the threshold: |rho - rho_eq| ~ sqrt(2 D / (1 + kappa)).
    const double span = std::sqrt(2.0 * c.excess_limit / (1.0 + p.kappa));
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int i = 0; i < 20000; ++i) {
      // Scales from 1e-3 to 3 times the threshold's span, on a logarithmic grid.
      const double scale = span * std::pow(10.0, -3.0 + 3.5 * (i % 100) / 100.0);
      const Vec y{delta_eq + scale * unit(gen), scale * std::sqrt(1.0 + p.kappa) * unit(gen), 0.0,
                  p.omega_bar};
      const double fast = full_model_detail::certain_rolling_margin(r, c, y, 1.0e-10, 1.0e-13);
      const double full = full_model_detail::full_rolling_margin(r, c, y, 1.0e-10, 1.0e-13);
      ASSERT_EQ(fast > 0.0, full > 0.0) << "delta " << y[0] << " rho' " << y[1];
      if (full > 0.0) {
        ASSERT_EQ(fast, full);
        ++certified;
      } else {
        ++refused;
        if (scale > 0.5 * span && scale < 2.0 * span) ++refused_near_edge;
      }
    }
  }
  // Both answers occur, and many refusals lie near the edge, where a bound that is too high
  // would refuse a state the full margin certifies.
  EXPECT_GT(certified, 10000);
  EXPECT_GT(refused, 10000);
  EXPECT_GT(refused_near_edge, 1000);
}

}  // namespace
}  // namespace whirlbench
