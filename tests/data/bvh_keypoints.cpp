#include "smf/data/keypoints/bvh_keypoints.hpp"

#include <doctest/doctest.h>

#include "support/test_models.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_bvh_keypoints_test {

TEST_CASE("a JSON joint map, with a missing keypoint interpolated and reported") {
  const smf::BvhClip c = smf::read_bvh(std::string(SMF_TEST_DATA_DIR) + "/files/three_joints.bvh");
  nlohmann::json j;
  for (const auto& n : smf::keypoint_names()) j[n] = "Root";
  j["spine2"] = nullptr;
  j["spine3"] = "Lower_end";
  j["head"] = {"Upper", "Lower"};
  const smf::BvhJointMap map = smf::bvh_joint_map_from_json(j);
  std::vector<std::string> warnings;
  smf::WarningCapture capture([&](const std::string& w) { warnings.push_back(w); });
  const Eigen::MatrixXd S = smf::bvh_keypoints(c, map, 2.0);
  CHECK(S.rows() == 6);
  CHECK(S.cols() == 66);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("'spine2' missing, interpolated between 'spine1' and 'spine3'") != std::string::npos);
  const Eigen::MatrixXd K = smf::keypoint_frame(S, 1);  // root (1,2,3), end (-1,3,6), Upper (-1,2,3), Lower (-1,3,3)
  CHECK((K.row(0) - Eigen::RowVector3d(2, 4, 6)).norm() < 1e-12);
  CHECK((K.row(6) - Eigen::RowVector3d(0, 5, 9)).norm() < 1e-12);
  CHECK((K.row(15) - Eigen::RowVector3d(-2, 5, 6)).norm() < 1e-12);

  j["head"] = "Neck";
  CHECK_THROWS_WITH_AS(smf::bvh_keypoints(c, smf::bvh_joint_map_from_json(j)),
                       doctest::Contains("'head' maps to joint 'Neck', which the skeleton lacks (joints: Root, Upper, Lower)"),
                       std::runtime_error);
  j["head"] = 3;
  CHECK_THROWS_WITH_AS(smf::bvh_joint_map_from_json(j, "map.json"), doctest::Contains("map.json: keypoint 'head' must map"),
                       std::runtime_error);
  j.erase("head");
  j["tail"] = "Root";
  CHECK_THROWS_WITH_AS(smf::bvh_joint_map_from_json(j), doctest::Contains("unknown keypoint name 'tail'"), std::runtime_error);
}

TEST_CASE("CMU 01_01 maps to 22 keypoints in metres, bones rigid over time") {
  const std::string path = assimp_model("BVH/01_01.bvh");
  smf::WarningCapture quiet([](const std::string&) {});
  const smf::BvhClip c = smf::read_bvh(path);
  const double scale = 1.7 / smf::bvh_rest_height(c);
  const Eigen::MatrixXd S = smf::bvh_keypoints(c, smf::cmu_joint_map(), scale);
  REQUIRE(S.rows() == 2752);
  REQUIRE(S.cols() == 66);
  const Eigen::MatrixXd K0 = smf::keypoint_frame(S, 0);
  auto bone = [&](int t, int a, int b) {
    const Eigen::MatrixXd K = smf::keypoint_frame(S, t);
    return (K.row(a) - K.row(b)).norm();
  };
  // A human's proportions: thigh and shin ~0.4 m, the head above the pelvis, the spine in order.
  CHECK(bone(0, 1, 4) > 0.3);
  CHECK(bone(0, 1, 4) < 0.55);
  CHECK(bone(0, 4, 7) > 0.3);
  CHECK(bone(0, 4, 7) < 0.55);
  CHECK(K0(15, 1) - K0(0, 1) > 0.4);
  CHECK(K0(3, 1) > K0(0, 1));
  CHECK(K0(6, 1) > K0(3, 1));
  CHECK(K0(12, 1) > K0(9, 1));
  for (int t = 0; t < c.num_frames(); t += 250) {
    CHECK(bone(t, 4, 7) == doctest::Approx(bone(0, 4, 7)).epsilon(1e-9));
    CHECK(bone(t, 18, 20) == doctest::Approx(bone(0, 18, 20)).epsilon(1e-9));
  }
  CHECK(S.allFinite());
}

}  // namespace data_bvh_keypoints_test
