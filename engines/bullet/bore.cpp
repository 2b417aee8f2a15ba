#include "bore.hpp"

#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>

#include <cmath>
#include <limits>
#include <new>

#include "whirlbench/core/conventions.hpp"
#include "whirlbench/core/errors.hpp"

namespace whirlbench::engines::bullet {

namespace {

btScalar to_bt(double x) {
  return static_cast<btScalar>(x);
}

bool is_disk(const btCollisionObjectWrapper* w) {
  return w->getCollisionShape()->getShapeType() == CYLINDER_SHAPE_PROXYTYPE;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Exact bore

ExactBoreShape::ExactBoreShape(double bore_radius, double half_height)
    : radius_(bore_radius), half_height_(half_height) {
  require_positive("bore_radius", bore_radius);
  require_positive("half_height", half_height);
  m_shapeType = CUSTOM_CONCAVE_SHAPE_TYPE;
}

void ExactBoreShape::getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const {
  // The wall's outer box, a little wider than R so that the disk's box (which lies inside the bore)
  // always overlaps it and the broadphase keeps the pair.
  const btVector3 half(to_bt(1.01 * radius_), to_bt(1.01 * radius_), to_bt(half_height_));
  btTransformAabb(half, btScalar(0), t, aabb_min, aabb_max);
}

void ExactBoreShape::calculateLocalInertia(btScalar /*mass*/, btVector3& inertia) const {
  inertia.setValue(0, 0, 0);  // static: never asked with a mass
}

void ExactBoreShape::processAllTriangles(btTriangleCallback* /*callback*/,
                                         const btVector3& /*aabb_min*/,
                                         const btVector3& /*aabb_max*/) const {}

ExactBoreAlgorithm::ExactBoreAlgorithm(const btCollisionAlgorithmConstructionInfo& ci,
                                       const btCollisionObjectWrapper* body0,
                                       const btCollisionObjectWrapper* body1)
    : btActivatingCollisionAlgorithm(ci, body0, body1) {
  const btCollisionObjectWrapper* disk = is_disk(body0) ? body0 : body1;
  const btCollisionObjectWrapper* bore = is_disk(body0) ? body1 : body0;
  // A = the disk, B = the bore, whatever the broadphase's pair order (see bore.hpp).
  manifold_ = m_dispatcher->getNewManifold(disk->getCollisionObject(), bore->getCollisionObject());
}

ExactBoreAlgorithm::~ExactBoreAlgorithm() {
  if (manifold_ != nullptr) m_dispatcher->releaseManifold(manifold_);
}

void ExactBoreAlgorithm::processCollision(const btCollisionObjectWrapper* body0,
                                          const btCollisionObjectWrapper* body1,
                                          const btDispatcherInfo& /*info*/,
                                          btManifoldResult* result) {
  const btCollisionObjectWrapper* disk = is_disk(body0) ? body0 : body1;
  const btCollisionObjectWrapper* bore = is_disk(body0) ? body1 : body0;
  const auto* cylinder = static_cast<const btCylinderShape*>(disk->getCollisionShape());
  const auto* wall = static_cast<const ExactBoreShape*>(bore->getCollisionShape());

  result->setPersistentManifold(manifold_);
  manifold_->clearManifold();

  // The disk centre in the bore's frame, in double precision even in the float32 build, so that
  // the distance R - r - |p| (a small difference of O(R) numbers) loses as little as possible.
  const btTransform& bore_frame = bore->getWorldTransform();
  const btVector3 p_bt = bore_frame.invXform(disk->getWorldTransform().getOrigin());
  const double px = p_bt.x(), py = p_bt.y(), pz = p_bt.z();
  const double rho = std::hypot(px, py);
  const double r = cylinder->getRadius();  // btCylinderShapeZ: the radius about z, margin included
  const double R = wall->radius();
  const double distance = R - r - rho;  // signed gap (m), negative when penetrating
  if (!(distance < 0.0)) return;        // also refuses NaN: a blown-up state makes no contact

  const double nx = px / rho, ny = py / rho;  // outward radial unit vector n (rho > R - r > 0)
  const btVector3 normal_on_bore = bore_frame.getBasis() * btVector3(to_bt(-nx), to_bt(-ny), 0);
  const btVector3 point_on_wall = bore_frame * btVector3(to_bt(R * nx), to_bt(R * ny), to_bt(pz));
  // Point on the disk = point on the wall + normal * distance = (rho + r) n: the disk's surface.
  result->addContactPoint(normal_on_bore, point_on_wall, to_bt(distance));
  result->refreshContactPoints();
}

btScalar ExactBoreAlgorithm::calculateTimeOfImpact(btCollisionObject* /*body0*/,
                                                   btCollisionObject* /*body1*/,
                                                   const btDispatcherInfo& /*info*/,
                                                   btManifoldResult* /*result*/) {
  return btScalar(1);
}

void ExactBoreAlgorithm::getAllContactManifolds(btManifoldArray& manifolds) {
  if (manifold_ != nullptr) manifolds.push_back(manifold_);
}

btCollisionAlgorithm* ExactBoreCreateFunc::CreateCollisionAlgorithm(
    btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* body0,
    const btCollisionObjectWrapper* body1) {
  void* memory = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(ExactBoreAlgorithm));
  return new (memory) ExactBoreAlgorithm(ci, body0, body1);
}

void register_exact_bore(btCollisionDispatcher& dispatcher, ExactBoreCreateFunc& create) {
  dispatcher.registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, CUSTOM_CONCAVE_SHAPE_TYPE,
                                         &create);
  dispatcher.registerCollisionCreateFunc(CUSTOM_CONCAVE_SHAPE_TYPE, CYLINDER_SHAPE_PROXYTYPE,
                                         &create);
}

double exact_penetration(double x, double y, double disk_radius, double bore_radius) {
  const double rho = std::hypot(x, y);
  if (!std::isfinite(rho)) return std::numeric_limits<double>::quiet_NaN();
  return std::max(0.0, rho + disk_radius - bore_radius);
}

// ---------------------------------------------------------------------------------------------
// Faceted bore

FacetedBore::FacetedBore(double bore_radius, int facets, double height)
    : polygon_(bore_radius, facets) {
  require_positive("height", height);
  const int N = polygon_.facets();
  const double z = 0.5 * height;
  mesh_ =
      std::make_unique<btTriangleMesh>(/*use32bitIndices=*/true, /*use4componentVertices=*/true);
  // The shared polygon's corners (bore_polygon.hpp): facet k spans corners k - 1 and k.
  auto corner = [&](int k, double zk) {
    double x = 0.0, y = 0.0;
    polygon_.corner(k, x, y);
    return btVector3(to_bt(x), to_bt(y), to_bt(zk));
  };
  for (int k = 0; k < N; ++k) {
    // Seen from the axis the corner a precedes b counter-clockwise; (a_bot, b_top, b_bot) then has
    // its normal towards the axis.
    const btVector3 a_bot = corner(k - 1, -z), a_top = corner(k - 1, z);
    const btVector3 b_bot = corner(k, -z), b_top = corner(k, z);
    mesh_->addTriangle(a_bot, b_top, b_bot, /*removeDuplicateVertices=*/false);
    mesh_->addTriangle(a_bot, a_top, b_top, /*removeDuplicateVertices=*/false);
  }
  shape_ =
      std::make_unique<btBvhTriangleMeshShape>(mesh_.get(), /*useQuantizedAabbCompression=*/true);
}

FacetedBore::~FacetedBore() = default;

double FacetedBore::penetration(double x, double y, double disk_radius) const {
  return polygon_.penetration(x, y, disk_radius);
}

}  // namespace whirlbench::engines::bullet
