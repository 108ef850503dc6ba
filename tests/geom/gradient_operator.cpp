#include "smf/geom/gradient_operator.hpp"

#include <doctest/doctest.h>

#include "smf/geom/face_normals.hpp"
#include "smf/geom/jacobians.hpp"
#include "smf/geom/face_bases.hpp"
#include "smf/geom/primitives.hpp"
#include "support/meshes.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_gradient_operator_test {

TEST_CASE("G: zero on constants, projected gradient of linear functions") {
  smf::Mesh m = smf::torus(2.0, 0.7, 24, 12);
  Eigen::SparseMatrix<double> G = smf::gradient_operator(m.V, m.F);
  REQUIRE(G.rows() == 3 * m.F.rows());
  REQUIRE(G.cols() == m.V.rows());
  CHECK((G * Eigen::VectorXd::Ones(m.V.rows())).cwiseAbs().maxCoeff() < 1e-12);
  Eigen::Vector3d a(0.3, -1.1, 2.0);
  Eigen::VectorXd g = G * (m.V * a);
  Eigen::MatrixXd N = smf::face_normals(m.V, m.F);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    Eigen::Vector3d n = N.row(f), expected = a - n * n.dot(a);
    CHECK((g.segment<3>(3 * f) - expected).norm() < 1e-12);
  }
}

TEST_CASE("jacobians: J0 = I - n n^T and J = A (I - n n^T) for an affine pose") {
  smf::Mesh m = smf::icosphere(2);
  Eigen::SparseMatrix<double> G = smf::gradient_operator(m.V, m.F);
  Eigen::MatrixXd N = smf::face_normals(m.V, m.F);
  Eigen::Matrix3d A;
  A << 1.2, 0.3, -0.1, 0.0, 0.8, 0.5, 0.2, -0.4, 1.5;
  Eigen::MatrixXd X = (m.V * A.transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3);
  Eigen::MatrixXd J0 = smf::jacobians(G, m.V), J = smf::jacobians(G, X);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    Eigen::Vector3d n = N.row(f);
    Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
    Eigen::Matrix3d Jf0, Jf;
    for (int k = 0; k < 9; ++k) Jf0(k / 3, k % 3) = J0(f, k), Jf(k / 3, k % 3) = J(f, k);
    CHECK((Jf0 - P).norm() < 1e-12);
    CHECK((Jf - A * P).norm() < 1e-12);
  }
  CHECK_THROWS_AS(smf::jacobians(G, X.leftCols(2)), std::invalid_argument);
}

TEST_CASE("restrict_jacobians: J B for the rest pose is B itself") {
  smf::Mesh m = smf::torus(1.5, 0.5, 12, 8);
  Eigen::SparseMatrix<double> G = smf::gradient_operator(m.V, m.F);
  Eigen::MatrixXd B = smf::face_bases(m.V, m.F), JB = smf::restrict_jacobians(smf::jacobians(G, m.V), B);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 2; ++k) CHECK(std::abs(JB(f, 2 * r + k) - B(f, 3 * k + r)) < 1e-12);
  CHECK_THROWS_AS(smf::restrict_jacobians(B, B), std::invalid_argument);
}

}  // namespace geom_gradient_operator_test
