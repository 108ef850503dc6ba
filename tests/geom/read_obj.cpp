#include "smf/geom/read_obj.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "smf/geom/primitives.hpp"
#include "smf/geom/write_obj.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_read_obj_test {

namespace {
std::string temp_path(const std::string& name) {
  static const smf::test::TempDir dir("read_obj", true);  // removed when the tests end
  return (dir.path / name).string();
}
std::string write_text(const std::string& name, const std::string& text) {
  std::string p = temp_path(name);
  std::ofstream(p) << text;
  return p;
}
smf::ValidateOptions quiet() {
  smf::ValidateOptions o;
  o.quiet = true;
  return o;
}
}  // namespace

TEST_CASE("write_obj then read_obj round-trips (float precision)") {
  smf::Mesh m = smf::torus(2.0, 0.5, 16, 8);
  std::string p = temp_path("torus.obj");
  smf::write_obj(p, m);
  CHECK_FALSE(smf::test::has_temporary(p));
  smf::Mesh r = smf::read_obj(p, nullptr, quiet());
  CHECK(r.F == m.F);
  CHECK((r.V - m.V).cwiseAbs().maxCoeff() < 1e-6);
  std::filesystem::remove(p);
}

TEST_CASE("read_obj: polygons are triangulated, unused vertices dropped") {
  std::string p = write_text("quad.obj", "# a quad and a stray vertex\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 9 9 9\nf 1 2 3 4\n");
  smf::MeshReport rep;
  smf::Mesh m = smf::read_obj(p, &rep, quiet());
  CHECK(m.F.rows() == 2);
  CHECK(m.V.rows() == 4);
  CHECK(rep.dropped_vertices == 1);
  std::filesystem::remove(p);
}

TEST_CASE("read_obj: errors name the file and the line") {
  std::string p = write_text("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n\nf 1 2 7\n");
  CHECK_THROWS_WITH_AS(smf::read_obj(p, nullptr, quiet()), doctest::Contains("bad_index.obj: face 1 (line 6): vertex index 6 out of range"),
                       std::invalid_argument);
  std::filesystem::remove(p);
  p = write_text("bad_repeat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 4\n");
  smf::MeshReport rep;
  CHECK(smf::read_obj(p, &rep, quiet()).F.rows() == 1);
  REQUIRE(!rep.warnings.empty());
  CHECK(rep.warnings[0].find("face 1 (line 6) repeats a vertex index") != std::string::npos);
  std::filesystem::remove(p);
  p = write_text("bad_nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  CHECK_THROWS_WITH_AS(smf::read_obj(p, nullptr, quiet()), doctest::Contains("bad_nan.obj: line 2: vertex coordinate 'nan'"), std::invalid_argument);
  std::filesystem::remove(p);
  p = write_text("bad_short.obj", "v 0 0\n");
  CHECK_THROWS_WITH_AS(smf::read_obj(p, nullptr, quiet()), doctest::Contains("line 1: vertex with fewer than 3"), std::invalid_argument);
  std::filesystem::remove(p);
  // values tinyobjloader would convert with undefined behaviour: an infinite vertex weight, an
  // index beyond int
  p = write_text("bad_vw.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvw 1 inf\nf 1 2 3\n");
  CHECK_THROWS_WITH_AS(smf::read_obj(p, nullptr, quiet()), doctest::Contains("bad_vw.obj: line 4: 'vw' value 'inf' is not a finite number"),
                       std::invalid_argument);
  std::filesystem::remove(p);
  p = write_text("bad_vt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 1e999 0\nf 1 2 3\n");
  CHECK_THROWS_WITH_AS(smf::read_obj(p, nullptr, quiet()), doctest::Contains("line 4: 'vt' value '1e999'"), std::invalid_argument);
  std::filesystem::remove(p);
  p = write_text("bad_huge_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2/1/99999999999 3\n");
  CHECK_THROWS_WITH_AS(smf::read_obj(p, nullptr, quiet()), doctest::Contains("line 4: index '2/1/99999999999' is not an integer in range"),
                       std::invalid_argument);
  std::filesystem::remove(p);
  p = write_text("comment.obj", "v 0 0 0 # origin\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n");
  CHECK(smf::read_obj(p, nullptr, quiet()).F.rows() == 1);
  std::filesystem::remove(p);
  p = write_text("empty.obj", "# nothing\n");
  CHECK_THROWS_WITH_AS(smf::read_obj(p, nullptr, quiet()), doctest::Contains("empty mesh"), std::invalid_argument);
  std::filesystem::remove(p);
  CHECK_THROWS_WITH_AS(smf::read_obj(temp_path("missing.obj")), doctest::Contains("cannot open"), std::runtime_error);
}

}  // namespace geom_read_obj_test
