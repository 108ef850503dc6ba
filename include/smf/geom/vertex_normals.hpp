#pragma once
// Per-vertex normals: the area-weighted mean of the incident faces' normals.
//   vertex_normals(V, F) -> #V by 3 unit normals; a vertex with no incident area (isolated, or
//                           only zero-area faces) gets +Y
#include <Eigen/Core>

#include "smf/geom/face_normals.hpp"

namespace smf {

// V  #V by 3 positions, F  #F by 3 indices
inline Eigen::MatrixXd vertex_normals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  const Eigen::MatrixXd A = face_area_vectors(V, F);  // area-weighted already
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) N.row(F(f, c)) += A.row(f);
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    const double len = N.row(v).norm();
    N.row(v) = len > 0 ? Eigen::RowVector3d(N.row(v) / len) : Eigen::RowVector3d(0, 1, 0);
  }
  return N;
}

}  // namespace smf
