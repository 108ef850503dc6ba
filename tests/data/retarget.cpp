#include "smf/data/keypoints/retarget.hpp"

#include <doctest/doctest.h>

#include <filesystem>

#include "support/test_models.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_retarget_test {

using namespace smf;

TEST_CASE("retarget_bvh: limb bones point where the mocap's do, root motion scales with the legs") {
  const std::string path = assimp_model("BVH/01_01.bvh");
  const BvhClip clip = resample(read_bvh(path), 30);
  const BvhJointMap map = cmu_joint_map();
  const Eigen::MatrixXd K = bvh_keypoints(clip, map);  // mocap keypoints, T by 66
  std::vector<double> travel, legs;
  for (auto [kind, seed] : {std::pair{BodyKind::Human, 9}, {BodyKind::HumanWithHole, 4}}) {
    const Skeleton sk = make_skeleton(sample_body_shape(kind, uint64_t(seed)));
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
    const Eigen::Vector3d ours = m.poses.back().root_translation - m.poses.front().root_translation;
    const Eigen::Vector3d theirs = (keypoint_frame(K, start + T - 1).row(0) - keypoint_frame(K, start).row(0)).transpose();
    REQUIRE(theirs.norm() > 0.1);  // frames 100-160 of 01_01 travel
    CHECK(ours.normalized().dot(theirs.normalized()) > 0.999);
    travel.push_back(ours.norm()), legs.push_back(sk.leg_length());
  }
  // pelvis travel = mocap travel x leg ratio: two figures' travels are in the ratio of their legs
  REQUIRE(std::abs(legs[0] / legs[1] - 1) > 0.01);
  CHECK(travel[0] / travel[1] == doctest::Approx(legs[0] / legs[1]).epsilon(1e-9));
}

TEST_CASE("retarget_bvh rejects bad input") {
  const std::string path = assimp_model("BVH/01_01.bvh");
  const BvhClip clip = read_bvh(path);
  const Skeleton sk = make_skeleton(sample_body_shape(BodyKind::Human, 1));
  BvhJointMap map = cmu_joint_map();
  CHECK_THROWS_WITH_AS(retarget_bvh(clip, map, sk, clip.num_frames() - 2, 5), doctest::Contains("outside the clip"), std::invalid_argument);
  map.joints[12] = {"Neck7"};
  CHECK_THROWS_WITH_AS(retarget_bvh(clip, map, sk), doctest::Contains("no joint 'Neck7'"), std::invalid_argument);
  map.joints[12].clear();
  CHECK_THROWS_WITH_AS(retarget_bvh(clip, map, sk), doctest::Contains("'neck' unmapped"), std::invalid_argument);
}

}  // namespace data_retarget_test
