#include <doctest/doctest.h>

#include "smf/geom/primitives.hpp"
#include "smf/geom/vertex_normals.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_vertex_normals_test {

using namespace smf;

TEST_CASE("vertex_normals: unit, outward on a sphere; area-weighted; an isolated vertex gets +Y") {
  const Mesh s = icosphere(2);
  const Eigen::MatrixXd N = vertex_normals(s.V, s.F);
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    CHECK(N.row(v).norm() == doctest::Approx(1.0));
    CHECK(N.row(v).dot(s.V.row(v).normalized()) > 0.99);  // a sphere's normal is its radius
  }
  // Two faces at a right angle sharing vertices 0 and 1: the shared normals lean to the larger face.
  Eigen::MatrixXd V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 1, 7, 7, 7;  // vertex 4 belongs to no face
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 1, 0, 3;  // normals +Z (area 1) and +Y (area 0.5)
  const Eigen::MatrixXd M = vertex_normals(V, F);
  CHECK((M.row(0) - Eigen::RowVector3d(0, 1, 2).normalized()).norm() < 1e-12);
  CHECK((M.row(2) - Eigen::RowVector3d(0, 0, 1)).norm() < 1e-12);
  CHECK((M.row(4) - Eigen::RowVector3d(0, 1, 0)).norm() < 1e-12);
}

}  // namespace geom_vertex_normals_test
