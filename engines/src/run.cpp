#include "whirlbench/engines/run.hpp"

#include <cmath>
#include <cstring>
#include <exception>
#include <limits>

namespace whirlbench::engines {

namespace {
constexpr std::uint64_t kFnvPrime = 0x100000001b3ULL;
thread_local RunCollector* t_collector = nullptr;  // the innermost live collector

std::uint64_t mix_bytes(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= kFnvPrime;
  }
  return h;
}

std::uint64_t mix(std::uint64_t h, double x) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  return mix_bytes(h, &bits, sizeof bits);
}
}  // namespace

RunCollector::RunCollector() : outer_(t_collector) {
  t_collector = this;
}
RunCollector::~RunCollector() {
  t_collector = outer_;
}
void RunCollector::add(const RunSummary& run) {
  points_.merge(run.contact_points);
  deviations_.merge(run.deviations);
  ++runs_;
}

std::uint64_t hash_sample(std::uint64_t h, const Sample& s) {
  for (double x : {s.time, s.x, s.y, s.z, s.vx, s.vy, s.vz, s.spin, s.tilt_rate, s.penetration,
                   s.normal_force, s.friction_force}) {
    h = mix(h, x);
  }
  return mix_bytes(h, &s.contact_points, sizeof s.contact_points);
}

RunSummary run_engine(Engine& engine, const Scene& scene, const EngineSettings& settings,
                      const RunOptions& options) {
  RunSummary out;
  // The step is resolved here once (EngineSettings::resolved_time_step: 0 -> T/50; the bench's
  // cases arrive resolved) and the resolved settings are what the engine is reset with.
  EngineSettings resolved = settings;
  resolved.time_step = settings.resolved_time_step(scene);
  engine.reset(scene, resolved);
  out.info = engine.info();
  out.settings_used = engine.settings_used();
  out.time_step = resolved.time_step;
  // Health gates what the engine declares it models (observer.hpp): a declared non-Coulomb
  // friction is measured, not failed.
  ObserverOptions observer_options = options.observer;
  const Capabilities& caps = out.info.capabilities(settings.variant);
  observer_options.coulomb_friction = caps.coulomb_friction;
  observer_options.engine_contact_law = caps.engine_defaults;
  Observer observer(scene, observer_options);
  // hold <= 0: rolling never decides the outcome.
  const double hold = options.hold > 0.0 ? options.hold : std::numeric_limits<double>::infinity();
  std::uint64_t hash = kFnvOffset;

  auto feed = [&](const Sample& s) {
    if (options.on_sample) options.on_sample(s);
    hash = hash_sample(hash, s);
    observer.add(s);
  };

  std::string ended;
  try {
    feed(engine.observe());
    // Steps are counted so that the limit is exact in steps, not accumulated in time.
    const auto max_steps =
        static_cast<std::int64_t>(std::ceil(options.duration / out.time_step - 1e-9));
    while (true) {
      if (!observer.health().ok()) {
        ended = "unhealthy: " + to_string(observer.health().issue);
        break;
      }
      if (options.stop_on_outcome) {
        const Outcome o = observer.outcome(hold, options.flight_limit);
        if (o == Outcome::rolling_precession || o == Outcome::loss_of_contact) {
          ended = "outcome decided";
          break;
        }
      }
      if (options.stop_when && observer.samples() > 0 && options.stop_when(observer)) {
        ended = "stop condition met";
        break;
      }
      if (out.steps >= max_steps) {
        ended = "duration reached";
        break;
      }
      engine.step();
      ++out.steps;
      feed(engine.observe());
    }
  } catch (const std::exception& e) {
    observer.fail(HealthIssue::engine_failure, std::string("engine threw: ") + e.what(),
                  observer.time());
    ended = "unhealthy: engine_failure";
  }

  out.health = observer.health();
  out.contacts = observer.contacts();
  out.last = observer.last();
  out.time_end = observer.time();
  out.sample_hash = hash;
  out.in_contact = observer.in_contact();
  out.rolling = observer.rolling();
  out.time_rolling = observer.time_rolling();
  const double window = options.hold > 0.0 ? options.hold : 0.1 * options.duration;
  out.Omega_bar = observer.Omega_bar(window);
  out.outcome = observer.outcome(hold, options.flight_limit);
  out.contact_points = observer.contact_points();
  out.deviations = observer.deviations();
  for (RunCollector* c = t_collector; c != nullptr; c = c->outer()) c->add(out);
  out.reason = ended;
  if (!out.health.ok()) {
    out.reason += " (" + out.health.reason + ")";
  } else if (out.outcome == Outcome::rolling_precession) {
    out.reason += ": rolling for " + std::to_string(out.time_rolling) + " s (hold " +
                  std::to_string(options.hold) + " s)";
  } else if (out.outcome == Outcome::loss_of_contact) {
    out.reason += ": in flight and the closed-form free flight never returns to the wall";
  }
  return out;
}

}  // namespace whirlbench::engines
