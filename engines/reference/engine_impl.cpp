#include "engine_impl.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/engines/adapter_support.hpp"
#include "whirlbench/engines/scaling.hpp"
#include "whirlbench/version.hpp"

namespace whirlbench::engines::reference {

namespace {

// The engine's description, fixed for the adapter's life (EngineAdapter::info()).
EngineInfo engine_info() {
  EngineInfo i;
  i.name = "reference";
  i.version = std::string("whirlbench ") + kVersion + "+" + kGitCommit;
  i.precision = "float64";
  i.variants = {{"", "event-driven integration of eqs 1-5 to reference_rtol",
                 Capabilities{.exact_between_steps = true}}};
  i.limitations = {
      "exact circular bore only: a faceted bore is refused",
      "no constraint solver: the contact mapping (textbook/matched) does not apply; the "
      "Kelvin-Voigt wall is integrated exactly",
      "solver_iterations do not apply (adaptive Runge-Kutta to reference_rtol)"};
  i.thread_safe = true;
  return i;
}

}  // namespace

ReferenceEngine::ReferenceEngine() : EngineAdapter(engine_info()) {}

void ReferenceEngine::reset(const Scene& scene, const EngineSettings& settings) {
  validate(scene);
  if (!settings.variant.empty()) {
    throw InvalidParameter("variant", settings.variant, "\"\" (the reference has no variants)");
  }
  if (settings.bore == BoreKind::faceted) {
    throw UnsupportedFeature(
        "reference: the exact integrator models the circular bore only (no faceted bore)");
  }
  require_in_range("reference_rtol", settings.reference_rtol, 0.0, 1.0, false, false);
  const double h = checked_time_step(scene, settings);
  start_run(scene, settings, h);
  IntegratorOptions opt;
  opt.rtol = settings.reference_rtol;
  opt.tau_max = std::numeric_limits<double>::max();  // stepped by advance_to: no limit
  opt.max_contacts = std::numeric_limits<int>::max();
  model_.emplace(scene.scaled(), scene.scaled_initial_state(), opt, 0.0);
  convert_state();
}

void ReferenceEngine::step() {
  if (!model_) throw std::logic_error("reference engine: step() before reset()");
  ++steps_;
  model_->advance_to(static_cast<double>(steps_) * time_step_ * scene_.bending_frequency);
  convert_state();
}

void ReferenceEngine::convert_state() {
  const double L = scene_.gap();
  const double V = L * scene_.bending_frequency;                // velocity scale (m/s)
  const double F = scene_.mass * scene_.bending_frequency * V;  // force scale M omegaB^2 L
  const ModelState& m = model_->state();
  Sample s = new_sample();
  s.x = m.x * L;
  s.y = m.y * L;
  s.vx = m.vx * V;
  s.vy = m.vy * V;
  s.spin = scene_.spin;
  const double rho = std::hypot(s.x, s.y);
  const double overlap = rho - L;
  s.contact_points = overlap > 0.0 ? 1 : 0;
  s.penetration = overlap > 0.0 ? overlap : 0.0;
  s.normal_force = model_->normal_force() * F;
  s.friction_force = model_->friction_force() * F;
  sample_ = s;
}

std::map<std::string, std::string> ReferenceEngine::settings_used() const {
  std::map<std::string, std::string> m;
  m["engine"] = "reference";
  m["time_step"] = exact_text(time_step_);
  m["time_step_over_T"] = exact_text(time_step_ / scene_.contact_time_scale());
  m["mapping"] = "not applicable (exact Kelvin-Voigt contact)";
  m["bore"] = "exact";
  m["variant"] = "";
  m["rtol"] = exact_text(settings_.reference_rtol);
  m["atol"] = exact_text(IntegratorOptions{}.atol);
  m["contact_point"] = "disk surface";
  m["friction"] = "Coulomb, true stick phase";
  return m;
}

}  // namespace whirlbench::engines::reference
