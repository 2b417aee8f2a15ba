// Purpose: the full-model integrator's own properties: its error against a tighter tolerance,
// a true stick phase (slip exactly zero, friction strictly inside the cone), invariants along the
// trajectory (friction never works against the slip... in its favour, N >= 0, conserved quantities
// without dissipation), re-entry into contact outside the wall found against an independent
// Odeint solution, resumability (advance_to gives the run's events exactly), every outcome, and
// the rejection of bad input.
#include <gtest/gtest.h>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "support/dense_root.hpp"
#include "support/near.hpp"
#include "support/scenes.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/full_model.hpp"
#include "whirlbench/core/outcome.hpp"

namespace whirlbench {
namespace {

using test::params;
using test::simulate_from_impact;

// A sequence of impacts with stick-slip in several of them, ending in rolling precession.
ScaledParameters impacting() {
  return params(0.2, 0.1, 0.1, 2.0, 1.0e4);
}

TEST(FullModel, ErrorAgainstTighterToleranceIsBoundedByTheTolerance) {
  const ScaledParameters p = impacting();
  const ModelState s0 = state_before_impact(p, 1.0, 0.5);
  auto run_at = [&](double rtol) {
    IntegratorOptions o;
    o.rtol = rtol;
    o.atol = rtol * 1.0e-3;
    o.tau_max = 3.0;  // the impacts and the start of the final, sticking contact
    FullModel m(p, s0, o);
    m.advance_to(o.tau_max);
    return std::make_pair(m.contacts(), m.state());
  };
  const auto [c10, s10] = run_at(1.0e-10);
  const auto [c12, s12] = run_at(1.0e-12);
  const auto [c8, s8] = run_at(1.0e-8);
  ASSERT_EQ(c10.size(), c12.size());
  ASSERT_EQ(c8.size(), c12.size());
  ASSERT_GE(c12.size(), 9u);
  IntegratorOptions o10;
  FullModel counter(p, s0, o10);
  counter.advance_to(3.0);
  // Bound: each accepted step commits a local error of at most rtol relative to the state's
  // scale (O(1) here); the contact oscillator is neutrally stable, so errors add at worst
  // linearly: |error| <= rtol x steps. The 1e-12 run's own error is 100 times smaller.
  const double bound = 1.0e-10 * static_cast<double>(counter.steps());
  double worst10 = 0.0, worst8 = 0.0;
  for (std::size_t i = 0; i < c12.size(); ++i) {
    for (auto field : {&ContactEvent::tau_onset, &ContactEvent::tau_exit, &ContactEvent::u_minus,
                       &ContactEvent::v_minus, &ContactEvent::u_plus, &ContactEvent::v_plus}) {
      if (!c12[i].ended && (field == &ContactEvent::tau_exit || field == &ContactEvent::u_plus ||
                            field == &ContactEvent::v_plus)) {
        continue;
      }
      worst10 = std::max(worst10, std::abs(c10[i].*field - c12[i].*field));
      worst8 = std::max(worst8, std::abs(c8[i].*field - c12[i].*field));
    }
  }
  worst10 = std::max({worst10, std::abs(s10.x - s12.x), std::abs(s10.y - s12.y),
                      std::abs(s10.vx - s12.vx), std::abs(s10.vy - s12.vy)});
  EXPECT_LT(worst10, bound) << "steps " << counter.steps();
  // The comparison measures the integration error: it grows with the tolerance.
  EXPECT_GT(worst8, 10.0 * worst10);
  std::ostringstream os;
  os << std::scientific << "rtol 1e-10: " << worst10 << ", rtol 1e-8: " << worst8
     << ", bound: " << bound;
  RecordProperty("difference_to_rtol_1e-12", os.str());
}

TEST(FullModel, TrueStickHasZeroSlipAndFrictionInsideTheCone) {
  // Rolling start well above the threshold (eq 20 gives 1.618 for mu = 0.2, xi = 0.1).
  const ScaledParameters p = params(0.2, 0.1, 0.1, 2.0, 1.0e4);
  FullModel m(p, state_in_contact(p, p.omega_bar), IntegratorOptions{});
  for (int i = 1; i <= 200; ++i) {
    m.advance_to(0.1 * i);
    ASSERT_EQ(m.phase(), ContactPhase::stick) << "at tau " << m.tau();
    EXPECT_EQ(m.slip(), 0.0);  // the constraint is held exactly, not approximately
    const double N = m.normal_force();
    EXPECT_GT(N, 0.0);
    EXPECT_LT(std::abs(m.friction_force()), p.mu * N);
    // Steady rolling needs the friction 2 xi omega_bar (eq 17 with Omega' = 0); rho' is zero
    // in the static start, so to the integrator's rounding.
    EXPECT_NEAR(m.friction_force(), 2.0 * p.xi * p.omega_bar, 1.0e-9);
  }
  EXPECT_EQ(m.contacts().size(), 1u);
  EXPECT_EQ(m.contacts()[0].stick_slip_transitions, 0);
  // The records follow the integration, which may run one step (<= 0.05) ahead of tau().
  EXPECT_GE(m.contacts()[0].time_sticking, 20.0);
  EXPECT_LE(m.contacts()[0].time_sticking, 20.05);
  const ModelResult r = m.run();
  EXPECT_EQ(r.outcome, Outcome::rolling_precession) << r.reason;
}

TEST(FullModel, StickingDuringAnImpact) {
  // v- inside the plateau of eq 9: the slip reaches zero during the impact, sticks, and slips
  // again as N falls to zero before the exit.
  const ScaledParameters p = params(0.3, 0.1, 0.1, 2.0, 1.0e4);
  IntegratorOptions o;
  o.trajectory_interval = 2.0e-5;  // ~1500 samples in the contact (duration ~0.03)
  FullModel m(p, state_before_impact(p, 1.0, 0.9), o);
  int stick_samples = 0;
  double tau = 0.0;
  while (m.contacts().empty() || !m.contacts()[0].ended) {
    tau += 2.0e-5;
    m.advance_to(tau);
    if (m.phase() == ContactPhase::stick) {
      ++stick_samples;
      EXPECT_EQ(m.slip(), 0.0);
      EXPECT_LE(std::abs(m.friction_force()), p.mu * m.normal_force());
    }
  }
  const ContactEvent& c = m.contacts()[0];
  EXPECT_GT(stick_samples, 10);
  EXPECT_GT(c.time_sticking, 0.0);
  EXPECT_EQ(c.stick_slip_transitions, 2);
}

TEST(FullModel, InvariantsAlongTheTrajectory) {
  const ScaledParameters p = impacting();
  IntegratorOptions o;
  o.trajectory_interval = 1.0e-3;
  o.rolling_hold = 1.0;
  const ModelResult r = simulate(p, state_before_impact(p, 1.0, 0.5), o);
  ASSERT_EQ(r.outcome, Outcome::rolling_precession) << r.reason;
  ASSERT_GT(r.trajectory.size(), 1000u);
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    const TrajectorySample& s = r.trajectory[i];
    SCOPED_TRACE(testing::Message() << "sample " << i << " at tau " << s.tau);
    EXPECT_NEAR(s.tau, 1.0e-3 * static_cast<double>(i), 1.0e-12);
    EXPECT_GE(s.normal_force, 0.0);
    // Friction never does positive work on the slip.
    EXPECT_LE(s.friction_force * s.slip, 0.0);
    if (s.phase == ContactPhase::stick) {
      EXPECT_EQ(s.slip, 0.0);
    }
    if (s.phase == ContactPhase::slip) {
      EXPECT_NEAR(std::abs(s.friction_force), p.mu * s.normal_force, 1.0e-12 * s.normal_force);
    }
    const double rho = std::hypot(s.state.x, s.state.y);
    if (s.phase == ContactPhase::flight) {
      EXPECT_EQ(s.normal_force, 0.0);
    } else {
      // In contact the disk is at or beyond the wall (onset at rho = 1 exactly, the dense output
      // interpolates to ~1e-12).
      EXPECT_GE(rho, 1.0 - 1.0e-12);
    }
  }
  for (const ContactEvent& c : r.contacts) {
    EXPECT_GE(c.u_minus, 0.0);
    if (c.ended) {
      EXPECT_GT(c.tau_exit, c.tau_onset);
      EXPECT_GT(c.u_plus, 0.0);
      EXPECT_LT(c.u_plus, c.u_minus);  // contact damping and bending take normal energy away
    }
  }
}

TEST(FullModel, ConservativeContactKeepsEnergyAndAngularMomentum) {
  // mu = eta = xi = 0: |z'|^2 + |z|^2 + kappa delta^2 is conserved and so is the angular
  // momentum rho v_t; with the exit at rho = 1 every impact returns (u, v) unchanged.
  const ScaledParameters p = params(0.0, 0.0, 0.0, 1.5, 1.0e4);
  const ModelResult r = simulate_from_impact(p, 0.7, 0.4, 20.0);
  ASSERT_GE(r.contacts.size(), 5u);
  EXPECT_EQ(r.outcome, Outcome::persistent_impacts) << r.reason;
  for (const ContactEvent& c : r.contacts) {
    if (!c.ended) continue;
    // (u-, v-, u+, v+). Tolerance: the integration's global error over one contact (~100 steps
    // at rtol 1e-10).
    EXPECT_CLOSE((std::array{c.u_minus, c.v_minus, c.u_plus, c.v_plus}),
                 (std::array{0.7, 0.4, 0.7, 0.4}), 1.0e-8);
  }
}

// The Kelvin-Voigt force turns compressive again during a flight that started outside the wall:
// an independent Odeint solution of the free oscillator locates the same time.
TEST(FullModel, ReentryOutsideTheWallMatchesOdeint) {
  const ScaledParameters p = params(0.2, 0.1, 0.1, 3.0, 1.0e4);
  const double damping = 2.0 * p.eta * std::sqrt(p.kappa);
  // rho = 1 + 3e-5 moving inward at 0.02 with v_t = 3: H = kappa delta + damping rho' = -0.1 < 0
  // (tensile: a flight), and the centrifugal acceleration ~8 turns it outward after ~2.5e-5.
  const ModelState s0{1.0 + 3.0e-5, 0.0, -0.02, 3.0};
  FullModel m(p, s0, IntegratorOptions{});
  EXPECT_EQ(m.phase(), ContactPhase::flight);
  m.advance_to(0.01);
  ASSERT_GE(m.contacts().size(), 1u);
  const ContactEvent& c = m.contacts()[0];

  using State = std::array<double, 4>;
  namespace odeint = boost::numeric::odeint;
  auto sys = [&](const State& x, State& d, double) {
    d = {x[2], x[3], -2.0 * p.xi * x[2] - x[0], -2.0 * p.xi * x[3] - x[1]};
  };
  auto H = [&](const State& x) {
    const double rho = std::hypot(x[0], x[1]);
    return p.kappa * (rho - 1.0) + damping * (x[0] * x[2] + x[1] * x[3]) / rho;
  };
  auto dense = odeint::make_dense_output(1.0e-13, 1.0e-13, odeint::runge_kutta_dopri5<State>());
  dense.initialize(State{s0.x, s0.y, s0.vx, s0.vy}, 0.0, 1.0e-7);
  double t_reentry = -1.0;
  while (t_reentry < 0.0 && dense.current_time() < 0.01) {
    const auto [t0, t1] = dense.do_step(sys);
    State a, b;
    dense.calc_state(t0, a);
    dense.calc_state(t1, b);
    if (H(a) < 0.0 && H(b) >= 0.0)
      t_reentry = test::dense_output_root(dense, H, t0, t1, H(a), H(b), 100);
  }
  ASSERT_GT(t_reentry, 0.0);
  // Tolerance: H's slope at the root is ~kappa |rho'| + damping rho'' ~ 1e2 and the reference's
  // state error ~1e-13 makes H uncertain by ~1e-9 (kappa times it): ~1e-11 in time; the
  // integrator's root is to full precision on the closed form.
  EXPECT_NEAR(c.tau_onset, t_reentry, 1.0e-10);
  EXPECT_LT(c.u_minus, 0.0);  // it re-enters while still moving inward
}

TEST(FullModel, AdvancingInStepsGivesTheRunsEventsExactly) {
  const ScaledParameters p = impacting();
  const ModelState s0 = state_before_impact(p, 1.0, 0.5);
  IntegratorOptions o;
  o.rolling_hold = 2.0;
  const ModelResult r = simulate(p, s0, o);
  FullModel stepped(p, s0, o);
  const double h = 1.0e-3;
  for (int i = 1; i * h <= r.tau_end; ++i) {
    stepped.advance_to(i * h);
    ASSERT_GE(stepped.normal_force(), 0.0);
  }
  // The integration never depends on where it is observed: the events are bitwise the same.
  ASSERT_GE(stepped.contacts().size(), r.contacts.size() - 1);
  for (std::size_t i = 0; i + 1 < r.contacts.size(); ++i) {
    EXPECT_EQ(stepped.contacts()[i].tau_onset, r.contacts[i].tau_onset);
    EXPECT_EQ(stepped.contacts()[i].tau_exit, r.contacts[i].tau_exit);
    EXPECT_EQ(stepped.contacts()[i].u_plus, r.contacts[i].u_plus);
    EXPECT_EQ(stepped.contacts()[i].v_plus, r.contacts[i].v_plus);
  }
  // And an observation does not depend on the path to it.
  FullModel direct(p, s0, o);
  direct.advance_to(1.2345);
  FullModel walked(p, s0, o);
  for (double t = 0.0; t < 1.2345; t += 0.01) walked.advance_to(t);
  walked.advance_to(1.2345);
  EXPECT_EQ(direct.state().x, walked.state().x);
  EXPECT_EQ(direct.state().vy, walked.state().vy);
  EXPECT_EQ(direct.phase(), walked.phase());
}

TEST(FullModel, EveryOutcome) {
  {
    // Loss of contact: no friction, so nothing drives the orbit; the bending mode wins.
    const ScaledParameters p = params(0.0, 0.1, 0.1, 2.0, 1.0e4);
    const ModelResult r = simulate(p, state_before_impact(p, 1.0, 0.5));
    EXPECT_EQ(r.outcome, Outcome::loss_of_contact) << r.reason;
    EXPECT_EQ(r.final_phase, ContactPhase::flight);
    ASSERT_FALSE(r.contacts.empty());
    EXPECT_TRUE(r.contacts.back().ended);
    EXPECT_EQ(r.tau_end, r.contacts.back().tau_exit);
  }
  {
    const ScaledParameters p = impacting();
    const ModelResult r = simulate(p, state_before_impact(p, 1.0, 0.5));
    EXPECT_EQ(r.outcome, Outcome::rolling_precession) << r.reason;
    EXPECT_EQ(r.final_phase, ContactPhase::stick);
    EXPECT_GT(r.rhs_evaluations, 0);
  }
  {
    // eta = 0, xi = 0: nothing takes normal energy away; the impacts go on for ever.
    const ScaledParameters p = params(0.2, 0.0, 0.0, 1.5, 1.0e4);
    const ModelResult r = simulate_from_impact(p, 1.0, 0.2, 100.0);
    EXPECT_EQ(r.outcome, Outcome::persistent_impacts) << r.reason;
    EXPECT_EQ(r.tau_end, 100.0);
  }
  {
    // xi = 0, omega_bar <= 1: friction cannot raise v_t above 1, the impacts decay (eta > 0).
    const ScaledParameters p = params(0.2, 0.1, 0.0, 0.8, 1.0e4);
    const ModelResult r = simulate(p, state_before_impact(p, 1.0, 0.5));
    EXPECT_EQ(r.outcome, Outcome::grazing_orbit) << r.reason;
  }
  {
    // A long sliding contact (case c of Section 4) stopped early by tau_max: undecided.
    const ScaledParameters p = params(0.2, 0.1, 0.05, 2.0, 1.0e4);
    IntegratorOptions o;
    o.tau_max = 0.5;
    const ModelResult r = simulate(p, state_in_contact(p, 1.5), o);
    EXPECT_EQ(r.outcome, Outcome::undecided) << r.reason;
    EXPECT_EQ(r.final_phase, ContactPhase::slip);
  }
  {
    // The contact limit.
    const ScaledParameters p = params(0.2, 0.0, 0.0, 1.5, 1.0e4);
    IntegratorOptions o;
    o.max_contacts = 3;
    const ModelResult r = simulate(p, state_before_impact(p, 1.0, 0.2), o);
    EXPECT_EQ(r.outcome, Outcome::persistent_impacts) << r.reason;
    EXPECT_EQ(r.contacts.size(), 3u);
    EXPECT_NE(r.reason.find("max_contacts"), std::string::npos);
  }
}

// Rolling precession is declared as soon as it is certain (the stick phase's energy certificate
// in full_model/stick.cpp): whenever run() declares it, continuing the same model for 100 (twice
// the fixed hold the integrator used before the certificate) must keep the disk sticking with no
// new contact event. The grid straddles eq 20 (0.9 to 1.5 times the limit), where sticking is
// temporary and the certificate must not fire, and covers impacts that end in stick-slip chatter.
TEST(FullModel, RollingIsDeclaredOnlyWhenCertainAndItLasts) {
  int certified = 0, not_rolling = 0;
  for (const double mu : {0.1, 0.3}) {
    for (const double xi : {0.05, 0.1}) {
      for (const double eta : {0.005, 0.1}) {
        for (const double factor : {0.9, 1.02, 1.1, 1.5}) {
          for (const double v0 : {0.5, 1.0}) {
            const double ratio = xi / mu;
            const double omega_bar = factor * (ratio + std::sqrt(1.0 + ratio * ratio));  // eq 20
            const ScaledParameters p = params(mu, eta, xi, omega_bar, 1.0e4);
            FullModel model(p, state_before_impact(p, 0.5, v0), IntegratorOptions{});
            const ModelResult r = model.run();
            SCOPED_TRACE(::testing::Message() << "mu " << mu << " xi " << xi << " eta " << eta
                                              << " omega_bar " << omega_bar << " v0 " << v0);
            if (r.outcome != Outcome::rolling_precession) {
              ++not_rolling;
              continue;
            }
            if (r.reason.find("certain") == std::string::npos) continue;
            ++certified;
            const std::size_t n = model.contacts().size();
            for (double tau = r.tau_end + 0.5; tau <= r.tau_end + 100.0; tau += 0.5) {
              model.advance_to(tau);
              ASSERT_EQ(model.phase(), ContactPhase::stick) << "at tau " << tau << ": " << r.reason;
            }
            EXPECT_EQ(model.contacts().size(), n);
          }
        }
      }
    }
  }
  // Both kinds occur on this grid (below the limit contact is lost; above it the disk rolls).
  EXPECT_GT(certified, 8);
  EXPECT_GT(not_rolling, 4);
}

// A copy is an independent model: advancing the copy leaves the original where it was, and both
// continue exactly (bit for bit) as an uncopied model does, rhs evaluations included.
TEST(FullModel, CopiesAreIndependentAndContinueExactly) {
  const ScaledParameters p = impacting();
  const ModelState s0 = state_before_impact(p, 1.0, 0.5);
  FullModel straight(p, s0, IntegratorOptions{});
  FullModel original(p, s0, IntegratorOptions{});
  straight.advance_to(0.7);
  original.advance_to(0.7);
  FullModel copy = original;
  copy.advance_to(3.0);
  EXPECT_EQ(original.tau(), 0.7);
  EXPECT_EQ(original.state().x, straight.state().x);
  EXPECT_EQ(original.rhs_evaluations(), straight.rhs_evaluations());
  straight.advance_to(3.0);
  original.advance_to(3.0);
  for (const FullModel* m : {&original, &copy}) {
    EXPECT_EQ(m->state().x, straight.state().x);
    EXPECT_EQ(m->state().vy, straight.state().vy);
    EXPECT_EQ(m->contacts().size(), straight.contacts().size());
    EXPECT_EQ(m->rhs_evaluations(), straight.rhs_evaluations());
  }
  FullModel assigned(p, s0, IntegratorOptions{});
  assigned = copy;
  assigned.advance_to(5.0);
  EXPECT_EQ(copy.tau(), 3.0);
  straight.advance_to(5.0);
  EXPECT_EQ(assigned.state().y, straight.state().y);
  EXPECT_EQ(assigned.rhs_evaluations(), straight.rhs_evaluations());
}

TEST(FullModel, InitialStates) {
  const ScaledParameters p = impacting();
  const ModelState b = state_before_impact(p, 0.5, -0.25);
  EXPECT_EQ(b.x, 1.0);
  EXPECT_EQ(b.y, 0.0);
  EXPECT_EQ(b.vx, 0.5 * p.omega_bar);
  EXPECT_EQ(b.vy, -0.25 * p.omega_bar);
  // The static radius balances the centrifugal force against bending and contact stiffness.
  const ModelState c = state_in_contact(p, 3.0);
  const double rho = c.x;
  EXPECT_NEAR(9.0 / rho, rho + p.kappa * (rho - 1.0), 1.0e-12 * 9.0);
  EXPECT_EQ(c.vx, 0.0);
  EXPECT_EQ(c.vy, 3.0);
  // Sliding starts as sliding, rolling starts as sticking.
  EXPECT_EQ(FullModel(p, c, IntegratorOptions{}).phase(), ContactPhase::slip);
  EXPECT_EQ(FullModel(p, state_in_contact(p, p.omega_bar), IntegratorOptions{}).phase(),
            ContactPhase::stick);
}

TEST(FullModel, BadInputThrows) {
  const ScaledParameters good = impacting();
  const ModelState s = state_before_impact(good, 1.0, 0.5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto with = [&](auto field, double value) {
    ScaledParameters p = good;
    p.*field = value;
    return p;
  };
  EXPECT_THROW(simulate(with(&ScaledParameters::mu, -0.1), s), InvalidParameter);
  EXPECT_THROW(simulate(with(&ScaledParameters::mu, nan), s), InvalidParameter);
  EXPECT_THROW(simulate(with(&ScaledParameters::eta, 1.0), s), InvalidParameter);
  EXPECT_THROW(simulate(with(&ScaledParameters::eta, -0.01), s), InvalidParameter);
  EXPECT_THROW(simulate(with(&ScaledParameters::xi, 1.0), s), InvalidParameter);
  EXPECT_THROW(simulate(with(&ScaledParameters::omega_bar, 0.0), s), InvalidParameter);
  EXPECT_THROW(simulate(with(&ScaledParameters::kappa, 0.0), s), InvalidParameter);
  EXPECT_THROW(simulate(with(&ScaledParameters::kappa, std::numeric_limits<double>::infinity()), s),
               InvalidParameter);
  EXPECT_THROW(simulate(good, ModelState{nan, 0.0, 0.0, 0.0}), InvalidParameter);
  auto with_option = [&](auto field, auto value) {
    IntegratorOptions o;
    o.*field = value;
    return o;
  };
  EXPECT_THROW(simulate(good, s, with_option(&IntegratorOptions::rtol, 0.0)), InvalidParameter);
  EXPECT_THROW(simulate(good, s, with_option(&IntegratorOptions::atol, -1.0)), InvalidParameter);
  EXPECT_THROW(simulate(good, s, with_option(&IntegratorOptions::tau_max, nan)), InvalidParameter);
  EXPECT_THROW(simulate(good, s, with_option(&IntegratorOptions::max_contacts, 0)),
               InvalidParameter);
  EXPECT_THROW(simulate(good, s, with_option(&IntegratorOptions::trajectory_interval, -1.0)),
               InvalidParameter);
  EXPECT_THROW(state_before_impact(good, -1.0, 0.0), InvalidParameter);
  EXPECT_THROW(state_in_contact(good, 1.0), InvalidParameter);
  EXPECT_THROW(state_in_contact(good, -0.5), InvalidParameter);
  FullModel m(good, s, IntegratorOptions{});
  m.advance_to(0.5);
  EXPECT_THROW(m.advance_to(0.25), InvalidParameter);
  EXPECT_THROW(m.advance_to(nan), InvalidParameter);
  try {
    simulate(with(&ScaledParameters::eta, 1.5), s);
    FAIL() << "no exception";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "eta");
    EXPECT_NE(std::string(e.what()).find("[0, 1)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace whirlbench
