#include "smf/data/keypoints.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>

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
  const std::string p = (std::filesystem::temp_directory_path() / "smf_test_keypoints.npy").string();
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
  std::remove(p.c_str());
}
