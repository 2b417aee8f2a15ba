// The engine-neutral half of the per-engine recipe tests (engines/<name>/recipe_test.cpp): a body
// of mass M_eff moving at a flat wall, no gravity, no rotation, in the engine's own native scene
// (not the bore). The test supplies two callbacks, `reset(gap0, vn, vt)` (build its scene with the
// body gap0 metres from the wall, approaching at vn, sliding along it at vt; apply the recipe)
// and `step()` (one step of h, returning the body's state); this helper chooses the starts
// (contact onset at (3 + phase) h, phases (k + 1/2)/8 as the bench's restitution scenario) and
// reads the result. A new engine adds one test file with its scene (a class with those two
// members, measured by the measure_wall_drop overload taking it).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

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

// The value of the recipe's parameter `name` (the index-th of that name, from 0), as a test hands
// it to its engine. Throws std::runtime_error when the recipe has no such parameter.
inline double recipe_parameter(const Recipe& r, const std::string& name, int index = 0) {
  for (const auto& p : r.parameters) {
    if (p.name == name && index-- == 0) return p.value;
  }
  throw std::runtime_error("the recipe has no parameter " + name);
}

// The flat-wall tests' request: K = 1e6 N/m, M_eff = 2 kg (not 1, so that a recipe that drops
// M_eff fails), damping ratio eta, friction mu and h = T / steps_per_T (T = pi sqrt(M_eff / K)).
// Mapping and variant are left at their defaults for the test to set.
inline RecipeRequest flat_wall_request(double steps_per_T, double eta, double mu) {
  RecipeRequest q;
  q.stiffness = 1.0e6;  // N/m
  q.damping_ratio = eta;
  q.effective_mass = 2.0;  // kg
  q.time_step = contact_time_scale(q) / steps_per_T;
  q.friction = mu;
  return q;
}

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

// The same for a scene object with the two members: reset(gap0, vn, vt) and step().
template <class WallScene>
WallDropResult measure_wall_drop(WallScene& scene, const RecipeRequest& q, double vn, double vt,
                                 int phases = 8) {
  return measure_wall_drop(
      q, vn, vt, [&](double g, double n, double t) { scene.reset(g, n, t); },
      [&] { return scene.step(); }, phases);
}

}  // namespace whirlbench::engines
