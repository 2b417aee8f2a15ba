// The reference engine: whirlbench::FullModel (core/full_model.hpp), the exact event-driven
// integrator of the paper's model at finite stiffness, seen through the Engine interface.
//
// - reset() turns the SI Scene into the scaled ScaledParameters and ModelState (lengths by R - r,
//   time by omegaB; engines/scaling.hpp) and starts the integrator at tau = 0.
// - step() integrates exactly to the next sample time: the n-th step ends at tau = n h omegaB
//   (counted, not accumulated), through every contact event inside the step. The step size only
//   sets the sampling; there is no step-size error (EngineInfo::exact_between_steps).
// - Every sample (at reset and after each step) converts back to SI: the contact point on the
// disk's surface (the model's own
//   convention), the geometric penetration rho - (R - r) while the disk overlaps the wall (as a
//   collider would report it, also during a release at zero force), the normal force
//   N M omegaB^2 (R - r), the friction force along +theta and the slip rho theta_dot - r |omega|.
// - The bore is the exact circle; a faceted bore is refused (UnsupportedFeature). The contact
//   mapping does not apply (no constraint solver): it is recorded as such. No variants.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "whirlbench/core/full_model.hpp"
#include "whirlbench/core/scene.hpp"
#include "whirlbench/engines/engine_adapter.hpp"

namespace whirlbench::engines::reference {

class ReferenceEngine final : public EngineAdapter {
 public:
  ReferenceEngine();

  void reset(const Scene& scene, const EngineSettings& settings) override;
  void step() override;
  std::map<std::string, std::string> settings_used() const override;
  // The native contact parameters for a Kelvin-Voigt wall (recipe.cpp).
  Recipe recipe(const RecipeRequest& request) const override;

 private:
  // sample_ from the model's scaled state, in SI (the conversions above).
  void convert_state();

  std::optional<FullModel> model_;
};

}  // namespace whirlbench::engines::reference
