#include "whirlbench/engines/bore_polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "whirlbench/core/conventions.hpp"
#include "whirlbench/core/errors.hpp"

namespace whirlbench::engines {

BorePolygon::BorePolygon(double bore_radius, int facets) : radius_(bore_radius), facets_(facets) {
  require_positive("bore_radius", bore_radius);
  if (facets < 3 || facets > 1000000) throw InvalidParameter("facets", facets, "[3, 1000000]");
}

double BorePolygon::apothem() const {
  return radius_ * std::cos(kPi / facets_);
}

double BorePolygon::sagitta() const {
  // R (1 - cos x) = 2 R sin^2(x / 2): no cancellation at large N.
  const double h = std::sin(0.5 * kPi / facets_);
  return 2.0 * radius_ * h * h;
}

double BorePolygon::mean_radius() const {
  // (N / pi) integral over |phi| <= pi/N of a / cos(phi) dphi / 2 = a (N/pi) asinh(tan(pi/N)).
  const double x = kPi / facets_;
  return apothem() * std::asinh(std::tan(x)) / x;
}

double BorePolygon::facet_azimuth(int k) const {
  return 2.0 * kPi * static_cast<double>(k) / facets_;
}

double BorePolygon::corner_azimuth(int k) const {
  return 2.0 * kPi * (static_cast<double>(k) + 0.5) / facets_;
}

void BorePolygon::corner(int k, double& x, double& y) const {
  const double a = corner_azimuth(k);
  x = radius_ * std::cos(a);
  y = radius_ * std::sin(a);
}

double BorePolygon::wall_radius(double theta) const {
  const double pitch = 2.0 * kPi / facets_;
  const double phi = theta - pitch * std::nearbyint(theta / pitch);
  return apothem() / std::cos(phi);
}

double BorePolygon::penetration(double x, double y, double disk_radius) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return std::numeric_limits<double>::quiet_NaN();
  // The deepest facet plane is the nearest facet's or a neighbour's (within one pitch of the
  // disk's azimuth): the disk's support point along facet k's normal is p . n_k + r.
  const double theta = std::atan2(y, x);
  const auto nearest = static_cast<long>(std::lround(theta * facets_ / (2.0 * kPi)));
  const double a = apothem();
  double depth = 0.0;
  for (long k = nearest - 1; k <= nearest + 1; ++k) {
    const double phi = 2.0 * kPi * static_cast<double>(k) / facets_;
    depth = std::max(depth, x * std::cos(phi) + y * std::sin(phi) + disk_radius - a);
  }
  return depth;
}

}  // namespace whirlbench::engines
