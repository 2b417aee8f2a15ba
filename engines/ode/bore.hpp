// The bore in ODE: an exact analytic wall (a custom geometry class with its own collider) and a
// faceted wall (an ODE triangle mesh), both static (attached to no body).
//
// Frame (core/conventions.hpp): the bore's axis is +z through the origin; the disk is an ODE
// cylinder geom whose axis is +z. SI units throughout.
//
// ODE's contact convention (collision.h, dContactGeom): for a contact between geoms g1 and g2 the
// normal points out of g2 into g1, so that moving g1 by `depth` along the normal separates them.
// The bore's collider is called by ODE with g1 = bore and g2 = disk, and returns the outward radial
// unit vector n = p / |p| (p the disk centre) as the normal; ODE flips it (and swaps g1 and g2)
// when the adapter calls dCollide(disk, bore), so the contact joint attached to (disk, 0) pushes
// the disk along -n, towards the bore's centre.
#pragma once

#include <ode/ode.h>

#include <string>
#include <vector>

#include "whirlbench/engines/bore_polygon.hpp"

namespace whirlbench::engines::ode {

// The geometric penetration of a disk of radius r (m) centred at (x, y) (m) into the wall (m), >=
// 0; NaN when the position is not finite.
class Bore {
 public:
  virtual ~Bore() = default;
  virtual dGeomID geom() const = 0;
  virtual double penetration(double x, double y, double disk_radius) const = 0;
  virtual std::string description() const = 0;
};

// The exact circular wall of radius R: one contact when the disk's surface crosses it, placed on
// the disk's surface (pos = p + r n, the reference's contact point), depth = |p| + r - R.
class ExactBore final : public Bore {
 public:
  explicit ExactBore(double bore_radius);  // R (m)
  ~ExactBore() override;
  ExactBore(const ExactBore&) = delete;
  ExactBore& operator=(const ExactBore&) = delete;

  dGeomID geom() const override { return geom_; }
  double penetration(double x, double y, double disk_radius) const override;
  std::string description() const override;

  // The ODE class number of the exact bore (registered once per process with dCreateGeomClass).
  static int geom_class();

 private:
  double radius_;
  dGeomID geom_ = nullptr;
};

// A wall of N flat facets, the project's one faceted bore (whirlbench/engines/bore_polygon.hpp:
// corners on the circle of radius R, facet k centred on the azimuth 2 pi k / N, a facet's centre
// the sagitta R (1 - cos(pi/N)) inside the circle). Each facet is a rectangle of height `height`
// centred on z = 0, split into two triangles whose normals point towards the axis (ODE trimeshes
// are one-sided).
class FacetedBore final : public Bore {
 public:
  FacetedBore(double bore_radius, int facets, double height);  // R (m), N, height (m)
  ~FacetedBore() override;
  FacetedBore(const FacetedBore&) = delete;
  FacetedBore& operator=(const FacetedBore&) = delete;

  dGeomID geom() const override { return geom_; }
  // The deepest penetration of the disk beyond the planes of the facets nearest its azimuth.
  double penetration(double x, double y, double disk_radius) const override;
  std::string description() const override;

  int facets() const { return polygon_.facets(); }
  // R (1 - cos(pi/N)): how far a facet's centre lies inside the circle through its corners (m).
  double sagitta() const { return polygon_.sagitta(); }

 private:
  BorePolygon polygon_;
  double height_;
  std::vector<dReal> vertices_;     // 2N vertices (bottom ring, then top ring), x y z each
  std::vector<dTriIndex> indices_;  // 2N triangles; ODE reads both arrays in place
  dTriMeshDataID data_ = nullptr;
  dGeomID geom_ = nullptr;
};

}  // namespace whirlbench::engines::ode
