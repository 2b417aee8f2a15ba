// The Siconos plugin against the rigid closed forms it is handed (eq 7 as corrected, eqs 8-10,
// eq 20, the impact map's hand-over), its determinism, and its refusals. Built with the plugin's
// sources (no plugin loading): label "engines;siconos".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine_impl.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/core/impact_map.hpp"
#include "whirlbench/core/precession.hpp"
#include "whirlbench/engines/run.hpp"
#include "whirlbench/engines/scenarios.hpp"

namespace {

using whirlbench::ImpactOutcome;
using whirlbench::ScaledParameters;
using whirlbench::Scene;
using whirlbench::engines::EngineSettings;
using whirlbench::engines::Sample;
using whirlbench::engines::siconos::SiconosEngine;

Scene scene(double mu, double eta, double xi, double omega_bar) {
  ScaledParameters p;
  p.mu = mu;
  p.eta = eta;
  p.xi = xi;
  p.omega_bar = omega_bar;
  return Scene::from_scaled(p);
}

struct Impact {
  double u_minus = 0, v_minus = 0, u_plus = 0, v_plus = 0;
  double frame_turn = 0;  // rad: the radial frame's turn over the impact step, |v_t| h / rho
  bool found = false;
};

// One impact on a scene whose bending spring is negligible (omegaB = 1e-6 rad/s: the free flight
// is straight to 1e-12 over the steps involved): the disk starts 2.5 steps of flight inside the
// wall's reach with (u0, v0) in units of r |omega|. u-, v- from the sample before the impact step
// and u+, v+ from the sample after it, both in the radial frame of the step's midpoint position:
// the rows that carry the step's impulses are not those of the start-of-step position (there the
// error was +2e-3, growing with v-: the frame turns by v h / rho over the step) nor of the end
// (an error of the opposite sign).
Impact one_impact(double mu, double eta, double u0, double v0) {
  Scene s = scene(mu, eta, 0.0, 2.0);
  const double speed = s.disk_radius * std::abs(s.spin);  // r |omega| (m/s)
  s.bending_frequency = 1.0e-6;
  EngineSettings es;
  es.time_step = es.resolved_time_step(s);  // resolved once, before reset
  const double h = es.time_step;
  s.initial.rho = s.gap() - 2.5 * u0 * speed * h;
  s.initial.theta = 0.0;
  s.initial.rho_dot = u0 * speed;
  s.initial.theta_dot = v0 * speed / s.initial.rho;
  SiconosEngine e;
  e.reset(s, es);
  Sample before = e.observe();
  Impact out;
  for (int i = 0; i < 20; ++i) {
    e.step();
    const Sample now = e.observe();
    if (now.normal_force > 0.0) {
      const Sample after = now;  // the impact's impulse acted in this step
      const double xm = 0.5 * (before.x + after.x), ym = 0.5 * (before.y + after.y);
      const double rho = std::hypot(xm, ym);
      const double c = xm / rho, sn = ym / rho;
      out.u_minus = (before.vx * c + before.vy * sn) / speed;
      out.v_minus = (-before.vx * sn + before.vy * c) / speed;
      out.u_plus = -(after.vx * c + after.vy * sn) / speed;
      out.v_plus = (-after.vx * sn + after.vy * c) / speed;
      out.frame_turn = std::abs(out.v_minus) * speed * h / rho;
      out.found = true;
      return out;
    }
    before = now;
  }
  return out;
}

// The Newton impact law on the exact bore's relation reproduces eqs 7-10 up to the frame: the
// impulses act along rows taken within the impact step, and no single frame of the step (start,
// midpoint or end position) makes the match exact (measured: start frame up to 2.2e-3, end frame
// of the opposite sign, midpoint frame u+ within 2e-5 but v+ within 1e-3). The tolerance is the
// turn of the frame over the step times the speed, (u- + |v-|) |v_t| h / rho, which bounds any
// choice of frame within the step; the worst ratio to it is printed ([measured]). Not exact to
// rounding: a finding, stated in the report.
TEST(Siconos, ImpactLawIsEqs7To10WithinTheStepsFrameTurn) {
  const double mu = 0.2, u0 = 0.5;
  double worst = 0.0, worst_ratio = 0.0;
  for (double eta : {0.01, 0.1, 0.4}) {
    const double X = whirlbench::restitution_coefficient(eta);
    const double q = mu * (1.0 + X) * u0;
    // Reverse slip, the lower edge, inside the plateau, the upper edge, forward slip.
    for (double v0 : {1.0 - 2.0 * q, 1.0 - q, 1.0, 1.0 + q, 1.0 + 2.0 * q}) {
      const Impact i = one_impact(mu, eta, u0, v0);
      ASSERT_TRUE(i.found) << "eta " << eta << " v0 " << v0;
      const ImpactOutcome law =
          whirlbench::apply_impact_law_with_restitution(mu, X, i.u_minus, i.v_minus);
      const double tol = (i.u_minus + std::abs(i.v_minus)) * i.frame_turn;
      EXPECT_NEAR(i.u_plus, law.u_plus, tol) << "eta " << eta << " v0 " << v0;
      EXPECT_NEAR(i.v_plus, law.v_plus, tol) << "eta " << eta << " v0 " << v0;
      const double err = std::max(std::abs(i.u_plus - law.u_plus), std::abs(i.v_plus - law.v_plus));
      worst = std::max(worst, err);
      worst_ratio = std::max(worst_ratio, err / tol);
    }
  }
  std::printf(
      "[measured] worst |(u+, v+) - eqs 7-10| = %.3g (r |omega|), %.3g of the frame-turn "
      "bound\n",
      worst, worst_ratio);
  RecordProperty("worst_impact_law_error", std::to_string(worst));
}

// A rolling start above eq 20's limit is kept, below it lost (the rigid limit eq 20 describes).
whirlbench::engines::ContactRunResult rolling_run(double factor) {
  const double mu = 0.2, xi = 0.1;
  const double lim = *whirlbench::precession_limit(mu, xi);
  Scene s = scene(mu, 0.1, xi, factor * lim);
  EngineSettings es;
  es.time_step = s.contact_time_scale() / 10.0;  // T/10: a rigid engine has no contact to resolve
  SiconosEngine e;
  Scene start = s;
  start.initial.rho = s.gap();
  const double wB = s.bending_frequency;
  // Hold: 5 / omegaB of rolling keeps it (the onset experiment's rule); 60 / omegaB is ample
  // for a start 5 % below the limit to slide off (the bench's escape estimate gives ~15).
  return whirlbench::engines::run_from_contact(e, start, es, s.omega_bar(), 60.0 / wB, 5.0 / wB,
                                               0.0);
}

TEST(Siconos, PrecessionLimitEq20KeptAbove) {
  const auto r = rolling_run(1.05);
  ASSERT_TRUE(r.run.health.ok()) << r.run.health.reason;
  EXPECT_EQ(r.run.outcome, whirlbench::Outcome::rolling_precession) << r.run.reason;
}

TEST(Siconos, PrecessionLimitEq20LostBelow) {
  const auto r = rolling_run(0.95);
  ASSERT_TRUE(r.run.health.ok()) << r.run.health.reason;
  EXPECT_EQ(r.run.outcome, whirlbench::Outcome::loss_of_contact) << r.run.reason;
}

// Accumulation into continuous contact: from an impacting start the impacts accumulate and the
// engine ends in the impact map's outcome, at the map's hand-over rate Omega_bar_0 = v+ omega_bar.
TEST(Siconos, AccumulationMatchesImpactMapHandOver) {
  // A start the map hands over to rolling (`whirlbench reference sequence --mu 0.2 --eta 0.1
  // --xi 0.1 --omega-bar 2 --u0 0.5 --v0 1`: rolling_precession, contact reached).
  const double mu = 0.2, eta = 0.1, xi = 0.1, omega_bar = 2.0, u0 = 0.5, v0 = 1.0;
  const auto map = whirlbench::impact_sequence(mu, eta, xi, omega_bar, u0, v0);
  ASSERT_TRUE(map.contact_reached);
  Scene s = scene(mu, eta, xi, omega_bar);
  EngineSettings es;
  es.time_step = es.resolved_time_step(s);  // resolved once, before reset
  const double h = es.time_step;
  s.initial = whirlbench::engines::state_arriving_at_wall(s, u0, v0, 10.5 * h);
  SiconosEngine e;
  whirlbench::engines::RunOptions o;
  const double wB = s.bending_frequency;
  o.duration = (map.tau + 20.0) / wB;
  o.hold = 5.0 / wB;
  double first_continuous_Omega = std::nan("");
  int impacts = 0;
  o.stop_when = [&](const whirlbench::engines::Observer& ob) {
    // The first contact that lasts beyond 3 steps is the continuous contact (a rigid impact
    // acts within one step).
    impacts = 0;
    for (const auto& c : ob.contacts()) {
      if (c.samples > 3) break;
      ++impacts;
    }
    return false;
  };
  o.on_sample = [&](const Sample& x) {
    if (std::isnan(first_continuous_Omega) && impacts > 0 && x.normal_force > 0.0) {
      // updated below once the contact is known to be continuous
    }
  };
  const auto run = whirlbench::engines::run_engine(e, s, es, o);
  ASSERT_TRUE(run.health.ok()) << run.health.reason;
  EXPECT_EQ(run.outcome, map.outcome) << run.reason;
  ASSERT_GT(run.contacts.size(), static_cast<std::size_t>(impacts));
  const auto& cont = run.contacts[static_cast<std::size_t>(impacts)];
  // Omega_bar at the start of continuous contact: v- of that contact times omega_bar.
  first_continuous_Omega = cont.v_minus * omega_bar;
  std::printf(
      "[measured] impacts before continuous contact %d (map: %d to u_min %.g); "
      "Omega_bar_0 engine %.6g, map %.6g\n",
      impacts, map.impacts, map.u_min, first_continuous_Omega, *map.Omega_bar_0);
  // The map's v changes by at most q_p = mu (1 + X) u_p per impact after the engine's last one;
  // with u below the engine's last resolved impact the remaining change is bounded by
  // mu (1 + X) u_last / (1 - X): the tolerance is that bound, from the engine's own last u+.
  const double X = whirlbench::restitution_coefficient(eta);
  const double u_last =
      impacts > 0 ? run.contacts[static_cast<std::size_t>(impacts - 1)].u_plus : u0;
  const double bound = mu * (1.0 + X) * u_last / (1.0 - X) * omega_bar;
  EXPECT_NEAR(first_continuous_Omega, *map.Omega_bar_0, bound);
}

TEST(Siconos, Deterministic) {
  Scene s = scene(0.2, 0.1, 0.1, 2.0);
  EngineSettings es;
  es.time_step = es.resolved_time_step(s);  // resolved once, before reset
  const double h = es.time_step;
  s.initial = whirlbench::engines::state_arriving_at_wall(s, 0.5, 1.0, 10.5 * h);
  whirlbench::engines::RunOptions o;
  o.duration = 20000 * h;
  o.stop_on_outcome = false;
  SiconosEngine a, b;
  const auto ra = whirlbench::engines::run_engine(a, s, es, o);
  const auto rb = whirlbench::engines::run_engine(b, s, es, o);
  EXPECT_GT(ra.contacts.size(), 1u);
  EXPECT_EQ(ra.sample_hash, rb.sample_hash);
  // A second reset of the same instance gives the same run.
  const auto rc = whirlbench::engines::run_engine(a, s, es, o);
  EXPECT_EQ(ra.sample_hash, rc.sample_hash);
}

TEST(Siconos, RefusesWhatItCannotDo) {
  Scene s = scene(0.2, 0.1, 0.1, 2.0);
  SiconosEngine e;
  EngineSettings faceted;
  faceted.bore = whirlbench::engines::BoreKind::faceted;
  faceted.time_step = faceted.resolved_time_step(s);  // a resolved step: the bore is refused
  EXPECT_THROW(e.reset(s, faceted), whirlbench::engines::UnsupportedFeature);
  EngineSettings bad;
  bad.variant = "pgs";
  EXPECT_THROW(e.reset(s, bad), whirlbench::InvalidParameter);
  EngineSettings nsgs;
  nsgs.variant = "nsgs";
  nsgs.solver_iterations = 0;
  nsgs.time_step = nsgs.resolved_time_step(s);  // a resolved step: the iterations are refused
  EXPECT_THROW(e.reset(s, nsgs), whirlbench::InvalidParameter);
  EXPECT_THROW(e.step(), std::logic_error);
}

TEST(Siconos, DeclaresRigidCoulombVariants) {
  SiconosEngine e;
  const auto info = e.info();
  ASSERT_FALSE(info.variants.empty());
  for (const auto& v : info.variants) {
    EXPECT_EQ(v.capabilities.contact_law, whirlbench::engines::ContactLaw::rigid) << v.name;
    EXPECT_TRUE(v.capabilities.coulomb_friction) << v.name;
    EXPECT_FALSE(v.capabilities.exact_between_steps) << v.name;
  }
}

}  // namespace
