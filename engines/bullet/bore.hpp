// The bore in Bullet: an exact analytic wall (a custom concave shape with its own collision
// algorithm) and a faceted wall (Bullet's own triangle-mesh pipeline), both static.
//
// Frame (core/conventions.hpp): the bore's axis is +z through the origin of the bore object's
// frame; the disk is a btCylinderShapeZ (axis +z). SI units throughout.
//
// Bullet's contact convention (btManifoldResult::addContactPoint, btPersistentManifold): a manifold
// joins body A = getBody0() and body B = getBody1(); each point stores the normal on B pointing
// towards A, the point on B, the point on A = point on B + normal * distance, and the signed
// distance (negative when penetrating). The arguments of addContactPoint are always in the
// manifold's (A, B) order, whatever the order of the wrappers passed to the algorithm. The exact
// bore's manifold always has A = the disk, B = the bore, so the normal is the inward radial -n
// (n = p / |p|, p the disk centre) and the point on A is the disk's surface point p + r n: the
// solver's lever arm for the disk is r n, the reference's contact point (core/conventions.hpp).
#pragma once

#include <btBulletCollisionCommon.h>

#include <memory>
#include <string>

#include "whirlbench/engines/bore_polygon.hpp"

namespace whirlbench::engines::bullet {

// The exact circular wall of radius R as a Bullet shape. It has no triangles: collisions with the
// disk go through ExactBoreAlgorithm, registered for (cylinder, bore) and (bore, cylinder).
class ExactBoreShape final : public btConcaveShape {
 public:
  // R (m); half_height (m) only sizes the bounding box along z.
  ExactBoreShape(double bore_radius, double half_height);

  void getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const override;
  // Scaling is not supported: the wall's radius is R; the stored value is reported, never used.
  void setLocalScaling(const btVector3& scaling) override { scaling_ = scaling; }
  const btVector3& getLocalScaling() const override { return scaling_; }
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override;
  const char* getName() const override { return "whirlbench exact bore"; }
  // No triangles: nothing to enumerate (only ray casts and the generic convex-concave algorithm
  // would ask, and the latter is replaced for the disk).
  void processAllTriangles(btTriangleCallback* callback, const btVector3& aabb_min,
                           const btVector3& aabb_max) const override;

  double radius() const { return radius_; }  // R (m), kept in double for the float32 build too

 private:
  double radius_;
  double half_height_;
  btVector3 scaling_{1, 1, 1};
};

// The disk-versus-exact-bore collision: one contact point while |p| + r > R (penetration), none
// otherwise. Normal on the bore -n (radial, inward), point on the wall R n (at the disk's z), point
// on the disk p + r n, distance R - r - |p| < 0. The manifold is emptied and refilled at every
// call, so it never holds a stale second point (Bullet's manifold cache matches points within the
// contact breaking threshold, which a sliding disk can leave within a few steps). Warm starting is
// therefore unused for this contact: the normal row is exact after one Gauss-Seidel sweep anyway
// (a single row per direction, decoupled because the disk's rotational inertia is infinite).
class ExactBoreAlgorithm final : public btActivatingCollisionAlgorithm {
 public:
  ExactBoreAlgorithm(const btCollisionAlgorithmConstructionInfo& ci,
                     const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1);
  ~ExactBoreAlgorithm() override;
  ExactBoreAlgorithm(const ExactBoreAlgorithm&) = delete;
  ExactBoreAlgorithm& operator=(const ExactBoreAlgorithm&) = delete;

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                        btManifoldResult* result) override;
  // No continuous collision: the disk never moves more than a fraction of the gap per step.
  btScalar calculateTimeOfImpact(btCollisionObject* body0, btCollisionObject* body1,
                                 const btDispatcherInfo& info, btManifoldResult* result) override;
  void getAllContactManifolds(btManifoldArray& manifolds) override;

 private:
  btPersistentManifold* manifold_ = nullptr;
};

struct ExactBoreCreateFunc final : btCollisionAlgorithmCreateFunc {
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* body0,
                                                 const btCollisionObjectWrapper* body1) override;
};

// Registers `create` for (CYLINDER_SHAPE_PROXYTYPE, CUSTOM_CONCAVE_SHAPE_TYPE) and the reverse
// order. `create` must outlive the dispatcher's use of it.
void register_exact_bore(btCollisionDispatcher& dispatcher, ExactBoreCreateFunc& create);

// A wall of N flat facets, the project's one faceted bore (whirlbench/engines/bore_polygon.hpp:
// corners on the circle of radius R, facet k centred on the azimuth 2 pi k / N, a facet's centre
// the sagitta R (1 - cos(pi/N)) inside the circle). Each facet is a rectangle of height `height`
// centred on z = 0, split into two triangles (wound so that their normals point towards the axis;
// Bullet's triangle-mesh collisions are two-sided). The mesh goes through btBvhTriangleMeshShape
// and Bullet's own convex-concave pipeline (GJK per triangle, at most 4 manifold points per pair).
class FacetedBore {
 public:
  FacetedBore(double bore_radius, int facets, double height);  // R (m), N >= 3, height (m)
  FacetedBore(const FacetedBore&) = delete;
  FacetedBore& operator=(const FacetedBore&) = delete;
  ~FacetedBore();

  btBvhTriangleMeshShape* shape() const { return shape_.get(); }
  int facets() const { return polygon_.facets(); }
  // R (1 - cos(pi/N)) (m): how far a facet's centre lies inside the circle through its corners.
  double sagitta() const { return polygon_.sagitta(); }
  // The deepest penetration (m, >= 0) of a disk of radius r centred at (x, y) beyond the facets'
  // planes (BorePolygon::penetration); NaN if not finite.
  double penetration(double x, double y, double disk_radius) const;

 private:
  BorePolygon polygon_;
  std::unique_ptr<btTriangleMesh> mesh_;
  std::unique_ptr<btBvhTriangleMeshShape> shape_;
};

// The penetration (m, >= 0) of a disk of radius r centred at (x, y) into the exact wall of radius
// R: max(0, |p| + r - R); NaN if not finite.
double exact_penetration(double x, double y, double disk_radius, double bore_radius);

}  // namespace whirlbench::engines::bullet
