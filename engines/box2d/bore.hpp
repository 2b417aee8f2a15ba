// The Box2D 2.4.1 bores and the contact listener that reads (and, for the exact bore, writes) the
// disk-wall contact. Native Box2D types stay in this folder.
//
// Exact bore. Box2D has no custom shapes (b2Contact's shape registry is private), so the exact
// circular wall is a manifold rewrite: a static circle of radius kExactProxyRadiusFactor R centred
// on the bore axis, which overlaps the disk wherever the disk is inside the bore (rho < R + r),
// keeps a circle-circle contact alive; WallContacts::PreSolve replaces its manifold every step
// with the exact bore's: a face manifold whose reference face belongs to the static circle
// (e_faceA, or e_faceB when Box2D ordered the disk first), localNormal = -e_r, one clip point
// t e_r from the disk centre (in the disk's frame) and the plane point (R_proxy + R - s + t) e_r,
// with pen = rho + r - R > 0 the true penetration, s = b2_linearSlop (5 mm) and t = (s + pen)/2.
// Box2D then evaluates (b2WorldManifold, b2PositionSolverManifold)
//     separation = (R - s + t) - (rho + t) - r = -(s + pen),
// so its position solver, which corrects only what lies beyond s, removes the true penetration;
// and the contact point, halfway between the plane and the disk's surface as Box2D places them,
// is (rho + t) e_r + (r + separation / 2) e_r = (rho + r) e_r, the disk's surface point: the
// friction acts with the lever arm r. (With the clip point at the disk centre and the plane at
// R, a rolling disk sank to the 5 mm slop, 5 % of the gap, and its surface slipped at |omega|
// times half of it, 2.5 % of r |omega|: rolling was never held.) While the disk does not
// penetrate the exact bore (rho + r <= R) the contact is disabled for the step
// (b2Contact::SetEnabled).
// The radial frame e_r is taken from the disk position at the start of the step (the contact
// manager collides before it solves).
//
// Faceted bore. A b2ChainShape loop. Chains are one-sided (b2EdgeShape::m_oneSided): an edge
// collides only on its right, so the loop is wound clockwise and its edges face the axis. Every
// edge carries a skin of b2_polygonRadius = 0.01 m (2 b2_linearSlop) on both sides, so a loop on
// the shared polygon would put the wall kSkin inside it. The loop is therefore built on the
// shared polygon scaled by (a + kSkin) / a, a = R cos(pi/N) its apothem (corners on
// R + kSkin / cos(pi/N)): each facet's skinned face is the shared polygon's facet plane exactly;
// near a corner the skin rounds it off (radius kSkin, inside the shared polygon's corner).
// b2ChainShape::CreateLoop asserts consecutive vertices more than b2_linearSlop = 5 mm apart
// (Debian's build keeps b2Assert, so it aborts the process): facet counts whose corners fall
// closer are refused with UnsupportedFeature before Box2D is called (max_loop_facets).
#pragma once

#include <box2d/box2d.h>

#include <string>
#include <vector>

#include "whirlbench/engines/engine.hpp"

namespace whirlbench::engines::box2d {

// The skin Box2D puts on every edge and chain (m), b2_polygonRadius.
inline constexpr double kSkin = static_cast<double>(b2_polygonRadius);
// The exact bore's static proxy circle, in units of R: any radius with rho < R_proxy + r for a
// disk inside the bore keeps the contact alive. R itself does (rho <= R - r + penetration); a
// larger one only adds rounding to the float32 plane point (R + R_proxy) e_r, so R is used.
inline constexpr double kExactProxyRadiusFactor = 1.0;

// The clockwise chain loop of the faceted bore (see the file comment), in Box2D's float32.
// Throws UnsupportedFeature when CreateLoop would assert (consecutive vertices b2_linearSlop or
// less apart), naming the limit, and InvalidParameter for facets < 3.
std::vector<b2Vec2> faceted_loop(double bore_radius, int facets);
// The largest N whose loop CreateLoop accepts for the bore radius R (m).
int max_loop_facets(double bore_radius);

// The static bore: a body at the origin with the wall fixture (friction 1, restitution 0,
// restitution threshold 0; the disk's fixture carries mu^2 and X, see engine_impl.hpp).
b2Body* build_bore(b2World& world, BoreKind kind, double bore_radius, int facets);

// Reads the disk-wall contact of each step (PostSolve: the impulses the solver applied) and,
// for the exact bore, rewrites its manifold (PreSolve).
class WallContacts final : public b2ContactListener {
 public:
  WallContacts() = default;
  void configure(b2Fixture* disk, BoreKind kind, double bore_radius, double disk_radius);
  // Called before every b2World::Step: forgets the previous step's impulses.
  void begin_step();

  void PreSolve(b2Contact* contact, const b2Manifold* old_manifold) override;
  void PostSolve(b2Contact* contact, const b2ContactImpulse* impulse) override;

  // The wall impulse on the disk in the last step (N s, world frame), the points that carried
  // a normal impulse, and the sum of the normal impulses (N s).
  double impulse_x() const { return jx_; }
  double impulse_y() const { return jy_; }
  int points() const { return points_; }
  double normal_impulse() const { return jn_; }
  long long rewritten() const { return rewritten_; }  // exact bore: manifolds rewritten
  long long disabled() const { return disabled_; }    // exact bore: steps the contact was off

 private:
  b2Fixture* disk_ = nullptr;
  BoreKind kind_ = BoreKind::exact;
  double bore_radius_ = 0.0, disk_radius_ = 0.0;  // m
  double jx_ = 0.0, jy_ = 0.0, jn_ = 0.0;
  int points_ = 0;
  long long rewritten_ = 0, disabled_ = 0;
};

}  // namespace whirlbench::engines::box2d
