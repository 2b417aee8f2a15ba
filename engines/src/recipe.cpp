#include "whirlbench/engines/recipe.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"
#include "whirlbench/engines/scenarios.hpp"

namespace whirlbench::engines {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string g(double x, int digits = 6) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

// The bench's scenario scaled to the request: kappa = K/(M omegaB^2) = 1e4 (the bending spring's
// stiffness M omegaB^2 a ten-thousandth of the wall's), omega_bar 2, xi 0.1, r/(R - r) = 5,
// R - r = 0.1 m (the restitution experiment's defaults). M and K are the request's exactly.
constexpr double kKappa = 1.0e4;
constexpr double kOmegaBar = 2.0;
constexpr double kXi = 0.1;
constexpr double kU0 = 0.5;  // u- in units of r |omega|
constexpr int kPhases = 8;   // onset phases within a step (measure_impact's midpoint rule)

Scene recipe_scene(const RecipeRequest& r, double mu) {
  ScaledParameters p;
  p.mu = mu;
  p.eta = r.damping_ratio;
  p.xi = kXi;
  p.omega_bar = kOmegaBar;
  p.kappa = kKappa;
  p.radius_ratio = 5.0;
  SiReference si;
  si.mass = r.effective_mass;
  si.gap = 0.1;
  si.bending_frequency = std::sqrt(r.stiffness / (r.effective_mass * kKappa));
  return Scene::from_scaled(p, si);
}

EngineSettings recipe_settings(const RecipeRequest& r, double h) {
  EngineSettings s;
  s.time_step = h;
  s.mapping = r.mapping;
  s.bore = BoreKind::exact;
  s.variant = r.variant;
  return s;
}

struct Restitution {
  bool ok = false;
  double X = kNaN, steps = kNaN;
};

Restitution measure_restitution(Engine& engine, const Scene& scene, double h,
                                const RecipeRequest& r) {
  Restitution out;
  const ImpactStatistics st =
      measure_impact(engine, scene, recipe_settings(r, h), kU0, 0.0, kPhases);
  if (!st.health.ok() || !st.all_observed) return out;
  double steps = 0.0;
  for (const auto& obs : st.per_phase)
    steps += (obs.contact.exit_time - obs.contact.onset_time) / h;
  out.ok = true;
  out.X = st.restitution_mean;
  out.steps = steps / static_cast<double>(st.per_phase.size());
  return out;
}

}  // namespace

void validate(const RecipeRequest& r) {
  require_in_range("stiffness", r.stiffness, 0.0, kInf, false, false);
  require_in_range("damping_ratio", r.damping_ratio, 0.0, 1.0, true, false);
  require_in_range("effective_mass", r.effective_mass, 0.0, kInf, false, false);
  require_in_range("time_step", r.time_step, 0.0, kInf, false, false);
  require_in_range("friction", r.friction, 0.0, kInf, true, false);
}

double contact_time_scale(const RecipeRequest& r) {
  return std::numbers::pi * std::sqrt(r.effective_mass / r.stiffness);
}

double contact_duration(const RecipeRequest& r) {
  return whirlbench::contact_duration(r.damping_ratio) * std::sqrt(r.effective_mass / r.stiffness);
}

std::string effective_mass_note() {
  return "effective mass M_eff is the request's: for two bodies 1/M_eff = 1/m1 + 1/m2 along the "
         "contact normal (add (r x n)^T I^-1 (r x n) for each body whose centre of mass the "
         "normal misses); against a static or kinematic wall M_eff = the moving body's mass";
}

std::vector<std::string> rigid_restitution_notes(double eta) {
  const double X = restitution_coefficient(eta);
  const double classic = restitution_at_zero_penetration(eta);
  return {
      "restitution coefficient = X(eta) = " + g(X) +
          " (eq 7 corrected, X = exp(-eta phi / sqrt(1 - eta^2)), phi = atan2(2 eta sqrt(1 - "
          "eta^2), 2 eta^2 - 1)), not the classic exp(-pi eta / sqrt(1 - eta^2)) = " +
          g(classic) +
          ": a Kelvin-Voigt contact lets go when its force K x + c x' returns to zero, which "
          "happens before the penetration x does (the damping term pulls), so the release phase "
          "is phi < pi and the bounce is stronger than the half-period formula says",
      "disable any restitution velocity threshold (or set it below the smallest impact speed "
      "of interest): below it the engine treats the impact as plastic (X = 0)",
  };
}

namespace {

// What the variant's capabilities and the request decide alone: the contact law, whether the
// mapping applies (a rigid contact, an exact integrator or the engine's own defaults: it does
// not), X(eta), the classic restitution, the contact duration and its steps.
void set_contact_figures(const VariantInfo& v, const RecipeRequest& request, Recipe& r) {
  r.contact_law = v.capabilities.contact_law;
  r.mapping_applies = v.capabilities.contact_law == ContactLaw::compliant &&
                      !v.capabilities.exact_between_steps && !v.capabilities.engine_defaults;
  r.restitution_target = restitution_coefficient(request.damping_ratio);
  r.restitution_classic = restitution_at_zero_penetration(request.damping_ratio);
  r.contact_duration = contact_duration(request);
  r.contact_steps = r.contact_duration / request.time_step;
}

// The textbook damping c = 2 eta sqrt(M_eff K) (paper eq 3), N s/m.
double textbook_damping(const RecipeRequest& request) {
  return 2.0 * request.damping_ratio * std::sqrt(request.effective_mass * request.stiffness);
}

}  // namespace

Recipe begin_recipe(const EngineInfo& info, const RecipeRequest& request) {
  validate(request);
  const VariantInfo& v = info.variant(request.variant);  // throws InvalidParameter
  Recipe r;
  r.engine = info.name;
  r.variant = v.name;
  r.mapping = request.mapping;
  set_contact_figures(v, request, r);
  r.largest_step = r.mapping_applies ? r.contact_duration : kInf;
  r.stiffness_effective = request.stiffness;
  r.damping_effective = textbook_damping(request);
  r.notes.push_back(effective_mass_note());
  return r;
}

void complete_recipe(const EngineInfo& info, const RecipeRequest& request, Recipe& r) {
  const VariantInfo& v = info.variant(request.variant);  // throws InvalidParameter
  if (r.engine.empty()) r.engine = info.name;
  if (r.variant.empty()) r.variant = v.name;
  set_contact_figures(v, request, r);
  if (r.largest_step == 0.0) r.largest_step = r.mapping_applies ? r.contact_duration : kInf;
  if (r.stiffness_effective == 0.0) r.stiffness_effective = request.stiffness;
  if (r.damping_effective == 0.0) r.damping_effective = textbook_damping(request);
  const std::string note = effective_mass_note();
  if (std::find(r.notes.begin(), r.notes.end(), note) == r.notes.end()) {
    r.notes.insert(r.notes.begin(), note);
  }
}

void require_resolvable_step(const Recipe& recipe, const RecipeRequest& request,
                             const std::string& why) {
  if (request.time_step < recipe.largest_step) return;
  throw InvalidParameter("time_step", request.time_step,
                         "(0, " + g(recipe.largest_step, 6) + ") s for " + recipe.engine +
                             (recipe.variant.empty() ? "" : ":" + recipe.variant) + " " +
                             to_string(recipe.mapping) + ": " + why);
}

ErpCfm erp_cfm_recipe(const RecipeRequest& request, const std::string& engine, Recipe& r) {
  const SpringDamper sd =
      effective_spring_damper(request.mapping, request.stiffness, request.damping_ratio,
                              request.effective_mass, request.time_step);
  ErpCfm ec;
  try {
    ec = erp_cfm(sd, request.time_step);
  } catch (const InvalidParameter& e) {
    throw InvalidParameter(
        "damping_ratio", request.damping_ratio,
        "(0, 1) for the matched mapping on " + engine + " (" + e.valid_range() + ")");
  }
  require_resolvable_step(r, request,
                          "the largest h is the contact duration (eq 25 corrected): a longer step "
                          "begins and ends the contact inside one step");
  r.stiffness_effective = sd.stiffness;
  r.damping_effective = sd.damping;
  return ec;
}

RecipeMeasurement measure_recipe(Engine& engine, const RecipeRequest& r, bool search_usable_step) {
  validate(r);
  RecipeMeasurement m;
  m.restitution = m.restitution_reference = m.restitution_error = m.contact_steps = kNaN;
  m.v_plus = m.v_plus_reference = kNaN;
  m.largest_usable_step = kNaN;
  m.usable_error = kRecipeUsableError;
  const Scene scene = recipe_scene(r, 0.0);
  m.scene =
      "the bench's restitution scenario (bore wall, exact bore) scaled to this K, eta, M: normal "
      "impact at u- = 0.5 r|omega| = " +
      g(kU0 * scene.disk_radius * std::abs(scene.spin), 4) + " m/s, mean over " +
      std::to_string(kPhases) +
      " contact-onset phases within a step, kappa = K/(M omegaB^2) = " + g(kKappa) +
      " (omegaB = " + g(scene.bending_frequency, 4) +
      " rad/s), against the exact integrator of the same scene";
  const ContactEvent ref = reference_impact(scene, kU0, 0.0);
  m.restitution_reference = ref.u_plus / ref.u_minus;
  const Restitution x = measure_restitution(engine, scene, r.time_step, r);
  m.measured = x.ok;
  if (x.ok) {
    m.restitution = x.X;
    m.restitution_error = x.X / m.restitution_reference - 1.0;
    m.contact_steps = x.steps;
  }
  if (r.friction > 0.0) {
    const Scene sliding = recipe_scene(r, r.friction);
    const double q = r.friction * (1.0 + restitution_coefficient(r.damping_ratio)) * kU0;
    const double v0 = 1.0 - 0.5 * q;
    m.scene += "; sticking: the sticking scenario's oblique impact at v- = 1 - q/2 = " + g(v0, 4) +
               " r|omega| (q = mu (1 + X) u-), inside the plateau where the exact answer sticks";
    const ContactEvent ref_t = reference_impact(sliding, kU0, v0);
    m.v_plus_reference = ref_t.v_plus;
    m.sticking_band = kRecipeStickBand * q;
    const ImpactStatistics st =
        measure_impact(engine, sliding, recipe_settings(r, r.time_step), kU0, v0, kPhases);
    if (st.health.ok() && st.all_observed) {
      m.sticking_measured = true;
      m.v_plus = st.v_plus_mean;
      m.sticking_survives = std::abs(st.v_plus_mean - 1.0) <= m.sticking_band;
    }
  }
  if (search_usable_step) {
    m.largest_usable_step = 0.0;
    const double T = contact_time_scale(r);
    for (double h_over_T : {0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0}) {
      Restitution xs;
      try {
        xs = measure_restitution(engine, scene, h_over_T * T, r);
      } catch (const InvalidParameter&) {
        break;  // the mapping does not exist at this step
      }
      if (!xs.ok || !(std::abs(xs.X / m.restitution_reference - 1.0) <= kRecipeUsableError)) break;
      m.largest_usable_step = h_over_T * T;
    }
  }
  return m;
}

}  // namespace whirlbench::engines
