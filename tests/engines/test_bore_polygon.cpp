// Purpose: the one faceted bore polygon every engine meshes (engines/bore_polygon.hpp): its
// radial error against the sagitta formula R (1 - cos(pi/N)) and its mean radius against the
// closed form, corners on R, the penetration of a disk beyond its facets, bad input named; and,
// per engine plugin with a faceted bore, that the engine's mesh is that polygon (a disk at rest
// inside the exact circle but beyond a facet's plane is in contact, at the polygon's depth); the
// continuous-contact start on the faceted bore sits at the exact bore's static penetration
// beyond the facet, as the engines see it at reset.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/plugins.hpp"
#include "support/scenes.hpp"
#include "whirlbench/core/conventions.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/engines/bore_polygon.hpp"
#include "whirlbench/engines/registry.hpp"
#include "whirlbench/engines/scenarios.hpp"

namespace {

using namespace whirlbench;
using namespace whirlbench::engines;

TEST(BorePolygon, RadialErrorIsTheSagitta) {
  const double R = 0.6;
  for (int N : {3, 8, 64, 360, 1024}) {
    SCOPED_TRACE("N = " + std::to_string(N));
    const BorePolygon poly(R, N);
    const double s = R * (1.0 - std::cos(kPi / N));
    EXPECT_NEAR(poly.sagitta(), s, 1e-15 * R);
    EXPECT_NEAR(poly.apothem(), R - s, 1e-15 * R);
    // The wall's distance from the axis over a fine azimuth grid: from R at the corners to R - s
    // at the facet centres, never outside the circle. The grid (64 points a facet, a corner and a
    // centre on it) hits both ends; rounding of the cosines allows 1e-15 R.
    double lo = R, hi = 0.0, mean = 0.0;
    const int per = 64, M = per * N;
    for (int i = 0; i < M; ++i) {
      const double theta = 2.0 * kPi * (i + 0.5) / M;  // midpoints: the mean is second order
      const double w = poly.wall_radius(theta);
      lo = std::min(lo, w);
      hi = std::max(hi, w);
      mean += w / M;
    }
    const double w_corner = poly.wall_radius(poly.corner_azimuth(0));
    EXPECT_NEAR(w_corner, R, 1e-15 * R);
    EXPECT_NEAR(poly.wall_radius(poly.facet_azimuth(1)), R - s, 1e-15 * R);
    EXPECT_LE(hi, R * (1.0 + 1e-15));
    EXPECT_GE(lo, R - s - 1e-15 * R);
    // Mean radius: the closed form against the midpoint rule, whose error is (2 pi / (N per))^2
    // / 24 of the curvature of a / cos(phi) (about R): s / (3 per^2) = 8.1e-5 s (measured
    // 8.1e-5 s at N = 64 and 360), bounded by 2e-4 s; and the expansion R - 2 s / 3 to O(N^-4)
    // (s^2 / R at most).
    EXPECT_NEAR(poly.mean_radius(), mean, 2e-4 * s + 1e-15 * R);
    EXPECT_NEAR(poly.mean_radius(), R - 2.0 * s / 3.0, s * s / R);
  }
  // The numbers stated in bore_polygon.hpp: N = 360, R = 0.6 m.
  EXPECT_NEAR(BorePolygon(0.6, 360).sagitta(), 2.28462e-5, 1e-10);
  EXPECT_NEAR(BorePolygon(0.6, 360).sagitta() / 0.6, 3.8e-5, 0.05e-5);
  EXPECT_NEAR(BorePolygon(0.6, 64).sagitta() / 0.6, 1.2e-3, 0.05e-3);
}

TEST(BorePolygon, CornersOnTheCircleAndFacetZeroAtThetaZero) {
  const BorePolygon poly(0.6, 12);
  for (int k = -1; k <= 12; ++k) {
    double x = 0.0, y = 0.0;
    poly.corner(k, x, y);
    EXPECT_NEAR(std::hypot(x, y), 0.6, 1e-15);
    EXPECT_NEAR(std::atan2(y, x), std::remainder(2.0 * kPi * (k + 0.5) / 12, 2.0 * kPi), 1e-14);
  }
  EXPECT_DOUBLE_EQ(poly.facet_azimuth(0), 0.0);
}

TEST(BorePolygon, PenetrationBeyondTheFacets) {
  const double R = 0.6, r = 0.5;
  const BorePolygon poly(R, 36);
  const double a = poly.apothem();
  // Facing facet 0's centre: depth is the distance beyond its plane.
  EXPECT_NEAR(poly.penetration(a - r + 1e-4, 0.0, r), 1e-4, 1e-15);
  EXPECT_DOUBLE_EQ(poly.penetration(a - r - 1e-4, 0.0, r), 0.0);  // clear
  // Facing a corner (azimuth pi / 36): the two facets' planes meet there; the disk's support
  // point along either normal is rho cos(pi/36) + r.
  const double rho = R - r, phi = kPi / 36;
  EXPECT_NEAR(poly.penetration(rho * std::cos(phi), rho * std::sin(phi), r),
              rho * std::cos(phi) + r - a, 1e-15);
  // Just past the nearest facet's edge the neighbour's plane is deeper: it is found.
  const double phi2 = kPi / 36 * 0.99;
  const double x = rho * std::cos(phi2), y = rho * std::sin(phi2);
  const double d1 = x * std::cos(2 * kPi / 36) + y * std::sin(2 * kPi / 36) + r - a;
  const double d0 = x + r - a;
  EXPECT_NEAR(poly.penetration(x, y, r), std::max(d0, d1), 1e-15);
  EXPECT_TRUE(std::isnan(poly.penetration(std::nan(""), 0.0, r)));
}

TEST(BorePolygon, BadInputIsNamed) {
  try {
    BorePolygon(0.6, 2);
    FAIL() << "N = 2 accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("facets"), std::string::npos) << e.what();
  }
  try {
    BorePolygon(-1.0, 12);
    FAIL() << "R = -1 accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("bore_radius"), std::string::npos) << e.what();
  }
}

// The rolling start of the onset experiment (omega_bar 1.05 x eq 20's 1.618 at mu 0.2, xi 0.1;
// kappa 1e4, R = 0.6 m): on the exact bore the disk sits at the static penetration d0 = 1.9e-5 m.
// On the faceted bore it must sit d0 beyond the facet, not d0 + R (1 - cos(pi/N)) (7.4e-4 m at
// N = 64, a wall force 39 times the load). 1e-15 R: the shift is one subtraction on R-sized
// numbers.
Scene rolling_scene() {
  ScaledParameters p = test::documented_parameters(0.2);
  p.omega_bar = 1.05 * 1.618;
  return default_si_scene(p);
}

TEST(BorePolygon, ContactStartSitsAtTheStaticPenetrationBeyondTheFacet) {
  const Scene scene = rolling_scene();
  const double Om = scene.omega_bar();
  const InitialState exact = state_in_contact_si(scene, Om);
  const double d0 = exact.rho - scene.gap();
  ASSERT_GT(d0, 0.0);
  EngineSettings ex;
  const InitialState same = state_in_contact_si(scene, Om, ex);  // exact bore: unchanged
  EXPECT_EQ(same.rho, exact.rho);
  EXPECT_EQ(same.theta_dot, exact.theta_dot);
  for (int N : {64, 256, 1024}) {
    SCOPED_TRACE("N = " + std::to_string(N));
    EngineSettings st;
    st.bore = BoreKind::faceted;
    st.facets = N;
    const InitialState f = state_in_contact_si(scene, Om, st);
    const BorePolygon poly(scene.bore_radius, N);
    const double x = f.rho * std::cos(f.theta), y = f.rho * std::sin(f.theta);
    EXPECT_NEAR(poly.penetration(x, y, scene.disk_radius), d0, 1e-15 * scene.bore_radius);
    EXPECT_NEAR(f.rho * f.theta_dot, exact.rho * exact.theta_dot,
                1e-15 * exact.rho * std::abs(exact.theta_dot));  // the same slip
    EXPECT_EQ(f.rho_dot, exact.rho_dot);
    EXPECT_EQ(f.theta, exact.theta);
  }
}

// ---- Per engine: the faceted mesh is the shared polygon ------------------------------------

// The build tree's engine plugins (support/plugins.hpp).
const Registry& registry() {
  return test::plugin_registry();
}

class EngineBorePolygon : public ::testing::TestWithParam<std::string> {};

// At rest at theta = 0 (facing facet 0's centre) with the disk's surface half a sagitta short of
// the exact circle (d = -s/2) at N = 36 facets (s = 1.4 mm): clear of the exact bore, but s/2
// beyond the inscribed facet's plane. An engine whose mesh is the shared polygon reports the
// contact after one step and a penetration of s/2 (to its own contact resolution of that step:
// h = T/50, the wall pushes the disk back by far less than s/2 in one step; 2 % of s/2). A
// circumscribed mesh (facet centres on R) would see no contact.
TEST_P(EngineBorePolygon, FacetedMeshIsTheSharedPolygon) {
  auto e = registry().create(GetParam());
  Scene scene = test::documented_scene();
  const BorePolygon poly(scene.bore_radius, 36);
  scene.initial = InitialState{scene.gap() - 0.5 * poly.sagitta(), 0.0, 0.0, 0.0};
  // A rigid (impulsive) contact acts only on an approach: the disk moves outward at 0.01 m/s,
  // 6e-7 m in one step, 5e-4 of s/2 (ContactLaw::rigid; a compliant wall pushes at rest).
  if (registry().info(GetParam()).capabilities().contact_law == ContactLaw::rigid) {
    scene.initial.rho_dot = 0.01;
  }
  EngineSettings st;
  st.time_step = scene.contact_time_scale() / 50.0;
  st.bore = BoreKind::faceted;
  st.facets = 36;
  try {
    e->reset(scene, st);
  } catch (const UnsupportedFeature& u) {
    GTEST_SKIP() << GetParam() << " has no faceted bore: " << u.what();
  }
  const Sample s0 = e->observe();
  // The sample at reset, from the engine's own position: float32 rounds 0.1 m to 7.5e-9 m.
  EXPECT_NEAR(s0.penetration, 0.5 * poly.sagitta(), 1e-8) << "at reset";
  e->step();
  const Sample s1 = e->observe();
  EXPECT_GT(s1.contact_points, 0);
  EXPECT_GT(s1.normal_force, 0.0);
  EXPECT_NEAR(s1.penetration, 0.5 * poly.sagitta(), 0.02 * 0.5 * poly.sagitta());
}

// The engine at reset from that start reports the static penetration beyond its facet
// (1e-8 m: float32 rounds positions near 0.1 m to 7.5e-9 m, as above).
TEST_P(EngineBorePolygon, ContactStartOnTheFacetsIsAtTheStaticPenetration) {
  auto e = registry().create(GetParam());
  Scene scene = rolling_scene();
  const double d0 = state_in_contact_si(scene, scene.omega_bar()).rho - scene.gap();
  for (int N : {64, 1024}) {
    SCOPED_TRACE("N = " + std::to_string(N));
    EngineSettings st;
    st.time_step = scene.contact_time_scale() / 50.0;
    st.bore = BoreKind::faceted;
    st.facets = N;
    scene.initial = state_in_contact_si(scene, scene.omega_bar(), st);
    try {
      e->reset(scene, st);
    } catch (const UnsupportedFeature& u) {
      GTEST_SKIP() << GetParam() << " has no faceted bore: " << u.what();
    }
    EXPECT_NEAR(e->observe().penetration, d0, 1e-8);
  }
}

INSTANTIATE_TEST_SUITE_P(Engines, EngineBorePolygon, ::testing::ValuesIn(registry().engine_names()),
                         test::engine_test_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(EngineBorePolygon);

}  // namespace
