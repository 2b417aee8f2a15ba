#include "bore.hpp"

#include <cmath>
#include <sstream>

namespace whirlbench::engines::siconos {

namespace {

// The unit radial direction of the disk centre (x, y); (1, 0) at the bore's centre.
void radial(double x, double y, double& cx, double& sy) {
  const double rho = std::hypot(x, y);
  if (rho > 0.0) {
    cx = x / rho;
    sy = y / rho;
  } else {
    cx = 1.0;
    sy = 0.0;
  }
}

}  // namespace

ExactBoreRelation::ExactBoreRelation(double bore_radius, double disk_radius)
    : LagrangianScleronomousR(), bore_radius_(bore_radius), disk_radius_(disk_radius) {
  _jachq.reset(new SimpleMatrix(2, 3));
}

void ExactBoreRelation::computeh(const BlockVector& q, BlockVector& /*z*/, SiconosVector& y) {
  const double x = q.getValue(0), yc = q.getValue(1);
  y.setValue(0, (bore_radius_ - disk_radius_) - std::hypot(x, yc));  // the gap (m)
  y.setValue(1, 0.0);  // tangential: only its velocity enters the friction law
}

void ExactBoreRelation::computeJachq(const BlockVector& q, BlockVector& /*z*/) {
  double c = 1.0, s = 0.0;
  radial(q.getValue(0), q.getValue(1), c, s);
  SimpleMatrix& J = *_jachq;
  J.setValue(0, 0, -c);  // -e_r
  J.setValue(0, 1, -s);
  J.setValue(0, 2, 0.0);
  J.setValue(1, 0, -s);  // e_t = (-sin, cos)
  J.setValue(1, 1, c);
  J.setValue(1, 2, disk_radius_);
}

std::string ExactBoreRelation::description() const {
  std::ostringstream out;
  out.precision(17);
  out << "exact bore relation: h = (R - r) - rho, R = " << bore_radius_
      << " m, r = " << disk_radius_ << " m; rows (-e_r, 0), (e_t, r)";
  return out.str();
}

}  // namespace whirlbench::engines::siconos
