#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "smf/model/motion_input.hpp"
#include "support/test_models.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace model_motion_input_test {

using namespace smf;
namespace fs = std::filesystem;

TEST_CASE("motion input: keypoints.npy as is, first frames kept, as a [T, K, D] tensor") {
  const smf::test::TempDir scratch("motion_input", true);
  const fs::path dir = scratch.path;
  const std::string path = (dir / "keypoints.npy").string();
  Eigen::MatrixXd S = Eigen::MatrixXd::Random(7, kNumKeypoints * 2);
  write_keypoints_npy(path, S, 2);
  MotionOptions o;
  o.frames = 5;
  const KeypointMotion m = read_keypoint_motion(path, o);
  CHECK(m.dim == 2);
  REQUIRE(m.num_frames() == 5);
  CHECK((m.keypoints - S.topRows(5)).cwiseAbs().maxCoeff() < 1e-6);
  const Tensor<float> g = motion_tensor<float>(m);
  CHECK(g.shape() == Shape{5, kNumKeypoints, 2});
  CHECK(g[(4 * kNumKeypoints + 3) * 2 + 1] == doctest::Approx(S(4, 7)).epsilon(1e-6));

  // 17 keypoints: refused, naming the count.
  write_keypoints_npy(path, Eigen::MatrixXd::Random(3, 17 * 3), 3);
  CHECK_THROWS_WITH(read_keypoint_motion(path), doctest::Contains("17 keypoints, expected 22"));
  // Options that only BVH takes, unknown formats, NaN.
  o.frames = 0;
  o.fps = 30;
  CHECK_THROWS_WITH(read_keypoint_motion(path, o), doctest::Contains("BVH motions only"));
  CHECK_THROWS_WITH(read_keypoint_motion((dir / "motion.txt").string()), doctest::Contains("unknown motion format"));
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(2, kNumKeypoints * 3);
  bad(1, 4) = std::nan("");
  write_keypoints_npy(path, bad, 3);
  CHECK_THROWS_WITH(read_keypoint_motion(path), doctest::Contains("NaN"));
}

TEST_CASE("motion input: a CMU BVH becomes 3D keypoints of a figure `height` tall, resampled") {
  const std::string path = assimp_model("BVH/01_01.bvh");
  MotionOptions o;
  o.fps = 30;
  o.frames = 40;
  const KeypointMotion m = read_keypoint_motion(path, o);
  CHECK(m.dim == 3);
  CHECK(m.fps == doctest::Approx(30));
  CHECK(m.num_frames() == 40);
  // Head above the feet by most of 1.7 m.
  const double head = m.keypoints(0, 15 * 3 + 1), foot = m.keypoints(0, 10 * 3 + 1);
  CHECK(head - foot > 1.2);
  CHECK(head - foot < 1.7);
}

TEST_CASE("motion input: COCO-17 pixels become Y-up 2D keypoints scaled to the figure") {
  const smf::test::TempDir scratch("motion_coco", true);
  const fs::path path = scratch.path / "coco.json";
  // Two frames of one person standing, image y down: nose, eyes and ears at 100 px, ankles at 500 px.
  auto person = [](int image, double dx) {
    std::vector<double> k;
    const double xy[17][2] = {{0, 100}, {-5, 100}, {5, 100}, {-10, 100}, {10, 100}, {-40, 160}, {40, 160}, {-60, 250}, {60, 250},
                              {-70, 330}, {70, 330}, {-25, 300}, {25, 300}, {-25, 400}, {25, 400}, {-25, 500}, {25, 500}};
    for (auto& p : xy) k.insert(k.end(), {p[0] + 300 + dx, p[1], 2.0});
    return nlohmann::json{{"image_id", image}, {"keypoints", k}, {"score", 0.9}};
  };
  std::ofstream(path) << nlohmann::json::array({person(1, 0), person(2, 10)}).dump();
  const KeypointMotion m = read_keypoint_motion(path.string());
  CHECK(m.dim == 2);
  REQUIRE(m.num_frames() == 2);
  const double head = m.keypoints(0, 15 * 2 + 1), ankle = m.keypoints(0, 7 * 2 + 1);
  CHECK(head > ankle);  // Y up
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < kNumKeypoints; ++k) lo = std::min(lo, m.keypoints(0, 2 * k + 1)), hi = std::max(hi, m.keypoints(0, 2 * k + 1));
  CHECK(hi - lo == doctest::Approx(0.89 * 1.7));
  // 10 px to the right in frame 1 = 10 px at the same scale.
  CHECK(m.keypoints(1, 0) - m.keypoints(0, 0) == doctest::Approx(10.0 * 0.89 * 1.7 / 400.0));
}

}  // namespace model_motion_input_test
