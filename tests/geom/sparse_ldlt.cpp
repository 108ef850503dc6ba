#include "smf/geom/sparse_ldlt.hpp"

#include <doctest/doctest.h>

#include <random>

#include "smf/geom/cotangent_laplacian.hpp"
#include "smf/geom/primitives.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_sparse_ldlt_test {

TEST_CASE("SparseLDLT: multi-column solve matches Eigen's SimplicialLDLT") {
  smf::Mesh m = smf::torus(2.0, 0.6, 30, 14);
  Eigen::SparseMatrix<double> K = smf::cotangent_laplacian(m.V, m.F);
  for (Eigen::Index i = 0; i < K.rows(); ++i) K.coeffRef(i, i) += 0.01 * (1 + i % 3);
  smf::SparseLDLT ldlt(K);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ref(K);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (Eigen::Index k : {1, 3, 17, 96}) {
    smf::RowMatrixXd B(K.rows(), k);
    for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = g(rng);
    Eigen::MatrixXd expected = ref.solve(Eigen::MatrixXd(B));
    smf::RowMatrixXd X = B;
    ldlt.solve_in_place(X);
    CHECK((X - expected).cwiseAbs().maxCoeff() < 1e-9 * expected.cwiseAbs().maxCoeff());
    CHECK((Eigen::MatrixXd(K * Eigen::MatrixXd(X)) - Eigen::MatrixXd(B)).cwiseAbs().maxCoeff() < 1e-9);
  }
  smf::RowMatrixXd wrong(K.rows() + 1, 2);
  CHECK_THROWS_AS(ldlt.solve_in_place(wrong), std::invalid_argument);
  Eigen::SparseMatrix<double> L = smf::cotangent_laplacian(m.V, m.F);  // singular: constants
  Eigen::SparseMatrix<double> neg = -K;
  CHECK_THROWS_AS(smf::SparseLDLT{neg}, std::runtime_error);
}

}  // namespace geom_sparse_ldlt_test
