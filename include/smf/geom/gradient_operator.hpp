#pragma once
// gradient_operator(V, F) -> G, 3#F by #V sparse: rows 3f..3f+2 hold the x, y, z components of the
// gradients of face f's three hat functions (in the face plane), so (G X) stacks per face the 3 by 3
// matrix whose row d is d X / d x_d. grad phi_i = n x e_i / (2 area), e_i the edge opposite vertex i
// taken counter-clockwise. Throws on a zero-area face, naming it.
#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <vector>

#include "smf/geom/face_normals.hpp"

namespace smf {

inline Eigen::SparseMatrix<double> gradient_operator(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  std::vector<Eigen::Triplet<double>> T;
  T.reserve(size_t(F.rows()) * 9);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Eigen::Vector3d p[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
    Eigen::Vector3d n2a = (p[1] - p[0]).cross(p[2] - p[0]);  // normal times twice the area
    double dbl_area_sq = n2a.squaredNorm();
    if (!(dbl_area_sq > 0)) throw std::invalid_argument("gradient_operator: face " + std::to_string(f) + " has zero area");
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d e = p[(i + 2) % 3] - p[(i + 1) % 3];
      Eigen::Vector3d g = n2a.cross(e) / dbl_area_sq;  // (n x e) / (2A) with n = n2a / 2A
      for (int d = 0; d < 3; ++d) T.emplace_back(int(3 * f + d), F(f, i), g[d]);
    }
  }
  Eigen::SparseMatrix<double> G(3 * F.rows(), V.rows());
  G.setFromTriplets(T.begin(), T.end());
  return G;
}

}  // namespace smf
