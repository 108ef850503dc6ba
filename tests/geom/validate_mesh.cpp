#include "smf/geom/validate_mesh.hpp"

#include <doctest/doctest.h>

#include "smf/geom/primitives.hpp"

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
  CHECK_THROWS_WITH_AS(smf::validate_mesh(bad, "x.obj", nullptr, quiet()), doctest::Contains("face 7: vertex index repeated"),
                       std::invalid_argument);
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
  smf::Mesh m;
  m.V.resize(a.V.rows() * 2, 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() * 2, 3);
  m.F << a.F, (b.F.array() + int(a.V.rows())).matrix();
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
