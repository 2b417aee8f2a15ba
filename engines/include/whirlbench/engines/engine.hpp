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
  // For engines whose friction is regularised (Capabilities::coulomb_friction = false) by a
  // transition speed: the slip speed vt (m/s) below which the friction force ramps linearly from
  // 0 to mu N. 0 means the engine's own default (stated in its settings_used()).
  double friction_transition_speed = 0.0;
  // For an error-controlled integrator variant: its relative accuracy (dimensionless). 0 means the
  // engine's own default (stated in its settings_used()).
  double integrator_accuracy = 0.0;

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
  int contact_points = 0;               // how many contact points the engine reports
  double penetration = 0.0;             // max wall penetration (m), >= 0
  double normal_force = 0.0;            // total wall normal force magnitude (N), >= 0
  double friction_force = 0.0;          // total wall friction along +theta (N)
};
// The slip and whether the disk is in contact are the observer's, from the state and the forces
// (observer.hpp), the same for every engine: an adapter does not report them.

// How an engine's contact law relates to the paper's Kelvin-Voigt wall, which decides the
// reference it is scored against.
enum class ContactLaw {
  compliant,  // a finite stiffness K and damping c (or their constraint form): scored against the
              // finite-kappa event-driven integrator (core/full_model.hpp)
  rigid,      // impulsive contact handed the restitution X(eta) and mu: scored against the rigid
              // closed forms (eq 7, eqs 8-10, the impact map of Section 3, eq 20)
};

std::string to_string(ContactLaw law);

// What one variant of an engine does. Experiments, the observer and the tests decide by these,
// never by an engine's or a variant's name.
struct Capabilities {
  ContactLaw contact_law = ContactLaw::compliant;
  // true: the engine integrates exactly between samples (the event-driven reference), so h only
  // sets the sampling; step-size effects (mapping errors, a step too large) do not exist for it.
  bool exact_between_steps = false;
  // friction obeys Coulomb's law exactly: true sticking inside the cone, sliding at mu N.
  bool coulomb_friction = true;
  // The variant keeps the engine's own contact defaults instead of the scene's matched
  // Kelvin-Voigt contact (e.g. Bullet's "shipped"): measured beside the others, not expected to
  // match the reference.
  bool engine_defaults = false;
  // The default suite runs this variant besides the engine's default one, for variants engine
  // users run as often as the default (ODE's "quickstep"). An explicit --engines list is not
  // extended by it. Ignored on the default variant (which always runs).
  bool in_default_suite = false;
};

// One variant of an engine: a name accepted as EngineSettings::variant and what it does.
struct VariantInfo {
  std::string name;         // "" only for an engine without named variants (the reference)
  std::string description;  // one line, for `whirlbench engines` and the report
  Capabilities capabilities;
};

struct EngineInfo {
  std::string name;                      // "reference", "bullet", "ode", ...
  std::string version;                   // the engine library's version
  std::string precision;                 // "float64", "float32"
  std::vector<std::string> limitations;  // what it cannot do (faceted bore, ...), in words
  // false: never step two instances of this engine at once in one process (ODE's Debian build
  // has no thread-local collision caches); callers serialise its runs.
  bool thread_safe = true;
  // At least one; the first is the default (what EngineSettings::variant "" selects). An engine
  // without named variants has exactly one, named "".
  std::vector<VariantInfo> variants;
  // Why the default and quick suites leave this engine out ("" = they run it): its steps cost
  // too much for their budget (the default suite within 5 minutes on 2 cores). The extended suite
  // and an explicit --engines list run it; a run that leaves it out records this reason.
  std::string suite_exclusion;

  // The variant a setting selects: "" the first, otherwise the one of that name. Throws
  // InvalidParameter("variant", name, <the accepted names>) for any other.
  const VariantInfo& variant(const std::string& name = "") const;
  // The named variants' names, in order (empty for an engine without named variants).
  std::vector<std::string> variant_names() const;
  // The capabilities of the variant a setting selects (variant(name).capabilities).
  const Capabilities& capabilities(const std::string& variant_name = "") const {
    return variant(variant_name).capabilities;
  }
};

// A contact recipe (`whirlbench recipe`): the engine's native parameters that make its contact a
// Kelvin-Voigt wall of stiffness K and damping ratio eta for a contact of effective mass M_eff
// stepped at h. Any scene, not only the disk in the bore.
struct RecipeRequest {
  double stiffness = 0.0;       // K (N/m), > 0
  double damping_ratio = 0.0;   // eta = c / (2 sqrt(K M_eff)) (-), [0, 1)
  double effective_mass = 0.0;  // M_eff (kg), > 0: 1/M_eff = 1/m1 + 1/m2 along the normal
  double time_step = 0.0;       // h (s), > 0
  ContactMapping mapping = ContactMapping::matched;
  double friction = 0.0;  // mu (-), >= 0
  std::string variant;    // the engine's variant ("" = its default)
};

struct RecipeParameter {
  std::string name;  // the engine's own name for it, e.g. "soft_erp"
  double value = 0.0;
  std::string unit;   // SI unit, or "-" for a dimensionless one
  std::string where;  // where it goes in the engine's own API (field, function, XML attribute)
};

// What the bench measured for a recipe (engines/recipe.hpp, measure_recipe): the engine run
// through this interface on the bench's own impact scenarios at the request's K, eta, M_eff and h.
// NaN where not measured.
struct RecipeMeasurement {
  bool measured = false;
  std::string scene;                   // which scene and impacts the numbers come from, in words
  double restitution = 0.0;            // the engine's u+/u-, mean over onset phases (-)
  double restitution_reference = 0.0;  // the exact integrator's for the same scene (-)
  double restitution_error = 0.0;      // restitution / restitution_reference - 1 (-)
  double contact_steps = 0.0;          // the engine's contact duration in steps of h, mean (-)
  // Friction (only when the request's mu > 0): an oblique impact whose exact answer sticks.
  bool sticking_measured = false;
  bool sticking_survives = false;  // the engine's v+ is within the sticking band of rolling
  double v_plus = 0.0;             // the engine's tangential velocity after impact / (r|omega|)
  double v_plus_reference = 0.0;   // the exact integrator's (1 when it sticks)
  double sticking_band = 0.0;      // |v+ - 1| below this counts as sticking (-)
  // The largest step of the bench's step grid (h/T) up to which the restitution error stays
  // within usable_error (measured; 0 when none does; NaN when not searched).
  double largest_usable_step = 0.0;  // s
  double usable_error = 0.0;         // the error level of that search (-)
};

struct Recipe {
  std::string engine;
  std::string variant;
  ContactMapping mapping = ContactMapping::matched;
  std::vector<RecipeParameter> parameters;
  std::vector<std::string> notes;  // what else to set or disable, in words
  // Added for `whirlbench recipe` (engines/recipe.hpp fills them from the request):
  ContactLaw contact_law = ContactLaw::compliant;
  bool mapping_applies = true;  // false: the engine ignores the mapping (rigid, exact, shipped)
  double stiffness_effective = 0.0;  // K' (N/m) the engine is handed (K for textbook)
  double damping_effective = 0.0;    // c' (N s/m) likewise; may be negative for matched
  double restitution_target = 0.0;   // X(eta), eq 7 corrected: what the contact should give (-)
  double restitution_classic = 0.0;  // exp(-pi eta / sqrt(1 - eta^2)), release at zero depth (-)
  double contact_duration = 0.0;     // Kelvin-Voigt contact duration, eq 25 corrected (s)
  double contact_steps = 0.0;        // contact_duration / h (-)
  double largest_step = 0.0;         // s: the largest h for which this mapping exists (inf: none)
  RecipeMeasurement measured;        // filled by measure_recipe, not by the engine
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
  // The native parameters for a Kelvin-Voigt contact (RecipeRequest). Throws InvalidParameter for
  // a request the engine cannot meet (naming the parameter and its usable range) and
  // UnsupportedFeature where the engine has no such recipe. The default: UnsupportedFeature.
  virtual Recipe recipe(const RecipeRequest& request) const;
};

class UnsupportedFeature : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace whirlbench::engines
