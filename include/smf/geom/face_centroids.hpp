#pragma once
// face_centroids(V, F) -> #F by 3, the mean of each face's three vertices.
#include <Eigen/Core>

namespace smf {

inline Eigen::MatrixXd face_centroids(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::MatrixXd C(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) C.row(f) = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
  return C;
}

}  // namespace smf
