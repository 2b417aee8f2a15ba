// Purpose: an engine whose EngineInfo says it is thread safe (EngineInfo::thread_safe) must keep
// that promise: kThreads instances of it, created and run in kThreads threads of one process at
// the same time, each on the same case, give bit for bit the trajectory one instance gives when it
// runs alone. Instantiated per variant of every engine plugin found in the build tree's plugin
// folder (a variant may take its own code path: its own integrator, contact law or constraint).
// An engine that declares itself not thread safe is skipped, naming its declared reason; the bench
// honours that flag by construction (harness/runner.hpp: every case runs in a single-threaded
// worker process, so two instances never step at once in one process).
//
// The case: the documented SI scene (engines/scenarios.hpp) at kappa = 1e4, mu = 0.2, an oblique
// impact (u0 = 0.5, v0 = 1) arriving at the wall after 0.01 s, h = T/50, the matched mapping, run
// for 0.05 s (about 800 steps, the impact's contact, its friction and the flight after it), once
// on the exact bore and once on the faceted one (the engine's mesh pipeline, where collision
// caches live) where the engine has one. The comparison is the run's FNV-1a hash of every
// sample's bits (RunSummary::sample_hash), its step count and its last sample: no tolerance.
//
// Cost: the serial run, then rounds of four concurrent runs of about 800 steps each, repeated
// until about kMinConcurrentSeconds of concurrent stepping (one round for Simbody, whose steps
// cost 0.1-0.2 ms, up to kMaxRounds for the fast engines). Measured in Release on a busy 2-core
// machine (load average 18): 0.4 s (the reference) to 5.9 s (Bullet float32 "shipped" with its
// faceted bore) per variant.
//
// A race shows only when two threads meet inside it, so this check is statistical: with a
// deliberate race (a static scratch buffer holding MuJoCo's position and velocity across
// mj_forward in one step) it failed 8 of 9 variant cases (3 to 28 of 16-200 concurrent runs
// differing) on that loaded machine; more idle cores meet more often.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <iostream>
#include <latch>
#include <memory>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "support/plugins.hpp"
#include "support/scenes.hpp"
#include "whirlbench/engines/registry.hpp"
#include "whirlbench/engines/run.hpp"
#include "whirlbench/engines/scenarios.hpp"

namespace {

using namespace whirlbench;
using namespace whirlbench::engines;

// More threads than the 2 cores the suite is measured on, so that the runs interleave through
// preemption as well as run side by side.
constexpr int kThreads = 4;
// Concurrent stepping per check (s of wall time, about), reached by repeating rounds of kThreads
// runs, at most kMaxRounds of them: a race must meet another thread's step to show.
constexpr double kMinConcurrentSeconds = 0.5;
constexpr int kMaxRounds = 50;

// Every variant of every engine plugin in the build tree (support/plugins.hpp).
using test::VariantCase;
const Registry& registry() {
  return test::plugin_registry();
}

Scene oblique_impact_scene() {
  Scene scene = test::documented_scene(0.2);
  scene.initial = state_arriving_at_wall(scene, 0.5, 1.0, 0.01);
  return scene;
}

struct Trajectory {
  std::int64_t steps = 0;
  std::uint64_t hash = 0;
  std::size_t contacts = 0;
  std::string health;  // the observer's verdict (healthy, or the issue that ended the run)
  Sample last;
  std::string error;         // what an instance threw (reset refused the case, ...)
  bool unsupported = false;  // the throw was UnsupportedFeature (the engine cannot do the case)
};

// One run on a new instance. With `start`, the run waits there after its reset (at its first
// sample) until every concurrent run has reset too, so that the runs step at the same time
// whatever their engines' reset costs; a run that throws before it gets there counts down anyway.
Trajectory run_once(const VariantCase& c, const Scene& scene, const EngineSettings& settings,
                    std::latch* start = nullptr) {
  Trajectory t;
  bool arrived = false;
  try {
    EnginePtr e = registry().create(c.engine);
    RunOptions opt;
    opt.duration = 0.05;
    opt.stop_on_outcome = false;
    if (start != nullptr) {
      opt.on_sample = [&](const Sample&) {
        if (!arrived) {
          arrived = true;
          start->arrive_and_wait();
        }
      };
    }
    const RunSummary r = run_engine(*e, scene, settings, opt);
    t.steps = r.steps;
    t.hash = r.sample_hash;
    t.contacts = r.contacts.size();
    t.health = r.health.ok() ? "healthy" : to_string(r.health.issue);
    t.last = r.last;
  } catch (const UnsupportedFeature& ex) {
    t.error = ex.what();
    t.unsupported = true;
  } catch (const std::exception& ex) {
    t.error = ex.what();
  }
  if (start != nullptr && !arrived) start->count_down();
  return t;
}

bool same_bits(const Sample& a, const Sample& b) {
  const double fa[] = {
      a.time, a.x,    a.y,         a.z,           a.vx,           a.vy,
      a.vz,   a.spin, a.tilt_rate, a.penetration, a.normal_force, a.friction_force};
  const double fb[] = {
      b.time, b.x,    b.y,         b.z,           b.vx,           b.vy,
      b.vz,   b.spin, b.tilt_rate, b.penetration, b.normal_force, b.friction_force};
  return std::memcmp(fa, fb, sizeof fa) == 0 && a.contact_points == b.contact_points;
}

class ThreadSafety : public ::testing::TestWithParam<VariantCase> {
 protected:
  std::string label() const {
    return GetParam().variant.empty() ? GetParam().engine
                                      : GetParam().engine + ":" + GetParam().variant;
  }
  // The serial run, then kThreads concurrent ones released together by a latch; every one of
  // them must equal the serial run bit for bit.
  void check(BoreKind bore) {
    const VariantCase& c = GetParam();
    const Scene scene = oblique_impact_scene();
    EngineSettings st;
    st.time_step = scene.contact_time_scale() / 50.0;  // s
    st.mapping = ContactMapping::matched;
    st.bore = bore;
    st.variant = c.variant;
    const auto t0 = std::chrono::steady_clock::now();
    const Trajectory serial = run_once(c, scene, st);
    const double serial_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (bore == BoreKind::faceted && serial.unsupported) {
      // An engine without a faceted bore refuses it at reset (UnsupportedFeature): recorded.
      RecordProperty("not_applicable.faceted", serial.error);
      std::cout << "[not applicable] engine=" << label() << " faceted bore: " << serial.error
                << "\n";
      return;
    }
    ASSERT_TRUE(serial.error.empty()) << serial.error;
    // A run the observer finds unhealthy stops there (Bullet's faceted bore at mu 0.2, after about
    // 170 steps); it must stop at the same step in every thread. Either way the impact has begun.
    ASSERT_GE(serial.contacts, 1u) << "the case must exercise the contact code";

    // Rounds of kThreads concurrent runs: enough for about kMinConcurrentSeconds of concurrent
    // stepping (one round for the slow engines, up to kMaxRounds for the fast ones, whose 800
    // steps take a few milliseconds). Only how often the check repeats depends on timing.
    const int rounds = static_cast<int>(
        std::clamp(std::ceil(kMinConcurrentSeconds / std::max(serial_seconds, 1.0e-6)), 1.0,
                   static_cast<double>(kMaxRounds)));
    std::vector<std::unique_ptr<std::latch>> starts;
    for (int j = 0; j < rounds; ++j) starts.push_back(std::make_unique<std::latch>(kThreads));
    std::vector<Trajectory> parallel(static_cast<std::size_t>(kThreads * rounds));
    std::vector<std::thread> threads;
    for (int k = 0; k < kThreads; ++k) {
      threads.emplace_back([&, k] {
        for (int j = 0; j < rounds; ++j) {
          parallel[static_cast<std::size_t>(j * kThreads + k)] =
              run_once(c, scene, st, starts[static_cast<std::size_t>(j)].get());
        }
      });
    }
    for (auto& t : threads) t.join();
    int differing = 0;
    for (std::size_t n = 0; n < parallel.size(); ++n) {
      const Trajectory& p = parallel[n];
      const std::string who =
          "round " + std::to_string(n / kThreads) + ", thread " + std::to_string(n % kThreads);
      EXPECT_TRUE(p.error.empty()) << who << ": " << p.error;
      EXPECT_EQ(p.steps, serial.steps) << who;
      EXPECT_EQ(p.health, serial.health) << who;
      EXPECT_EQ(p.hash, serial.hash) << who << ": the trajectory differs from the serial run's";
      EXPECT_TRUE(same_bits(p.last, serial.last))
          << who << ": last sample x = " << p.last.x << " against " << serial.last.x;
      differing += p.hash != serial.hash ? 1 : 0;
    }
    std::cout << "[measured] engine=" << label() << " bore=" << to_string(bore)
              << " threads=" << kThreads << " rounds=" << rounds << " steps=" << serial.steps
              << " contacts=" << serial.contacts << " health=" << serial.health
              << " concurrent_runs_differing_from_serial=" << differing << " of " << parallel.size()
              << "\n";
  }
};

TEST_P(ThreadSafety, ConcurrentRunsEqualTheSerialRunBitForBit) {
  const EngineInfo info = registry().info(GetParam().engine);
  if (!info.thread_safe) {
    std::string why;
    for (const std::string& l : info.limitations) {
      if (l.find("thread") != std::string::npos) why = l;
    }
    GTEST_SKIP() << label() << " declares itself not thread safe (EngineInfo::thread_safe = "
                 << "false)" << (why.empty() ? std::string() : ": " + why)
                 << "; the bench runs each case alone in a single-threaded worker process";
  }
  check(BoreKind::exact);
  check(BoreKind::faceted);
}

INSTANTIATE_TEST_SUITE_P(Engines, ThreadSafety, ::testing::ValuesIn(test::variant_cases()),
                         [](const ::testing::TestParamInfo<VariantCase>& p) {
                           return test::test_identifier(
                               p.param.engine + "_" +
                               (p.param.variant.empty() ? "default" : p.param.variant));
                         });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ThreadSafety);

}  // namespace
