// Purpose: check the Scene's validation (every bad field is rejected with its name, value and
// valid range) and that the dimensionless groups and the scaled constructor are consistent.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/scene.hpp"

namespace {

using whirlbench::InvalidParameter;
using whirlbench::Scene;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A scene with a reachable initial state.
Scene valid_scene() {
  Scene s;
  s.initial.rho = 0.05;
  return s;
}

struct BadField {
  const char* parameter;              // the name the error must carry
  std::function<void(Scene&)> spoil;  // makes the scene invalid
};

TEST(Scene, DefaultSceneIsValid) {
  EXPECT_NO_THROW(whirlbench::validate(Scene{}));
  EXPECT_NO_THROW(whirlbench::validate(valid_scene()));
  EXPECT_NO_THROW(whirlbench::validate(whirlbench::ScaledParameters{}));
}

TEST(Scene, EveryBadFieldIsRejectedByName) {
  const std::vector<BadField> bad = {
      {"mass", [](Scene& s) { s.mass = 0.0; }},
      {"mass", [](Scene& s) { s.mass = -1.0; }},
      {"mass", [](Scene& s) { s.mass = kNaN; }},
      {"mass", [](Scene& s) { s.mass = kInf; }},
      {"disk_radius", [](Scene& s) { s.disk_radius = 0.0; }},
      {"disk_radius", [](Scene& s) { s.disk_radius = kNaN; }},
      {"bore_radius", [](Scene& s) { s.bore_radius = -0.6; }},
      {"bore_radius", [](Scene& s) { s.bore_radius = s.disk_radius; }},  // r >= R
      {"bore_radius", [](Scene& s) { s.bore_radius = 0.4; }},
      {"contact_stiffness", [](Scene& s) { s.contact_stiffness = 0.0; }},
      {"contact_stiffness", [](Scene& s) { s.contact_stiffness = kInf; }},
      {"contact_damping", [](Scene& s) { s.contact_damping = 1.0; }},  // eta outside [0, 1)
      {"contact_damping", [](Scene& s) { s.contact_damping = -0.01; }},
      {"contact_damping", [](Scene& s) { s.contact_damping = kNaN; }},
      {"friction", [](Scene& s) { s.friction = -0.1; }},
      {"friction", [](Scene& s) { s.friction = kInf; }},
      {"spin", [](Scene& s) { s.spin = 0.0; }},
      {"spin", [](Scene& s) { s.spin = 4.0; }},  // omega < 0 is the convention
      {"spin", [](Scene& s) { s.spin = -kInf; }},
      {"spin", [](Scene& s) { s.spin = kNaN; }},
      {"bending_frequency", [](Scene& s) { s.bending_frequency = 0.0; }},
      {"bending_damping", [](Scene& s) { s.bending_damping = 1.0; }},  // xi outside [0, 1)
      {"bending_damping", [](Scene& s) { s.bending_damping = -0.5; }},
      {"initial.rho", [](Scene& s) { s.initial.rho = -0.01; }},
      {"initial.rho", [](Scene& s) { s.initial.rho = kNaN; }},
      {"initial.rho", [](Scene& s) { s.initial.rho = s.bore_radius; }},
      {"initial.theta", [](Scene& s) { s.initial.theta = kInf; }},
      {"initial.rho_dot", [](Scene& s) { s.initial.rho_dot = kNaN; }},
      {"initial.theta_dot", [](Scene& s) { s.initial.theta_dot = -kInf; }},
  };
  for (const auto& b : bad) {
    Scene s = valid_scene();
    b.spoil(s);
    SCOPED_TRACE(b.parameter);
    try {
      whirlbench::validate(s);
      ADD_FAILURE() << "accepted a bad " << b.parameter;
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.parameter(), b.parameter);
      const std::string what = e.what();
      EXPECT_NE(what.find(b.parameter), std::string::npos) << what;
      EXPECT_NE(what.find(e.value()), std::string::npos) << what;
      EXPECT_FALSE(e.valid_range().empty());
      EXPECT_NE(what.find(e.valid_range()), std::string::npos) << what;
    }
  }
}

TEST(Scene, ErrorMessageStatesValueAndRange) {
  Scene s = valid_scene();
  s.contact_damping = 1.25;
  try {
    whirlbench::validate(s);
    FAIL() << "accepted eta = 1.25";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.value(), "1.25");
    EXPECT_EQ(e.valid_range(), "[0, 1)");
  }
}

TEST(Scene, ScaledParametersValidation) {
  const std::vector<std::pair<const char*, std::function<void(whirlbench::ScaledParameters&)>>>
      bad = {
          {"mu", [](auto& p) { p.mu = -1.0; }},
          {"eta", [](auto& p) { p.eta = 1.0; }},
          {"xi", [](auto& p) { p.xi = kNaN; }},
          {"omega_bar", [](auto& p) { p.omega_bar = 0.0; }},
          {"kappa", [](auto& p) { p.kappa = -1.0; }},
          {"radius_ratio", [](auto& p) { p.radius_ratio = kInf; }},
      };
  for (const auto& [name, spoil] : bad) {
    whirlbench::ScaledParameters p;
    spoil(p);
    try {
      whirlbench::validate(p);
      ADD_FAILURE() << "accepted a bad " << name;
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.parameter(), name);
    }
  }
}

TEST(Scene, FromScaledRoundTrips) {
  const whirlbench::ScaledParameters p{
      .mu = 0.35, .eta = 0.07, .xi = 0.12, .omega_bar = 3.3, .kappa = 2.5e4, .radius_ratio = 4.0};
  const whirlbench::SiReference si{.mass = 2.0, .gap = 0.05, .bending_frequency = 7.0};
  const Scene s = Scene::from_scaled(p, si);
  EXPECT_NO_THROW(whirlbench::validate(s));
  EXPECT_LT(s.spin, 0.0);  // the convention
  EXPECT_DOUBLE_EQ(s.gap(), si.gap);
  const auto back = s.scaled();
  EXPECT_DOUBLE_EQ(back.mu, p.mu);
  EXPECT_DOUBLE_EQ(back.eta, p.eta);
  EXPECT_DOUBLE_EQ(back.xi, p.xi);
  EXPECT_NEAR(back.omega_bar, p.omega_bar, 1e-14 * p.omega_bar);
  EXPECT_NEAR(back.kappa, p.kappa, 1e-12 * p.kappa);
  EXPECT_NEAR(back.radius_ratio, p.radius_ratio, 1e-14 * p.radius_ratio);
  // Physical meaning of the groups, from the SI fields: the rim speed r|omega| equals
  // omega_bar (R - r) omegaB, and K = kappa M omegaB^2.
  EXPECT_NEAR(s.disk_radius * std::abs(s.spin), p.omega_bar * si.gap * si.bending_frequency, 1e-13);
  EXPECT_NEAR(s.contact_stiffness, p.kappa * si.mass * 49.0, 1e-9);
}

TEST(Scene, DerivedGroups) {
  Scene s = valid_scene();
  s.friction = 0.2;
  s.bending_damping = 0.1;
  // alpha = xi/mu = 0.5, beta = sqrt(1.25).
  EXPECT_DOUBLE_EQ(s.alpha(), 0.5);
  EXPECT_DOUBLE_EQ(s.beta(), std::sqrt(1.25));
  s.friction = 0.0;
  EXPECT_TRUE(std::isinf(s.alpha()));
  // c = 2 eta sqrt(M K): at eta = 1 it is the critical damping 2 sqrt(M K).
  s.contact_damping = 0.5;
  s.mass = 4.0;
  s.contact_stiffness = 100.0;
  EXPECT_DOUBLE_EQ(s.contact_damping_coefficient(), 20.0);
  EXPECT_DOUBLE_EQ(s.contact_time_scale(), std::acos(-1.0) * 0.2);
}

TEST(Scene, FromScaledRejectsBadReference) {
  whirlbench::SiReference si;
  si.gap = 0.0;
  EXPECT_THROW(Scene::from_scaled({}, si), InvalidParameter);
  whirlbench::ScaledParameters p;
  p.eta = 1.0;
  EXPECT_THROW(Scene::from_scaled(p), InvalidParameter);
}

}  // namespace
