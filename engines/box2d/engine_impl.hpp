// The Box2D 2.4.1 adapter: the disk-in-bore scene built in Box2D and seen through the Engine
// interface. Box2D is planar and single precision (float32 throughout, Debian's only build); its
// contacts are rigid (impulsive): no contact stiffness or damping (soft contact came with
// Box2D v3). It is scored against the rigid closed forms (ContactLaw::rigid).
//
// The scene (SI, metres: Box2D's b2_lengthUnitsPerMeter = 1, no scaling; core/conventions.hpp):
// one dynamic body, the disk, a b2CircleShape of radius r; the bore static (exact or faceted,
// bore.hpp). Gravity 0, sleeping off, warm starting off (one contact point whose normal and
// friction rows decouple: the solve converges without it, and the exact bore's rewritten manifold
// carries no impulse from the step before), continuous collision (time of impact) off: the disk
// moves at most about 1e-4 m a step at the scenes' speeds and h = T/50, far below the wall's
// 0.01 m skin and b2_linearSlop.
//
// - Spin: SetMassData with the mass M and a moment of inertia kSpinInertiaFactor M r^2, and
//   SetAngularVelocity(omega) before every step, so contact cannot change the spin and the
//   friction row sees the mass M alone (relative error 1 / kSpinInertiaFactor).
// - Bending mode (paper eqs 1-2): the force -M omegaB^2 p - 2 xi omegaB M v from the state at the
//   start of the step, ApplyForceToCenter before every step (Box2D clears forces after a step).
//   Box2D integrates v += h F / M, then solves the contact, then x += h v (symplectic Euler).
// - Contact: restitution X(eta) (core's corrected eq 7, restitution_coefficient) and friction
//   mu^2 on the disk's fixture, 0 and 1 on the wall's: Box2D mixes restitution by max and
//   friction by sqrt, so the contact has X and mu. restitutionThreshold 0 on both fixtures
//   (mixed by min): Box2D applies restitution only when the approach speed exceeds it, strictly,
//   and its 1 m/s default silently removes every bounce at or below 1 m/s. The velocity solver
//   (solver_iterations velocity iterations, kPositionIterations position iterations) gives
//   vn+ = -X vn- at the contact point and clamps the friction impulse at mu times the normal one
//   (Coulomb at the impulse level). Position correction acts only beyond b2_linearSlop = 5 mm
//   of penetration, which the scenes never reach.
#pragma once

#include <box2d/box2d.h>

#include <map>
#include <memory>
#include <string>

#include "bore.hpp"
#include "whirlbench/engines/engine_adapter.hpp"

namespace whirlbench::engines::box2d {

// The disk's moment of inertia, in units of M r^2 (dimensionless). float32 holds 1/I.
inline constexpr double kSpinInertiaFactor = 1.0e12;
// Box2D's default position iterations (b2World::Step's positionIterations).
inline constexpr int kPositionIterations = 3;

// b2_version at run time: "2.4.0" in the 2.4.1 release (its b2_version was not bumped); the
// package version (CMake's box2d_VERSION, WHIRLBENCH_BOX2D_VERSION) is the one reported.
std::string box2d_version();

// The world every user of Box2D here builds the same way (the adapter and the benchmark's bare
// loop): gravity 0, sleeping, warm starting and continuous collision off, the disk and the bore.
struct Box2dWorld {
  std::unique_ptr<b2World> world;
  b2Body* disk = nullptr;
  b2Fixture* disk_fixture = nullptr;
  b2Body* bore = nullptr;
  WallContacts contacts;
};
// Builds it from the scene's initial state with restitution X on the disk. Throws
// UnsupportedFeature for a faceted bore Box2D cannot build (bore.hpp).
void build_world(Box2dWorld& w, const Scene& scene, const EngineSettings& settings, double X);

class Box2dEngine final : public EngineAdapter {
 public:
  Box2dEngine();
  ~Box2dEngine() override;

  void reset(const Scene& scene, const EngineSettings& settings) override;
  void step() override;
  std::map<std::string, std::string> settings_used() const override;
  Recipe recipe(const RecipeRequest& request) const override;

 private:
  void update_sample(double fx, double fy, int points, double nx, double ny);
  double penetration(double x, double y) const;

  double restitution_ = 0.0;  // X (-)
  Box2dWorld w_;
};

}  // namespace whirlbench::engines::box2d
