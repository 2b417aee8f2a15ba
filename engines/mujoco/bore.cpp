#include "bore.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>

namespace whirlbench::engines::mujoco {

namespace {

// The sphere-cylinder function the bore collider replaced (MuJoCo's general convex collider).
mjfCollision g_replaced = nullptr;

bool is_bore(const mjModel* m, int geom) {
  if (m->geom_type[geom] != mjGEOM_CYLINDER) return false;
  const int adr = m->name_geomadr[geom];
  return adr >= 0 && std::strcmp(m->names + adr, kBoreGeomName) == 0;
}

}  // namespace

void install_bore_collider() {
  static std::once_flag once;
  std::call_once(once, [] {
    g_replaced = mjCOLLISIONFUNC[mjGEOM_SPHERE][mjGEOM_CYLINDER];
    mjCOLLISIONFUNC[mjGEOM_SPHERE][mjGEOM_CYLINDER] = &bore_collider;
  });
}

int bore_collider(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2,
                  mjtNum margin) {
  if (!is_bore(m, g2)) return g_replaced != nullptr ? g_replaced(m, d, con, g1, g2, margin) : 0;
  // The disk centre relative to the bore's axis (the bore geom is static at the origin with its
  // axis along +z, as the adapter builds it).
  const mjtNum* p = d->geom_xpos + 3 * g1;
  const mjtNum* c = d->geom_xpos + 3 * g2;
  const double px = p[0] - c[0], py = p[1] - c[1];
  const double rho = std::hypot(px, py);
  const double r = m->geom_size[3 * g1];           // sphere: radius
  const double R = m->geom_size[3 * g2];           // cylinder: radius, half-height
  const double dist = R - r - rho;                 // signed gap (m), negative when penetrating
  if (!(dist < margin) || !(rho > 0.0)) return 0;  // also refuses NaN
  const double nx = px / rho, ny = py / rho;       // outward radial: from the disk to the wall
  mjContact& k = con[0];
  k.dist = dist;
  k.pos[0] = p[0] + r * nx;  // the disk's surface facing the wall
  k.pos[1] = p[1] + r * ny;
  k.pos[2] = p[2];
  k.frame[0] = nx;
  k.frame[1] = ny;
  k.frame[2] = 0.0;
  k.frame[3] = -ny;  // e_theta = z x n
  k.frame[4] = nx;
  k.frame[5] = 0.0;
  k.frame[6] = k.frame[7] = k.frame[8] = 0.0;  // completed by MuJoCo (n x e_theta = z)
  return 1;
}

double exact_penetration(double x, double y, double disk_radius, double bore_radius) {
  const double rho = std::hypot(x, y);
  if (!std::isfinite(rho)) return std::numeric_limits<double>::quiet_NaN();
  return std::max(0.0, rho + disk_radius - bore_radius);
}

}  // namespace whirlbench::engines::mujoco
