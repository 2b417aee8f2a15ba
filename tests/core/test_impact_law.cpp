// Purpose: prove the law of impact (eqs 7-10, 25 corrected) against a numerical integration of
// the flat-plane Kelvin-Voigt impact with Coulomb friction and true sticking, and show where the
// printed eqs 7 and 25 fail.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "event_integration.hpp"
#include "whirlbench/core/conventions.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"

namespace {

using whirlbench::ImpactRegime;
using whirlbench::testing::EventHit;
using whirlbench::testing::integrate_to_event;
using whirlbench::testing::OdeState;

// Event location with rtol 1e-12 on a smooth oscillation of unit amplitude: the located times and
// the velocities there are good to ~1e-11; 1e-9 leaves a factor 100 of margin.
constexpr double kOdeTol = 1.0e-9;

// Normal contact in units of sqrt(M/K) for time: x'' = -(x + 2 eta x'), force N = x + 2 eta x'.
struct NormalContact {
  double eta;
  void operator()(const OdeState<2>& s, OdeState<2>& d, double) const {
    d[0] = s[1];
    d[1] = -(s[0] + 2.0 * eta * s[1]);
  }
};

struct NumericalRelease {
  double X;         // restitution: exit speed / entry speed
  double duration;  // time to zero force
};

NumericalRelease release_at_zero_force(double eta) {
  const NormalContact sys{eta};
  const auto hit = integrate_to_event<2>(
      sys, OdeState<2>{0.0, 1.0}, 0.0, 10.0 * whirlbench::kPi,
      [eta](const OdeState<2>& s, double) { return s[0] + 2.0 * eta * s[1]; }, -1);
  EXPECT_TRUE(hit.found);
  return {-hit.x[1], hit.t};
}

const std::vector<double> kEtas = {0.0,   0.001, 0.01, 0.05, 0.1,  0.2, 0.3,  0.5,  0.6,  0.7,
                                   0.705, 0.72,  0.75, 0.8,  0.85, 0.9, 0.95, 0.99, 0.999};

TEST(ImpactLaw, RestitutionMatchesNumericalContactReleasedAtZeroForce) {
  for (double eta : kEtas) {
    SCOPED_TRACE(::testing::Message() << "eta = " << eta);
    const NumericalRelease num = release_at_zero_force(eta);
    EXPECT_NEAR(whirlbench::restitution_coefficient(eta), num.X, kOdeTol);
    EXPECT_NEAR(whirlbench::contact_duration(eta), num.duration, kOdeTol);
  }
}

TEST(ImpactLaw, PrintedEq7FailsAboveSqrt2Over2AndHoldsBelow) {
  const double edge = std::sqrt(0.5);
  for (double eta : kEtas) {
    SCOPED_TRACE(::testing::Message() << "eta = " << eta);
    const double printed = whirlbench::restitution_coefficient_printed(eta);
    const double num = release_at_zero_force(eta).X;
    if (eta < edge) {
      EXPECT_NEAR(printed, num, kOdeTol);
    } else {
      // Above the edge the "+ pi" branch adds pi to the release phase: X is far too small.
      EXPECT_GT(std::abs(printed - num), 1.0e-2 * num);
    }
  }
}

TEST(ImpactLaw, PrintedEq25LacksTheDampedFrequencyFactor) {
  for (double eta : kEtas) {
    if (eta >= std::sqrt(0.5)) continue;  // the printed branch is wrong there anyway
    SCOPED_TRACE(::testing::Message() << "eta = " << eta);
    const double printed = whirlbench::contact_duration_printed(eta);
    const double num = release_at_zero_force(eta).duration;
    if (eta == 0.0) {
      EXPECT_NEAR(printed, num, kOdeTol);
    } else {
      // The missing factor 1/sqrt(1 - eta^2) - 1 ~ eta^2/2 is 5e-7 at eta = 0.001, far above
      // the integration error.
      EXPECT_GT(std::abs(printed - num), 0.25 * eta * eta * num);
      // and the printed value is exactly the corrected one times sqrt(1 - eta^2):
      EXPECT_NEAR(printed / std::sqrt(1.0 - eta * eta), num, kOdeTol);
    }
  }
}

TEST(ImpactLaw, ZeroPenetrationReleaseAndItsTangentialImpulse) {
  // Released at zero penetration instead, the tensile part of the force is included; the
  // impulse of |N| is then M V (1 + 2X - X_pen), the notes' check for engines.
  for (double eta : {0.0, 0.05, 0.1, 0.3, 0.6, 0.9}) {
    SCOPED_TRACE(::testing::Message() << "eta = " << eta);
    // State: x, x', integral of |N| dt.
    auto sys = [eta](const OdeState<3>& s, OdeState<3>& d, double) {
      d[0] = s[1];
      const double N = s[0] + 2.0 * eta * s[1];
      d[1] = -N;
      d[2] = std::abs(N);
    };
    whirlbench::testing::OdeSettings settings;
    settings.dt_max = 0.005;  // |N| has a kink at the zero-force point: keep steps short
    const auto hit = integrate_to_event<3>(
        sys, OdeState<3>{0.0, 1.0, 0.0}, 0.0, 10.0 * whirlbench::kPi,
        [](const OdeState<3>& s, double t) { return t == 0.0 ? 1.0 : s[0]; }, -1, settings);
    ASSERT_TRUE(hit.found);
    const double X_pen = whirlbench::restitution_at_zero_penetration(eta);
    EXPECT_NEAR(X_pen, -hit.x[1], kOdeTol);
    const double X = whirlbench::restitution_coefficient(eta);
    // The kink costs the integrator accuracy at one step: 1e-7 measured margin.
    EXPECT_NEAR(1.0 + 2.0 * X - X_pen, hit.x[2], 1.0e-7);
  }
}

// The flat-plane impact with Coulomb friction, tangential velocity v in units of r |omega| and
// time in sqrt(M/K): slipping, v' = -mu N sign(v - 1); sticking, v = 1 (on a flat plane nothing
// drives the contact off the plateau, so it stays stuck). Returns (u+, v+, stuck?).
struct PlaneImpact {
  double u_plus, v_plus;
  bool stuck;
};

PlaneImpact integrate_plane_impact(double mu, double eta, double u_minus, double v_minus) {
  const double slip_sign = v_minus > 1.0 ? 1.0 : -1.0;
  auto slipping = [&](const OdeState<3>& s, OdeState<3>& d, double) {
    const double N = s[0] + 2.0 * eta * s[1];
    d[0] = s[1];
    d[1] = -N;
    d[2] = -mu * N * slip_sign;
  };
  const double t_max = 10.0 * whirlbench::kPi;
  auto force = [eta](const OdeState<3>& s, double t) {
    return t == 0.0 ? 1.0 : s[0] + 2.0 * eta * s[1];
  };
  if (v_minus == 1.0) {
    const auto rel =
        integrate_to_event<3>(slipping, OdeState<3>{0.0, u_minus, v_minus}, 0.0, t_max, force, -1);
    return {-rel.x[1], 1.0, true};
  }
  // Slip phase until either the slip reaches zero or the force does.
  auto slip_or_release = [&](const OdeState<3>& s, double t) {
    const double N = t == 0.0 ? 1.0 : s[0] + 2.0 * eta * s[1];
    const double slip = (s[2] - 1.0) * slip_sign;  // > 0 while slipping
    return std::fmin(N, slip);
  };
  const auto first = integrate_to_event<3>(slipping, OdeState<3>{0.0, u_minus, v_minus}, 0.0, t_max,
                                           slip_or_release, -1);
  EXPECT_TRUE(first.found);
  const double N_end = first.x[0] + 2.0 * eta * first.x[1];
  const double slip_end = (first.x[2] - 1.0) * slip_sign;
  if (N_end <= slip_end) return {-first.x[1], first.x[2], false};  // released while slipping
  // Stuck: v = 1 from here; the normal motion continues to release.
  auto stuck = [eta](const OdeState<3>& s, OdeState<3>& d, double) {
    d[0] = s[1];
    d[1] = -(s[0] + 2.0 * eta * s[1]);
    d[2] = 0.0;
  };
  OdeState<3> x = first.x;
  x[2] = 1.0;
  const auto rel = integrate_to_event<3>(stuck, x, first.t, t_max, force, -1);
  EXPECT_TRUE(rel.found);
  return {-rel.x[1], 1.0, true};
}

struct TangentialCase {
  const char* name;
  double mu, eta, u_minus;
  double v_offset;  // v- = 1 + v_offset * q
  ImpactRegime regime;
};

TEST(ImpactLaw, TangentialMapMatchesCoulombPlaneImpact) {
  // The plateau edges are probed at 1e-6 q inside and outside: the integration decides the
  // regime to ~1e-11, far finer.
  const std::vector<TangentialCase> cases = {
      {"reverse", 0.3, 0.1, 0.8, -2.5, ImpactRegime::reverse_slip},
      {"reverse_backward_spin", 0.2, 0.05, 0.5, -9.0, ImpactRegime::reverse_slip},
      {"stick_low", 0.3, 0.1, 0.8, -0.5, ImpactRegime::stick},
      {"stick_center", 0.3, 0.1, 0.8, 0.0, ImpactRegime::stick},
      {"stick_high", 0.3, 0.1, 0.8, 0.7, ImpactRegime::stick},
      {"forward", 0.3, 0.1, 0.8, 3.0, ImpactRegime::forward_slip},
      {"forward_damped", 0.5, 0.8, 0.3, 1.5, ImpactRegime::forward_slip},
      {"stick_damped", 0.5, 0.8, 0.3, 0.9, ImpactRegime::stick},
      {"edge_low_inside", 0.3, 0.1, 0.8, -(1.0 - 1.0e-6), ImpactRegime::stick},
      {"edge_low_outside", 0.3, 0.1, 0.8, -(1.0 + 1.0e-6), ImpactRegime::reverse_slip},
      {"edge_high_inside", 0.3, 0.1, 0.8, 1.0 - 1.0e-6, ImpactRegime::stick},
      {"edge_high_outside", 0.3, 0.1, 0.8, 1.0 + 1.0e-6, ImpactRegime::forward_slip},
      {"undamped_stick", 0.4, 0.0, 1.0, 0.3, ImpactRegime::stick},
      {"undamped_forward", 0.4, 0.0, 1.0, 1.2, ImpactRegime::forward_slip},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const double X = whirlbench::restitution_coefficient(c.eta);
    const double q = c.mu * (1.0 + X) * c.u_minus;
    const double v_minus = 1.0 + c.v_offset * q;
    const auto law = whirlbench::apply_impact_law(c.mu, c.eta, c.u_minus, v_minus);
    const PlaneImpact num = integrate_plane_impact(c.mu, c.eta, c.u_minus, v_minus);
    EXPECT_EQ(law.regime, c.regime) << to_string(law.regime);
    EXPECT_EQ(num.stuck, c.regime == ImpactRegime::stick);
    EXPECT_NEAR(law.u_plus, num.u_plus, kOdeTol);
    EXPECT_NEAR(law.v_plus, num.v_plus, kOdeTol);
  }
}

TEST(ImpactLaw, PlateauEdgesAreStick) {
  // Exactly on v- = 1 -/+ q the slip reaches zero at release; both formulas give v+ = 1.
  const double mu = 0.25, eta = 0.2, u = 0.5;
  const double X = whirlbench::restitution_coefficient(eta);
  const double q = mu * (1.0 + X) * u;
  for (double v : {1.0 - q, 1.0 + q}) {
    const auto out = whirlbench::apply_impact_law(mu, eta, u, v);
    EXPECT_EQ(out.regime, ImpactRegime::stick);
    EXPECT_NEAR(out.v_plus, 1.0, 1e-15);
  }
}

TEST(ImpactLaw, FrictionlessImpactKeepsTangentialVelocity) {
  for (double v : {-2.0, 0.0, 0.5, 3.0}) {
    const auto out = whirlbench::apply_impact_law(0.0, 0.3, 1.2, v);
    EXPECT_EQ(out.v_plus, v);
  }
}

TEST(ImpactLaw, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(whirlbench::restitution_coefficient(1.0), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::restitution_coefficient(-0.1), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::restitution_coefficient(nan), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::contact_duration(1.5), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::apply_impact_law(-0.1, 0.1, 1.0, 0.0), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::apply_impact_law(0.1, 0.1, -1.0, 0.0), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::apply_impact_law(0.1, 0.1, 1.0, inf), whirlbench::InvalidParameter);
  EXPECT_THROW(whirlbench::apply_impact_law(0.1, 0.1, nan, 0.0), whirlbench::InvalidParameter);
  try {
    whirlbench::restitution_coefficient(1.2);
    FAIL() << "no exception";
  } catch (const whirlbench::InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "eta");
    EXPECT_NE(std::string(e.what()).find("1.2"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("[0, 1)"), std::string::npos);
  }
}

}  // namespace
