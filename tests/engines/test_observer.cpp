// Purpose: the engine-neutral observer against synthetic sample streams whose answers are known by
// construction (an exact free flight to a chosen wall crossing, a prescribed contact, an exact
// free flight from a chosen exit; a slow, coarsely sampled approach and a parabolic force return
// on which first- and second-order extrapolations differ; a steady rolling orbit; an inward
// spiral), and its health checks on crafted bad runs (each trips exactly its check) and on good
// ones (none trips). Also the run loop: it stops early on an unhealthy run and turns an engine's
// exception into a result.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

#include "support/samples.hpp"
#include "support/scenes.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/observer.hpp"
#include "whirlbench/engines/run.hpp"
#include "whirlbench/engines/scaling.hpp"
#include "whirlbench/engines/scenarios.hpp"

namespace {

using namespace whirlbench;
using namespace whirlbench::engines;

using test::observe_stream;
using test::spin_speed;

Sample sample_from_state(const Scene& sc, const InitialState& st, double t) {
  const double c = std::cos(st.theta), sn = std::sin(st.theta);
  const double vt = st.rho * st.theta_dot;
  return test::sample_at(sc, t, st.rho * c, st.rho * sn, st.rho_dot * c - vt * sn,
                         st.rho_dot * sn + vt * c);
}

// A synthetic impact: exact free flight reaching the wall (rho = L, theta = 0) at t_c with
// (u0, v0), a prescribed contact until t_e (penetration a half sine of peak P, force a triangle
// that returns linearly to zero at t_e, or a parabola 4 P f (1 - f) that returns to zero at t_e
// with curvature), then the exact free flight from the wall at t_e with (u+, v+) (u+ inward).
// Sampled every h from t = 0.
struct SyntheticImpact {
  double t_c = 0.0, t_e = 0.0;
  double u0 = 0.5, v0 = 0.3, u_plus = 0.4, v_plus = 0.3;
  double peak_penetration = 2.0e-4, peak_force = 500.0;
  int lag_steps = 0;      // the engine applies its first force this many samples after the crossing
  double friction = 0.0;  // friction force during contact (N)
  bool parabolic_force = false;  // the force 4 P f (1 - f) instead of the triangle
};

std::vector<Sample> synthesize(const Scene& sc, const SyntheticImpact& im, double h, double t_end) {
  const double L = sc.gap(), ss = spin_speed(sc);
  InitialState in;
  in.rho = L;
  in.rho_dot = im.u0 * ss;
  in.theta_dot = im.v0 * ss / L;
  const double D = im.t_e - im.t_c;
  InitialState out;
  out.rho = L;
  out.theta = in.theta_dot * D;
  out.rho_dot = -im.u_plus * ss;
  out.theta_dot = im.v_plus * ss / L;
  std::vector<Sample> v;
  int after_crossing = 0;
  for (int n = 0; n * h <= t_end; ++n) {
    const double t = n * h;
    Sample s;
    if (t < im.t_c) {
      s = sample_from_state(sc, propagate_free_si(sc, in, t - im.t_c), t);
    } else if (t < im.t_e) {
      const double f = (t - im.t_c) / D;
      InitialState st;
      st.rho = L + im.peak_penetration * std::sin(kPi * f);
      st.theta = in.theta_dot * (t - im.t_c);
      st.rho_dot = im.peak_penetration * kPi / D * std::cos(kPi * f);
      st.theta_dot = in.theta_dot * L / st.rho;
      s = sample_from_state(sc, st, t);
      s.contact_points = 1;
      s.penetration = st.rho - L;
      s.normal_force = im.parabolic_force ? 4.0 * im.peak_force * f * (1.0 - f)
                                          : im.peak_force * (f < 0.5 ? 2.0 * f : 2.0 * (1.0 - f));
      s.friction_force = im.friction;
      if (after_crossing++ < im.lag_steps) s.normal_force = 0.0;
    } else {
      s = sample_from_state(sc, propagate_free_si(sc, out, t - im.t_e), t);
    }
    v.push_back(s);
  }
  return v;
}

// The observer saw the synthetic stream healthy, with one contact whose onset and exit it saw.
::testing::AssertionResult one_observed_contact(const Observer& o) {
  if (!o.health().ok()) return ::testing::AssertionFailure() << "unhealthy: " << o.health().reason;
  if (o.contacts().size() != 1) {
    return ::testing::AssertionFailure() << o.contacts().size() << " contacts, not 1";
  }
  if (!o.contacts()[0].onset_observed) return ::testing::AssertionFailure() << "onset not seen";
  if (!o.contacts()[0].ended) return ::testing::AssertionFailure() << "the contact did not end";
  return ::testing::AssertionSuccess();
}

class SyntheticImpactTest : public ::testing::TestWithParam<int> {};

TEST_P(SyntheticImpactTest, RecoversOnsetAndExit) {
  const Scene sc = test::documented_scene();
  const double h = sc.contact_time_scale() / 50.0;
  SyntheticImpact im;
  im.lag_steps = GetParam();
  im.t_c = (5.0 + 0.37) * h;
  im.t_e = im.t_c +
           0.97 * contact_duration(sc.contact_damping) * std::sqrt(sc.mass / sc.contact_stiffness);
  const Observer o = observe_stream(sc, synthesize(sc, im, h, im.t_e + 20.0 * h));
  ASSERT_TRUE(one_observed_contact(o));
  const ObservedContact& c = o.contacts()[0];
  // The crossing is extrapolated from the last free sample outside the wall to second order (its
  // radial velocity and free radial acceleration); even a first-order (linear) crossing would be
  // off only by the free flight's curvature, |a| dt^2 / (2 vr) < 1e-7 s for dt <= 2 h here
  // (|a| < 40 m/s^2, vr = 1 m/s), so this stream does not tell the orders apart
  // (ObserverCurvedStreams below does). The velocity carried by the free acceleration to first
  // order is off by the jerk term, |j| dt^2 / 2 < 1e-6 m/s, i.e. 1e-6 in units of r |omega| =
  // 2 m/s.
  EXPECT_NEAR(c.onset_time, im.t_c, 1.0e-7);
  EXPECT_NEAR(c.u_minus, im.u0, 1.0e-6);
  EXPECT_NEAR(c.v_minus, im.v0, 1.0e-6);
  // The force falls linearly to zero at t_e and the last three contact samples lie on that ramp:
  // the parabola through them is that line, exact up to rounding (a line through two would be
  // too: ObserverCurvedStreams below separates them). The exit velocity is the first free
  // sample's carried back, as at onset.
  EXPECT_NEAR(c.exit_time, im.t_e, 1.0e-12);
  EXPECT_NEAR(c.u_plus, im.u_plus, 1.0e-6);
  EXPECT_NEAR(c.v_plus, im.v_plus, 1.0e-6);
  // Peaks are those of the samples: within the half sine's flatness over half a step.
  EXPECT_LE(c.peak_penetration, im.peak_penetration * (1.0 + 1e-12));
  EXPECT_GT(c.peak_penetration, im.peak_penetration * std::cos(kPi * h / (im.t_e - im.t_c)));
  EXPECT_LE(c.peak_normal_force, im.peak_force);
  EXPECT_EQ(o.outcome(1.0), Outcome::undecided);  // back in flight towards the centre, will return
}

// Streams on which first- and second-order extrapolations differ by far more than the
// tolerance, with the exact crossings known by construction: a slow approach (u0 = 0.05, i.e.
// vr = 0.1 m/s) sampled coarsely (h = T / 16 = 1.96e-4 s), crossing the wall 0.9 h after the last
// free sample, and a force 4 P f (1 - f) that returns to zero with curvature, t_e half a step
// after the last contact sample.
TEST(ObserverCurvedStreams, OnsetAndExitAreSecondOrder) {
  const Scene sc = test::documented_scene();
  const double h = sc.contact_time_scale() / 16.0;
  SyntheticImpact im;
  im.u0 = 0.05;
  im.v0 = 0.3;
  im.u_plus = 0.04;
  im.parabolic_force = true;
  im.t_c = (5.0 + 0.9) * h;
  im.t_e = (5.0 + 16.0 + 0.5) * h;  // a contact of 15.6 h = 3.06 ms, about the Kelvin-Voigt one
  const Observer o = observe_stream(sc, synthesize(sc, im, h, im.t_e + 10.0 * h));
  ASSERT_TRUE(one_observed_contact(o));
  const ObservedContact& c = o.contacts()[0];

  // Onset. From the last free sample dt = 0.9 h = 1.77e-4 s before the crossing, with
  // vr = 0.1 m/s and the free radial acceleration a_r = v_t^2 / rho - omegaB^2 rho - 2 xi omegaB
  // vr = 3.6 - 10 - 0.2 = -6.6 m/s^2 (v_t = 0.6 m/s, rho = 0.1 m): a linear crossing is off by
  // |a_r| dt^2 / (2 vr) = 1.0e-6 s, the second-order one by the cubic term |d3 rho/dt3| dt^3 /
  // (6 vr) with |d3 rho/dt3| <~ omegaB^2 |v| + d(v_t^2 / rho)/dt ~ 100 m/s^3: ~1e-9 s.
  // Tolerance 1e-8 s, a hundredth of the linear error.
  const double a_r = 0.6 * 0.6 / 0.1 - 100.0 * 0.1 - 2.0 * 0.1 * 10.0 * 0.1;
  const double linear_onset_error = std::abs(a_r) * std::pow(0.9 * h, 2) / (2.0 * 0.1);
  constexpr double kOnsetTolerance = 1.0e-8;
  ASSERT_GT(linear_onset_error, 100.0 * kOnsetTolerance);  // the stream separates the orders
  EXPECT_NEAR(c.onset_time, im.t_c, kOnsetTolerance);
  // u-: the velocity carried over dt to first order in a, second in the jerk: off by the onset
  // time's error times |a| (7e-8 m/s) plus |dj/dt| dt^3 / 6 (~1e-10 m/s): 1e-7 in units of
  // r |omega| = 2 m/s bounds it; a linear crossing moves it by |a_r| 1.0e-6 s / 2 m/s = 3.3e-6.
  EXPECT_NEAR(c.u_minus, im.u0, 1.0e-7);
  EXPECT_NEAR(c.v_minus, im.v0, 1.0e-7);

  // Exit. The parabola through the last three forces is the force itself: exact to rounding
  // (1e-12 s against t_e = 4.2 ms). A line through the last two (0.5 h and 1.5 h before t_e,
  // on a parabola of length D = 15.6 h) is off by about (0.5 h)(1.5 h) / D = 0.048 h = 9.4e-6 s.
  const double D = im.t_e - im.t_c;
  const double linear_exit_error = (0.5 * h) * (1.5 * h) / D;
  constexpr double kExitTolerance = 1.0e-12;
  ASSERT_GT(linear_exit_error, 1.0e6 * kExitTolerance);
  EXPECT_NEAR(c.exit_time, im.t_e, kExitTolerance);
  // u+, v+: the first free sample (0.5 h after the exit) carried back, as at onset.
  EXPECT_NEAR(c.u_plus, im.u_plus, 1.0e-7);
  EXPECT_NEAR(c.v_plus, im.v_plus, 1.0e-7);
}

// 0: the force appears in the sample at the end of the step that crossed the wall (the reference);
// 1: a step later (an engine whose collision detection sees the penetration at the step's start).
INSTANTIATE_TEST_SUITE_P(Lag, SyntheticImpactTest, ::testing::Values(0, 1),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return "lag" + std::to_string(i.param);
                         });

// The documented scene's synthetic impact at 5.5 steps of h = T/50, a contact of D = 3 ms, and
// u+ = gain u0: the observer's verdict on its samples up to 10 steps after the exit.
Observer observe_impact_with_gain(double gain) {
  const Scene sc = test::documented_scene();
  const double h = sc.contact_time_scale() / 50.0;
  SyntheticImpact im;
  im.t_c = 5.5 * h;
  im.t_e = im.t_c + 0.003;
  im.u_plus = gain * im.u0;
  return observe_stream(sc, synthesize(sc, im, h, im.t_e + 10 * h));
}

TEST(ObserverHealth, GoodImpactIsHealthy) {
  // Restitution just below the allowed gain, sqrt(1 + 0.05) = 1.0247, minus the external margin.
  const Observer o = observe_impact_with_gain(1.02);
  EXPECT_TRUE(o.health().ok()) << o.health().reason;
}

TEST(ObserverHealth, EnergyGainAcrossAnImpactTrips) {
  // The external radial acceleration adds at most |a| D = (v_t^2 / rho + omegaB^2 rho) D =
  // (0.36 / 0.1 + 10) 0.003 = 0.04 m/s to the normal speed (1 m/s): 1.0247 + 0.04 < 1.1.
  const Observer o = observe_impact_with_gain(1.1);
  EXPECT_EQ(o.health().issue, HealthIssue::energy_gain) << o.health().reason;
  EXPECT_EQ(o.outcome(1.0), Outcome::unhealthy);
}

TEST(ObserverHealth, NotFiniteTrips) {
  const Scene sc = test::documented_scene();
  Observer o(sc);
  Sample s = sample_from_state(sc, InitialState{0.05, 0.0, 0.1, 0.0}, 0.0);
  o.add(s);
  s.time = 1e-4;
  s.vx = std::numeric_limits<double>::quiet_NaN();
  o.add(s);
  EXPECT_EQ(o.health().issue, HealthIssue::not_finite);
}

TEST(ObserverHealth, SpinDriftTripsAndRoundingDoesNot) {
  const Scene sc = test::documented_scene();
  Sample s = sample_from_state(sc, InitialState{0.05, 0.0, 0.1, 0.0}, 0.0);
  Observer ok(sc);
  s.spin = sc.spin * (1.0 + 1.0e-9);  // below the 1e-6 relative tolerance
  ok.add(s);
  EXPECT_TRUE(ok.health().ok()) << ok.health().reason;
  Observer bad(sc);
  s.spin = sc.spin * 1.001;
  bad.add(s);
  EXPECT_EQ(bad.health().issue, HealthIssue::spin_drift);
}

TEST(ObserverHealth, OutOfPlaneTrips) {
  const Scene sc = test::documented_scene();
  Sample s = sample_from_state(sc, InitialState{0.05, 0.0, 0.1, 0.0}, 0.0);
  for (int which = 0; which < 3; ++which) {
    Sample b = s;
    if (which == 0) b.z = 1e-6;
    if (which == 1) b.vz = 1e-6;
    if (which == 2) b.tilt_rate = 1e-5;
    Observer o(sc);
    o.add(b);
    EXPECT_EQ(o.health().issue, HealthIssue::non_planar) << which;
  }
}

TEST(ObserverHealth, TunnellingTripsBeyondThePhysicalBound) {
  const Scene sc = test::documented_scene();
  const double h = sc.contact_time_scale() / 50.0;
  // Fastest speed 1 m/s: bound = 5 (1 m/s sqrt(M/K) + M (1 m/s)^2 / (L K)) = 5 (1e-3 + 1e-5) m.
  const double bound = 5.0 * (1.0e-3 + 1.0e-5);
  for (double depth : {0.5 * bound, 2.0 * bound}) {
    Observer o(sc);
    InitialState st{sc.gap() - 1e-4, 0.0, 1.0, 0.0};
    o.add(sample_from_state(sc, st, 0.0));
    st.rho = sc.gap() + depth;
    Sample s = sample_from_state(sc, st, h);
    s.normal_force = 1.0;
    s.penetration = depth;
    o.add(s);
    if (depth < bound) {
      EXPECT_TRUE(o.health().ok()) << o.health().reason;
    } else {
      EXPECT_EQ(o.health().issue, HealthIssue::tunnelling) << o.health().reason;
    }
  }
}

// Steady rolling: rho = L + delta, rho theta_dot = r |omega| (zero slip), N = M rho (Omega^2 -
// omegaB^2) (eq 14); optionally slipping at v_t = factor r |omega| with a given friction force.
std::vector<Sample> steady_orbit(const Scene& sc, double h, double t_end, double speed_factor,
                                 double friction) {
  const double delta = 3.0e-5;
  const double rho = sc.gap() + delta;
  const double vt = speed_factor * spin_speed(sc);
  const double Omega = vt / rho;
  std::vector<Sample> v;
  for (int n = 0; n * h <= t_end; ++n) {
    InitialState st{rho, std::remainder(Omega * n * h, 2.0 * kPi), 0.0, Omega};
    Sample s = sample_from_state(sc, st, n * h);
    s.contact_points = 1;
    s.penetration = delta;
    s.normal_force = sc.mass * rho * (Omega * Omega - sc.bending_frequency * sc.bending_frequency);
    s.friction_force = friction;
    v.push_back(s);
  }
  return v;
}

TEST(ObserverHealth, FrictionAlongTheSlipTrips) {
  const Scene sc = test::documented_scene(0.2);
  const double h = sc.contact_time_scale() / 50.0;
  // Forward slip (v_t > r |omega|): friction must act against it (negative along +theta).
  const Observer good = observe_stream(sc, steady_orbit(sc, h, 0.01, 1.1, -10.0));
  EXPECT_TRUE(good.health().ok()) << good.health().reason;
  EXPECT_FALSE(good.rolling());
  const Observer bad = observe_stream(sc, steady_orbit(sc, h, 0.01, 1.1, +10.0));
  EXPECT_EQ(bad.health().issue, HealthIssue::friction_positive_work) << bad.health().reason;
}

TEST(ObserverOutcome, RollingPrecessionAfterTheHold) {
  const Scene sc = test::documented_scene(0.2);
  const double h = sc.contact_time_scale() / 50.0;
  const auto samples = steady_orbit(sc, h, 1.5, 1.0, 1.0);
  Observer o(sc);
  const double hold = 1.0;
  for (const auto& s : samples) {
    o.add(s);
    if (s.time < hold - 2 * h) {
      EXPECT_EQ(o.outcome(hold), Outcome::undecided) << s.time;
    }
  }
  EXPECT_TRUE(o.health().ok()) << o.health().reason;
  EXPECT_TRUE(o.rolling());
  EXPECT_EQ(o.outcome(hold), Outcome::rolling_precession);
  EXPECT_NEAR(o.time_rolling(), samples.back().time, 1e-12);
  // Omega_bar from the unwrapped azimuth over a window that spans several turns: exact up to the
  // rounding of theta (1e-16 rad per sample, over 1e4 samples).
  const double rho = sc.gap() + 3.0e-5;
  const auto Ob = o.Omega_bar(1.0);
  ASSERT_TRUE(Ob.has_value());
  EXPECT_NEAR(*Ob, spin_speed(sc) / rho / sc.bending_frequency, 1e-10);
  EXPECT_FALSE(o.Omega_bar(2.0).has_value());  // longer than the contact
  ASSERT_EQ(o.contacts().size(), 1u);
  EXPECT_FALSE(o.contacts()[0].onset_observed);  // the run started in contact
  EXPECT_NEAR(o.contacts()[0].time_sticking, samples.back().time, 1e-9);
}

TEST(ObserverOutcome, SlidingIsNotRolling) {
  const Scene sc = test::documented_scene(0.2);
  const double h = sc.contact_time_scale() / 50.0;
  const Observer o = observe_stream(sc, steady_orbit(sc, h, 1.5, 0.9, 10.0));
  EXPECT_TRUE(o.health().ok()) << o.health().reason;
  EXPECT_FALSE(o.rolling());
  EXPECT_EQ(o.outcome(1.0), Outcome::undecided);
}

TEST(ObserverOutcome, LossOfContactWhenTheFreeFlightNeverReturns) {
  const Scene sc = test::documented_scene(0.2);
  const double h = 1.0e-4;
  // Leaving the wall inward slowly: the damped free oscillator spirals in and never returns.
  const InitialState away{sc.gap(), 0.0, -0.05, 0.5 / sc.gap()};
  Observer o(sc);
  for (int n = 0; n < 100; ++n)
    o.add(sample_from_state(sc, propagate_free_si(sc, away, n * h), n * h));
  EXPECT_TRUE(o.health().ok()) << o.health().reason;
  EXPECT_TRUE(o.flight_never_returns());
  EXPECT_EQ(o.outcome(1.0), Outcome::loss_of_contact);
  // Heading for the wall fast: it returns, so nothing is decided.
  const InitialState towards{0.5 * sc.gap(), 0.0, 1.0, 0.0};
  Observer p(sc);
  for (int n = 0; n < 10; ++n)
    p.add(sample_from_state(sc, propagate_free_si(sc, towards, n * h), n * h));
  EXPECT_FALSE(p.flight_never_returns());
  EXPECT_EQ(p.outcome(1.0), Outcome::undecided);
}

// Free flight integrated with an explicit spring: forward Euler (unstable at any step) against
// symplectic Euler (stable below omegaB h = 2). The same step, two verdicts: the check looks at
// the energy, not at h.
std::vector<Sample> explicit_flight(const Scene& sc, double h, int steps, bool symplectic) {
  const double w = sc.bending_frequency, xi = sc.bending_damping;
  double x = 0.003, y = 0.0, vx = 0.0, vy = 0.02;
  std::vector<Sample> out;
  for (int n = 0; n <= steps; ++n) {
    out.push_back(test::sample_at(sc, n * h, x, y, vx, vy));
    const double ax = -w * w * x - 2 * xi * w * vx, ay = -w * w * y - 2 * xi * w * vy;
    if (symplectic) {
      vx += h * ax;
      vy += h * ay;
      x += h * vx;
      y += h * vy;
    } else {
      x += h * vx;
      y += h * vy;
      vx += h * ax;
      vy += h * ay;
    }
  }
  return out;
}

TEST(ObserverHealth, UnstableBendingSpringTrips) {
  const Scene sc = test::documented_scene();
  struct Case {
    double wh;  // omegaB h
    bool symplectic;
    bool unstable;
  };
  // Symplectic Euler is stable below omegaB h = 2. Forward Euler multiplies the energy by about
  // 1 + (omegaB h)^2 - 4 xi omegaB h per step: with xi = 0.1 it is stable below omegaB h = 0.4 and
  // unstable above. The verdict follows the energy, not the step.
  for (const Case& c : {Case{0.05, true, false}, Case{0.3, true, false}, Case{1.0, true, false},
                        Case{2.5, true, true}, Case{0.05, false, false}, Case{1.0, false, true}}) {
    SCOPED_TRACE(testing::Message() << "omegaB h = " << c.wh
                                    << (c.symplectic ? ", symplectic" : ", forward") << " Euler");
    const double h = c.wh / sc.bending_frequency;
    // About 20 bending periods (the stable orbits stay within |x| <= 0.004 m, far inside L = 0.1
    // m).
    const int steps = static_cast<int>(120.0 / c.wh) + 5;
    Observer o(sc);
    for (const Sample& s : explicit_flight(sc, h, steps, c.symplectic)) {
      if (std::hypot(s.x, s.y) > 0.9 * sc.gap()) break;  // stay in free flight
      o.add(s);
    }
    if (c.unstable) {
      EXPECT_EQ(o.health().issue, HealthIssue::bending_unstable) << o.health().reason;
    } else {
      EXPECT_TRUE(o.health().ok()) << o.health().reason;
    }
  }
}

// An engine stand-in that throws after a few steps, and one that goes out of plane.
class FaultyEngine final : public Engine {
 public:
  explicit FaultyEngine(bool throws) : throws_(throws) {}
  EngineInfo info() const override {
    EngineInfo i;
    i.name = "faulty";
    i.version = "0";
    i.precision = "float64";
    i.variants = {{"", "a stand-in", Capabilities{}}};
    return i;
  }
  void reset(const Scene& s, const EngineSettings& st) override {
    scene_ = s;
    h_ = st.resolved_time_step(s);
    n_ = 0;
  }
  void step() override {
    if (throws_ && ++n_ > 5) throw std::runtime_error("solver exploded");
    if (!throws_) ++n_;
  }
  Sample observe() const override {
    Sample s = sample_from_state(scene_, scene_.initial, static_cast<double>(n_) * h_);
    if (!throws_ && n_ > 7) s.z = 1e-3;
    return s;
  }
  std::map<std::string, std::string> settings_used() const override { return {}; }

 private:
  bool throws_;
  Scene scene_{};
  double h_ = 0.0;
  long n_ = 0;
};

// A FaultyEngine run for 1 s from rest inside the bore (stop_on_outcome off: loss_of_contact
// would end it at once).
RunSummary run_faulty(bool throws) {
  Scene sc = test::documented_scene();
  sc.initial = InitialState{0.05, 0.0, 0.0, 0.0};
  FaultyEngine e(throws);
  RunOptions opt;
  opt.duration = 1.0;
  opt.stop_on_outcome = false;
  return run_engine(e, sc, EngineSettings{}, opt);
}

TEST(RunEngine, ExceptionBecomesAnUnhealthyResult) {
  const RunSummary r = run_faulty(true);
  EXPECT_EQ(r.outcome, Outcome::unhealthy);
  EXPECT_EQ(r.health.issue, HealthIssue::engine_failure);
  EXPECT_NE(r.reason.find("solver exploded"), std::string::npos) << r.reason;
}

TEST(RunEngine, StopsEarlyWhenUnhealthy) {
  const RunSummary r = run_faulty(false);
  EXPECT_EQ(r.health.issue, HealthIssue::non_planar);
  EXPECT_EQ(r.steps, 8);  // stopped at the first bad sample, not at the duration
  EXPECT_EQ(r.outcome, Outcome::unhealthy);
}

}  // namespace
