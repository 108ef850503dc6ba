#include "smf/geom/primitives.hpp"

#include <doctest/doctest.h>

#include "smf/geom/connected_components.hpp"
#include "smf/geom/orient_outward.hpp"
#include "support/meshes.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_primitives_test {

namespace {
void check_closed_outward(const smf::Mesh& m, int euler) {
  CHECK(smf::test::euler_characteristic(m) == euler);
  smf::Components c = smf::connected_components(m.F, m.V.rows());
  REQUIRE(c.count == 1);
  auto o = smf::orientation(m.V, m.F, c);
  CHECK(o[0].closed);
  CHECK(o[0].inconsistent_edges == 0);
  CHECK(o[0].signed_volume > 0);
}
}  // namespace

TEST_CASE("icosphere: counts, unit radius, closed and outward") {
  smf::Mesh m = smf::icosphere(2);
  CHECK(m.V.rows() == 162);
  CHECK(m.F.rows() == 320);
  CHECK((m.V.rowwise().norm().array() - 1).abs().maxCoeff() < 1e-12);
  check_closed_outward(m, 2);
  CHECK_THROWS_AS(smf::icosphere(-1), std::invalid_argument);
}

TEST_CASE("torus: counts, genus 1, volume 2 pi^2 R r^2") {
  smf::Mesh m = smf::torus(2.0, 0.5, 64, 32);
  CHECK(m.V.rows() == 64 * 32);
  CHECK(m.F.rows() == 2 * 64 * 32);
  check_closed_outward(m, 0);
  auto o = smf::orientation(m.V, m.F, smf::connected_components(m.F, m.V.rows()));
  const double pi = 3.14159265358979323846;
  CHECK(o[0].signed_volume == doctest::Approx(2 * pi * pi * 2.0 * 0.25).epsilon(0.01));
  CHECK_THROWS_AS(smf::torus(0.5, 1.0, 8, 8), std::invalid_argument);
}

TEST_CASE("genus2: closed, genus 2, outward") {
  smf::Mesh m = smf::genus2(2);
  check_closed_outward(m, -2);
}

}  // namespace geom_primitives_test
