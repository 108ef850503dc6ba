#include "smf/geom/validate_mesh.hpp"

#include <doctest/doctest.h>

#include "smf/geom/orient_outward.hpp"
#include "smf/geom/primitives.hpp"
#include "support/meshes.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_validate_mesh_test {

namespace {
smf::ValidateOptions quiet() {
  smf::ValidateOptions o;
  o.quiet = true;
  return o;
}
}  // namespace

TEST_CASE("validate_mesh: clear errors naming the element") {
  smf::Mesh m = smf::icosphere(1);
  smf::Mesh bad = m;
  bad.F(5, 1) = int(m.V.rows());
  CHECK_THROWS_WITH_AS(smf::validate_mesh(bad, "x.obj", nullptr, quiet()), doctest::Contains("x.obj: face 5: vertex index 42 out of range"),
                       std::invalid_argument);
  bad = m;
  bad.F(7, 2) = bad.F(7, 0);
  smf::MeshReport r;
  CHECK(smf::validate_mesh(bad, "x.obj", &r, quiet()).F.rows() == m.F.rows() - 1);
  REQUIRE(r.warnings.size() >= 1);
  CHECK(r.warnings[0].find("x.obj: face 7 repeats a vertex index") != std::string::npos);
  CHECK(r.dropped_faces == std::vector<int>{7});
  smf::Mesh all_bad = m;
  all_bad.F.col(1) = all_bad.F.col(0);
  CHECK_THROWS_WITH_AS(smf::validate_mesh(all_bad, "x.obj", nullptr, quiet()), doctest::Contains("every face is degenerate"), std::invalid_argument);
  bad = m;
  bad.V(3, 1) = std::nan("");
  CHECK_THROWS_WITH_AS(smf::validate_mesh(bad, "x.obj", nullptr, quiet()), doctest::Contains("vertex 3 has a NaN or Inf"), std::invalid_argument);
  bad = m;
  bad.V(4, 0) = INFINITY;
  CHECK_THROWS_AS(smf::validate_mesh(bad, "x.obj", nullptr, quiet()), std::invalid_argument);
  CHECK_THROWS_WITH_AS(smf::validate_mesh(smf::Mesh{}, "e.obj", nullptr, quiet()), doctest::Contains("empty mesh"), std::invalid_argument);
  std::vector<int> lines(size_t(m.F.rows()), 0);
  for (size_t i = 0; i < lines.size(); ++i) lines[i] = int(i) + 100;
  smf::ValidateOptions o = quiet();
  o.lines = &lines;
  bad = m;
  bad.F(2, 0) = -1;
  CHECK_THROWS_WITH_AS(smf::validate_mesh(bad, "x.obj", nullptr, o), doctest::Contains("face 2 (line 102)"), std::invalid_argument);
}

TEST_CASE("validate_mesh: its warnings go through smf::warn, unless quiet") {
  smf::Mesh bad = smf::icosphere(1);
  bad.F(7, 2) = bad.F(7, 0);
  std::vector<std::string> seen;
  smf::WarningCapture capture([&](const std::string& w) { seen.push_back(w); });
  smf::validate_mesh(bad, "x.obj", nullptr, quiet());
  CHECK(seen.empty());
  smf::validate_mesh(bad, "x.obj");
  REQUIRE(seen.size() >= 1);
  CHECK(seen[0].find("x.obj: face 7 repeats a vertex index") != std::string::npos);
}

TEST_CASE("validate_mesh: zero-area faces and unreferenced vertices dropped") {
  smf::Mesh m = smf::icosphere(1);
  const int nf = int(m.F.rows()), nv = int(m.V.rows());
  m.V.conservativeResize(nv + 2, 3);
  m.V.row(nv) << 5, 5, 5;        // unreferenced
  m.V.row(nv + 1) = m.V.row(0);  // a duplicate of vertex 0: the face below has zero area
  m.F.conservativeResize(nf + 1, 3);
  m.F.row(nf) << 0, nv + 1, 1;
  smf::MeshReport r;
  smf::Mesh c = smf::validate_mesh(m, "m", &r, quiet());
  CHECK(r.dropped_faces == std::vector<int>{nf});
  CHECK(r.dropped_vertices == 2);
  CHECK(c.F.rows() == nf);
  CHECK(c.V.rows() == nv);
  CHECK(r.vertex_map[size_t(nv)] == -1);
  CHECK(r.vertex_map[size_t(nv + 1)] == -1);
  CHECK(r.vertex_map[3] == 3);
  CHECK(r.warnings.size() == 2);
  CHECK(r.num_components == 1);
}

TEST_CASE("validate_mesh: a closed component wound inward is flipped, others kept") {
  smf::Mesh a = smf::icosphere(1), b = smf::icosphere(1);
  b.V.col(0).array() += 3;
  b.F.col(1).swap(b.F.col(2));  // wound inward
  const smf::Mesh m = smf::test::join_meshes(a, b);
  smf::MeshReport r;
  smf::Mesh c = smf::validate_mesh(m, "m", &r, quiet());
  CHECK(r.num_components == 2);
  CHECK(r.flipped_components == std::vector<int>{1});
  CHECK(r.inconsistent_edges == 0);
  CHECK(c.F.topRows(a.F.rows()) == m.F.topRows(a.F.rows()));
  CHECK(c.F(a.F.rows(), 1) == m.F(a.F.rows(), 2));
}

TEST_CASE("validate_mesh: inconsistent winding is reported, not flipped") {
  smf::Mesh m = smf::icosphere(1);
  std::swap(m.F(0, 1), m.F(0, 2));
  smf::MeshReport r;
  smf::Mesh c = smf::validate_mesh(m, "m", &r, quiet());
  CHECK(r.inconsistent_edges == 3);
  CHECK(r.flipped_components.empty());
  CHECK(c.F == m.F);
}

TEST_CASE("orient_outward: a nearly closed component wound inward is flipped, an open sheet is left alone") {
  smf::Mesh m = smf::icosphere(2);
  m.F.col(1).swap(m.F.col(2));
  m.F.conservativeResize(m.F.rows() - 1, 3);  // one hole: 3 boundary edges of 480
  smf::Components c = smf::connected_components(m.F, m.V.rows());
  auto o = smf::orientation(m.V, m.F, c);
  CHECK(!o[0].closed);
  CHECK(o[0].boundary_edges == 3);
  CHECK(o[0].signed_volume < 0);
  smf::Mesh flipped = m;
  CHECK(smf::orient_outward(flipped.V, flipped.F, c) == std::vector<int>{0});
  CHECK(smf::orientation(flipped.V, flipped.F, c)[0].signed_volume > 0);
  // A hemisphere has no inside: left as it is, whichever way it is wound.
  smf::Mesh s = smf::icosphere(2);
  std::vector<int> keep;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f)
    if (s.V(s.F(f, 0), 2) + s.V(s.F(f, 1), 2) + s.V(s.F(f, 2), 2) > 0) keep.push_back(int(f));
  Eigen::MatrixXi H(Eigen::Index(keep.size()), 3);
  for (size_t i = 0; i < keep.size(); ++i) H.row(Eigen::Index(i)) = s.F.row(keep[i]);
  H.col(1).swap(H.col(2));
  smf::Components ch = smf::connected_components(H, s.V.rows());
  CHECK(smf::orient_outward(s.V, H, ch).empty());
}

TEST_CASE("orient_outward: a body with open seams (many boundary edges, small holes) wound inward is flipped") {
  // An icosphere with a hole at each of the six axis poles (as a body open at the neck, wrists and
  // ankles): more than 5% of its edges are on a boundary, but the holes are small.
  smf::Mesh m = smf::icosphere(3);
  std::vector<int> keep;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3.0;
    if (c.cwiseAbs().maxCoeff() < 0.9 * c.norm()) keep.push_back(int(f));
  }
  Eigen::MatrixXi F(Eigen::Index(keep.size()), 3);
  for (size_t i = 0; i < keep.size(); ++i) F.row(Eigen::Index(i)) = m.F.row(keep[i]);
  F.col(1).swap(F.col(2));
  smf::Components c = smf::connected_components(F, m.V.rows());
  REQUIRE(c.count == 1);
  const auto o = smf::orientation(m.V, F, c)[0];
  CHECK(o.boundary_edges * 20 > o.edges);  // not "nearly closed" by the edge count
  CHECK(o.vector_area.norm() < 0.01 * o.area);
  CHECK(smf::orient_outward(m.V, F, c) == std::vector<int>{0});
  CHECK(smf::orientation(m.V, F, c)[0].signed_volume > 0);
}

}  // namespace geom_validate_mesh_test
