#pragma once
// rotation_between(a, b): the minimal rotation taking direction a to direction b (about a x b),
// the same rotation as Eigen::Quaterniond::FromTwoVectors(a, b), which costs every translation
// unit that includes it seconds of compile time (its antiparallel case instantiates a JacobiSVD).
//   a, b  3-vectors, any non-zero length
//   returns the 3 by 3 rotation matrix R with R a / |a| = b / |b|
// Antiparallel directions: a half turn about an axis perpendicular to a (any such axis is minimal).
#include <Eigen/Core>
#include <cmath>

namespace smf {

inline Eigen::Matrix3d rotation_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d u = a.normalized(), v = b.normalized();
  const double c = u.dot(v);
  if (c < -1 + 1e-12) {
    // the coordinate axis least aligned with u gives a well-conditioned perpendicular
    Eigen::Index k;
    u.cwiseAbs().minCoeff(&k);
    const Eigen::Vector3d n = u.cross(Eigen::Vector3d::Unit(k)).normalized();
    return 2 * n * n.transpose() - Eigen::Matrix3d::Identity();
  }
  // the half-angle quaternion (w, x) = (cos(t/2), sin(t/2) axis), proportional to (1 + c, u x v);
  // normalised, so that R stays orthonormal when 1 + c has lost digits
  Eigen::Vector4d q;
  q << 1 + c, u.cross(v);
  q.normalize();
  const double w = q[0];
  const Eigen::Vector3d x = q.tail<3>();
  Eigen::Matrix3d X;
  X << 0, -x.z(), x.y(), x.z(), 0, -x.x(), -x.y(), x.x(), 0;
  return Eigen::Matrix3d::Identity() + 2 * w * X + 2 * X * X;
}

}  // namespace smf
