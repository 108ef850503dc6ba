#include "smf/data/keypoints/contour_centroid.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "smf/geom/primitives.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_contour_centroid_test {

using namespace smf;

TEST_CASE("contour_loops: a torus sliced across its tube is two rings; a mask that cuts them open does not split them") {
  const double R = 1.0, r = 0.3;
  const Mesh t = torus(R, r, 48, 24);  // around z
  const Eigen::VectorXd z = t.V.col(2);
  const std::vector<Contour> loops = contour_loops(t.V, t.F, z, 0.013);
  REQUIRE(loops.size() == 2);
  const Contour& outer = loops[0].length > loops[1].length ? loops[0] : loops[1];
  const Contour& inner = loops[0].length > loops[1].length ? loops[1] : loops[0];
  // rings of radius about R + r and R - r, centred on the axis
  CHECK(outer.length == doctest::Approx(2 * M_PI * (R + r)).epsilon(0.02));
  CHECK(inner.length == doctest::Approx(2 * M_PI * (R - r)).epsilon(0.02));
  CHECK(outer.hi.x() == doctest::Approx(R + r).epsilon(0.01));
  CHECK(inner.hi.x() == doctest::Approx(R - r).epsilon(0.01));
  for (const Contour* c : {&outer, &inner}) {
    CHECK(c->centroid.head<2>().norm() < 1e-3);
    CHECK(c->centroid.z() == doctest::Approx(0.013));
  }
  // the whole iso-line: both rings together
  const Contour all = contour_centroid(t.V, t.F, z, 0.013);
  CHECK(all.length == doctest::Approx(outer.length + inner.length));
  CHECK(all.segments == outer.segments + inner.segments);
  CHECK(all.lo.x() == doctest::Approx(outer.lo.x()));

  // Faces with x > 0.5 masked out: each ring loses an arc but stays one piece (joined over every face).
  std::vector<char> left(size_t(t.num_faces()));
  for (int f = 0; f < t.num_faces(); ++f) left[size_t(f)] = t.V(t.F(f, 0), 0) < 0.5;
  const std::vector<Contour> cut = contour_loops(t.V, t.F, z, 0.013, left);
  REQUIRE(cut.size() == 2);
  double sum = 0;
  for (const Contour& c : cut) {
    sum += c.length;
    CHECK(c.hi.x() < 0.75);  // a face kept reaches a little past its first vertex
  }
  CHECK(sum == doctest::Approx(contour_centroid(t.V, t.F, z, 0.013, left).length));
  // A slice that misses the surface has no loops, and contour_centroid's length 0.
  CHECK(contour_loops(t.V, t.F, z, 1.0).empty());
  CHECK(contour_centroid(t.V, t.F, z, 1.0).length == 0);
  CHECK_THROWS_WITH_AS(contour_loops(t.V, t.F, Eigen::VectorXd::Zero(3), 0.0), "contour_centroid: field needs one value per vertex",
                       std::invalid_argument);
}

}  // namespace data_contour_centroid_test
