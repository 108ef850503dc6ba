#include <doctest/doctest.h>

#include "support/annotations.hpp"

#include "smf/geom/primitives.hpp"
#include "smf/model/placement.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace model_placement_test {

using namespace smf;

namespace {

// K keypoints all displaced by d from the origin in frame 1 (frame 0 at random positions).
std::vector<double> two_frames(const Eigen::RowVector3d& d, int D) {
  std::vector<double> g(size_t(2 * kNumKeypoints * D));
  for (int k = 0; k < kNumKeypoints; ++k)
    for (int c = 0; c < D; ++c) {
      g[size_t(k * D + c)] = 0.1 * k - 0.3 * c;
      g[size_t((kNumKeypoints + k) * D + c)] = g[size_t(k * D + c)] + d[c] + (k % 2 ? 0.05 : -0.05);  // mean is d
    }
  return g;
}

}  // namespace

TEST_CASE("placement: the anchor is the mean of the keypoints' face centroids") {
  Mesh m = torus(1.0, 0.3, 12, 8);
  m.V.rowwise() += Eigen::RowVector3d(0.5, 2.0, -1.0);
  KeypointAnnotation a = test::spread_annotation(int(m.F.rows()));
  KeypointPlacement p(m, a, 3);
  const Eigen::RowVector3d expected = keypoint_positions(m, a).colwise().mean();
  CHECK((p.anchor(m.V) - expected).norm() < 1e-12);
  CHECK((p.rest_anchor() - expected).norm() < 1e-12);
}

TEST_CASE("placement: absolute puts the anchor on the keypoints' mean, whatever frame 0 is (3D)") {
  Mesh m = icosphere(2);
  m.V.rowwise() += Eigen::RowVector3d(0.2, 0.9, 0.4);
  KeypointPlacement p(m, test::spread_annotation(int(m.F.rows())), 3);
  CHECK(p.mode() == Placement::absolute);
  const Eigen::MatrixXd centred = m.V.rowwise() - m.V.colwise().mean();
  const std::vector<double> g = two_frames(Eigen::RowVector3d(0.3, -0.1, 0.7), 3);
  for (int t = 0; t < 2; ++t) {
    const double* gt = g.data() + t * kNumKeypoints * 3;
    const Eigen::MatrixXd X = p.place(centred, gt, g.data());
    CHECK((p.anchor(X) - p.keypoint_mean(gt)).norm() < 1e-12);
    CHECK((X - centred).rowwise().norm().maxCoeff() - (X - centred).rowwise().norm().minCoeff() < 1e-12);  // a translation
  }
  // Keypoints measured on the mesh itself (the data sets' keypoints) place it exactly where it is.
  const Eigen::MatrixXd own = keypoint_positions(m, test::spread_annotation(int(m.F.rows())));
  std::vector<double> gm(size_t(own.size()));
  for (int k = 0; k < kNumKeypoints; ++k)
    for (int c = 0; c < 3; ++c) gm[size_t(k * 3 + c)] = own(k, c);
  CHECK((p.place(centred, gm.data(), g.data()) - m.V).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("placement: relative keeps frame 0 at rest, then follows the keypoints' mean displacement (3D)") {
  Mesh m = icosphere(2);
  m.V.rowwise() += Eigen::RowVector3d(0.2, 0.9, 0.4);
  KeypointPlacement p(m, test::spread_annotation(int(m.F.rows())), 3, Placement::relative);
  const Eigen::MatrixXd centred = m.V.rowwise() - m.V.colwise().mean();
  const Eigen::RowVector3d d(0.3, -0.1, 0.7);
  const std::vector<double> g = two_frames(d, 3);
  // Frame 0: no displacement -> the rest mesh itself.
  CHECK((p.place(centred, g.data(), g.data()) - m.V).cwiseAbs().maxCoeff() < 1e-12);
  // Frame 1: the anchor moves by exactly d; a rigid pose moves by d.
  const Eigen::MatrixXd X1 = p.place(centred, g.data() + kNumKeypoints * 3, g.data());
  CHECK((p.anchor(X1) - p.rest_anchor() - d).norm() < 1e-12);
  CHECK((X1.rowwise() - d - m.V).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("placement: 2D input sets x and y (absolute); the anchor keeps its rest depth") {
  Mesh m = icosphere(1);
  m.V.rowwise() += Eigen::RowVector3d(0.0, 1.0, 2.5);
  KeypointPlacement p(m, test::spread_annotation(int(m.F.rows())), 2);
  const std::vector<double> g = two_frames(Eigen::RowVector3d(0.4, 0.2, 0.0), 2);
  Eigen::MatrixXd pose = m.V.rowwise() - m.V.colwise().mean();
  pose.col(2) *= 0.5;
  const double* g1 = g.data() + kNumKeypoints * 2;
  const Eigen::RowVector3d a = p.anchor(p.place(pose, g1, g.data()));
  CHECK(a.x() == doctest::Approx(p.keypoint_mean(g1).x()).epsilon(1e-12));
  CHECK(a.y() == doctest::Approx(p.keypoint_mean(g1).y()).epsilon(1e-12));
  CHECK(a.z() == doctest::Approx(p.rest_anchor().z()).epsilon(1e-12));
}

TEST_CASE("placement: 2D input moves x and y (relative); the anchor keeps its rest depth") {
  Mesh m = icosphere(1);
  m.V.rowwise() += Eigen::RowVector3d(0.0, 1.0, 2.5);
  KeypointPlacement p(m, test::spread_annotation(int(m.F.rows())), 2, Placement::relative);
  const std::vector<double> g = two_frames(Eigen::RowVector3d(0.4, 0.2, 0.0), 2);
  Eigen::MatrixXd pose = m.V.rowwise() - m.V.colwise().mean();
  pose.col(2) *= 0.5;  // a non-rigid pose
  const Eigen::MatrixXd X1 = p.place(pose, g.data() + kNumKeypoints * 2, g.data());
  const Eigen::RowVector3d moved = p.anchor(X1) - p.rest_anchor();
  CHECK(moved.x() == doctest::Approx(0.4).epsilon(1e-12));
  CHECK(moved.y() == doctest::Approx(0.2).epsilon(1e-12));
  CHECK(std::abs(moved.z()) < 1e-12);
}

TEST_CASE("placement: bad input is refused") {
  Mesh m = icosphere(1);
  KeypointAnnotation a = test::spread_annotation(int(m.F.rows()));
  CHECK_THROWS_AS(KeypointPlacement(m, a, 4), std::invalid_argument);
  a.faces[3] = {int(m.F.rows())};  // out of range
  CHECK_THROWS_WITH(KeypointPlacement(m, a, 3), doctest::Contains("out of range"));
  KeypointPlacement p(m, test::spread_annotation(int(m.F.rows())), 3);
  CHECK_THROWS_AS(p.anchor(Eigen::MatrixXd::Zero(5, 3)), std::invalid_argument);
  CHECK(parse_placement("relative") == Placement::relative);
  CHECK_THROWS_WITH(parse_placement("centre"), doctest::Contains("'absolute' or 'relative', got 'centre'"));
}

}  // namespace model_placement_test
