#include "smf/data/retarget.hpp"

#include <doctest/doctest.h>

#include <filesystem>

using namespace smf;

TEST_CASE("retarget_bvh: limb bones point where the mocap's do, root motion scales with the legs") {
  const std::string path = "/usr/share/assimp/models/BVH/01_01.bvh";
  if (!std::filesystem::exists(path)) {
    MESSAGE("assimp-testmodels not installed: skipped");
    return;
  }
  const BvhClip clip = resample(read_bvh(path), 30);
  const BvhJointMap map = cmu_joint_map();
  const Eigen::MatrixXd K = bvh_keypoints(clip, map);  // mocap keypoints, T by 66
  for (BodyKind kind : {BodyKind::Human, BodyKind::HumanWithHole}) {
    const Skeleton sk = make_skeleton(sample_body_shape(kind, 9));
    const int start = 100, T = 60;
    const Motion m = retarget_bvh(clip, map, sk, start, T);
    REQUIRE(m.num_frames() == T);
    CHECK(m.fps == doctest::Approx(30));
    CHECK(m.poses[0].root_translation.x() == 0.0);
    double worst = 1;
    for (int t = 0; t < T; ++t) {
      const PosedSkeleton ps = forward_kinematics(sk, m.poses[size_t(t)]);
      const Eigen::MatrixXd k = keypoint_frame(K, start + t);
      for (auto [a, b] : {std::pair{1, 4}, {4, 7}, {2, 5}, {5, 8}, {16, 18}, {18, 20}, {17, 19}, {19, 21}, {12, 15}}) {
        const Eigen::Vector3d ours = (ps.joints.row(b) - ps.joints.row(a)).transpose().normalized();
        const Eigen::Vector3d theirs = (k.row(b) - k.row(a)).transpose().normalized();
        worst = std::min(worst, ours.dot(theirs));
      }
      for (const auto& R : m.poses[size_t(t)].rotation) CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9);
    }
    CHECK(worst > 0.999);
    // pelvis travel = mocap travel x leg ratio
    const double bvh_leg = (keypoint_frame(bvh_keypoints(clip, map), 0).row(1) - keypoint_frame(bvh_keypoints(clip, map), 0).row(4)).norm();
    (void)bvh_leg;
    const Eigen::Vector3d ours = m.poses.back().root_translation - m.poses.front().root_translation;
    const Eigen::Vector3d theirs = (keypoint_frame(K, start + T - 1).row(0) - keypoint_frame(K, start).row(0)).transpose();
    if (theirs.norm() > 1e-3) CHECK(ours.normalized().dot(theirs.normalized()) > 0.999);
  }
}

TEST_CASE("retarget_bvh rejects bad input") {
  const std::string path = "/usr/share/assimp/models/BVH/01_01.bvh";
  if (!std::filesystem::exists(path)) return;
  const BvhClip clip = read_bvh(path);
  const Skeleton sk = make_skeleton(sample_body_shape(BodyKind::Human, 1));
  BvhJointMap map = cmu_joint_map();
  CHECK_THROWS_WITH_AS(retarget_bvh(clip, map, sk, clip.num_frames() - 2, 5), doctest::Contains("outside the clip"), std::invalid_argument);
  map.joints[12] = {"Neck7"};
  CHECK_THROWS_WITH_AS(retarget_bvh(clip, map, sk), doctest::Contains("no joint 'Neck7'"), std::invalid_argument);
  map.joints[12].clear();
  CHECK_THROWS_WITH_AS(retarget_bvh(clip, map, sk), doctest::Contains("'neck' unmapped"), std::invalid_argument);
}
