#include "smf/geom/cotangent_laplacian.hpp"

#include <doctest/doctest.h>

#include <random>

#include "smf/geom/primitives.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_cotangent_laplacian_test {

namespace {
// The classic formula, L_ij = -(cot a + cot b) / 2, assembled per face angle.
Eigen::SparseMatrix<double> classic_cotmatrix(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  std::vector<Eigen::Triplet<double>> T;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      int i = F(f, (k + 1) % 3), j = F(f, (k + 2) % 3);
      Eigen::Vector3d u = V.row(i) - V.row(F(f, k)), v = V.row(j) - V.row(F(f, k));
      double w = 0.5 * u.dot(v) / u.cross(v).norm();  // half the cotangent of the angle at corner k
      T.emplace_back(i, j, -w);
      T.emplace_back(j, i, -w);
      T.emplace_back(i, i, w);
      T.emplace_back(j, j, w);
    }
  Eigen::SparseMatrix<double> L(V.rows(), V.rows());
  L.setFromTriplets(T.begin(), T.end());
  return L;
}
}  // namespace

TEST_CASE("cotangent Laplacian G^T A G equals the classic cotangent formula") {
  smf::Mesh m = smf::torus(2.0, 0.8, 20, 10);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    for (int k = 0; k < 3; ++k) m.V(i, k) += u(rng);  // irregular triangles, some obtuse
  Eigen::SparseMatrix<double> L = smf::cotangent_laplacian(m.V, m.F), C = classic_cotmatrix(m.V, m.F);
  CHECK(Eigen::MatrixXd(L - C).cwiseAbs().maxCoeff() < 1e-10);
  CHECK(Eigen::MatrixXd(L - Eigen::SparseMatrix<double>(L.transpose())).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((L * Eigen::VectorXd::Ones(m.V.rows())).cwiseAbs().maxCoeff() < 1e-10);
}

}  // namespace geom_cotangent_laplacian_test
