#include "smf/geom/face_normals.hpp"

#include <doctest/doctest.h>

#include "smf/geom/face_areas.hpp"
#include "smf/geom/face_bases.hpp"
#include "smf/geom/face_centroids.hpp"
#include "smf/geom/mass_matrix.hpp"
#include "smf/geom/primitives.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_face_normals_test {

TEST_CASE("face frames of one triangle") {
  Eigen::MatrixXd V(3, 3);
  V << 0, 0, 0, 2, 0, 0, 0, 1, 0;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  CHECK(smf::face_areas(V, F)[0] == doctest::Approx(1.0));
  CHECK((smf::face_normals(V, F).row(0) - Eigen::RowVector3d(0, 0, 1)).norm() < 1e-15);
  CHECK((smf::face_centroids(V, F).row(0) - Eigen::RowVector3d(2.0 / 3, 1.0 / 3, 0)).norm() < 1e-15);
  Eigen::MatrixXd B = smf::face_bases(V, F);
  CHECK((B.row(0) - (Eigen::RowVectorXd(6) << 1, 0, 0, 0, 1, 0).finished()).norm() < 1e-15);
  CHECK((smf::lumped_mass(V, F) - Eigen::Vector3d::Constant(1.0 / 3)).norm() < 1e-15);
  Eigen::MatrixXd D = V;
  D.row(2) = D.row(1);
  CHECK_THROWS_WITH_AS(smf::face_normals(D, F), doctest::Contains("face 0"), std::invalid_argument);
}

TEST_CASE("face frames on a sphere: outward normals, orthonormal bases, mass = area") {
  smf::Mesh m = smf::icosphere(3);
  Eigen::MatrixXd N = smf::face_normals(m.V, m.F), C = smf::face_centroids(m.V, m.F), B = smf::face_bases(m.V, m.F);
  Eigen::VectorXd A = smf::face_areas(m.V, m.F);
  const double pi = 3.14159265358979323846;
  CHECK(A.sum() == doctest::Approx(4 * pi).epsilon(0.02));
  CHECK(smf::lumped_mass(m.V, m.F).sum() == doctest::Approx(A.sum()).epsilon(1e-12));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    Eigen::Vector3d n = N.row(f), b1 = B.block<1, 3>(f, 0).transpose(), b2 = B.block<1, 3>(f, 3).transpose();
    CHECK(n.dot(C.row(f).transpose()) > 0.9);
    CHECK(std::abs(b1.norm() - 1) < 1e-12);
    CHECK(std::abs(b2.norm() - 1) < 1e-12);
    CHECK(std::abs(b1.dot(b2)) < 1e-12);
    CHECK((b1.cross(b2) - n).norm() < 1e-12);
  }
}

}  // namespace geom_face_normals_test
