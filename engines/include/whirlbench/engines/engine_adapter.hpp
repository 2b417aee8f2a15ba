// The base of an engine adapter (engines/<name>/engine_impl.hpp): the state every adapter keeps
// beside its engine, with no native engine type. An adapter derives from EngineAdapter, hands it
// its EngineInfo at construction, declares reset(), step(), settings_used() and recipe(), and
// keeps its native objects itself:
//
//   reset():  the adapter's checks, then start_run(scene, settings, h), then it builds its scene
//             and reports the initial sample (sample_);
//   step():   if (!count_step()) return;              // blown up before: not called again
//             read the state at the start of the step;
//             if (!within_guard(p, v)) return;        // blown up now
//             step the engine, then fill sample_ (new_sample(), keep_finite(...)).
//
// observe() returns sample_. Adapters are not copyable (they own native objects).
#pragma once

#include <utility>

#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/adapter_support.hpp"
#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines {

class EngineAdapter : public Engine {
 public:
  EngineAdapter(const EngineAdapter&) = delete;
  EngineAdapter& operator=(const EngineAdapter&) = delete;

  // The description handed over at construction.
  EngineInfo info() const final { return info_; }
  // The sample of the last step (or of the reset).
  Sample observe() const override { return sample_; }

 protected:
  explicit EngineAdapter(EngineInfo info) : info_(std::move(info)) {}
  ~EngineAdapter() override = default;

  // reset()'s common part, once the adapter's own checks have passed: keeps the scene, its
  // settings and the step h (s), takes the blow-up bounds of the scene, and starts a finite run
  // of no steps.
  void start_run(const Scene& scene, const EngineSettings& settings, double time_step);

  // step()'s start: counts the step; false once the run has blown up (an earlier step), with the
  // blow-up sample reported: the adapter no longer calls its engine.
  bool count_step();
  // false when the state at the step's start (m, m/s) is outside the blow-up bounds: the run is
  // blown up from here on, its sample reported as not finite.
  bool within_guard(double px, double py, double pz, double vx, double vy, double vz);

  // The time of the sample after steps_ steps (s): steps_ h, counted, not accumulated.
  double sample_time() const { return static_cast<double>(steps_) * time_step_; }
  // An empty sample at sample_time().
  Sample new_sample() const;
  // Records whether the observed numbers are finite (`finite`); false once any is not, now or at
  // an earlier step, with sample_ the not-finite sample at sample_time() (for the observer to
  // flag).
  bool keep_finite(bool finite);

  Scene scene_{};
  EngineSettings settings_{};
  double time_step_ = 0.0;  // h (s)
  BlowUpGuard guard_;       // the blow-up bounds of the scene (adapter_support.hpp)
  bool finite_ = true;      // false once the state has blown up: the engine is no longer called
  long long steps_ = 0;
  Sample sample_{};

 private:
  EngineInfo info_;
};

}  // namespace whirlbench::engines
