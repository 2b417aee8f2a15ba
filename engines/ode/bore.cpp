#include "bore.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "engine_impl.hpp"
#include "whirlbench/core/conventions.hpp"

namespace whirlbench::engines::ode {

namespace {

// What the exact bore's geom stores (ODE allocates it, dGeomGetClassData returns it).
struct ExactBoreData {
  double radius;  // R (m)
};

// Collider of the exact bore against the disk's cylinder. ODE calls user-class colliders with the
// user geom first (collision_kernel.cpp, dCollideUserGeomWithGeom), but the roles are checked
// rather than assumed: the normal points into g1 (dContactGeom's convention), so it is the outward
// radial n when g1 is the bore and -n when g1 is the disk.
int collide_bore_cylinder(dGeomID o1, dGeomID o2, int flags, dContactGeom* contact, int skip) {
  if ((flags & 0xffff) < 1) return 0;  // NUMC_MASK: the number of contact slots
  const bool bore_first = dGeomGetClass(o1) == ExactBore::geom_class();
  dGeomID bore = bore_first ? o1 : o2;
  dGeomID disk = bore_first ? o2 : o1;
  if (dGeomGetClass(disk) != dCylinderClass) return 0;

  const double R = static_cast<const ExactBoreData*>(dGeomGetClassData(bore))->radius;
  dReal r = 0.0, length = 0.0;
  dGeomCylinderGetParams(disk, &r, &length);
  const dReal* p = dGeomGetPosition(disk);
  const double rho = std::sqrt(p[0] * p[0] + p[1] * p[1]);
  const double depth = rho + r - R;               // the disk's surface beyond the wall, along n
  if (!(depth > 0.0)) return 0;                   // also refuses NaN positions
  const double nx = p[0] / rho, ny = p[1] / rho;  // rho > R - r > 0 here

  dContactGeom& c = *contact;
  // The reference's contact point: on the disk's surface, at distance r from its centre, so the
  // friction row's relative velocity is the slip rho theta_dot - r |omega| (conventions.hpp).
  c.pos[0] = p[0] + r * nx;
  c.pos[1] = p[1] + r * ny;
  c.pos[2] = p[2];
  c.pos[3] = 0.0;
  const double sign = bore_first ? 1.0 : -1.0;
  c.normal[0] = sign * nx;
  c.normal[1] = sign * ny;
  c.normal[2] = 0.0;
  c.normal[3] = 0.0;
  c.depth = depth;
  c.g1 = o1;
  c.g2 = o2;
  c.side1 = -1;
  c.side2 = -1;
  (void)skip;  // a single contact: the stride is not needed
  return 1;
}

dColliderFn* bore_collider_for(int other_class) {
  return other_class == dCylinderClass ? &collide_bore_cylinder : nullptr;
}

// The wall is unbounded in z and the geom is never put in a space: an infinite box.
void infinite_aabb(dGeomID, dReal aabb[6]) {
  constexpr dReal inf = std::numeric_limits<dReal>::infinity();
  aabb[0] = -inf;
  aabb[1] = inf;
  aabb[2] = -inf;
  aabb[3] = inf;
  aabb[4] = -inf;
  aabb[5] = inf;
}

}  // namespace

int ExactBore::geom_class() {
  // ODE keeps a small fixed table of user classes (dMaxUserClasses): register once per process.
  static const int number = [] {
    ensure_ode_initialised();
    dGeomClass c{};
    c.bytes = static_cast<int>(sizeof(ExactBoreData));
    c.collider = &bore_collider_for;
    c.aabb = &infinite_aabb;
    c.aabb_test = nullptr;
    c.dtor = nullptr;
    return dCreateGeomClass(&c);
  }();
  return number;
}

ExactBore::ExactBore(double bore_radius) : radius_(bore_radius) {
  geom_ = dCreateGeom(geom_class());
  static_cast<ExactBoreData*>(dGeomGetClassData(geom_))->radius = radius_;
}

ExactBore::~ExactBore() {
  if (geom_ != nullptr) dGeomDestroy(geom_);
}

double ExactBore::penetration(double x, double y, double disk_radius) const {
  const double depth = std::sqrt(x * x + y * y) + disk_radius - radius_;
  if (!std::isfinite(depth)) return std::numeric_limits<double>::quiet_NaN();
  return std::max(0.0, depth);
}

std::string ExactBore::description() const {
  return "exact: custom geom class, one contact on the disk surface, radial normal";
}

FacetedBore::FacetedBore(double bore_radius, int facets, double height)
    : polygon_(bore_radius, facets), height_(height) {
  ensure_ode_initialised();
  const int N = polygon_.facets();
  // The shared polygon's corners (bore_polygon.hpp): facet k, between corners k - 1 and k, is
  // centred on the azimuth 2 pi k / N at the apothem R cos(pi / N).
  vertices_.reserve(static_cast<std::size_t>(6 * N));
  for (int ring = 0; ring < 2; ++ring) {
    const double z = ring == 0 ? -0.5 * height_ : 0.5 * height_;
    for (int k = 0; k < N; ++k) {
      double x = 0.0, y = 0.0;
      polygon_.corner(k, x, y);
      vertices_.push_back(x);
      vertices_.push_back(y);
      vertices_.push_back(z);
    }
  }
  // Quad between corners k (B_k bottom, T_k top) and k + 1, as (B_k, T_k, B_k+1) and
  // (B_k+1, T_k, T_k+1): with counter-clockwise corners, (v1 - v0) x (v2 - v0) points to the axis.
  indices_.reserve(static_cast<std::size_t>(6 * N));
  for (int k = 0; k < N; ++k) {
    const auto b0 = static_cast<dTriIndex>(k), b1 = static_cast<dTriIndex>((k + 1) % N);
    const auto t0 = static_cast<dTriIndex>(N + k), t1 = static_cast<dTriIndex>(N + (k + 1) % N);
    for (dTriIndex i : {b0, t0, b1, b1, t0, t1}) indices_.push_back(i);
  }
  data_ = dGeomTriMeshDataCreate();
  dGeomTriMeshDataBuildDouble(data_, vertices_.data(), 3 * static_cast<int>(sizeof(dReal)), 2 * N,
                              indices_.data(), static_cast<int>(indices_.size()),
                              3 * static_cast<int>(sizeof(dTriIndex)));
  geom_ = dCreateTriMesh(nullptr, data_, nullptr, nullptr, nullptr);
}

FacetedBore::~FacetedBore() {
  if (geom_ != nullptr) dGeomDestroy(geom_);
  if (data_ != nullptr) dGeomTriMeshDataDestroy(data_);
}

double FacetedBore::penetration(double x, double y, double disk_radius) const {
  return polygon_.penetration(x, y, disk_radius);
}

std::string FacetedBore::description() const {
  return "faceted: ODE trimesh of " + std::to_string(polygon_.facets()) +
         " facets inscribed in the bore (corners on it), cylinder-trimesh collider";
}

}  // namespace whirlbench::engines::ode
