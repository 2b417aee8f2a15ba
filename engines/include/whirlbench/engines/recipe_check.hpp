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
#include <cstdio>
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

// The matched recipe on the flat wall beside the bench's measurement of the same request
// (measure_recipe: the bore scenario, through the Engine interface) and beside the textbook
// recipe on the flat wall. The tests of the compliant engines ask for the matched error within
// the bench's plus the spread between the two scenes, and below the textbook recipe's.
struct MatchedRecipeCheck {
  WallDropResult matched, textbook;
  RecipeMeasurement bench;

  // |matched error| <= |bench error| + spread (spread: the scenes' difference, dimensionless).
  bool within_bench_error(double spread) const {
    return std::abs(matched.restitution_error) <= std::abs(bench.restitution_error) + spread;
  }
  bool beats_textbook() const {
    return std::abs(matched.restitution_error) < std::abs(textbook.restitution_error);
  }
  // "matched error +x % (bench +y %), textbook +z %, contact n steps; restitution r against X(eta)"
  std::string text() const {
    char buffer[240];
    std::snprintf(buffer, sizeof buffer,
                  "matched error %+.4f %% (bench %+.4f %%), textbook %+.4f %%, contact %.1f "
                  "steps; restitution %.9f against X(eta) %.9f",
                  100.0 * matched.restitution_error, 100.0 * bench.restitution_error,
                  100.0 * textbook.restitution_error, matched.contact_steps, matched.restitution,
                  matched.restitution / (1.0 + matched.restitution_error));
    return buffer;
  }
};

// The bench's measurement of request q for a new engine of type E (measure_recipe: the bore
// scenario, through the Engine interface). Throws std::runtime_error when the bench measured
// nothing (the test fails there).
template <class E>
RecipeMeasurement measure_bench_recipe(const RecipeRequest& q) {
  E engine;
  RecipeMeasurement m = measure_recipe(engine, q, false);
  if (!m.measured) throw std::runtime_error("the bench measured no restitution for the request");
  return m;
}

// The matched drop, then the bench's measurement (check bench.measured), then the textbook drop.
inline MatchedRecipeCheck check_matched_recipe(
    Engine& engine, const RecipeRequest& matched, const RecipeRequest& textbook,
    const std::function<WallDropResult(const RecipeRequest&)>& drop) {
  MatchedRecipeCheck c;
  c.matched = drop(matched);
  c.bench = measure_recipe(engine, matched, false);
  if (c.bench.measured) c.textbook = drop(textbook);
  return c;
}

// Coulomb friction on the flat wall (request q with its mu): a sliding drop (v_n- 0.5 m/s, v_t-
// 1 m/s) loses mu (1 + X) v_n- of its tangential speed (the engine's own X), a slow one (v_t-
// 0.05 m/s, below mu (1 + X) v_n-) sticks (v_t+ = 0).
struct FrictionCheck {
  WallDropResult sliding, sticking;

  // The sliding drop within `tolerance` (m/s) of Coulomb's v_t+ and below 0.9 m/s (friction
  // acted: 1 - 0.2 (1 + 0.73) 0.5 = 0.83 at mu 0.2, eta 0.1), the sticking one within it of 0.
  bool is_coulombs(double tolerance) const {
    return std::abs(sliding.tangential_after - sliding.tangential_expected) <= tolerance &&
           sliding.tangential_after < 0.9 && std::abs(sticking.tangential_after) <= tolerance;
  }
  // "sliding v_t+ a (Coulomb b), sticking v_t+ c"
  std::string text() const {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "sliding v_t+ %.9f (Coulomb %.9f), sticking v_t+ %.3e",
                  sliding.tangential_after, sliding.tangential_expected, sticking.tangential_after);
    return buffer;
  }
};

// The two drops of FrictionCheck, by the test's drop(q, vn, vt).
inline FrictionCheck check_coulomb_friction(
    const RecipeRequest& q,
    const std::function<WallDropResult(const RecipeRequest&, double, double)>& drop) {
  FrictionCheck f;
  f.sliding = drop(q, 0.5, 1.0);
  f.sticking = drop(q, 0.5, 0.05);
  return f;
}

// The same for a scene object with the two members: reset(gap0, vn, vt) and step().
template <class WallScene>
WallDropResult measure_wall_drop(WallScene& scene, const RecipeRequest& q, double vn, double vt,
                                 int phases = 8) {
  return measure_wall_drop(
      q, vn, vt, [&](double g, double n, double t) { scene.reset(g, n, t); },
      [&] { return scene.step(); }, phases);
}

// What every flat-wall scene keeps: the recipe it applies and the request it was made for. A test's
// WallScene derives from it and adds reset(gap0, vn, vt) and step().
class FlatWallScene {
 public:
  FlatWallScene(const Recipe& recipe, const RecipeRequest& q) : recipe_(recipe), q_(q) {}

 protected:
  static constexpr double kRadius = 0.1;  // m: the moving body's radius (a sphere, circle or disk)
  Recipe recipe_;
  RecipeRequest q_;
};

// One flat-wall drop series (measure_wall_drop) at normal speed vn and tangential speed vt (m/s)
// on a WallScene(recipe, q) built from EngineType's recipe for q.
template <class EngineType, class WallScene>
WallDropResult drop_on_flat_wall(const RecipeRequest& q, double vn, double vt) {
  WallScene scene(EngineType().recipe(q), q);
  return measure_wall_drop(scene, q, vn, vt);
}

}  // namespace whirlbench::engines
