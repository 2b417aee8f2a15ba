// Running an engine through the interface while an Observer watches: the loop every test,
// experiment and benchmark shares. A run stops early when the observer finds the run unhealthy
// (the result is then `unhealthy` with its reason, never a crash), when the outcome is decided
// (optional), or when a caller's predicate says so.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "whirlbench/core/outcome.hpp"
#include "whirlbench/engines/engine.hpp"
#include "whirlbench/engines/observer.hpp"

namespace whirlbench::engines {

struct RunOptions {
  double duration = 1.0;        // s of simulated time after reset (the run's limit)
  double hold = 0.0;            // s of continuous rolling contact for rolling_precession (0: none)
  double flight_limit = 0.0;    // s in flight after the last contact before loss_of_contact
  bool stop_on_outcome = true;  // stop once rolling_precession or loss_of_contact is decided
  // The observer's options; run_engine sets coulomb_friction from the engine's EngineInfo.
  ObserverOptions observer;
  // Called with every sample (the one after reset first), before the observer sees it.
  std::function<void(const Sample&)> on_sample;
  // Called after every sample has been observed; returning true ends the run.
  std::function<bool(const Observer&)> stop_when;
};

struct RunSummary {
  Outcome outcome = Outcome::undecided;
  std::string reason;  // how the run ended and the outcome was decided
  Health health;
  std::vector<ObservedContact> contacts;
  double time_step = 0.0;  // h used (s)
  double time_end = 0.0;   // s
  std::int64_t steps = 0;
  std::uint64_t sample_hash = 0;  // FNV-1a of every sample's bits, in order (determinism)
  Sample last;
  bool in_contact = false;
  bool rolling = false;
  double time_rolling = 0.0;        // s of uninterrupted rolling at the end
  std::optional<double> Omega_bar;  // over the last `hold` s (or 10 % of the run) in contact
  EngineInfo info;
  std::map<std::string, std::string> settings_used;
  ContactPointStats contact_points;  // the engine's contact points per step in contact
  ModelDeviations deviations;        // measured contact-model deviations (observer.hpp)
};

// Collects what every run_engine on this thread measures while it is alive (the runs of one
// bench case: several onset phases, a bisection): contact points per step and the model
// deviations, merged over the runs. Collectors nest; each run adds to every live one.
class RunCollector {
 public:
  RunCollector();
  ~RunCollector();
  RunCollector(const RunCollector&) = delete;
  RunCollector& operator=(const RunCollector&) = delete;

  const ContactPointStats& contact_points() const { return points_; }
  const ModelDeviations& deviations() const { return deviations_; }
  int runs() const { return runs_; }
  void add(const RunSummary& run);
  RunCollector* outer() const { return outer_; }  // the collector live when this one began

 private:
  ContactPointStats points_;
  ModelDeviations deviations_;
  int runs_ = 0;
  RunCollector* outer_ = nullptr;
};

// Resets the engine from the scene and settings (exceptions from reset propagate: they mean the
// engine refuses the case), builds the observer with options.observer and coulomb_friction taken
// from the engine's EngineInfo, then steps and observes until an end condition. Exceptions thrown
// by step() or observe() end the run as unhealthy (engine_failure).
RunSummary run_engine(Engine& engine, const Scene& scene, const EngineSettings& settings,
                      const RunOptions& options);

// FNV-1a (64-bit) of a sample's fields, bit for bit, continuing from `hash`.
inline constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ULL;
std::uint64_t hash_sample(std::uint64_t hash, const Sample& s);

}  // namespace whirlbench::engines
