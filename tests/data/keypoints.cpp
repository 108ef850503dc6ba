#include "smf/data/keypoints/keypoints.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_keypoints_test {

TEST_CASE("the 22 keypoints are in SMPL order with a consistent tree") {
  CHECK(smf::kNumKeypoints == 22);
  CHECK(smf::keypoint_names()[0] == "pelvis");
  CHECK(smf::keypoint_names()[15] == "head");
  CHECK(smf::keypoint_names()[21] == "right_wrist");
  CHECK(smf::keypoint_index("left_ankle") == 7);
  CHECK(smf::find_keypoint("tail") == -1);
  CHECK_THROWS_WITH_AS(smf::keypoint_index("tail"), doctest::Contains("unknown keypoint 'tail'"), std::invalid_argument);
  for (int k = 1; k < smf::kNumKeypoints; ++k) CHECK(smf::keypoint_parents()[size_t(k)] < k);
  CHECK(smf::keypoint_parents()[20] == 18);  // left_wrist -> left_elbow
}

TEST_CASE("keypoint sequences round-trip through keypoints.npy as T x K x D") {
  Eigen::MatrixXd S = Eigen::MatrixXd::Random(4, 44);
  const smf::test::TempDir scratch("keypoints", true);
  const std::string p = (scratch.path / "keypoints.npy").string();
  smf::write_keypoints_npy(p, S, 2);
  const smf::NpyArray a = smf::read_npy(p);
  CHECK(a.shape == std::vector<int64_t>{4, 22, 2});
  int D = 0;
  const Eigen::MatrixXd R = smf::read_keypoints_npy(p, &D);
  CHECK(D == 2);
  CHECK((R - S).cwiseAbs().maxCoeff() < 1e-6);
  const Eigen::MatrixXd K = smf::keypoint_frame(S, 3, 2);
  CHECK(K.rows() == 22);
  CHECK(K(5, 1) == S(3, 11));
  CHECK_THROWS_AS(smf::keypoint_frame(S, 4, 2), std::invalid_argument);
  CHECK_THROWS_AS(smf::write_keypoints_npy(p, S, 3), std::invalid_argument);
}

TEST_CASE("missing keypoints are interpolated along their chain, with a warning each") {
  // A straight vertical figure: keypoint k at height k (one frame), x = 0; frame 2 doubled.
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(2, 66);
  for (int k = 0; k < 22; ++k) {
    S(0, 3 * k + 1) = k;
    S(1, 3 * k + 1) = 2 * k;
  }
  const Eigen::MatrixXd truth = S;
  std::array<bool, 22> present;
  present.fill(true);
  present[6] = present[9] = false;  // spine2, spine3 between spine1 (3) and neck (12)
  present[13] = false;              // left_collar between spine3 (missing) and left_shoulder (16)
  S.col(3 * 6 + 1).setConstant(-99);
  std::vector<std::string> warnings;
  {
    smf::WarningCapture capture([&](const std::string& w) { warnings.push_back(w); });
    smf::fill_missing_keypoints(S, present, "test source");
  }
  CHECK(warnings.size() == 3);
  CHECK(warnings[0] == "test source: keypoint 'spine2' missing, interpolated between 'spine1' and 'neck'");
  CHECK(S(0, 3 * 6 + 1) == doctest::Approx(3 + (12 - 3) / 3.0));
  CHECK(S(1, 3 * 9 + 1) == doctest::Approx(2 * (3 + 2 * (12 - 3) / 3.0)));
  CHECK(S(0, 3 * 13 + 1) == doctest::Approx(3 + (16 - 3) * 3.0 / 4.0));  // spine1 -> left_shoulder, 3 of 4 steps
  CHECK(S.col(3 * 15 + 1) == truth.col(3 * 15 + 1));

  present.fill(true);
  present[0] = false;
  S = truth;
  {
    smf::WarningCapture capture([&](const std::string&) {});
    smf::fill_missing_keypoints(S, present, "src");
  }
  CHECK(S(1, 1) == doctest::Approx(2 * 1.5));  // mean of hips at heights 1 and 2
  present[20] = false;                          // a wrist: a chain end
  smf::WarningCapture quiet([&](const std::string&) {});
  CHECK_THROWS_WITH_AS(smf::fill_missing_keypoints(S, present, "src"), doctest::Contains("'left_wrist' is missing"),
                       std::runtime_error);
}

}  // namespace data_keypoints_test
