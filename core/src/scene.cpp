#include "whirlbench/core/scene.hpp"

#include <cmath>
#include <limits>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/core/impact_law.hpp"

namespace whirlbench {

double Scene::omega_bar() const {
  return disk_radius * std::abs(spin) / (gap() * bending_frequency);
}
double Scene::kappa() const {
  return contact_stiffness / (mass * bending_frequency * bending_frequency);
}
double Scene::alpha() const {
  return friction > 0.0 ? bending_damping / friction : std::numeric_limits<double>::infinity();
}
double Scene::beta() const {
  return std::sqrt(1.0 + alpha() * alpha());
}
double Scene::radius_ratio() const {
  return disk_radius / gap();
}
double Scene::contact_damping_coefficient() const {
  return 2.0 * contact_damping * std::sqrt(mass * contact_stiffness);
}
double Scene::contact_time_scale() const {
  return kPi * std::sqrt(mass / contact_stiffness);
}

double Scene::contact_duration() const {
  return whirlbench::contact_duration(contact_damping) * std::sqrt(mass / contact_stiffness);
}

PlanarForce Scene::bending_force(double x, double y, double vx, double vy) const {
  const double k = mass * bending_frequency * bending_frequency;      // M omegaB^2 (N/m)
  const double c = 2.0 * bending_damping * bending_frequency * mass;  // 2 xi omegaB M (N s/m)
  return PlanarForce{-k * x - c * vx, -k * y - c * vy};
}

PolarKinematics polar(double x, double y, double vx, double vy) {
  PolarKinematics p;
  p.rho = std::hypot(x, y);
  p.theta = std::atan2(y, x);
  if (p.rho > 0.0) {
    const double nx = x / p.rho, ny = y / p.rho;
    p.radial_velocity = vx * nx + vy * ny;
    p.tangential_velocity = -vx * ny + vy * nx;  // t = z x n, the rolling direction
  } else {
    p.radial_velocity = std::hypot(vx, vy);
    p.tangential_velocity = 0.0;
  }
  return p;
}

InitialState initial_state_at(double x, double y, double vx, double vy) {
  const PolarKinematics p = polar(x, y, vx, vy);
  InitialState s;
  s.rho = p.rho;
  s.theta = p.theta;
  s.rho_dot = p.radial_velocity;
  s.theta_dot = p.rho > 0.0 ? p.tangential_velocity / p.rho : 0.0;
  return s;
}

ModelState Scene::scaled_state(const InitialState& s) const {
  const double L = gap();
  const double V = L * bending_frequency;
  const double c = std::cos(s.theta), sn = std::sin(s.theta);
  const double vt = s.rho * s.theta_dot;
  ModelState m;
  m.x = s.rho * c / L;
  m.y = s.rho * sn / L;
  m.vx = (s.rho_dot * c - vt * sn) / V;
  m.vy = (s.rho_dot * sn + vt * c) / V;
  return m;
}

InitialState Scene::si_state(const ModelState& m) const {
  const double L = gap();
  const double V = L * bending_frequency;
  return initial_state_at(m.x * L, m.y * L, m.vx * V, m.vy * V);
}

ScaledParameters Scene::scaled() const {
  ScaledParameters p;
  p.mu = friction;
  p.eta = contact_damping;
  p.xi = bending_damping;
  p.omega_bar = omega_bar();
  p.kappa = kappa();
  p.radius_ratio = radius_ratio();
  return p;
}

Scene Scene::from_scaled(const ScaledParameters& p, const SiReference& si) {
  validate(p);
  require_positive("mass", si.mass);
  require_positive("gap", si.gap);
  require_positive("bending_frequency", si.bending_frequency);
  Scene s;
  s.mass = si.mass;
  s.disk_radius = p.radius_ratio * si.gap;
  s.bore_radius = s.disk_radius + si.gap;
  s.bending_frequency = si.bending_frequency;
  s.contact_stiffness = p.kappa * si.mass * si.bending_frequency * si.bending_frequency;
  s.contact_damping = p.eta;
  s.friction = p.mu;
  s.bending_damping = p.xi;
  // omega_bar = r |omega| / (L omegaB), omega < 0 by convention.
  s.spin = -p.omega_bar * si.gap * si.bending_frequency / s.disk_radius;
  s.initial = InitialState{};
  return s;
}

void validate(const ScaledParameters& p) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  require_in_range("mu", p.mu, 0.0, inf, true, false);
  require_in_range("eta", p.eta, 0.0, 1.0, true, false);
  require_in_range("xi", p.xi, 0.0, 1.0, true, false);
  require_positive("omega_bar", p.omega_bar);
  require_positive("kappa", p.kappa);
  require_positive("radius_ratio", p.radius_ratio);
}

void validate(const Scene& s) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  require_positive("mass", s.mass);
  require_positive("disk_radius", s.disk_radius);
  require_positive("bore_radius", s.bore_radius);
  if (!(s.bore_radius > s.disk_radius)) {
    throw InvalidParameter("bore_radius", s.bore_radius,
                           "(disk_radius, inf) = (" + std::to_string(s.disk_radius) + ", inf)");
  }
  require_positive("contact_stiffness", s.contact_stiffness);
  require_in_range("contact_damping", s.contact_damping, 0.0, 1.0, true, false);
  require_in_range("friction", s.friction, 0.0, inf, true, false);
  // omega < 0 by convention (core/conventions.hpp): the rolling direction is then +theta. A
  // counter-clockwise spin is the mirror image of a clockwise one; mirror the scene instead.
  require_in_range("spin", s.spin, -std::numeric_limits<double>::infinity(), 0.0, false, false);
  require_positive("bending_frequency", s.bending_frequency);
  require_in_range("bending_damping", s.bending_damping, 0.0, 1.0, true, false);
  require_in_range("initial.rho", s.initial.rho, 0.0, s.bore_radius, true, false);
  require_finite("initial.theta", s.initial.theta);
  require_finite("initial.rho_dot", s.initial.rho_dot);
  require_finite("initial.theta_dot", s.initial.theta_dot);
}

}  // namespace whirlbench
