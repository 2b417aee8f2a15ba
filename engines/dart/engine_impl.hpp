// The DART 6.12 adapter: the disk-in-bore scene built in DART and seen through the Engine
// interface.
//
// The scene (SI, core/conventions.hpp): a skeleton of one body node, the disk, of mass M on a
// PlanarJoint in the xy plane (x, y and the rotation about z), with a SphereShape of radius r
// (collision and dynamics aspects); the wall is an immobile skeleton that is not added to the
// world (the world's own collision detection then finds nothing: every contact is handed to the
// constraint solver by the adapter). No gravity.
//
// - Spin: the disk's moment of inertia about z is kSpinInertiaFactor M r^2 and the rotation's
//   velocity is set to omega before every step, so contact cannot change the spin and the
//   friction row sees the mass M alone (relative error r^2 M / I = 1 / kSpinInertiaFactor).
// - Bending mode (paper eqs 1-2): the force -M omegaB^2 p - 2 xi omegaB M v, from the state at the
//   start of the step, added with BodyNode::addExtForce before every step (World::step clears it).
// - Contact (paper eqs 3-5): each step the bore's contacts (bore.hpp) become constraints built
//   just before World::step (their Jacobians are taken in the constructor), added with
//   ConstraintSolver::addConstraint and removed after the step. Friction: DART's friction rows
//   are its primary direction (for an in-plane normal n and the default first friction direction
//   z: -z) and the secondary n x z (the in-plane tangent), each bounded by its coefficient times
//   the normal impulse (Coulomb's box); the disk's primary coefficient is 0 and its secondary mu
//   (DART takes the minimum of the two shapes'; the wall's are mu as well).
//
// How DART applies ERP and CFM (read in DART 6.12, constraint/ContactConstraint.cpp and
// BoxedLcpConstraintSolver.cpp): per contact row the LCP is A (1 + cfm) lambda = b + w with A the
// row's inverse effective mass (1/M on the normal row through the disk's centre), lambda the
// impulse, b = -J v0 + ERP depth0 / h on the normal row (v0 the velocity after the free step)
// and cfm a *relative* constraint force mixing added to A's diagonal (A_ii *= 1 + cfm). With
// F = lambda / h that is
//     J v1 + (cfm h / M) F = ERP depth0 / h,
// ODE's form with CFM_ode = cfm h / M. So ERP = h K' / (h K' + c') and cfm = M / (h (h K' + c'))
// give the backward-Euler Kelvin-Voigt wall F = K' (depth0 - h s) - c' s, clamped at F >= 0
// (engines/contact_mapping.hpp), textbook (K, c) or matched (K', c').
//
// The variants differ in where that cfm goes:
// - soft: DART's own ContactConstraint with the global statics ERP and CFM (what a DART user
//   gets). DART applies the same relative CFM to the friction rows: a sticking contact creeps at
//   v_t = -(cfm h / M) F_t, so sticking is lost (Capabilities::coulomb_friction = false).
// - kv: a ContactConstraint subclass (NormalCompliantContactConstraint) that applies cfm to the
//   normal row only and kTinyCfm to the friction rows: Coulomb friction, eqs 8-10.
// - rigid: DART's ContactConstraint with the restitution coefficient X(eta) (eq 7, core's
//   restitution_coefficient) on the disk (1 on the wall: DART multiplies them), ERP kRigidErp
//   (DART's default: the penetration correction that bounds the rolling drift) and CFM kTinyCfm:
//   an impulsive wall. DART bounces only when X times the approach speed exceeds its
//   compile-time DART_BOUNCING_VELOCITY_THRESHOLD (kDartBounceThreshold, 0.1 m/s); below it the
//   contact becomes plastic.
//
// The ERP, CFM, error allowance and maximum error-reduction velocity are process-wide statics of
// constraint::ContactConstraint: every step() writes them (so instances stepped one after the
// other in one thread never see each other's), and two instances must never step at once
// (EngineInfo::thread_safe = false).
#pragma once

#include <dart/collision/Contact.hpp>
#include <dart/constraint/ContactConstraint.hpp>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/simulation/World.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bore.hpp"
#include "whirlbench/engines/contact_mapping.hpp"
#include "whirlbench/engines/engine_adapter.hpp"

namespace whirlbench::engines::dart_engine {

// The disk's moment of inertia about z, in units of M r^2 (dimensionless).
inline constexpr double kSpinInertiaFactor = 1.0e12;
// The faceted wall's height (m per m of r): the sphere touches it on its equator only.
inline constexpr double kWallHeightFactor = 0.4;
// The relative CFM of rows meant to be rigid (DART's setter clamps anything smaller to 1e-9).
inline constexpr double kTinyCfm = 1.0e-9;
// The rigid variant's error reduction parameter (dimensionless): DART's own default (DART_ERP in
// constraint/ContactConstraint.cpp). Why not 0: DART's contact row holds the normal velocity at
// the step's start normal n0, J v1 = b, and the disk then moves along the tangent of its circle,
// so each step of rolling on the bore at speed V takes it h^2 V^2 / (2 rho) outward (rho = R - r
// for the centre's circle). With ERP 0 nothing takes it back: the penetration grows by
// h V^2 / (2 rho) per second without bound (9.2e-3 m/s at h = T/5, V = 1.72 m/s, the onset
// experiment's drift past the observer's bound after 1 s). DART's correction velocity
// b = ERP (depth - allowance) / h balances it at depth = h^2 V^2 / (2 rho ERP): 7.9e-4 m at T/5
// and 2 m/s (measured 7.8e-4 m, engines_test_rigid_conformance RollingContactDepthDoesNotDrift,
// where ERP 0 grew 1.1e-2 m in a second), 4.9e-7 m at T/200. It leaves the restitution alone: DART
// takes the larger of the correction and X times the approach speed, and an impact's depth is at
// most h u-, so the correction ERP depth / h <= ERP u- is below X u- for X > ERP (X(0.8) = 0.18, eq
// 7 corrected). The maximum error-reduction velocity stays unlimited: DART's default cap (1e-3 m/s)
// is below that drift.
inline constexpr double kRigidErp = 0.01;
// DART_BOUNCING_VELOCITY_THRESHOLD in constraint/ContactConstraint.cpp (m/s), a compile-time
// constant of the library: no bounce while restitution x approach speed is at or below it.
inline constexpr double kDartBounceThreshold = 0.1;

enum class Variant { soft, kv, rigid };

std::string dart_version();

// DART's ContactConstraint with the compliance on the normal row only: the relative CFM
// cfm_normal on row 0 and cfm_friction on the friction rows (instead of the global CFM on all).
// It records the row whose unit impulse DART applies (applyUnitImpulse) and scales that row's
// diagonal in getVelocityChange. Holds the Contact by reference (DART's base does): keep it alive
// until the constraint is removed.
class NormalCompliantContactConstraint final : public ::dart::constraint::ContactConstraint {
 public:
  NormalCompliantContactConstraint(::dart::collision::Contact& contact, double time_step,
                                   double cfm_normal, double cfm_friction);

 protected:
  void applyUnitImpulse(std::size_t index) override;
  void getVelocityChange(double* vel, bool withCfm) override;

 private:
  double cfm_normal_, cfm_friction_;
  std::size_t row_ = 0;
};

class DartEngine final : public EngineAdapter {
 public:
  DartEngine();
  ~DartEngine() override;

  void reset(const Scene& scene, const EngineSettings& settings) override;
  void step() override;
  std::map<std::string, std::string> settings_used() const override;
  Recipe recipe(const RecipeRequest& request) const override;

  // For the benchmark's bare loop: the same native calls without the observation.
  void step_native();

 private:
  void apply_globals(std::size_t contacts) const;
  void observe_initial_contacts();
  void update_sample(std::size_t contacts, double fx, double fy, double nx, double ny);
  double relative_cfm(std::size_t contacts) const;

  Variant variant_ = Variant::soft;
  SpringDamper spring_damper_{};
  ErpCfm erp_cfm_{};          // the compliant variants' ERP and CFM (ODE's form), 0 for rigid
  double restitution_ = 0.0;  // the rigid variant's X(eta), 0 for the compliant ones

  std::shared_ptr<::dart::simulation::World> world_;
  std::shared_ptr<::dart::dynamics::Skeleton> disk_, wall_;
  ::dart::dynamics::BodyNode* disk_body_ = nullptr;
  ::dart::dynamics::ShapeNode* disk_shape_ = nullptr;
  ::dart::dynamics::ShapeNode* wall_shape_ = nullptr;
  std::unique_ptr<Bore> bore_;
  std::vector<::dart::collision::Contact> contacts_;  // held by reference by the constraints
  std::vector<std::shared_ptr<::dart::constraint::ContactConstraint>> constraints_;

  std::size_t max_contacts_ = 0;
};

}  // namespace whirlbench::engines::dart_engine
