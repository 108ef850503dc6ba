#include "smf/data/keypoints/keypoint_sensitivity.hpp"

#include <doctest/doctest.h>

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_keypoint_sensitivity_test {

namespace {
// Two strips of 2 n triangles along x (y in [0, 1]), one at z = 0 and, when `slab`, one at z = 1.
smf::Mesh strips(int n, bool slab) {
  smf::Mesh m;
  const int layers = slab ? 2 : 1;
  m.V.resize(2 * (n + 1) * layers, 3);
  m.F.resize(2 * n * layers, 3);
  for (int l = 0; l < layers; ++l) {
    const int v0 = 2 * (n + 1) * l, f0 = 2 * n * l;
    for (int i = 0; i <= n; ++i) m.V.row(v0 + 2 * i) << i, 0, l, m.V.row(v0 + 2 * i + 1) << i, 1, l;
    for (int i = 0; i < n; ++i) {
      m.F.row(f0 + 2 * i) << v0 + 2 * i, v0 + 2 * i + 2, v0 + 2 * i + 3;
      m.F.row(f0 + 2 * i + 1) << v0 + 2 * i, v0 + 2 * i + 3, v0 + 2 * i + 1;
    }
  }
  return m;
}
Eigen::MatrixXd joints_along_x(double z) {  // 22 by 3, each over its own quad's middle, x = 19.5 ... 40.5
  Eigen::MatrixXd J(smf::kNumKeypoints, 3);
  for (int k = 0; k < smf::kNumKeypoints; ++k) J.row(k) << 19.5 + k, 0.5, z;
  return J;
}
}  // namespace

TEST_CASE("keypoint_sensitivity: a ball on a surface follows its joint; one grazing a far surface jumps") {
  // A ball of radius 3 (pad only) on one strip: a move by one quad along x shifts the faces by one
  // quad, so the keypoint moves as far; moves across and up change the set symmetrically about x.
  const smf::Mesh one = strips(60, false);
  const auto follow = smf::keypoint_sensitivity(one.V, one.F, joints_along_x(0), 0.0, 3.0, 1.0);
  for (int k = 0; k < smf::kNumKeypoints; ++k) CHECK(follow[size_t(k)] == doctest::Approx(1.0));
  // A ball that takes every face: nothing changes.
  const auto all = smf::keypoint_sensitivity(one.V, one.F, joints_along_x(0), 0.0, 1000.0, 1.0);
  for (double r : all) CHECK(r == 0.0);
  // Near the back strip of a slab, reaching just across to the front one (0.7 away, radius 0.75):
  // a move of 0.05 towards the front takes in more of the front's faces, and the keypoint, their
  // mix with the back's, moves several times as far.
  const smf::Mesh slab = strips(60, true);
  const auto graze = smf::keypoint_sensitivity(slab.V, slab.F, joints_along_x(0.3), 0.0, 0.75, 0.05);
  for (int k = 0; k < smf::kNumKeypoints; ++k) CHECK(graze[size_t(k)] > 3);
  CHECK_THROWS_WITH_AS(smf::keypoint_sensitivity(one.V, one.F, joints_along_x(0), 0.0, 3.0, 0.0), doctest::Contains("step must be > 0"),
                       std::invalid_argument);
}

}  // namespace data_keypoint_sensitivity_test
