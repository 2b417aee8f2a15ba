#include "whirlbench/engines/adapter_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/engines/engine_adapter.hpp"

namespace whirlbench::engines {

std::string exact_text(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

void set_motion(Sample& s, const std::array<double, 3>& p, const std::array<double, 3>& v,
                const std::array<double, 3>& w) {
  s.x = p[0];
  s.y = p[1];
  s.z = p[2];
  s.vx = v[0];
  s.vy = v[1];
  s.vz = v[2];
  s.spin = w[2];
  s.tilt_rate = std::hypot(w[0], w[1]);
}

std::map<std::string, std::string> common_settings_used(const std::string& engine,
                                                        const std::string& precision,
                                                        const std::string& variant,
                                                        double time_step,
                                                        const EngineSettings& settings) {
  std::map<std::string, std::string> m;
  m["engine"] = engine;
  m["precision"] = precision;
  m["variant"] = variant;
  m["time_step"] = exact_text(time_step);
  m["mapping"] = to_string(settings.mapping);
  m["bore"] = to_string(settings.bore);
  return m;
}

double checked_time_step(const Scene& /*scene*/, const EngineSettings& settings) {
  // The caller resolves the step once (EngineSettings::resolved_time_step, 0 -> T/50) before
  // the settings reach an adapter: an adapter never resolves it again.
  const double h = settings.time_step;
  if (!std::isfinite(h) || !(h > 0.0)) {
    throw InvalidParameter("time_step", h,
                           "(0, inf) s, finite (0 for T/50 is resolved by the caller with "
                           "EngineSettings::resolved_time_step before reset)");
  }
  return h;
}

void require_solver_iterations(const EngineSettings& settings, const std::string& where) {
  if (settings.solver_iterations < 1) {
    throw InvalidParameter("solver_iterations", static_cast<double>(settings.solver_iterations),
                           "[1, inf)" + where);
  }
}

void require_facets(const EngineSettings& settings) {
  if (settings.bore == BoreKind::faceted && (settings.facets < 3 || settings.facets > kMaxFacets)) {
    throw InvalidParameter("facets", static_cast<double>(settings.facets),
                           "[3, " + std::to_string(kMaxFacets) + "]");
  }
}

BlowUpGuard::BlowUpGuard(const Scene& scene)
    : position_bound_(kBlowUpFactor * scene.bore_radius),
      speed_bound_(kBlowUpFactor *
                   std::max({scene.disk_radius * std::abs(scene.spin),
                             scene.bore_radius * scene.bending_frequency,
                             std::hypot(scene.initial.rho_dot,
                                        scene.initial.rho * scene.initial.theta_dot)})) {}

bool BlowUpGuard::within(double px, double py, double pz, double vx, double vy, double vz) const {
  return px * px + py * py + pz * pz < position_bound_ * position_bound_ &&
         vx * vx + vy * vy + vz * vz < speed_bound_ * speed_bound_;
}

std::string BlowUpGuard::text() const {
  return "|p| < " + exact_text(position_bound_) + " m, |v| < " + exact_text(speed_bound_) + " m/s";
}

Sample not_finite_sample(double time) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Sample s;
  s.time = time;
  s.x = s.y = s.z = s.vx = s.vy = s.vz = s.spin = s.tilt_rate = nan;
  s.penetration = s.normal_force = s.friction_force = nan;
  return s;
}

void EngineAdapter::start_run(const Scene& scene, const EngineSettings& settings,
                              double time_step) {
  scene_ = scene;
  settings_ = settings;
  time_step_ = time_step;
  guard_ = BlowUpGuard(scene);
  finite_ = true;
  steps_ = 0;
}

bool EngineAdapter::count_step() {
  ++steps_;
  return keep_finite(true);
}

bool EngineAdapter::within_guard(double px, double py, double pz, double vx, double vy, double vz) {
  return keep_finite(guard_.within(px, py, pz, vx, vy, vz));
}

Sample EngineAdapter::new_sample() const {
  Sample s;
  s.time = sample_time();
  return s;
}

bool EngineAdapter::keep_finite(bool finite) {
  if (!finite) finite_ = false;
  if (!finite_) sample_ = not_finite_sample(sample_time());
  return finite_;
}

}  // namespace whirlbench::engines
