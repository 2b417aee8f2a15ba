#include "bore.hpp"

#include <cmath>
#include <string>

#include "whirlbench/core/conventions.hpp"
#include "whirlbench/core/errors.hpp"
#include "whirlbench/engines/bore_polygon.hpp"

namespace whirlbench::engines::box2d {

namespace {

// The loop's vertices in double: the shared polygon's corners scaled so that each facet's
// plane lies kSkin beyond the shared facet, in clockwise order (corner N-1, ..., 0).
std::vector<b2Vec2> loop_vertices(double bore_radius, int facets) {
  const BorePolygon poly(bore_radius, facets);
  const double scale = (poly.apothem() + kSkin) / poly.apothem();
  std::vector<b2Vec2> v;
  v.reserve(static_cast<std::size_t>(facets));
  for (int k = facets - 1; k >= 0; --k) {
    double x = 0.0, y = 0.0;
    poly.corner(k, x, y);
    v.emplace_back(static_cast<float>(scale * x), static_cast<float>(scale * y));
  }
  return v;
}

// CreateLoop's check, in its own float arithmetic: b2DistanceSquared(v[i-1], v[i]) >
// b2_linearSlop^2 for i = 1 .. count - 1.
bool loop_accepted(const std::vector<b2Vec2>& v) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (!(b2DistanceSquared(v[i - 1], v[i]) > b2_linearSlop * b2_linearSlop)) return false;
  }
  return true;
}

}  // namespace

int max_loop_facets(double bore_radius) {
  // The chord 2 R' sin(pi/N) falls with N: start from the continuous estimate and step to the
  // exact float32 boundary.
  int n = static_cast<int>(
      std::floor(kPi / std::asin(0.5 * static_cast<double>(b2_linearSlop) / bore_radius)));
  n = std::max(n, 3);
  while (n > 3 && !loop_accepted(loop_vertices(bore_radius, n))) --n;
  while (loop_accepted(loop_vertices(bore_radius, n + 1))) ++n;
  return n;
}

std::vector<b2Vec2> faceted_loop(double bore_radius, int facets) {
  if (facets < 3) throw InvalidParameter("facets", static_cast<double>(facets), "[3, inf)");
  std::vector<b2Vec2> v = loop_vertices(bore_radius, facets);
  if (!loop_accepted(v)) {
    throw UnsupportedFeature(
        "box2d: a faceted bore of " + std::to_string(facets) +
        " facets at R = " + std::to_string(bore_radius) +
        " m has corners closer than b2_linearSlop = 5 mm, which b2ChainShape::CreateLoop "
        "asserts against (the process would abort): at most " +
        std::to_string(max_loop_facets(bore_radius)) + " facets for this R");
  }
  return v;
}

b2Body* build_bore(b2World& world, BoreKind kind, double bore_radius, int facets) {
  b2BodyDef bd;
  bd.type = b2_staticBody;
  bd.position.Set(0.0f, 0.0f);
  b2Body* body = world.CreateBody(&bd);
  b2FixtureDef fd;
  fd.friction = 1.0f;              // mixed by sqrt with the disk's mu^2 (b2MixFriction)
  fd.restitution = 0.0f;           // mixed by max with the disk's X (b2MixRestitution)
  fd.restitutionThreshold = 0.0f;  // mixed by min: every approach bounces
  fd.density = 0.0f;
  if (kind == BoreKind::exact) {
    b2CircleShape proxy;
    proxy.m_p.Set(0.0f, 0.0f);
    proxy.m_radius = static_cast<float>(kExactProxyRadiusFactor * bore_radius);
    fd.shape = &proxy;
    body->CreateFixture(&fd);
  } else {
    const std::vector<b2Vec2> v = faceted_loop(bore_radius, facets);
    b2ChainShape chain;
    chain.CreateLoop(v.data(), static_cast<int32>(v.size()));
    fd.shape = &chain;
    body->CreateFixture(&fd);
  }
  return body;
}

void WallContacts::configure(b2Fixture* disk, BoreKind kind, double bore_radius,
                             double disk_radius) {
  disk_ = disk;
  kind_ = kind;
  bore_radius_ = bore_radius;
  disk_radius_ = disk_radius;
  rewritten_ = disabled_ = 0;
  begin_step();
}

void WallContacts::begin_step() {
  jx_ = jy_ = jn_ = 0.0;
  points_ = 0;
}

void WallContacts::PreSolve(b2Contact* contact, const b2Manifold* /*old_manifold*/) {
  if (kind_ != BoreKind::exact) return;
  const bool disk_is_a = contact->GetFixtureA() == disk_;
  if (!disk_is_a && contact->GetFixtureB() != disk_) return;
  const b2Vec2 p = disk_->GetBody()->GetPosition();
  const double x = p.x, y = p.y, rho = std::hypot(x, y);
  if (!(rho + disk_radius_ > bore_radius_) || !(rho > 0.0)) {
    contact->SetEnabled(false);
    ++disabled_;
    return;
  }
  const double ex = x / rho, ey = y / rho;
  // The penetration pen > 0 and the clip point t e_r beyond the disk centre, with the plane so
  // placed that Box2D's separation is -(b2_linearSlop + pen) (its position solver then removes
  // the true penetration, not only what exceeds its slop) and the contact point, halfway
  // between the plane and the disk's surface as Box2D evaluates them, is the disk's surface
  // point (rho + r) e_r (the friction's lever arm is r): see the file comment.
  const double slop = static_cast<double>(b2_linearSlop);
  const double pen = rho + disk_radius_ - bore_radius_;
  const double t = 0.5 * (slop + pen);
  const double plane = kExactProxyRadiusFactor * bore_radius_ + bore_radius_ - slop + t;
  b2Manifold* m = contact->GetManifold();
  // The static proxy sits at the origin with zero angle: its local frame is the world frame.
  m->type = disk_is_a ? b2Manifold::e_faceB : b2Manifold::e_faceA;
  m->localNormal.Set(static_cast<float>(-ex), static_cast<float>(-ey));
  m->localPoint.Set(static_cast<float>(plane * ex), static_cast<float>(plane * ey));
  m->pointCount = 1;
  // The clip point t e_r from the disk centre, in the disk's (spinning) frame.
  const double angle = disk_->GetBody()->GetAngle();
  const double ca = std::cos(angle), sa = std::sin(angle);
  m->points[0].localPoint.Set(static_cast<float>(t * (ca * ex + sa * ey)),
                              static_cast<float>(t * (-sa * ex + ca * ey)));
  m->points[0].id.key = 0;
  m->points[0].normalImpulse = 0.0f;  // warm starting is off (engine_impl.hpp)
  m->points[0].tangentImpulse = 0.0f;
  ++rewritten_;
}

void WallContacts::PostSolve(b2Contact* contact, const b2ContactImpulse* impulse) {
  const bool disk_is_a = contact->GetFixtureA() == disk_;
  if (!disk_is_a && contact->GetFixtureB() != disk_) return;
  b2WorldManifold wm;
  contact->GetWorldManifold(&wm);
  // The normal points from A to B; the impulse P n + T t (t = b2Cross(n, 1) = (n.y, -n.x)) acts
  // on B, its opposite on A.
  const double sign = disk_is_a ? -1.0 : 1.0;
  const double nx = wm.normal.x, ny = wm.normal.y, tx = ny, ty = -nx;
  for (int i = 0; i < impulse->count; ++i) {
    const double pn = impulse->normalImpulses[i], pt = impulse->tangentImpulses[i];
    if (pn > 0.0) ++points_;
    jn_ += pn;
    jx_ += sign * (pn * nx + pt * tx);
    jy_ += sign * (pn * ny + pt * ty);
  }
}

}  // namespace whirlbench::engines::box2d
