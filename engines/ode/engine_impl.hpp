// The ODE 0.16 adapter: the disk-in-bore scene built in ODE and seen through the Engine interface.
//
// The scene (SI, core/conventions.hpp): one dynamic body, the disk, of mass M, an ODE cylinder geom
// of radius r and axis +z, kept in the plane z = 0 by a Plane2D joint; the bore is static (exact or
// faceted, bore.hpp). No gravity, auto-disable off, gyroscopic term off.
//
// - Spin: the disk's moment of inertia is kSpinInertiaFactor M r^2 about every axis and its
//   angular velocity is set to (0, 0, omega) before every step, so contact cannot change the spin
//   and the friction row sees the mass M alone (relative error r^2 M / I = 1 / kSpinInertiaFactor).
// - Bending mode (paper eqs 1-2): the force -M omegaB^2 p - 2 xi omegaB M v, from the state at the
//   start of the step, added with dBodyAddForce before every step (ODE clears forces after a step).
// - Contact (paper eqs 3-5): per step dCollide(disk, bore) -> dJointCreateContact into a joint
//   group -> attach (disk, 0) -> step -> dJointGroupEmpty. Surface mode dContactSoftERP |
//   dContactSoftCFM | dContactApprox1 | dContactFDir1 | dContactMu2 with mu2 = 0: Coulomb friction
//   with mu as a coefficient of the normal force (Approx1), one friction row along
//   fdir1 = z x normal (the in-plane tangent), none along z, no bounce.
//
// How ODE applies soft_erp and soft_cfm (read in ODE 0.16.2, joints/contact.cpp and step.cpp /
// quickstep.cpp): the contact row's right-hand side is c = soft_erp * depth / h (capped by the
// world's max correcting velocity, depth reduced by the surface layer) and its CFM is soft_cfm; the
// stepper multiplies both by 1/h and solves (J M^-1 J^T + soft_cfm / h) F = c / h - J (v0 / h +
// M^-1 f_ext) for the row's force F >= 0 (a force, not an impulse). With v1 = v0 + h M^-1 (f_ext +
// J^T F) this is exactly
//     J v1 + soft_cfm F = soft_erp depth0 / h.
// With ERP = h K' / (h K' + c') and CFM = 1 / (h K' + c') (engines/contact_mapping.hpp, no
// further scaling by h) and the separation rate s = J v1 (= -d(depth)/dt), it reads
//     F = K' (depth0 - h s) - c' s,  clamped at F >= 0,
// a backward-Euler Kelvin-Voigt wall whose spring sees the end-of-step penetration
// depth1 = depth0 - h s and which lets go when the force returns to zero. Textbook: (K', c') =
// (K, c); matched: the discretisation-matched pair with Meff = M (the normal passes through the
// disk's centre, so its rotational inertia does not enter the normal row). The max correcting
// velocity is infinite and the surface layer 0, so neither alters the spring term.
#pragma once

#include <ode/ode.h>

#include <array>
#include <map>
#include <memory>
#include <string>

#include "bore.hpp"
#include "whirlbench/engines/contact_mapping.hpp"
#include "whirlbench/engines/engine_adapter.hpp"

namespace whirlbench::engines::ode {

// The disk's moment of inertia about every axis, in units of M r^2 (dimensionless).
inline constexpr double kSpinInertiaFactor = 1.0e12;
// The disk's thickness (the cylinder geom's length), in units of r: it matters only to the faceted
// wall, whose facets are kWallHeightFactor times taller and centred on the disk's plane.
inline constexpr double kDiskThicknessFactor = 0.2;
inline constexpr double kWallHeightFactor = 2.0;
// Contact slots offered to dCollide per step. The exact bore uses one; the faceted bore's
// cylinder-trimesh collider reports about 2 points per triangle touched (86 for a 2 mm deep
// impact on 360 facets). Steps that fill every slot are counted in settings_used().
inline constexpr int kMaxContacts = 256;
// A blown-up state (BlowUpGuard, adapter_support.hpp) is reported as NaN and ODE is no longer
// stepped, because ODE aborts the process when its numbers overflow (dxNormalize4's assertion).
// dRandSetSeed's value at every reset: dWorldQuickStep reorders rows with ODE's global generator.
inline constexpr unsigned long kRandomSeed = 0;

enum class Variant { step, quickstep };

// Initialises ODE once per process (dInitODE2(0), guarded; ODE's messages are counted instead of
// printed) and allocates ODE's per-thread data for the calling thread. Safe to call repeatedly.
void ensure_ode_initialised();
// ODE's warnings (dMessage, e.g. "LCP internal error" from dWorldStep's Dantzig solver on
// degenerate multi-contact rows) since the process started, and the last one's text.
long long ode_message_count();
std::string ode_last_message();

// The ODE version the plugin was built against (pkg-config) and the runtime's configuration string.
std::string ode_version();
std::string ode_configuration();
bool ode_is_double_precision();  // dReal is double and dGetConfiguration says so

// The scene built in ODE (the adapter's and the benchmark's bare loop's, build_native_scene): the
// world, the contact joint group, the disk's body and cylinder geom kept in z = 0 by a Plane2D
// joint, and the bore. Destroys them all with itself.
struct NativeScene {
  dWorldID world = nullptr;
  dJointGroupID contact_group = nullptr;
  dBodyID body = nullptr;
  dGeomID disk_geom = nullptr;
  dJointID plane_joint = nullptr;
  std::unique_ptr<Bore> bore;

  NativeScene() = default;
  ~NativeScene();
  NativeScene(const NativeScene&) = delete;
  NativeScene& operator=(const NativeScene&) = delete;
};

// The disk's thickness for a scene (m): kDiskThicknessFactor r.
double disk_thickness(const Scene& scene);

// Builds the scene in ODE as the header describes: ODE initialised, the random seed reset to
// kRandomSeed, no gravity, auto-disable off, no correcting-velocity cap, no surface layer,
// settings.solver_iterations quickstep sweeps, the disk of mass M and inertia kSpinInertiaFactor M
// r^2, gyroscopic term off, the bore of settings.bore (and settings.facets), and the scene's
// initial state and spin. The settings are taken as validated.
std::unique_ptr<NativeScene> build_native_scene(const Scene& scene, const EngineSettings& settings);

// Joins the step's contacts (geoms[0, contacts), from dCollide) to the disk as contact joints in
// the scene's group, with the surface the header describes: Coulomb friction mu, soft_erp and
// soft_cfm from ec (K' and c' shared among the points), and their feedback in feedback[0,
// contacts).
void attach_contacts(NativeScene& native, const dContactGeom* geoms, int contacts, double friction,
                     const ErpCfm& ec, dJointFeedback* feedback);

class OdeEngine final : public EngineAdapter {
 public:
  OdeEngine();
  ~OdeEngine() override;

  void reset(const Scene& scene, const EngineSettings& settings) override;
  void step() override;
  std::map<std::string, std::string> settings_used() const override;
  // The native contact parameters for a Kelvin-Voigt wall (recipe.cpp).
  Recipe recipe(const RecipeRequest& request) const override;

 private:
  void observe_initial_contacts(double nx, double ny);
  void update_sample(int contacts, double fx, double fy, double nx, double ny);

  Variant variant_ = Variant::step;
  SpringDamper spring_damper_{};
  ErpCfm erp_cfm_{};
  double disk_thickness_ = 0.0;  // m

  std::unique_ptr<NativeScene> native_;

  std::array<dContactGeom, kMaxContacts> contact_geoms_{};
  std::array<dJointFeedback, kMaxContacts> feedback_{};  // ODE writes here during the step

  long long saturated_steps_ = 0;    // steps whose contacts filled every slot
  long long messages_at_reset_ = 0;  // ode_message_count() at reset
};

}  // namespace whirlbench::engines::ode
