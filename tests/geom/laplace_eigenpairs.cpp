#include "smf/geom/laplace_eigenpairs.hpp"

#include <doctest/doctest.h>

#include <cmath>

#include "smf/geom/primitives.hpp"
#include "support/meshes.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_laplace_eigenpairs_test {

TEST_CASE("laplace_eigenpairs: unit sphere eigenvalues near l(l+1) with multiplicity 2l+1") {
  smf::Mesh m = smf::icosphere(3);
  smf::Eigenpairs e = smf::laplace_eigenpairs(m.V, m.F, 15);
  int i = 0;
  for (int l = 1; l <= 3; ++l)
    for (int j = 0; j < 2 * l + 1; ++j, ++i) CHECK(e.values[i] == doctest::Approx(l * (l + 1)).epsilon(0.02));
  // M-orthonormal eigenvectors that satisfy L phi = lambda M phi.
  Eigen::VectorXd M = smf::lumped_mass(m.V, m.F);
  Eigen::SparseMatrix<double> L = smf::cotangent_laplacian(m.V, m.F);
  Eigen::MatrixXd gram = e.vectors.transpose() * M.asDiagonal() * e.vectors;
  CHECK((gram - Eigen::MatrixXd::Identity(15, 15)).cwiseAbs().maxCoeff() < 1e-8);
  Eigen::MatrixXd residual = L * e.vectors - M.asDiagonal() * e.vectors * e.values.asDiagonal();
  CHECK(residual.cwiseAbs().maxCoeff() < 1e-6 * e.values.maxCoeff());
}

TEST_CASE("laplace_eigenpairs: every component's zero eigenvalue is skipped") {
  smf::Mesh a = smf::icosphere(2), b = a;
  b.V.rowwise() += Eigen::RowVector3d(3, 0, 0);
  const smf::Mesh m = smf::test::join_meshes(a, b);
  smf::Eigenpairs e = smf::laplace_eigenpairs(m.V, m.F, 6);
  // The first non-zero eigenvalue is l = 1's 2.0, three times per sphere. Lanczos from one start
  // vector finds copies of an exactly repeated eigenvalue only through round-off, so how many of the
  // six it returns depends on the CPU's arithmetic (all six on one machine, five on another, the
  // sixth value then l = 2's 6.0); what must hold is that neither zero eigenvalue is returned.
  int l1 = 0;
  for (int i = 0; i < 6; ++i) {
    CHECK(e.values[i] > 1.9);
    l1 += std::abs(e.values[i] - 2.0) < 0.04;
  }
  CHECK(e.values[0] == doctest::Approx(2.0).epsilon(0.02));
  CHECK(l1 >= 3);
}

TEST_CASE("laplace_eigenpairs: a clear error when the mesh is too small for k") {
  smf::Mesh m = smf::icosphere(0);  // 12 vertices
  CHECK_THROWS_WITH_AS(smf::laplace_eigenpairs(m.V, m.F, 50), doctest::Contains("too small for k = 50"), std::invalid_argument);
  CHECK_NOTHROW(smf::laplace_eigenpairs(m.V, m.F, 5));
}

}  // namespace geom_laplace_eigenpairs_test
