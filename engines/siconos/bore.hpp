// The exact bore as a Siconos relation (Siconos' native types stay in engines/siconos/).
//
// The disk is a LagrangianLinearTIDS with q = (x, y, theta): its centre (m) and its rotation
// (rad). The wall is one LagrangianScleronomousR of size 2 (the normal gap and the tangential row
// of a 2D friction contact):
//     h(q) = ((R - r) - rho, 0),  rho = |(x, y)|                        (gap >= 0 is free)
//     dh/dq = [ -e_r   0 ]        the gap closes when the centre moves outward
//             [  e_t   r ]        the contact point's velocity along e_t = z x e_r (the rolling
//                                 direction, +theta): v.e_t + r theta_dot
// so the normal impulse acts along -e_r (inward) on the centre and the tangential impulse along
// e_t on the centre and with lever arm r on the rotation. Through the bore's centre (rho = 0) the
// direction is undefined; e_r = (1, 0) is taken there (the gap is R - r > 0, the relation idle).
#pragma once

#include <SiconosKernel.hpp>
#include <string>

namespace whirlbench::engines::siconos {

class ExactBoreRelation final : public LagrangianScleronomousR {
 public:
  ExactBoreRelation(double bore_radius, double disk_radius);

  void computeh(const BlockVector& q, BlockVector& z, SiconosVector& y) override;
  void computeJachq(const BlockVector& q, BlockVector& z) override;

  double bore_radius() const { return bore_radius_; }
  double disk_radius() const { return disk_radius_; }
  std::string description() const;

 private:
  double bore_radius_;  // R (m)
  double disk_radius_;  // r (m)
};

}  // namespace whirlbench::engines::siconos
