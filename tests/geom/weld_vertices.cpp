#include "smf/geom/weld_vertices.hpp"

#include <doctest/doctest.h>

#include "smf/geom/connected_components.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_weld_vertices_test {

using namespace smf;

TEST_CASE("weld_vertices: two triangles whose shared edge is repeated become one piece") {
  // triangle 0 on vertices 0 1 2; triangle 1 on 3 4 5, where 3 and 4 repeat 1 and 2 (4 within
  // 1e-7 of 2) and 5 lies apart
  Eigen::MatrixXd V(6, 3);
  V << 0, 0, 0,  1, 0, 0,  0, 1, 0,  1, 0, 0,  1e-7, 1, 0,  1, 1, 0;
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2,  3, 4, 5;
  REQUIRE(connected_components(F, V.rows()).count == 2);
  const Eigen::MatrixXi W = weld_vertices(V, F, 1e-6);
  CHECK(W.row(0) == F.row(0));                         // the lowest index of a group is kept
  CHECK(W.row(1) == Eigen::RowVector3i(1, 2, 5));      // the face keeps its place
  CHECK(connected_components(W, V.rows()).count == 1);
  // an exact weld (tolerance 0) leaves the vertex 1e-7 off apart
  CHECK(weld_vertices(V, F, 0).row(1) == Eigen::RowVector3i(1, 4, 5));
  // a chain: 0 within reach of 1, 1 of 2, but 0 and 2 not within reach of each other
  Eigen::MatrixXd P(3, 3);
  P << 0, 0, 0,  0.8, 0, 0,  1.6, 0, 0;
  Eigen::MatrixXi G(1, 3);
  G << 2, 1, 0;
  CHECK(weld_vertices(P, G, 1.0).row(0) == Eigen::RowVector3i(0, 0, 0));
}

TEST_CASE("weld_vertices: bad input is an error") {
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(3, 3);
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 3;
  CHECK_THROWS_WITH_AS(weld_vertices(V, F, 0.0), doctest::Contains("outside [0, 3)"), std::invalid_argument);
  F << 0, 1, 2;
  CHECK_THROWS_WITH_AS(weld_vertices(V, F, -1.0), doctest::Contains("tolerance"), std::invalid_argument);
  V(0, 0) = std::nan("");
  CHECK_THROWS_WITH_AS(weld_vertices(V, F, 0.0), doctest::Contains("not finite"), std::invalid_argument);
}

}  // namespace geom_weld_vertices_test
