#include "smf/geom/mesh_of_faces.hpp"

#include <doctest/doctest.h>

#include "smf/geom/largest_component.hpp"
#include "smf/geom/primitives.hpp"

using namespace smf;

namespace geom_mesh_of_faces_test {

// Two triangles sharing vertices 1 and 2 (4 vertices) and a separate one (vertices 5, 6, 7);
// vertex 4 is in no face.
Mesh two_parts() {
  Mesh m;
  m.V.resize(8, 3);
  for (int v = 0; v < 8; ++v) m.V.row(v) << v, 10 * v, 100 * v;
  m.F.resize(3, 3);
  m.F << 7, 6, 5,  //
      0, 1, 2,     //
      2, 1, 3;
  return m;
}

}  // namespace geom_mesh_of_faces_test

using namespace geom_mesh_of_faces_test;

TEST_CASE("mesh_of_faces: the kept faces with only their vertices, in input or first-use order") {
  const Mesh m = two_parts();
  std::vector<int> map;
  const Mesh in_order = mesh_of_faces(m, {2, 0}, VertexOrder::input, &map);
  CHECK(map == std::vector<int>{-1, 0, 1, 2, -1, 3, 4, 5});
  REQUIRE(in_order.V.rows() == 6);
  for (int v = 0; v < 8; ++v)
    if (map[size_t(v)] >= 0) CHECK(in_order.V.row(map[size_t(v)]) == m.V.row(v));
  REQUIRE(in_order.F.rows() == 2);
  CHECK(in_order.F.row(0) == Eigen::RowVector3i(1, 0, 2));  // face 2 first: (2, 1, 3)
  CHECK(in_order.F.row(1) == Eigen::RowVector3i(5, 4, 3));  // face 0: (7, 6, 5)

  const Mesh first_use = mesh_of_faces(m, {2, 0}, VertexOrder::first_use, &map);
  CHECK(map == std::vector<int>{-1, 1, 0, 2, -1, 5, 4, 3});
  CHECK(first_use.F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(first_use.F.row(1) == Eigen::RowVector3i(3, 4, 5));
  CHECK(first_use.V.row(3) == m.V.row(7));

  CHECK(mesh_of_faces(m, {}, VertexOrder::input).V.rows() == 0);
  CHECK_THROWS_AS(mesh_of_faces(m, {3}, VertexOrder::input), std::out_of_range);
}

TEST_CASE("largest_component: the component with the most faces, its vertices in first-use order") {
  const Mesh m = two_parts();
  const Mesh big = largest_component(m);
  REQUIRE(big.F.rows() == 2);
  REQUIRE(big.V.rows() == 4);
  CHECK(big.V.row(0) == m.V.row(0));
  CHECK(big.V.row(3) == m.V.row(3));
  CHECK(big.F.row(1) == Eigen::RowVector3i(2, 1, 3));
  // a sphere beside a smaller one: the larger survives whole
  Mesh two = icosphere(2);
  const Mesh small = icosphere(1);
  const Eigen::Index nv = two.V.rows(), nf = two.F.rows();
  two.V.conservativeResize(nv + small.V.rows(), 3);
  two.V.bottomRows(small.V.rows()) = small.V.rowwise() + Eigen::RowVector3d(5, 0, 0);
  two.F.conservativeResize(nf + small.F.rows(), 3);
  two.F.bottomRows(small.F.rows()) = small.F.array() + int(nv);
  Mesh swapped;  // the small one first: order does not matter
  swapped.V = two.V;
  swapped.F.resize(two.F.rows(), 3);
  swapped.F << two.F.bottomRows(small.F.rows()), two.F.topRows(nf);
  for (const Mesh& input : {two, swapped}) {
    const Mesh kept = largest_component(input);
    CHECK(kept.F.rows() == nf);
    CHECK(kept.V.rows() == nv);
    CHECK(kept.V.col(0).maxCoeff() < 2);
  }
}
