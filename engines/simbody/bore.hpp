// The bore in Simbody: an exact-bore contact tracker for a sphere (the disk) inside a
// ContactGeometry::Cylinder (the wall, on Ground), and the Kelvin-Voigt contact force generator
// for the circular point contact it reports. SI units throughout.
//
// Frame (core/conventions.hpp): the bore's axis is +z through the origin (the cylinder's own axis
// is its frame's z); the disk is a sphere of radius r centred on the disk's centre, kept in the
// plane z = 0 by its Planar mobiliser.
//
// Simbody's conventions (read in Simbody 3.7, CompliantContactSubsystem.cpp and
// ContactTracker.cpp): a tracker declared for (Sphere, Cylinder) is handed the surfaces in that
// order whatever order they were added in; its CircularPointContact carries the normal pointing
// away from surface 1 (here the sphere: outward, e_rho) and the contact origin, both in surface
// 1's frame. A force generator is handed that contact and the velocity of surface 2 relative to
// surface 1 (in S1), and returns the force on surface 2 (the wall) at its contact point, in S1;
// the subsystem applies its opposite to the disk.
//
// No faceted bore: Simbody's mesh contact (TriangleMeshContact) is served by the elastic
// foundation generator only, a pressure-per-depth law over the mesh faces that is not a
// Kelvin-Voigt point contact, and its sphere-mesh tracker treats the mesh as the surface of a
// solid; the adapter refuses BoreKind::faceted (UnsupportedFeature, engine_impl.cpp).
#pragma once

#include <Simbody.h>

namespace whirlbench::engines::simbody {

// The exact circular wall: one contact while the disk's surface crosses it, depth
// rho + r - R > 0, normal e_rho (outward, from the disk into the wall), origin on the disk's
// surface (r e_rho from its centre: the project's contact point, where the slip is measured),
// effective radius r R / (R - r) (a sphere inside a concave cylinder).
class ExactBoreTracker final : public SimTK::ContactTracker {
 public:
  ExactBoreTracker();
  bool trackContact(const SimTK::Contact& prior, const SimTK::Transform& X_GS1,
                    const SimTK::ContactGeometry& sphere, const SimTK::Transform& X_GS2,
                    const SimTK::ContactGeometry& cylinder, SimTK::Real cutoff,
                    SimTK::Contact& current) const override;
};

// The geometric penetration of a disk of radius r (m) centred at (x, y) (m) into the wall of
// radius R (m), >= 0.
double exact_penetration(double x, double y, double disk_radius, double bore_radius);

// The Kelvin-Voigt wall for CircularPointContact (engine_impl.hpp): N = K x + c xdot released at
// N <= 0, friction -mu N v_t / max(|v_t|, vt).
class KelvinVoigtGenerator final : public SimTK::ContactForceGenerator {
 public:
  KelvinVoigtGenerator(double stiffness, double damping, double friction,
                       double transition_speed);  // K (N/m), c (N s/m), mu (-), vt (m/s)
  void calcContactForce(const SimTK::State& state, const SimTK::Contact& overlapping,
                        const SimTK::SpatialVec& V_S1S2, SimTK::ContactForce& force) const override;
  void calcContactPatch(const SimTK::State& state, const SimTK::Contact& overlapping,
                        const SimTK::SpatialVec& V_S1S2, SimTK::ContactPatch& patch) const override;

 private:
  double stiffness_, damping_, friction_, transition_speed_;
};

}  // namespace whirlbench::engines::simbody
