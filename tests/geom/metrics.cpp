#include "smf/geom/metrics.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include "smf/geom/primitives.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_metrics_test {

namespace {
smf::Mesh square() {  // two triangles in the z = 0 plane
  smf::Mesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  return m;
}
}  // namespace

TEST_CASE("metrics: translations give closed-form L2-V and L2-dV, nothing else") {
  smf::Mesh m = smf::icosphere(1);
  std::vector<Eigen::MatrixXd> gt, pred;
  for (int t = 0; t < 4; ++t) {
    Eigen::MatrixXd X = m.V.rowwise() + Eigen::RowVector3d(0.1 * t, 0, 0);
    gt.push_back(X);
    pred.push_back(X.rowwise() + Eigen::RowVector3d(3.0, 4.0 + t, 0.0));  // offset 5 at t = 0, growing 1 per frame in y
  }
  smf::SequenceMetrics s = smf::sequence_metrics(m, pred, gt, 2.0);
  CHECK(s.v[0] == doctest::Approx(2 * 5.0));
  CHECK(s.v[1] == doctest::Approx(2 * std::sqrt(9.0 + 25.0)));
  REQUIRE(s.dv.size() == 3);
  CHECK(s.mean_dv == doctest::Approx(2 * 1.0));
  CHECK(s.mean_j < 1e-12);
  CHECK(s.mean_n < 1e-6);
  CHECK(s.mean_v == doctest::Approx(s.v.mean()));
}

TEST_CASE("metrics: a rotation by theta gives L2-N = theta and L2-J = 2 sin(theta / 2)") {
  smf::Mesh m = square();
  const double theta = 0.7;
  Eigen::Matrix3d R = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitX()).toRotationMatrix();
  std::vector<Eigen::MatrixXd> gt = {m.V}, pred = {m.V * R.transpose()};
  smf::SequenceMetrics s = smf::sequence_metrics(m, pred, gt);
  CHECK(s.mean_n == doctest::Approx(theta * 180.0 / 3.14159265358979323846));
  CHECK(s.mean_j == doctest::Approx(2 * std::sin(theta / 2)));
  CHECK(s.dv.size() == 0);
  CHECK(s.mean_dv == 0);
  // Uniform scale by s: J = s P, so |(s - 1) B|_F = |s - 1| sqrt(2); normals unchanged.
  smf::SequenceMetrics k = smf::sequence_metrics(m, {m.V * 1.5}, {m.V});
  CHECK(k.mean_j == doctest::Approx(0.5 * std::sqrt(2.0)));
  CHECK(k.mean_n < 1e-9);
  CHECK(k.mean_v == doctest::Approx((m.V * 0.5).rowwise().norm().mean()));
}

TEST_CASE("metrics: centimetre scale and size errors") {
  smf::Mesh m = smf::icosphere(1);  // height 2 along y
  CHECK(smf::centimetre_scale(m) == doctest::Approx(85.0));
  smf::Mesh flat = m;
  flat.V.col(1).setZero();
  CHECK_THROWS_WITH_AS(smf::centimetre_scale(flat), doctest::Contains("no height"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(smf::sequence_metrics(m, {m.V}, {m.V, m.V}), doctest::Contains("1 predicted and 2 ground-truth"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(smf::sequence_metrics(m, {m.V}, {m.V.topRows(5)}), doctest::Contains("frame 0 is 5 by 3"), std::invalid_argument);
}

}  // namespace geom_metrics_test
