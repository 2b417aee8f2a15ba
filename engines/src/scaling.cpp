#include "whirlbench/engines/scaling.hpp"

#include <cmath>

namespace whirlbench::engines {

FreeFlightState free_flight_state(const Scene& scene, const Sample& s) {
  const double L = scene.gap();
  const double V = L * scene.bending_frequency;
  return FreeFlightState{s.x / L, s.y / L, s.vx / V, s.vy / V};
}

namespace {
// One component of the damped oscillator, exact for either sign of t.
void oscillator_1d(double xi, double w, double x0, double v0, double t, double& x, double& v) {
  const double wd = w * std::sqrt(1.0 - xi * xi);
  const double decay = std::exp(-xi * w * t);
  const double c = std::cos(wd * t), s = std::sin(wd * t);
  const double b = (v0 + xi * w * x0) / wd;
  x = decay * (x0 * c + b * s);
  v = decay * (v0 * c - (x0 * wd + xi * w * b) * s);
}
}  // namespace

InitialState propagate_free_si(const Scene& scene, const InitialState& s, double t) {
  const double c = std::cos(s.theta), sn = std::sin(s.theta);
  const double vt = s.rho * s.theta_dot;
  const double x0 = s.rho * c, y0 = s.rho * sn;
  const double vx0 = s.rho_dot * c - vt * sn, vy0 = s.rho_dot * sn + vt * c;
  double x, y, vx, vy;
  oscillator_1d(scene.bending_damping, scene.bending_frequency, x0, vx0, t, x, vx);
  oscillator_1d(scene.bending_damping, scene.bending_frequency, y0, vy0, t, y, vy);
  return initial_state_at(x, y, vx, vy);
}

void free_acceleration(const Scene& scene, double x, double y, double vx, double vy, double& ax,
                       double& ay) {
  const double w = scene.bending_frequency, xi = scene.bending_damping;
  ax = -w * w * x - 2.0 * xi * w * vx;  // paper eqs 1-2 with F = 0, in Cartesian form
  ay = -w * w * y - 2.0 * xi * w * vy;
}

}  // namespace whirlbench::engines
