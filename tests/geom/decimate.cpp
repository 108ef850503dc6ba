#include "smf/geom/decimate.hpp"

#include <doctest/doctest.h>

#include "smf/geom/primitives.hpp"
#include "support/meshes.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_decimate_test {

using namespace smf;

namespace {
// The farthest of a's vertices from b's surface.
double farthest_from_surface(const Mesh& a, const Mesh& b) {
  double worst = 0;
  for (int v = 0; v < a.num_vertices(); ++v) {
    double best = std::numeric_limits<double>::infinity();
    for (int f = 0; f < b.num_faces(); ++f)
      best = std::min(best, point_triangle_squared_distance(a.V.row(v).transpose(), b.V.row(b.F(f, 0)).transpose(),
                                                            b.V.row(b.F(f, 1)).transpose(), b.V.row(b.F(f, 2)).transpose()));
    worst = std::max(worst, best);
  }
  return std::sqrt(worst);
}
}  // namespace

TEST_CASE("point_triangle_squared_distance: the least distance to points sampled on the triangle") {
  const Eigen::Vector3d a(0, 0, 0), b(2, 0, 0.5), c(0.3, 1.5, -0.2);
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d p(rng.uniform(-2, 3), rng.uniform(-2, 3), rng.uniform(-2, 2));
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; i + j <= 200; ++j) sampled = std::min(sampled, (p - (a + (b - a) * i / 200.0 + (c - a) * j / 200.0)).squaredNorm());
    const double d = point_triangle_squared_distance(p, a, b, c);
    INFO("trial " << trial);
    CHECK(d <= sampled + 1e-12);
    CHECK(std::sqrt(sampled) - std::sqrt(d) < 0.02);  // the grid's spacing
  }
  // degenerate triangles: a segment and a point
  CHECK(point_triangle_squared_distance({1, 1, 0}, a, Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(1, 0, 0)) == doctest::Approx(1.0));
  CHECK(point_triangle_squared_distance({0, 3, 4}, a, a, a) == doctest::Approx(25.0));
}

TEST_CASE("decimate: a closed manifold stays one, at the target, near the input surface") {
  Mesh thin = icosphere(4);  // 5120 faces, stretched to a 8 x 0.4 x 0.4 spindle
  thin.V.col(0) *= 4.0;
  thin.V.col(1) *= 0.2;
  thin.V.col(2) *= 0.2;
  for (int target : {1000, 300}) {
    const Mesh m = decimate(thin, target, 5);
    INFO("target " << target);
    const auto r = smf::test::check_mesh(m);
    CHECK(r.edges_ok);
    CHECK(r.vertices_ok);
    CHECK(r.components == 1);
    CHECK(r.degenerate == 0);
    CHECK(r.euler == 2);
    CHECK(m.num_faces() <= target);
    CHECK(m.num_faces() >= target - 2);
    // the tips kept (each collapse gives up at most 0.5% of the largest side while it can)
    CHECK(m.V.col(0).maxCoeff() > 4.0 - 0.04);
    CHECK(m.V.col(0).minCoeff() < -4.0 + 0.04);
    CHECK(farthest_from_surface(thin, m) < 0.02 * 8.0);
  }
}

TEST_CASE("decimate rejects an out-of-range face index") {
  Mesh m = icosphere(1);
  m.F(3, 1) = m.num_vertices();
  CHECK_THROWS_WITH_AS(decimate(m, 20, 1), doctest::Contains("face 3 has an out-of-range index"), std::invalid_argument);
}

}  // namespace geom_decimate_test
