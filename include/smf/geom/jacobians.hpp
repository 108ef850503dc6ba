#pragma once
// Per-face Jacobians of a pose X of a mesh (DESIGN.md, "Geometry conventions").
//   jacobians(G, X)            -> #F by 9: row f is J_f = (G X)_f^T in row-major order, J_f(r, c) at
//                                 column 3r + c (r = output coordinate, c = ambient direction).
//                                 For the rest pose, J0_f = I - n_f n_f^T.
//   restrict_jacobians(J, B)   -> #F by 6: row f is J_f B_f (3 by 2) in row-major order, B from
//                                 face_bases(); what the Jacobian loss and the L2-J metric compare.
#include <Eigen/Sparse>
#include <stdexcept>
#include <string>

namespace smf {

// G  3#F by #V gradient operator of the rest mesh, X  #V by 3 pose of the same mesh
inline Eigen::MatrixXd jacobians(const Eigen::SparseMatrix<double>& G, const Eigen::MatrixXd& X) {
  if (X.rows() != G.cols() || X.cols() != 3)
    throw std::invalid_argument("jacobians: pose is " + std::to_string(X.rows()) + " by " + std::to_string(X.cols()) +
                                ", expected " + std::to_string(G.cols()) + " by 3");
  Eigen::MatrixXd GX = G * X;  // 3#F by 3, block f = J_f^T
  const Eigen::Index nf = G.rows() / 3;
  Eigen::MatrixXd J(nf, 9);
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) J(f, 3 * r + c) = GX(3 * f + c, r);
  return J;
}

// J  #F by 9 row-major Jacobians, B  #F by 6 bases [b1 b2]
inline Eigen::MatrixXd restrict_jacobians(const Eigen::MatrixXd& J, const Eigen::MatrixXd& B) {
  if (J.cols() != 9 || B.cols() != 6 || J.rows() != B.rows())
    throw std::invalid_argument("restrict_jacobians: need #F by 9 Jacobians and #F by 6 bases, got " +
                                std::to_string(J.rows()) + " by " + std::to_string(J.cols()) + " and " +
                                std::to_string(B.rows()) + " by " + std::to_string(B.cols()));
  Eigen::MatrixXd JB(J.rows(), 6);
  for (Eigen::Index f = 0; f < J.rows(); ++f)
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 2; ++k)
        JB(f, 2 * r + k) = J(f, 3 * r) * B(f, 3 * k) + J(f, 3 * r + 1) * B(f, 3 * k + 1) + J(f, 3 * r + 2) * B(f, 3 * k + 2);
  return JB;
}

}  // namespace smf
