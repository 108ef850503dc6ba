#pragma once
// lumped_mass(V, F) -> #V vector: each vertex gets a third of the area of its faces (the diagonal
// of the lumped mass matrix M used by the WKS eigenproblem L phi = lambda M phi).
#include "smf/geom/face_areas.hpp"

namespace smf {

inline Eigen::VectorXd lumped_mass(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::VectorXd A = face_areas(V, F), M = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) M[F(f, k)] += A[f] / 3.0;
  return M;
}

}  // namespace smf
