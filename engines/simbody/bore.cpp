#include "bore.hpp"

#include <algorithm>
#include <cmath>

namespace whirlbench::engines::simbody {

using SimTK::ContactGeometry;
using SimTK::Real;
using SimTK::Transform;
using SimTK::UnitVec3;
using SimTK::Vec3;

ExactBoreTracker::ExactBoreTracker()
    : SimTK::ContactTracker(ContactGeometry::Sphere::classTypeId(),
                            ContactGeometry::Cylinder::classTypeId()) {}

bool ExactBoreTracker::trackContact(const SimTK::Contact& prior, const Transform& X_GS1,
                                    const ContactGeometry& sphere, const Transform& X_GS2,
                                    const ContactGeometry& cylinder, Real cutoff,
                                    SimTK::Contact& current) const {
  const double r = ContactGeometry::Sphere::getAs(sphere).getRadius();
  const double R = ContactGeometry::Cylinder::getAs(cylinder).getRadius();
  // The sphere's centre in the cylinder's frame; the radial offset from its axis.
  const Vec3 p_C = ~X_GS2.R() * (X_GS1.p() - X_GS2.p());
  const double rho = std::hypot(p_C[0], p_C[1]);
  const double depth = rho + r - R;  // > 0: the disk's surface is beyond the wall
  if (!(depth > -cutoff) || !(rho > 0.0)) {
    current.clear();  // not touching (and a centred disk cannot touch: R > r)
    return true;
  }
  // e_rho in Ground (the cylinder's axis is its frame's z), then in the sphere's frame.
  const UnitVec3 normal_G(X_GS2.R() * Vec3(p_C[0] / rho, p_C[1] / rho, 0.0), true);
  const UnitVec3 normal_S1(~X_GS1.R() * normal_G, true);
  const Transform X_S1S2 = ~X_GS1 * X_GS2;
  const Vec3 origin_S1 = r * Vec3(normal_S1);  // on the disk's surface
  const double effective_radius = r * R / (R - r);
  current = SimTK::CircularPointContact(prior.getSurface1(), r, prior.getSurface2(), -R, X_S1S2,
                                        effective_radius, depth, origin_S1, normal_S1);
  return true;
}

double exact_penetration(double x, double y, double disk_radius, double bore_radius) {
  return std::max(0.0, std::hypot(x, y) + disk_radius - bore_radius);
}

KelvinVoigtGenerator::KelvinVoigtGenerator(double stiffness, double damping, double friction,
                                           double transition_speed)
    : SimTK::ContactForceGenerator(SimTK::CircularPointContact::classTypeId()),
      stiffness_(stiffness),
      damping_(damping),
      friction_(friction),
      transition_speed_(transition_speed) {}

void KelvinVoigtGenerator::calcContactForce(const SimTK::State&, const SimTK::Contact& overlapping,
                                            const SimTK::SpatialVec& V_S1S2,
                                            SimTK::ContactForce& force) const {
  const auto& contact = SimTK::CircularPointContact::getAs(overlapping);
  const double x = contact.getDepth();
  if (!(x > 0.0)) {
    force.clear();  // no overlap: no force
    return;
  }
  const UnitVec3& n = contact.getNormal();  // away from the disk, in S1
  const Vec3& point = contact.getOrigin();  // on the disk's surface, in S1
  // The velocity, in S1, of the wall's material point coincident with the contact point.
  const Vec3 p12 = overlapping.getTransform().p();
  const Vec3 vel = V_S1S2[1] + V_S1S2[0] % (point - p12);
  const double xdot = -SimTK::dot(vel, n);  // the penetration rate (the wall moves along -n)
  const Vec3 vel_tangent = vel + xdot * Vec3(n);
  // Paper eq 3: the Kelvin-Voigt force, released while it would pull.
  const double N = stiffness_ * x + damping_ * xdot;
  force.setContactId(overlapping.getContactId());
  force.setContactPoint(point);
  if (!(N > 0.0)) {
    force.setForceOnSurface2(SimTK::SpatialVec(Vec3(0), Vec3(0)));
    force.setPotentialEnergy(0.0);
    force.setPowerDissipation(0.0);
    return;
  }
  // Regularised Coulomb friction on the wall, opposing its slip relative to the disk (so the
  // disk's friction opposes the disk surface's slip): mu N v_t / max(|v_t|, vt).
  const double slip = vel_tangent.norm();
  const Vec3 friction = (-friction_ * N / std::max(slip, transition_speed_)) * vel_tangent;
  force.setForceOnSurface2(SimTK::SpatialVec(Vec3(0), N * Vec3(n) + friction));
  force.setPotentialEnergy(0.5 * stiffness_ * x * x);
  force.setPowerDissipation(damping_ * xdot * xdot - SimTK::dot(friction, vel_tangent));
}

void KelvinVoigtGenerator::calcContactPatch(const SimTK::State& state,
                                            const SimTK::Contact& overlapping,
                                            const SimTK::SpatialVec& V_S1S2,
                                            SimTK::ContactPatch& patch) const {
  patch.m_elements.clear();  // a point contact: the resultant only
  calcContactForce(state, overlapping, V_S1S2, patch.m_resultant);
}

}  // namespace whirlbench::engines::simbody
