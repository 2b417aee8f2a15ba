// The MuJoCo 2.2 adapter: the disk-in-bore scene built in MuJoCo and seen through the Engine
// interface.
//
// The scene (SI, core/conventions.hpp), loaded from an XML string through a virtual file system
// and then given its exact numbers by editing mjModel: no gravity, Euler integrator, elliptic
// friction cone, Newton solver, dense Jacobian. The world body holds the bore (a cylinder geom
// standing in for the exact wall, bore.hpp); one body, the disk, a sphere geom of radius r and
// mass M, has three joints: slides along x and y (the disk stays in the plane z = 0 and cannot
// tilt) and a hinge about z for the spin.
//
// - Spin: the hinge carries an armature of kSpinInertiaFactor M r^2 and its velocity is set to
//   omega before every step, so contact cannot change the spin and the friction row sees the
//   mass M alone (relative error 1 / kSpinInertiaFactor).
// - Bending mode (paper eqs 1-2): the force -M omegaB^2 p - 2 xi omegaB M v, from the state at the
//   start of the step, in qfrc_applied before every step.
// - Contact (paper eqs 3-5): condim 3 with friction "mu 0 0" (condim 1, frictionless, when
//   mu = 0: MuJoCo clamps a zero friction to mjMINMU = 1e-5), solimp = (dmin, dmax, width,
//   midpoint, power) with dmin = dmax = d = mjMAXIMP = 0.9999, solref = (-k, -b) in MuJoCo's
//   "direct" form, both per unit effective mass (below), margin and gap 0.
//
// How MuJoCo 2.2.2 solves a contact (read in engine_core_constraint.c, mj_makeImpedance and
// mj_referenceConstraint; engine_forward.c, mj_step1/mj_step2 and mj_Euler):
//   1. At the start-of-step state (q0, v0) each contact row gets a reference acceleration
//        aref = -B vel - K I pos,   K = k / dmax^2,  B = b / dmax,  I = d (flat impedance),
//      with pos the contact's signed distance (< 0 in penetration) and vel = J v0 its separation
//      speed; and a regulariser R = (1 - d)/d * diagApprox, diagApprox the row's approximate
//      inverse inertia (body_invweight0 of the two bodies).
//   2. The convex solver finds the acceleration a minimising the Gauss term plus the soft
//      constraint cost. For a normal row inside the friction cone, with A = J M^-1 J^T, the
//      solution is J a = (A aref + R J a0) / (A + R), a0 the unconstrained acceleration. With
//      diagApprox = A (this adapter sets the disk's body_invweight0 to 1/M, the exact A of the
//      normal row, whose line passes through the disk's centre) that is
//        J a = (1 - d) J a0 + d aref = (1 - d) J a0 - (b vel + k pos).
//   3. Euler: v1 = v0 + h a, q1 = q0 + h v1 (symplectic Euler; no joint damping, so nothing
//      implicit). Forces are from the start-of-step state: the contact is an explicit
//      spring-damper, unlike ODE's and Bullet's backward-Euler rows.
// So MuJoCo's contact is not the paper's Kelvin-Voigt wall with a free external load: along the
// normal, the applied load (here the bending spring and its damping, J a0) acts with the weight
// 1 - d = 1e-4 only. Its penetration x = -pos then obeys x'' = -k x - b x' + (1 - d) g (g the
// load's acceleration into the wall), where the paper has x'' = -(K/M) x - (c/M) x' + g. In an
// impact the load is small (about 2 % of the peak wall force in the documented scene), but in
// rolling contact it is most of the balance: the static penetration comes out as
// M rho Omega^2 / K instead of M rho (Omega^2 - omegaB^2) / K, and the contact lets go when
// K x + c x' falls below d M g instead of 0. Two variants:
//   - "native" (the default, what a MuJoCo user gets): MuJoCo's own step (mj_step1, mj_step2),
//     nothing edited.
//   - "compensated": between MuJoCo's velocity stage and its constraint solve the
//     adapter adds J a0 to each contact's normal reference acceleration (efc_aref), so that
//     J a = J a0 - (b vel + k pos) exactly: the paper's wall with the load acting freely, the
//     normal force M (k x + b x') >= 0 and the release at zero force (eq 3 and
//     core/conventions.hpp). The friction rows are left as MuJoCo builds them. A named variant
//     for separating MuJoCo's normal-load weighting from the rest of its contact model.
//   - "shipped" (kShippedVariant): MuJoCo's own contact defaults, what a MuJoCo user gets who
//     sets only the geometry, the mass and the friction coefficient: solref and solimp left at
//     MuJoCo's defaults (solref = (0.02, 1), a time constant of 0.02 s at critical damping;
//     solimp = (0.9, 0.95, 0.001, 0.5, 2)), the default solver (Newton), iterations (100) and
//     tolerance (1e-8), the default pyramidal cone, Jacobian and impratio, and MuJoCo's own
//     body_invweight0. The scene's K, eta, the contact mapping and solver_iterations do not
//     apply to it; the scene's geometry, mass, friction, bending load and imposed spin do. Its
//     wall is therefore not the paper's Kelvin-Voigt wall: it is measured beside the others,
//     not expected to match the reference.
// Friction (both variants, elliptic cone): MuJoCo's friction rows have no position term and take
// the normal row's B as their velocity reference, aref_t = -B vel_t, with R_t = R_n / impratio.
// Inside the cone the slip therefore decays as exp(-b t) (b = c/M = 2 eta sqrt(K/M) for the
// textbook mapping) rather than being stopped within a step as in Coulomb's law: sticking is
// gradual, and a rolling disk carries a small steady slip (its friction force divided by M b).
// While sliding, MuJoCo's soft elliptic cone couples the friction back into the normal row: on
// the cone's surface the normal residual J a - aref grows by about mu |J_t a - aref_t|, and with
// aref_t = -b vel_t that is a separating push of about mu b |slip| per unit mass, carried by the
// reported normal force but not by the spring. Measured in the documented scene (h = T/50,
// matched): a sliding impact (v- = 1.5 r|omega|) leaves with u+ 1 % low and v+ 0.017 r|omega|
// high; in the sliding precession below the limit (0.95 omega_bar_lim, slip up to 0.13 r|omega|)
// the penetration reaches zero at 0.29 s while the reported normal force is still 8 N, and the
// disk chatters on the wall (about 160 re-contacts) until its loss at 0.510 s (reference
// 0.519 s). Both are properties of MuJoCo 2.2 (a per-friction solreffriction exists only from
// 2.3.6), measured and reported, not corrected here.
//
// Contact mappings for MuJoCo's own discretisation (per unit effective mass Meff = M; the solref
// values are -k, -b):
//   - textbook: k = K/M, b = c/M (c = 2 eta sqrt(M K), paper eq 3).
//   - matched: the explicit step of x'' = -k x - b x' above, x1 = x0 + h v1,
//     v1 = v0 - h (k x0 + b v0), has det = 1 - h b and trace = 2 - h b - h^2 k. The exact flow
//     over h has eigenvalues exp((-eta w +- i wd) h), w = sqrt(K/M), wd = w sqrt(1 - eta^2), so
//     det = q^2, trace = 2 q cos(wd h) with q = exp(-eta w h). Equating:
//        b' = (1 - q^2) / h,   k' = (1 + q^2 - 2 q cos(wd h)) / h^2,
//     both positive for every h > 0 and eta in [0, 1) (at eta = 0, b' = 0 and
//     k' = 2 (1 - cos(w h)) / h^2: defined, unlike the backward-Euler matched mapping of
//     engines/contact_mapping.hpp, which has no ERP/CFM form there). This is not the ODE/Bullet
//     matched pair: MuJoCo's step is explicit, theirs backward Euler.
#pragma once

#include <mujoco/mujoco.h>

#include <map>
#include <memory>
#include <string>

#include "bore.hpp"
#include "whirlbench/engines/contact_mapping.hpp"
#include "whirlbench/engines/engine_adapter.hpp"

namespace whirlbench::engines::mujoco {

// The hinge's armature in units of M r^2 (dimensionless).
inline constexpr double kSpinInertiaFactor = 1.0e12;
// The constraint impedance d = dmin = dmax: MuJoCo's maximum, mjMAXIMP.
inline constexpr double kImpedance = mjMAXIMP;
// solimp's width (m), midpoint and power: unused with dmin = dmax (a flat impedance), recorded.
inline constexpr double kImpedanceWidth = 1.0e-3;
// The Newton solver's tolerance: 0, i.e. iterate until a step brings no improvement (two to four
// iterations for the single contact) or solver_iterations is reached. MuJoCo scales its
// improvement and gradient tests by 1 / (stat.meaninertia nv), and meaninertia, the mean diagonal
// of the mass matrix, is dominated by the spin hinge's armature (about 1e11 kg m^2 here): with any
// positive tolerance the solver stops after one iteration with forces that disagree with the
// accelerations (measured: normal forces of 470 N reported in a rolling contact whose balance is
// 13.7 N, and a precession that neither decays nor holds).
inline constexpr double kSolverTolerance = 0.0;

enum class Variant { compensated, native, shipped };
inline constexpr const char* kShippedVariant = "shipped";

// "2.2.2" from mj_versionString() at run time; the header's mjVERSION_HEADER for the build.
std::string mujoco_version();

// The MuJoCo model and data of one scene, owned together.
struct NativeScene {
  NativeScene() = default;
  NativeScene(const NativeScene&) = delete;
  NativeScene& operator=(const NativeScene&) = delete;
  ~NativeScene();

  mjModel* model = nullptr;
  mjData* data = nullptr;
  int disk_body = -1;
  int disk_geom = -1;
  int bore_geom = -1;
};

// Builds the scene (XML through a VFS, then the exact numbers written into mjModel) at the
// scene's initial state. With `mujoco_defaults` (variant "shipped") the contact and solver keep
// MuJoCo's defaults and `contact` and `solver_iterations` are not used. Throws InvalidParameter
// for what the scene cannot be, std::runtime_error if MuJoCo refuses the model.
std::unique_ptr<NativeScene> build_native_scene(const Scene& scene, double time_step,
                                                const UnitSpringDamper& contact,
                                                int solver_iterations,
                                                bool mujoco_defaults = false);

// The bending load (paper eqs 1-2, from the state at the start of the step) into qfrc_applied and
// the imposed spin into the hinge's velocity: what the adapter does before every step.
void apply_bending_and_spin(const Scene& scene, mjData* d);

// One step of the compensated variant's sequence, without the adapter's checks and samples (for
// the benchmark's bare loop): the forward stages up to the smooth acceleration, J a0 added to each
// contact's normal reference acceleration, the constraint solve and the Euler update.
void compensated_step(const mjModel* m, mjData* d);

class MujocoEngine final : public EngineAdapter {
 public:
  MujocoEngine();
  ~MujocoEngine() override;

  void reset(const Scene& scene, const EngineSettings& settings) override;
  void step() override;
  std::map<std::string, std::string> settings_used() const override;
  // The native contact parameters for a Kelvin-Voigt wall (recipe.cpp).
  Recipe recipe(const RecipeRequest& request) const override;

 private:
  void apply_loads();
  void update_sample();

  std::unique_ptr<NativeScene> native_;
  Variant variant_ = Variant::native;
  UnitSpringDamper contact_{};
};

}  // namespace whirlbench::engines::mujoco
