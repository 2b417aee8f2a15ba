// The engine-neutral half of the per-engine recipe tests (engines/<name>/recipe_test.cpp): a body
// of mass M_eff moving at a flat wall, no gravity, no rotation, in the engine's own native scene
// (not the bore). The test supplies two callbacks, `reset(gap0, vn, vt)` (build its scene with the
// body gap0 metres from the wall, approaching at vn, sliding along it at vt; apply the recipe)
// and `step()` (one step of h, returning the body's state); this helper chooses the starts
// (contact onset at (3 + phase) h, phases (k + 1/2)/8 as the bench's restitution scenario) and
// reads the result. A new engine adds one test file with its two callbacks.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>

#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/engine.hpp"
#include "whirlbench/engines/recipe.hpp"

namespace whirlbench::engines {

struct WallState {
  double normal_velocity = 0.0;      // m/s, positive away from the wall
  double tangential_velocity = 0.0;  // m/s, along the wall
  bool in_contact = false;           // the engine applied a wall force this step
};

struct WallDropResult {
  double restitution = 0.0;          // mean over phases of v_n+ / v_n- (-)
  double restitution_error = 0.0;    // restitution / X(eta) - 1 (-): the flat wall's exact answer
  double tangential_after = 0.0;     // mean v_t+ (m/s)
  double tangential_expected = 0.0;  // mean of Coulomb's max(0, vt - mu (1 + X_eng) vn) (m/s)
  double contact_steps = 0.0;        // mean steps with a wall force (-)
};

// Runs `phases` drops at normal speed vn and tangential speed vt (m/s). The body leaves the wall
// at constant velocity (no gravity, no other force), so its velocity 4 contact durations after the
// onset is its exit velocity.
inline WallDropResult measure_wall_drop(const RecipeRequest& q, double vn, double vt,
                                        const std::function<void(double, double, double)>& reset,
                                        const std::function<WallState()>& step, int phases = 8) {
  WallDropResult r;
  const double h = q.time_step;
  const int contact_steps = static_cast<int>(std::ceil(contact_duration(q) / h));
  const int steps = 3 + 1 + 4 * contact_steps + 5;
  for (int k = 0; k < phases; ++k) {
    const double phase = (k + 0.5) / phases;
    reset(vn * (3.0 + phase) * h, vn, vt);
    WallState s;
    int in_contact = 0;
    for (int i = 0; i < steps; ++i) {
      s = step();
      in_contact += s.in_contact ? 1 : 0;
    }
    const double X = s.normal_velocity / vn;
    r.restitution += X / phases;
    r.tangential_after += s.tangential_velocity / phases;
    r.tangential_expected += std::max(0.0, vt - q.friction * (1.0 + X) * vn) / phases;
    r.contact_steps += static_cast<double>(in_contact) / phases;
  }
  r.restitution_error = r.restitution / restitution_coefficient(q.damping_ratio) - 1.0;
  return r;
}

}  // namespace whirlbench::engines
