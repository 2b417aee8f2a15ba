// Purpose: the observer's health checks measure what the engine's step did. (1) The friction
// power and the slip are taken over the radial frames the step swept (observer.hpp): a contact
// held stuck in the frame at the start of the step, as a velocity-level solver holds it, is not
// seen slipping at the exit of a hard impact, while friction that pushes along the slip in every
// frame still trips friction_positive_work. (2) An engine that declares non-Coulomb friction
// (EngineInfo::coulomb_friction = false) has its friction power and its normal-energy gain with
// friction measured (ModelDeviations), not failed; without friction the energy gain still fails.
// (3) Contact points per step are counted over the samples in contact, and run_engine hands them
// and the deviations to every live RunCollector. (4) Regression, per engine plugin: the default
// suite's evolution cases that the end-of-step frame turned unhealthy for Bullet, Bullet float32
// and ODE (mu 0.5, eta 0.005, omegaB/|omega| 1.15, xi 0.1, u0 1, v0 0 and -1, matched mapping,
// h = T/20, exact bore) end healthy, with the reference integrator's outcome and contact count.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "support/plugins.hpp"
#include "support/samples.hpp"
#include "support/scenes.hpp"
#include "whirlbench/core/full_model.hpp"
#include "whirlbench/engines/observer.hpp"
#include "whirlbench/engines/registry.hpp"
#include "whirlbench/engines/run.hpp"
#include "whirlbench/engines/scaling.hpp"
#include "whirlbench/engines/scenarios.hpp"

namespace {

using namespace whirlbench;
using namespace whirlbench::engines;

using test::observe_stream;
using test::spin_speed;

// A contact driven by a velocity-level solver: at every step the velocity is set in the radial
// frame of the step's start position x_k, v = v_r e_rho(x_k) + v_t e_theta(x_k), then
// x_{k+1} = x_k + h v (what Bullet, ODE and MuJoCo do: contacts found at x_k, solved for v_{k+1},
// positions integrated). The sample after the step reports (x_{k+1}, v) and the friction F that
// acted during it. v_r < 0: the disk leaves the wall fast, as at the exit of a hard impact.
std::vector<Sample> velocity_level_contact(const Scene& sc, double h, int steps, double v_r,
                                           double v_t, double normal, double friction) {
  double x = sc.gap() + 1.0e-5, y = 0.0;
  std::vector<Sample> out;
  for (int k = 0; k <= steps; ++k) {
    const double rho = std::hypot(x, y), c = x / rho, s = y / rho;
    const double vx = v_r * c - v_t * s, vy = v_r * s + v_t * c;
    if (k > 0) {  // k = 0: the sample at reset, its velocity in its own frame
      x += h * vx;
      y += h * vy;
    }
    Sample smp = test::sample_at(sc, k * h, x, y, vx, vy);
    smp.contact_points = 1;
    smp.penetration = 1.0e-5;
    smp.normal_force = normal;
    smp.friction_force = friction;
    out.push_back(smp);
  }
  return out;
}

TEST(ObserverFrictionFrame, StuckInTheStartFrameIsNotSlippingAtAHardExit) {
  const Scene sc = test::documented_scene(0.5);
  const double h = sc.contact_time_scale() / 20.0, ss = spin_speed(sc);
  // Stuck in the start frame (v_t = r |omega|), leaving at 2 m/s with friction 0.5 mu N along
  // +theta (inside the cone). In the end frame the slip is -v_r dtheta = 2 * 3.1e-3 = 6.3e-3 m/s,
  // 31 times the stick threshold (1e-4 r |omega| = 2e-4 m/s) and along the friction: the
  // end-of-step frame alone calls this positive work.
  const auto stream = velocity_level_contact(sc, h, 20, -2.0, ss, 500.0, 0.25 * 500.0);
  const Observer o = observe_stream(sc, stream);
  EXPECT_TRUE(o.health().ok()) << o.health().reason;
  EXPECT_TRUE(o.rolling());
  ASSERT_EQ(o.contacts().size(), 1u);
  EXPECT_NEAR(o.contacts()[0].time_sticking, 20 * h, 1e-12);  // every step after the first
  // The end-frame slip the check no longer trusts is there, far above the threshold.
  const PolarKinematics p =
      polar(stream.back().x, stream.back().y, stream.back().vx, stream.back().vy);
  EXPECT_GT(std::abs(p.tangential_velocity - ss), 20.0 * 1.0e-4 * ss);
}

TEST(ObserverFrictionFrame, FrictionAlongTheSlipInEveryFrameStillTrips) {
  const Scene sc = test::documented_scene(0.5);
  const double h = sc.contact_time_scale() / 20.0, ss = spin_speed(sc);
  const double N = 500.0, F = 0.5 * N;  // sliding at mu N
  // Forward slip of 0.1 r |omega| in the start frame, more in the end frame (v_r < 0 adds to it):
  // friction against it (-mu N) is healthy, along it (+mu N) is positive work in every frame.
  const Observer good =
      observe_stream(sc, velocity_level_contact(sc, h, 20, -2.0, 1.1 * ss, N, -F));
  EXPECT_TRUE(good.health().ok()) << good.health().reason;
  EXPECT_FALSE(good.rolling());
  const Observer bad = observe_stream(sc, velocity_level_contact(sc, h, 20, -2.0, 1.1 * ss, N, +F));
  EXPECT_EQ(bad.health().issue, HealthIssue::friction_positive_work) << bad.health().reason;
  // Reverse slip with the disk arriving (v_r > 0): the two frames' slips differ by v_r dtheta the
  // other way; friction along -theta (with the slip) trips, along +theta does not.
  const Observer bad2 = observe_stream(sc, velocity_level_contact(sc, h, 20, 2.0, 0.9 * ss, N, -F));
  EXPECT_EQ(bad2.health().issue, HealthIssue::friction_positive_work) << bad2.health().reason;
  const Observer good2 =
      observe_stream(sc, velocity_level_contact(sc, h, 20, 2.0, 0.9 * ss, N, +F));
  EXPECT_TRUE(good2.health().ok()) << good2.health().reason;
  // The measured ratio: the smaller of the two frames' powers, here the start frame's
  // F * 0.1 r |omega| / (N r |omega|) = 0.1 mu = 0.05 exactly.
  EXPECT_NEAR(bad.deviations().friction_power_ratio_max, 0.05, 1e-12);
  EXPECT_NEAR(good.deviations().friction_power_ratio_max, -0.05, 1e-12);
}

// Forward slip of 0.1 r |omega| (start frame) while leaving the wall at 2 m/s for 20 steps,
// N = 500 N, friction +250 N = mu N along the slip: positive work for a Coulomb contact.
std::vector<Sample> pushed_along_the_slip(const Scene& sc, double h) {
  return velocity_level_contact(sc, h, 20, -2.0, 1.1 * spin_speed(sc), 500.0, +250.0);
}

TEST(ObserverModelDeviations, NonCoulombFrictionPowerIsMeasuredNotFailed) {
  const Scene sc = test::documented_scene(0.5);
  const double h = sc.contact_time_scale() / 20.0, ss = spin_speed(sc);
  const auto stream = pushed_along_the_slip(sc, h);
  ObserverOptions opt;
  opt.coulomb_friction = false;
  const Observer o = observe_stream(sc, stream, opt);
  EXPECT_TRUE(o.health().ok()) << o.health().reason;
  EXPECT_NEAR(o.deviations().friction_power_ratio_max, 0.05, 1e-12);
  // The friction is at the cone (|F| = mu N): no in-cone slip is recorded.
  EXPECT_TRUE(std::isnan(o.deviations().slip_in_cone_max));
  // Inside the cone (|F| = 0.5 mu N) while slipping 0.1 r |omega| (start frame, the nearer to
  // stick): a Coulomb contact would stick there.
  const Observer in_cone =
      observe_stream(sc, velocity_level_contact(sc, h, 20, -2.0, 1.1 * ss, 500.0, -125.0), opt);
  EXPECT_NEAR(in_cone.deviations().slip_in_cone_max, 0.1, 1e-12);
}

// A synthetic impact: exact free flight reaching the wall (rho = L, theta = 0) at t_c with
// normal speed u0 r |omega|, a contact (force a half sine) until t_e, then exact free flight
// from the wall with normal speed u_plus r |omega| inward.
std::vector<Sample> impact(const Scene& sc, double h, double u0, double u_plus,
                           double depth = 1.0e-4) {
  const double L = sc.gap(), ss = spin_speed(sc);
  const double t_c = 3.3 * h, t_e = t_c + sc.contact_time_scale();
  InitialState in{L, 0.0, u0 * ss, 0.0}, out{L, 0.0, -u_plus * ss, 0.0};
  std::vector<Sample> v;
  for (int n = 0; n * h <= t_e + 20 * h; ++n) {
    const double t = n * h;
    InitialState st;
    Sample s;
    if (t < t_c) {
      st = propagate_free_si(sc, in, t - t_c);
    } else if (t < t_e) {
      const double f = (t - t_c) / (t_e - t_c);
      st = InitialState{L + depth * std::sin(kPi * f), 0.0, 0.0, 0.0};
      s.contact_points = 1;
      s.penetration = st.rho - L;
      s.normal_force = 300.0 * std::sin(kPi * f) + 1.0;
    } else {
      st = propagate_free_si(sc, out, t - t_e);
    }
    s.time = t;
    s.x = st.rho * std::cos(st.theta);
    s.y = st.rho * std::sin(st.theta);
    s.vx = st.rho_dot * std::cos(st.theta);
    s.vy = st.rho_dot * std::sin(st.theta);
    s.spin = sc.spin;
    v.push_back(s);
  }
  return v;
}

// A variant with the engine's own contact law (MuJoCo's or Bullet's "shipped") has a wall much
// softer than the scene's: a 2 cm penetration at 1 m/s is 4x the bound from the scene's K
// (5 (v sqrt(M/K) + M v^2 / (L K)) = 5.05 mm here) and is no tunnelling for it; a penetration
// beyond the disk radius (0.5 m) is tunnelling for every engine.
TEST(ObserverTunnelling, TheBoundFollowsTheEnginesContactLaw) {
  const Scene sc = whirlbench::test::documented_scene(0.0);
  const double h = sc.contact_time_scale() / 20.0;
  ObserverOptions own;
  own.engine_contact_law = true;
  const auto soft = impact(sc, h, 0.5, 0.4, 0.02);
  EXPECT_TRUE(observe_stream(sc, soft, own).health().ok())
      << observe_stream(sc, soft, own).health().reason;
  EXPECT_EQ(observe_stream(sc, soft, ObserverOptions{}).health().issue, HealthIssue::tunnelling);
  const auto through = impact(sc, h, 0.5, 0.4, 1.2 * sc.disk_radius);
  EXPECT_EQ(observe_stream(sc, through, own).health().issue, HealthIssue::tunnelling);
}

TEST(ObserverModelDeviations, EnergyGainWithFrictionIsMeasuredForANonCoulombEngine) {
  const double h = test::documented_scene(0.0).contact_time_scale() / 50.0;
  ObserverOptions non_coulomb;
  non_coulomb.coulomb_friction = false;
  // Restitution 1.3: 30 % beyond the onset speed, far above sqrt(1.05) = 1.025.
  {
    const Scene sc = test::documented_scene(0.2);
    const auto stream = impact(sc, h, 0.5, 0.65);
    const Observer coulomb = observe_stream(sc, stream);
    EXPECT_EQ(coulomb.health().issue, HealthIssue::energy_gain) << coulomb.health().reason;
    const Observer o = observe_stream(sc, stream, non_coulomb);
    EXPECT_TRUE(o.health().ok()) << o.health().reason;
    // (u+ - allowed) / u- with allowed = sqrt(1.05) u- + external: 1.3 - 1.0247 = 0.275 less
    // the external share (the bending spring's pull over one contact duration, 0.03 of u-).
    EXPECT_GT(o.deviations().restitution_excess_max, 0.2);
    EXPECT_LT(o.deviations().restitution_excess_max, 1.3 - std::sqrt(1.05));
  }
  {
    const Scene sc = test::documented_scene(0.0);  // frictionless: a gain is a numerical failure
    const Observer o = observe_stream(sc, impact(sc, h, 0.5, 0.65), non_coulomb);
    EXPECT_EQ(o.health().issue, HealthIssue::energy_gain) << o.health().reason;
  }
  {
    const Scene sc = test::documented_scene(0.2);  // a plain impact: no gain, nothing flagged
    const Observer o = observe_stream(sc, impact(sc, h, 0.5, 0.45));
    EXPECT_TRUE(o.health().ok()) << o.health().reason;
    EXPECT_LT(o.deviations().restitution_excess_max, 0.0);
  }
}

TEST(ObserverContactPoints, CountedOverTheSamplesInContact) {
  const Scene sc = test::documented_scene(0.0);
  const double h = sc.contact_time_scale() / 50.0;
  auto stream = impact(sc, h, 0.5, 0.45);
  int k = 0;
  long in_contact = 0, sum = 0;
  for (Sample& s : stream) {
    if (s.normal_force > 0.0) {
      s.contact_points = 1 + (k++ % 3);  // 1, 2, 3, 1, ...
      ++in_contact;
      sum += s.contact_points;
    } else {
      s.contact_points = 7;  // reported without a force: not a step in contact
    }
  }
  const Observer o = observe_stream(sc, stream);
  const ContactPointStats cp = o.contact_points();
  EXPECT_EQ(cp.steps_in_contact, in_contact);
  EXPECT_EQ(cp.points_max, 3);
  EXPECT_DOUBLE_EQ(cp.mean(), static_cast<double>(sum) / static_cast<double>(in_contact));
  EXPECT_TRUE(std::isnan(Observer(sc).contact_points().mean()));  // no contact: no mean
}

// Replays a sample stream as an engine, declaring Coulomb friction or not.
class ReplayEngine final : public Engine {
 public:
  ReplayEngine(std::vector<Sample> samples, bool coulomb)
      : samples_(std::move(samples)), coulomb_(coulomb) {}
  EngineInfo info() const override {
    EngineInfo i;
    i.name = "replay";
    i.version = "0";
    i.precision = "float64";
    i.variants = {{"", "replays a sample stream", Capabilities{.coulomb_friction = coulomb_}}};
    return i;
  }
  void reset(const Scene&, const EngineSettings&) override { n_ = 0; }
  void step() override { ++n_; }
  Sample observe() const override { return samples_.at(std::min(n_, samples_.size() - 1)); }
  std::map<std::string, std::string> settings_used() const override { return {}; }

 private:
  std::vector<Sample> samples_;
  bool coulomb_;
  std::size_t n_ = 0;
};

TEST(RunEngine, ObserverFollowsTheEngineCapabilityAndCollectorsSeeEveryRun) {
  const Scene sc = test::documented_scene(0.5);
  const double h = sc.contact_time_scale() / 20.0;
  const auto stream = pushed_along_the_slip(sc, h);
  EngineSettings st;
  st.time_step = h;
  RunOptions opt;
  opt.duration = 19.5 * h;
  opt.stop_on_outcome = false;
  const RunCollector outer;
  RunSummary coulomb, other;
  {
    const RunCollector inner;
    ReplayEngine a(stream, true), b(stream, false);
    coulomb = run_engine(a, sc, st, opt);
    other = run_engine(b, sc, st, opt);
    EXPECT_EQ(inner.runs(), 2);
  }
  // Same samples: a Coulomb engine's friction along the slip is unhealthy, a declared
  // non-Coulomb engine's is its model, measured.
  EXPECT_EQ(coulomb.health.issue, HealthIssue::friction_positive_work) << coulomb.health.reason;
  EXPECT_TRUE(other.health.ok()) << other.health.reason;
  EXPECT_NEAR(other.deviations.friction_power_ratio_max, 0.05, 1e-12);
  EXPECT_EQ(other.contact_points.points_max, 1);
  EXPECT_EQ(outer.runs(), 2);  // nested collectors both see the runs
  EXPECT_EQ(outer.contact_points().steps_in_contact,
            coulomb.contact_points.steps_in_contact + other.contact_points.steps_in_contact);
  EXPECT_NEAR(outer.deviations().friction_power_ratio_max, 0.05, 1e-12);
  ReplayEngine c(stream, true);
  run_engine(c, sc, st, opt);
  EXPECT_EQ(outer.runs(), 3);  // the inner collector is gone, the outer one still collects
}

// ---- Per engine: the evolution cases the end-of-step frame turned unhealthy -----------------

// The build tree's engine plugins (support/plugins.hpp).
const Registry& registry() {
  return test::plugin_registry();
}

class ObserverHealthRegression : public ::testing::TestWithParam<std::string> {};

// The default suite's evolution experiment at its base combination (bench evolution.cpp):
// mu 0.5, eta 0.005, omegaB/|omega| 1.15 (omega_bar = 5 / 1.15), xi 0.1, kappa 1e4, the disk
// started 2.5 steps before its first impact at (u0, v0), matched mapping, h = T/20, exact bore,
// rolling after a hold of 20 / omegaB, at most 150 / omegaB.
TEST_P(ObserverHealthRegression, HardImpactExitsStayHealthyAndMatchTheReference) {
  const EngineInfo info = registry().info(GetParam());
  for (double v0 : {0.0, -1.0}) {
    SCOPED_TRACE("v0 = " + std::to_string(v0));
    ScaledParameters p;
    p.mu = 0.5;
    p.eta = 0.005;
    p.xi = 0.1;
    p.omega_bar = 5.0 / 1.15;
    p.kappa = 1.0e4;
    p.radius_ratio = 5.0;
    Scene s = default_si_scene(p);
    EngineSettings st;
    st.time_step = 0.05 * s.contact_time_scale();
    st.mapping = ContactMapping::matched;
    s.initial = state_arriving_at_wall(s, 1.0, v0, 2.5 * st.time_step);
    const double wB = s.bending_frequency, tau_max = 150.0, hold = 20.0;
    RunOptions opt;
    opt.duration = tau_max / wB;
    opt.hold = hold / wB;
    opt.stop_on_outcome = true;
    auto engine = registry().create(GetParam());
    const RunSummary run = run_engine(*engine, s, st, opt);
    EXPECT_TRUE(run.health.ok()) << to_string(run.health.issue) << ": " << run.health.reason;

    IntegratorOptions io;
    io.tau_max = tau_max;
    io.rolling_hold = hold;
    const ModelResult ref = simulate(s.scaled(), s.scaled_initial_state(), io);
    std::cout << "[measured] " << GetParam() << " v0=" << v0 << ": " << to_string(run.outcome)
              << " after " << run.contacts.size() << " contacts (reference "
              << to_string(ref.outcome) << ", " << ref.contacts.size()
              << "); friction power ratio max " << run.deviations.friction_power_ratio_max
              << ", slip in cone max " << run.deviations.slip_in_cone_max << ", normal-force error "
              << run.deviations.normal_force_error() << "\n";
    if (!info.capabilities().coulomb_friction)
      continue;  // its friction is its own: outcome measured only
    // Rigid contact: the finite-kappa reference's outcome and contact count do not apply (the
    // rigid impact sequence is the bench's rigid class); health is asserted above.
    if (info.capabilities().contact_law == ContactLaw::rigid) continue;
    EXPECT_EQ(run.outcome, ref.outcome);
    EXPECT_EQ(run.contacts.size(), ref.contacts.size());
    // A Coulomb engine never pushes along the slip (the measured ratio is <= 0 up to the
    // friction_work_tolerance the health check allows).
    EXPECT_LE(run.deviations.friction_power_ratio_max, ObserverOptions{}.friction_work_tolerance);
  }
}

INSTANTIATE_TEST_SUITE_P(Engines, ObserverHealthRegression,
                         ::testing::ValuesIn(registry().engine_names()), test::engine_test_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ObserverHealthRegression);

}  // namespace
