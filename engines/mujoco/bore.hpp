// The bore in MuJoCo: an exact analytic wall, through MuJoCo's collision table.
//
// MuJoCo has no concave primitive, and its meshes collide as their convex hulls, so a hollow mesh
// of the bore would collide as a solid cylinder: there is no faceted bore in this adapter (the
// engine reports UnsupportedFeature for it). The exact wall is a cylinder geom of radius R and axis
// +z in the world body, named kBoreGeomName, standing in for the bore: the entry
// mjCOLLISIONFUNC[mjGEOM_SPHERE][mjGEOM_CYLINDER] is replaced, once per process, by a collider
// that treats a cylinder geom of that name as the inside of a circular wall, and hands every other
// sphere-cylinder pair to the function it replaced. The collider reads only its arguments (the
// geoms' sizes and positions from mjModel and mjData): no per-instance state lives in the global
// table, so instances in different threads share it safely once it is installed.
//
// Frame (core/conventions.hpp): the bore's axis is +z through the origin; the disk is a sphere
// geom of radius r whose centre moves in the plane z = 0. SI units throughout.
//
// MuJoCo's contact convention (engine_collision_driver.c, engine_core_constraint.c): the geom pair
// is ordered by type, so geom1 is the disk (sphere) and geom2 the bore (cylinder); the contact
// normal frame[0..2] points from geom1 to geom2, dist < 0 is a penetration, and the constraint
// Jacobian is taken at `pos` for both bodies. The collider returns the outward radial unit vector
// n = p / |p| (p the disk centre) as the normal, dist = R - r - |p|, and pos = p + r n, the point
// of the disk's surface facing the wall (the reference's contact point). The first tangent is set
// to e_theta = z x n (MuJoCo completes the frame with z), so the first friction row is along
// +theta.
#pragma once

#include <mujoco/mujoco.h>

namespace whirlbench::engines::mujoco {

// The name that marks a cylinder geom as the bore (m->names).
inline constexpr const char* kBoreGeomName = "whirlbench_bore";

// Installs the bore collider in mjCOLLISIONFUNC[mjGEOM_SPHERE][mjGEOM_CYLINDER], once per process
// (thread-safe; later calls do nothing). Must run before any model of this adapter is stepped.
void install_bore_collider();

// The collider itself (mjfCollision): one contact while the sphere geom g1 penetrates the wall of
// the bore geom g2 (dist < margin), none otherwise; pairs whose cylinder is not the bore go to the
// replaced function.
int bore_collider(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin);

// The penetration (m, >= 0) of a disk of radius r centred at (x, y) into the wall of radius R:
// max(0, |p| + r - R); NaN if not finite.
double exact_penetration(double x, double y, double disk_radius, double bore_radius);

}  // namespace whirlbench::engines::mujoco
