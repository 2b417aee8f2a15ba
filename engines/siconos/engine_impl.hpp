// The Siconos 4.4 adapter: the disk-in-bore scene as a nonsmooth Lagrangian system, seen through
// the Engine interface. Siconos' native types never leave engines/siconos/.
//
// The scene (SI, core/conventions.hpp):
// - The disk: a LagrangianLinearTIDS with q = (x, y, theta), mass matrix diag(M, M, I) with
//   I = kSpinInertiaFactor M r^2, and the bending mode (paper eqs 1-2) as its linear stiffness
//   K = diag(M omegaB^2, M omegaB^2, 0) and damping C = diag(2 xi omegaB M, 2 xi omegaB M, 0):
//   integrated implicitly with the contact, not added as an explicit force.
// - Spin: theta_dot is set back to omega after every step (before Siconos stores the step in its
//   memory), so contact cannot change it; the tangential row's effective mass is then
//   M (1 + 1/kSpinInertiaFactor).
// - The wall: the exact bore relation (bore.hpp), a 2D friction contact with the Newton impact
//   friction law NewtonImpactFrictionNSL(X, 0, mu, 2): normal restitution X = X(eta) (eq 7 as
//   corrected, core restitution_coefficient, from the scene's contact damping ratio), no
//   tangential restitution, Coulomb friction mu. This is the rigid limit (kappa -> infinity):
//   the scene's contact stiffness K only sets the default step T/50, T = pi sqrt(M/K).
// - Time stepping: Moreau-Jean (MoreauJeanOSI, theta = 0.5), the one-step problem
//   FrictionContact(2) solved by Lemke's method (the default variant) or by NSGS, TimeStepping;
//   per step computeOneStep(), spin reset, nextStep().
// Observation: the state at the step's end; the wall's normal and friction forces are the step's
//   impulses (Interaction::lambda(1)) divided by h, in the frame of the step's relation.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "whirlbench/engines/engine_adapter.hpp"

namespace whirlbench::engines::siconos {

// The disk's moment of inertia about z, in units of M r^2 (dimensionless): the spin is imposed.
inline constexpr double kSpinInertiaFactor = 1.0e12;
// The end of the nonsmooth system's time interval (s): far beyond any run; TimeStepping needs one.
inline constexpr double kHorizon = 1.0e12;

enum class Variant { lemke, nsgs };

std::string siconos_version();  // the version Siconos' CMake config states

struct NativeScene;  // the Siconos objects (native_scene.hpp)

class SiconosEngine final : public EngineAdapter {
 public:
  SiconosEngine();
  ~SiconosEngine() override;

  void reset(const Scene& scene, const EngineSettings& settings) override;
  void step() override;
  std::map<std::string, std::string> settings_used() const override;
  Recipe recipe(const RecipeRequest& request) const override;

 private:
  void update_sample(bool in_contact, double lambda_n, double lambda_t, double nx, double ny);

  Variant variant_ = Variant::lemke;
  double restitution_ = 0.0;       // X(eta) (-)
  long long contact_steps_ = 0;    // steps with the wall interaction active
  long long solver_failures_ = 0;  // one-step problems whose solver reported non-convergence
  std::unique_ptr<NativeScene> native_;
};

}  // namespace whirlbench::engines::siconos
