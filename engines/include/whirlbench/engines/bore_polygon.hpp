// The faceted bore's cross-section, defined once for every engine that meshes the bore (each
// engine's faceted wall is built from these corners and facets; no engine type appears here).
//
// A regular N-gon with its corners on the bore's circle of radius R (inscribed), corner k at the
// azimuth 2 pi (k + 1/2) / N, so that facet k, the chord from corner k - 1 to corner k, is
// centred on the azimuth 2 pi k / N (an impact at theta = 0 meets a facet centre). SI units.
//
// Radial error: the wall lies at the distance a / cos(phi) from the axis, a = R cos(pi/N) the
// apothem and phi the azimuth from the nearest facet centre. It coincides with the circle at the
// corners and lies inside it by up to the sagitta s = R (1 - cos(pi/N)) at the facet centres
// (3.8e-5 R at N = 360: 2.28e-5 m for R = 0.6 m; 1.2e-3 R at N = 64); its mean over the azimuth
// is R cos(pi/N) (N/pi) asinh(tan(pi/N)) = R - 2 s / 3 + O(N^-4).
//
// Why corners on R: it is what a mesh sampled on the bore's surface gives (a tessellated cylinder
// puts its vertices on the surface), and an inscribed wall never lies outside the exact circle,
// so a disk clear of the facets is also clear of the exact bore (d = rho - (R - r) < 0), which
// the engine-neutral observer's onset and flight checks assume (observer.hpp). A polygon whose
// mean radius or area equals the bore's would halve the largest radial error but put the
// corners outside the circle by about 2 s / 3.
#pragma once

namespace whirlbench::engines {

class BorePolygon {
 public:
  // R (m) > 0 and finite, N in [3, 1000000]; throws InvalidParameter naming the bad one.
  BorePolygon(double bore_radius, int facets);

  double bore_radius() const { return radius_; }  // R (m): the corners' distance from the axis
  int facets() const { return facets_; }          // N
  double apothem() const;                         // a = R cos(pi/N) (m): facet centres
  double sagitta() const;                         // s = R (1 - cos(pi/N)) (m)
  double mean_radius() const;                     // the wall's mean distance over azimuth (m)

  double facet_azimuth(int k) const;   // 2 pi k / N (rad): facet k's centre and outward normal
  double corner_azimuth(int k) const;  // 2 pi (k + 1/2) / N (rad)
  void corner(int k, double& x, double& y) const;  // corner k on the circle (m); any integer k

  // The wall's distance from the axis along the azimuth theta (m): a / cos(phi), phi the
  // azimuth from the nearest facet centre (|phi| <= pi/N).
  double wall_radius(double theta) const;
  // The penetration (m, >= 0) of a disk of radius r centred at (x, y) beyond the facets' planes:
  // max over facets k of x cos(2 pi k/N) + y sin(2 pi k/N) + r - a, 0 when clear (the disk lies
  // inside the convex polygon); NaN when the position is not finite.
  double penetration(double x, double y, double disk_radius) const;

 private:
  double radius_;
  int facets_;
};

}  // namespace whirlbench::engines
