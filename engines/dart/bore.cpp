#include "bore.hpp"

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <dart/dynamics/MeshShape.hpp>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "whirlbench/core/conventions.hpp"

namespace whirlbench::engines::dart_engine {

ExactBore::ExactBore(double bore_radius, const ::dart::dynamics::ShapeNode* disk,
                     const ::dart::dynamics::ShapeNode* wall)
    : radius_(bore_radius), detector_(std::make_shared<ClaimingCollisionDetector>()) {
  disk_object_ = detector_->claim(disk);
  wall_object_ = detector_->claim(wall);
}

void ExactBore::contacts(double x, double y, double r,
                         std::vector<::dart::collision::Contact>& out) {
  out.clear();
  const double rho = std::sqrt(x * x + y * y);
  const double depth = rho + r - radius_;   // the disk's surface beyond the wall, along e_rho
  if (!(depth > 0.0)) return;               // also refuses NaN positions
  const double nx = x / rho, ny = y / rho;  // rho > R - r > 0 here
  ::dart::collision::Contact c;
  c.point = Eigen::Vector3d(x + r * nx, y + r * ny, 0.0);
  c.normal = Eigen::Vector3d(-nx, -ny, 0.0);  // from the wall (object 2) into the disk (object 1)
  c.force = Eigen::Vector3d::Zero();
  c.collisionObject1 = disk_object_.get();
  c.collisionObject2 = wall_object_.get();
  c.penetrationDepth = depth;
  out.push_back(c);
}

double ExactBore::penetration(double x, double y, double r) const {
  const double depth = std::sqrt(x * x + y * y) + r - radius_;
  if (!std::isfinite(depth)) return std::numeric_limits<double>::quiet_NaN();
  return std::max(0.0, depth);
}

std::string ExactBore::description() const {
  return "exact: one analytic contact on the disk surface, radial normal, fed to DART's "
         "ContactConstraint";
}

namespace {

// The wall as a Wavefront OBJ text: on the shared polygon's corners, 2N vertices (bottom ring,
// then top ring) and N facet centres at z = 0; each facet is four triangles fanned around its
// centre C_k: (B_k, B_k+1, C_k), (B_k+1, T_k+1, C_k), (T_k+1, T_k, C_k), (T_k, B_k, C_k), normals
// towards the axis with counter-clockwise corners. The fan is symmetric about the facet's
// mid-line and about z = 0, where the sphere touches it. A quad split along one diagonal is not:
// with it (and one contact per facet) all 8 onset phases of the conformance suite's impact
// (eta 0.1, T/50, mu 0) carry a tangential wall force of 0.1-0.2 % of the normal force, in the
// diagonal's sense, which the observer flags as friction doing positive work.
std::string wall_obj(const BorePolygon& polygon, double height) {
  std::ostringstream obj;
  obj.precision(17);
  const int N = polygon.facets();
  for (int ring = 0; ring < 2; ++ring) {
    const double z = ring == 0 ? -0.5 * height : 0.5 * height;
    for (int k = 0; k < N; ++k) {
      double x = 0.0, y = 0.0;
      polygon.corner(k, x, y);
      obj << "v " << x << ' ' << y << ' ' << z << '\n';
    }
  }
  for (int k = 0; k < N; ++k) {  // the centre of the facet between corners k and k + 1
    double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
    polygon.corner(k, x0, y0);
    polygon.corner(k + 1, x1, y1);
    obj << "v " << 0.5 * (x0 + x1) << ' ' << 0.5 * (y0 + y1) << " 0\n";
  }
  for (int k = 0; k < N; ++k) {
    const int b0 = 1 + k, b1 = 1 + (k + 1) % N, t0 = 1 + N + k, t1 = 1 + N + (k + 1) % N;
    const int c = 1 + 2 * N + k;
    obj << "f " << b0 << ' ' << b1 << ' ' << c << '\n';
    obj << "f " << b1 << ' ' << t1 << ' ' << c << '\n';
    obj << "f " << t1 << ' ' << t0 << ' ' << c << '\n';
    obj << "f " << t0 << ' ' << b0 << ' ' << c << '\n';
  }
  return obj.str();
}

}  // namespace

FacetedBore::FacetedBore(double bore_radius, int facets, double height)
    : polygon_(bore_radius, facets), height_(height) {
  const std::string obj = wall_obj(polygon_, height_);
  // No post-processing that could merge, reorder or re-triangulate the vertices.
  const aiScene* scene =
      aiImportFileFromMemory(obj.data(), static_cast<unsigned>(obj.size()), 0u, "obj");
  if (scene == nullptr || scene->mNumMeshes != 1) {
    if (scene != nullptr) aiReleaseImport(scene);
    throw std::runtime_error(std::string("dart: assimp could not read the faceted bore: ") +
                             aiGetErrorString());
  }
  // The MeshShape owns the scene from here (it releases it with aiReleaseImport).
  mesh_ = std::make_shared<::dart::dynamics::MeshShape>(Eigen::Vector3d::Ones(), scene);
  detector_ = ::dart::collision::FCLCollisionDetector::create();
  // A true sphere against the triangles. DART's default (MESH) stands a coarse triangulated
  // sphere in for it: its vertices touch the facets up to a third shallower than the sphere
  // (measured 6.5e-4 m against the sphere's 1.02e-3 m at one azimuth), so the wall's spring
  // would depend on where the vertices fall.
  detector_->setPrimitiveShapeType(::dart::collision::FCLCollisionDetector::PRIMITIVE);
  option_ = ::dart::collision::CollisionOption(true, 1000u, nullptr);
}

void FacetedBore::attach(const ::dart::dynamics::ShapeNode* disk,
                         const ::dart::dynamics::ShapeNode* wall) {
  disk_ = disk;
  group_ = detector_->createCollisionGroupAsSharedPtr(disk, wall);
}

void FacetedBore::contacts(double x, double y, double,
                           std::vector<::dart::collision::Contact>& out) {
  out.clear();
  result_.clear();
  group_->collide(option_, &result_);
  // One contact per facet, the deepest of its triangles': DART's FCL pipeline reports one
  // contact per triangle and drops some that lie close to one already found, in an order that
  // depends on the traversal, so counting its contacts would weight the facets unevenly (and
  // asymmetrically about the disk's azimuth: a tangential force of up to 0.3 % of the normal one).
  const int N = polygon_.facets();
  const double facet_angle = 2.0 * kPi / N;
  facet_of_.clear();
  for (std::size_t i = 0; i < result_.getNumContacts(); ++i) {
    ::dart::collision::Contact c = result_.getContact(i);
    if (c.normal.squaredNorm() < 1.0e-12) continue;  // DART's solver drops these too
    // FCL's primitive sphere-triangle test, through DART 6.12 and FCL 0.7, swaps the two objects
    // from one call to the next but keeps the normal pointing out of the bore, and reports the
    // overlap with its sign reversed (measured: object 1 the wall on one step, the disk on the
    // next, the normal +e_rho and the depth -|overlap| on both). Each contact is put in the
    // convention DART's constraint reads: object 1 the disk, the normal from the wall into the
    // disk (towards the disk's centre from the contact point), the depth the overlap's size.
    if (c.collisionObject1->getShapeFrame() != disk_) {
      std::swap(c.collisionObject1, c.collisionObject2);
    }
    const Eigen::Vector3d to_centre = Eigen::Vector3d(x, y, 0.0) - c.point;
    if (c.normal.dot(to_centre) < 0.0) c.normal = -c.normal;
    c.penetrationDepth = std::abs(c.penetrationDepth);
    const long k =
        std::lround(std::atan2(c.point.y(), c.point.x()) / facet_angle) % static_cast<long>(N);
    const int facet = static_cast<int>(k < 0 ? k + N : k);
    const auto it = std::find(facet_of_.begin(), facet_of_.end(), facet);
    if (it == facet_of_.end()) {
      facet_of_.push_back(facet);
      out.push_back(c);
    } else {
      auto& kept = out[static_cast<std::size_t>(it - facet_of_.begin())];
      if (c.penetrationDepth > kept.penetrationDepth) kept = c;
    }
  }
}

double FacetedBore::penetration(double x, double y, double r) const {
  return polygon_.penetration(x, y, r);
}

std::string FacetedBore::description() const {
  return "faceted: DART MeshShape of " + std::to_string(polygon_.facets()) +
         " facets inscribed in the bore (corners on it), FCL sphere-mesh collision";
}

}  // namespace whirlbench::engines::dart_engine
