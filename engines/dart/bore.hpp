// The bore in DART: an exact analytic wall (one contact computed here, handed to the constraint
// solver as a collision::Contact) and a faceted wall (a DART MeshShape of the shared polygon,
// collided with the disk's sphere through DART's FCL collision detector), both on an immobile
// wall skeleton.
//
// Frame (core/conventions.hpp): the bore's axis is +z through the origin; the disk is a DART
// SphereShape of radius r centred in the plane z = 0. SI units throughout.
//
// DART's contact convention (constraint/ContactConstraint.cpp, read in 6.12): the impulse on
// collisionObject1's body acts along +normal and the one on collisionObject2's along -normal.
// Both bores hand over contacts with object 1 the disk and the normal pointing into it.
#pragma once

#include <dart/collision/CollisionGroup.hpp>
#include <dart/collision/CollisionObject.hpp>
#include <dart/collision/CollisionResult.hpp>
#include <dart/collision/Contact.hpp>
#include <dart/collision/dart/DARTCollisionDetector.hpp>
#include <dart/collision/fcl/FCLCollisionDetector.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <memory>
#include <string>
#include <vector>

#include "whirlbench/engines/bore_polygon.hpp"

namespace whirlbench::engines::dart_engine {

// DART's own collision detector with its protected claimCollisionObject made usable: the exact
// bore's contact needs the CollisionObjects of the disk's and the wall's shape nodes (the
// constraint reads each body, friction and restitution through them), without DART's geometry.
class ClaimingCollisionDetector final : public ::dart::collision::DARTCollisionDetector {
 public:
  ClaimingCollisionDetector() = default;
  std::shared_ptr<::dart::collision::CollisionObject> claim(
      const ::dart::dynamics::ShapeFrame* frame) {
    return claimCollisionObject(frame);
  }
};

class Bore {
 public:
  virtual ~Bore() = default;
  // Replaces `out` with the contacts of the disk (centre (x, y, 0), radius r, m) with the wall at
  // the current state of the skeletons.
  virtual void contacts(double x, double y, double r,
                        std::vector<::dart::collision::Contact>& out) = 0;
  // The geometric penetration of the disk into the wall (m), >= 0; NaN for a non-finite position.
  virtual double penetration(double x, double y, double r) const = 0;
  virtual std::string description() const = 0;
};

// The exact circular wall of radius R: one contact when the disk's surface crosses it, at the
// disk's surface point p + r e_rho (the reference's contact point, so the friction rows see the
// slip rho theta_dot - r |omega|), normal -e_rho, depth rho + r - R.
class ExactBore final : public Bore {
 public:
  ExactBore(double bore_radius, const ::dart::dynamics::ShapeNode* disk,
            const ::dart::dynamics::ShapeNode* wall);
  void contacts(double x, double y, double r,
                std::vector<::dart::collision::Contact>& out) override;
  double penetration(double x, double y, double r) const override;
  std::string description() const override;

 private:
  double radius_;
  std::shared_ptr<ClaimingCollisionDetector> detector_;
  std::shared_ptr<::dart::collision::CollisionObject> disk_object_, wall_object_;
};

// The project's one faceted bore (whirlbench/engines/bore_polygon.hpp: N facets, corners on the
// circle of radius R, facet k centred on the azimuth 2 pi k / N), as a triangle mesh of height
// `height` centred on z = 0 (four triangles a facet fanned around its centre, normals towards the
// axis), loaded into a DART MeshShape through assimp (an in-memory Wavefront OBJ) and collided with
// the disk's sphere by DART's FCL collision detector with FCL's primitive sphere (not DART's
// default mesh stand-in).
class FacetedBore final : public Bore {
 public:
  // Builds the mesh; the caller attaches mesh() to the wall's body node and then calls attach().
  FacetedBore(double bore_radius, int facets, double height);
  // The mesh, to be put on the wall's body node (ShapeNode with a collision aspect).
  std::shared_ptr<::dart::dynamics::Shape> mesh() const { return mesh_; }
  // The collision group of the disk's and the wall's shape nodes.
  void attach(const ::dart::dynamics::ShapeNode* disk, const ::dart::dynamics::ShapeNode* wall);
  void contacts(double x, double y, double r,
                std::vector<::dart::collision::Contact>& out) override;
  double penetration(double x, double y, double r) const override;
  std::string description() const override;
  double sagitta() const { return polygon_.sagitta(); }

 private:
  BorePolygon polygon_;
  double height_;
  std::shared_ptr<::dart::dynamics::Shape> mesh_;
  std::shared_ptr<::dart::collision::FCLCollisionDetector> detector_;
  std::shared_ptr<::dart::collision::CollisionGroup> group_;
  const ::dart::dynamics::ShapeFrame* disk_ = nullptr;
  std::vector<int> facet_of_;  // the facet of each contact handed out by contacts()
  ::dart::collision::CollisionOption option_;
  ::dart::collision::CollisionResult result_;
};

}  // namespace whirlbench::engines::dart_engine
