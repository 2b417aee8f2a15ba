// The engine-neutral interface. No engine header may be included here or by any user of it:
// native engine types stay inside engines/<name>/.
//
// An engine is created by its plugin, reset from the core Scene (SI, const&) and EngineSettings,
// stepped with the fixed step h, and observed as plain Samples in SI units and the bore frame of
// core/conventions.hpp (theta positive in the rolling direction, the disk spinning at
// Scene::spin about +z).
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "whirlbench/core/scene.hpp"

namespace whirlbench::engines {

// How the wall's stiffness K and damping c are handed to an engine's constraint solver.
enum class ContactMapping {
  textbook,  // ERP = hK/(hK + c), CFM = 1/(hK + c): a backward-Euler Kelvin-Voigt contact
  matched,   // effective K', c' whose one-step map has the exact damped-oscillator eigenvalues
};

// How the bore is represented.
enum class BoreKind {
  exact,    // an analytic collider (one contact point on the disk's surface, radial normal)
  faceted,  // N facets through the engine's own mesh pipeline
};

std::string to_string(ContactMapping m);
std::string to_string(BoreKind b);
ContactMapping parse_contact_mapping(const std::string& s);  // throws InvalidParameter
BoreKind parse_bore_kind(const std::string& s);              // throws InvalidParameter

struct EngineSettings {
  double time_step = 0.0;  // h (s); 0 means T/50 with T = pi sqrt(M/K)
  ContactMapping mapping = ContactMapping::matched;
  BoreKind bore = BoreKind::exact;
  int facets = 360;                 // number of facets of a faceted bore
  int solver_iterations = 50;       // constraint-solver iterations, where the engine has them
  std::string variant;              // the engine's own variant ("" = its default), see EngineInfo
  double reference_rtol = 1.0e-10;  // the reference engine's integrator tolerance

  // h after the 0 -> T/50 rule; throws InvalidParameter for a negative or non-finite time_step.
  double resolved_time_step(const Scene& scene) const;
};

// One observation of the disk, SI units, bore frame.
struct Sample {
  double time = 0.0;                    // s
  double x = 0.0, y = 0.0, z = 0.0;     // disk centre (m)
  double vx = 0.0, vy = 0.0, vz = 0.0;  // disk centre velocity (m/s)
  double spin = 0.0;                    // angular velocity about +z (rad/s)
  double tilt_rate = 0.0;               // |angular velocity about x, y| (rad/s): 0 if planar
  bool in_contact = false;              // the engine reports at least one wall contact
  int contact_points = 0;               // how many contact points the engine reports
  double penetration = 0.0;             // max wall penetration (m), >= 0
  double normal_force = 0.0;            // total wall normal force magnitude (N), >= 0
  double friction_force = 0.0;          // total wall friction along +theta (N)
  double slip_velocity = 0.0;           // rho theta_dot - r |omega| at the disk surface (m/s)
};

struct EngineInfo {
  std::string name;                      // "reference", "bullet", "ode", ...
  std::string version;                   // the engine library's version
  std::string precision;                 // "float64", "float32"
  std::vector<std::string> variants;     // accepted EngineSettings::variant values; the first is
                                         // the default (what "" selects)
  std::vector<std::string> limitations;  // what it cannot do (faceted bore, ...), in words
  // false: never step two instances of this engine at once in one process (ODE's Debian build
  // has no thread-local collision caches); callers serialise its runs.
  bool thread_safe = true;
  // true: the engine integrates exactly between samples (the event-driven reference), so h only
  // sets the sampling; step-size effects (mapping errors, a step too large) do not exist for it.
  bool exact_between_steps = false;
  bool coulomb_friction = true;  // friction obeys Coulomb's law exactly: true sticking inside the
                                 // cone, sliding at mu N
  // Variants that keep the engine's own contact defaults instead of the scene's matched
  // Kelvin-Voigt contact (e.g. Bullet's "shipped"): measured beside the others, not expected to
  // match the reference. A subset of variants.
  std::vector<std::string> defaults_variants;
  // Variants the default suite runs besides the default (the first of variants), for variants
  // engine users run as often as the default (ODE's "quickstep"). A subset of variants; an explicit
  // --engines list is not extended by them.
  std::vector<std::string> suite_variants;
};

class Engine {
 public:
  virtual ~Engine() = default;

  virtual EngineInfo info() const = 0;
  // Builds the scene. Throws InvalidParameter for settings the engine does not accept and
  // UnsupportedFeature (below) for what it cannot do.
  virtual void reset(const Scene& scene, const EngineSettings& settings) = 0;
  // Advances one step of h.
  virtual void step() = 0;
  virtual Sample observe() const = 0;
  // Every setting actually used, for provenance (name -> value as text).
  virtual std::map<std::string, std::string> settings_used() const = 0;
};

class UnsupportedFeature : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace whirlbench::engines
