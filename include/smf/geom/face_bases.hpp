#pragma once
// face_bases(V, F) -> #F by 6: row f is [b1 b2] of the orthonormal local basis B_f (3 by 2) in the
// face plane, b1 along the edge v0 -> v1 and b2 = n x b1, so (b1, b2, n) is right-handed.
// The Jacobian loss uses the restriction J_f B_f (see restrict_jacobians in jacobians.hpp).
#include "smf/geom/face_normals.hpp"

namespace smf {

inline Eigen::MatrixXd face_bases(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::MatrixXd N = face_normals(V, F);
  Eigen::MatrixXd B(F.rows(), 6);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Eigen::Vector3d b1 = (V.row(F(f, 1)) - V.row(F(f, 0))).transpose().normalized();
    Eigen::Vector3d n = N.row(f).transpose();
    B.block<1, 3>(f, 0) = b1.transpose();
    B.block<1, 3>(f, 3) = n.cross(b1).transpose();
  }
  return B;
}

}  // namespace smf
