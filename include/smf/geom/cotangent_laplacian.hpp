#pragma once
// cotangent_laplacian(V, F) -> L = G^T A G, #V by #V sparse, symmetric positive semi-definite
// (L_ij = -(cot a_ij + cot b_ij) / 2 off the diagonal, rows summing to zero); A holds each face's
// area three times. Also the matrix form used by the Poisson system.
#include "smf/geom/face_areas.hpp"
#include "smf/geom/gradient_operator.hpp"

namespace smf {

// G  3#F by #V gradient operator, A  #F face areas
inline Eigen::SparseMatrix<double> cotangent_laplacian(const Eigen::SparseMatrix<double>& G, const Eigen::VectorXd& A) {
  Eigen::VectorXd A3 = A.replicate(1, 3).transpose().reshaped();  // a0 a0 a0 a1 a1 a1 ...
  Eigen::SparseMatrix<double> L = G.transpose() * A3.asDiagonal() * G;
  L.prune(0.0);
  return L;
}

inline Eigen::SparseMatrix<double> cotangent_laplacian(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  return cotangent_laplacian(gradient_operator(V, F), face_areas(V, F));
}

}  // namespace smf
