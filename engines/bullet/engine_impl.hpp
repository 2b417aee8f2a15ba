// The Bullet 3.24 adapter: the disk-in-bore scene built in Bullet and seen through the Engine
// interface. Built twice from the same sources: against Bullet's double-precision libraries
// (engine "bullet", BT_USE_DOUBLE_PRECISION) and, where installed, its single-precision ones
// (engine "bullet-float32").
//
// The scene (SI, core/conventions.hpp): a btDiscreteDynamicsWorld without gravity holding two
// bodies, the disk (dynamic) and the bore (static, mass 0, exact or faceted: bore.hpp).
// - Disk: btCylinderShapeZ of radius r and thickness kDiskThicknessFactor r, mass M, restitution 0,
//   friction mu, rolling and spinning friction 0, linear and angular damping 0, deactivation
//   disabled, gyroscopic term off, linear factor (1, 1, 0) and angular factor (0, 0, 1).
// - Spin: the disk's local inertia is zero, which Bullet reads as an infinite moment of inertia
//   (btRigidBody::setMassProps stores 1/I = 0), and its angular velocity is set to (0, 0, omega)
//   before every step: contact cannot change the spin, neither within the step's solve (the
//   friction row sees the mass M alone) nor across steps.
// - Bending mode (paper eqs 1-2): the force -M omegaB^2 p - 2 xi omegaB M v, from the state at the
//   start of the step, applied with applyCentralForce before every step (Bullet clears forces at
//   the end of stepSimulation).
// - Stepping: stepSimulation(h, 0, h), exactly one internal step of h. Within it Bullet detects
//   contacts at the start-of-step positions x0, solves the contact rows for v1 (with the applied
//   force folded into v1), then integrates x1 = x0 + h v1 (symplectic Euler).
// - Contact (paper eqs 3-5): the disk carries the (K', c') of the contact mapping
//   (setContactStiffnessAndDamping), the wall (BT_LARGE_FLOAT, 0) and friction 1; no speculative
//   contacts (contact processing threshold 0 on both bodies), split impulse off, restitution 0,
//   two friction directions per point (the second is along z, where the disk cannot move).
//   engine_impl.cpp documents how Bullet turns these into its ERP and CFM.
#pragma once

#include <btBulletCollisionCommon.h>
#include <btBulletDynamicsCommon.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "bore.hpp"
#include "whirlbench/engines/adapter_support.hpp"
#include "whirlbench/engines/contact_mapping.hpp"
#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines::bullet {

#ifdef BT_USE_DOUBLE_PRECISION
inline constexpr std::string_view kEngineName = "bullet";
inline constexpr std::string_view kPrecision = "float64";
#else
inline constexpr std::string_view kEngineName = "bullet-float32";
inline constexpr std::string_view kPrecision = "float32";
#endif
inline constexpr std::string_view kVariant = "sequential_impulse";
// Variant "shipped": Bullet as its users get it. The scene's friction and the restitution
// coefficient X(eta) of eq 7 go into Bullet's own friction and restitution, and everything else
// keeps Bullet's defaults: no contact stiffness or damping (a rigid contact with the solver's
// ERP/ERP2 and global CFM), split impulse on, speculative contacts on (contact processing
// threshold BT_LARGE_FLOAT). The contact mapping setting does not apply to it.
inline constexpr std::string_view kShippedVariant = "shipped";

// The disk's thickness in units of r (dimensionless). It matters only to the faceted wall, whose
// facets are kWallHeightFactor times taller than the disk and centred on the disk's plane.
inline constexpr double kDiskThicknessFactor = 0.2;
inline constexpr double kWallHeightFactor = 2.0;
// The disk's collision margin: Bullet's default for convex shapes (m), capped at half the disk's
// half-thickness so that the cylinder keeps a core. Bullet puts the margin inside the cylinder's
// outer extents, so the wall still meets the disk at radius r; only the rim's rounding changes.
inline constexpr double kDefaultDiskMargin = 0.04;
// The sequential-impulse solver's mode: Bullet's default (warm starting, SIMD rows where the build
// has them) plus a second friction direction per contact.
inline constexpr int kSolverMode =
    SOLVER_USE_WARMSTARTING | SOLVER_SIMD | SOLVER_USE_2_FRICTION_DIRECTIONS;

// "3.24" from btGetVersion() (the version of the headers the plugin was built against).
std::string bullet_version();

// What Bullet's manifolds hold after a step, for diagnostics beyond Sample (faceted-bore findings).
struct ContactDiagnostics {
  int solved_points = 0;        // points the solver used (distance <= processing threshold)
  int manifold_points = 0;      // every point kept in the disk's manifolds
  double max_tilt = 0.0;        // rad, largest angle of a solved point's normal out of the plane
  double max_off_radial = 0.0;  // rad, largest in-plane angle between a normal and -e_rho
  double normal_tangential_force = 0.0;  // N, the normal impulses' component along +theta / h
  double combined_stiffness = 0.0;       // N/m, the first solved point's K used by the solver
  double combined_damping = 0.0;         // N s/m, the first solved point's c used by the solver
  double combined_friction = 0.0;        // the first solved point's friction coefficient
};

// A Bullet dynamics world and the parts it points to (the adapter's scene and the recipe test's
// flat wall build theirs alike, build_dynamics_world).
struct DynamicsWorld {
  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
};

// Builds w's parts in order: the default collision configuration, its dispatcher (then
// `on_dispatcher`, to register collision algorithms before the world exists), a dynamic AABB tree
// broadphase, the sequential-impulse solver and the discrete dynamics world, without gravity.
void build_dynamics_world(DynamicsWorld& w,
                          const std::function<void(btCollisionDispatcher&)>& on_dispatcher = {});

// The Bullet objects of one scene, owned together and torn down in a safe order.
struct NativeScene : DynamicsWorld {
  NativeScene() = default;
  NativeScene(const NativeScene&) = delete;
  NativeScene& operator=(const NativeScene&) = delete;
  ~NativeScene();

  ExactBoreCreateFunc exact_create;  // registered with the dispatcher; outlives it
  std::unique_ptr<btCylinderShapeZ> disk_shape;
  std::unique_ptr<ExactBoreShape> exact_bore;
  std::unique_ptr<FacetedBore> faceted_bore;
  std::unique_ptr<btRigidBody> bore;
  std::unique_ptr<btRigidBody> disk;
};

class BulletEngine final : public Engine {
 public:
  BulletEngine();
  ~BulletEngine() override;

  EngineInfo info() const override;
  void reset(const Scene& scene, const EngineSettings& settings) override;
  void step() override;
  Sample observe() const override;
  std::map<std::string, std::string> settings_used() const override;
  // The native contact parameters for a Kelvin-Voigt wall (recipe.cpp).
  Recipe recipe(const RecipeRequest& request) const override;

  // Native access for this folder's benchmark and trial programs (never leaves engines/bullet/).
  NativeScene& native() { return *native_; }
  double time_step() const { return h_; }  // s
  const Scene& scene() const { return scene_; }
  ContactDiagnostics contact_diagnostics() const;

 private:
  std::unique_ptr<NativeScene> native_;
  Scene scene_{};
  EngineSettings settings_{};
  double h_ = 0.0;        // s
  bool shipped_ = false;  // variant kShippedVariant
  long long steps_ = 0;
  SpringDamper spring_damper_{};       // (K', c') handed to Bullet
  int initial_points_ = 0;             // the sample at reset: contact points found there
  double initial_normal_force_ = 0.0;  // N, the contact law at the initial state (reset())
  std::map<std::string, std::string> used_;
};

}  // namespace whirlbench::engines::bullet
