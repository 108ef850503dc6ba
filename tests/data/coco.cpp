#include "smf/data/keypoints/coco.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_coco_test {

namespace {
const std::string kResults = std::string(SMF_TEST_DATA_DIR) + "/files/coco_results.json";

std::string error_of(const nlohmann::json& j) {
  try {
    smf::coco_sequence_from_json(j, "test.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// The file: image ids 5, 3, 3, 4; keypoint k of image i at (100 + 10 k + i, 200 + 5 k); image 3
// has a second, lower-scored person far right; image 4 lacks the left wrist (v = 0).
TEST_CASE("COCO results: frames by image id, best person, gaps interpolated in time") {
  std::vector<std::string> warnings;
  smf::WarningCapture capture([&](const std::string& w) { warnings.push_back(w); });
  const smf::CocoSequence s = smf::read_coco_keypoints(kResults);
  CHECK(s.image_ids == std::vector<int64_t>{3, 4, 5});
  REQUIRE(s.keypoints.rows() == 3);
  CHECK(s.keypoints(0, 0) == 103);                // the higher-scored person of image 3
  CHECK(s.keypoints(1, 2 * 9) == doctest::Approx(194));  // left wrist of image 4, from images 3 and 5
  CHECK(s.keypoints(1, 2 * 9 + 1) == doctest::Approx(245));
  CHECK(s.confidence(1, 9) == 0);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("'left_wrist' missing in 1 of 3 frames") != std::string::npos);
}

TEST_CASE("COCO-17 maps onto the 22 keypoints, derived ones reported") {
  std::vector<std::string> warnings;
  smf::WarningCapture capture([&](const std::string& w) { warnings.push_back(w); });
  const Eigen::MatrixXd S = smf::read_coco_as_keypoints22(kResults);
  REQUIRE(S.rows() == 3);
  REQUIRE(S.cols() == 44);
  const double i = 5;  // frame 2 is image 5
  auto x = [&](int k) { return S(2, 2 * k); };
  auto y = [&](int k) { return S(2, 2 * k + 1); };
  CHECK(x(1) == 100 + 110 + i);  // left_hip = COCO 11
  CHECK(x(21) == 100 + 100 + i);  // right_wrist = COCO 10
  CHECK(x(7) == 100 + 150 + i);  // left_ankle = COCO 15
  CHECK(x(0) == doctest::Approx(215 + i));  // pelvis: mean of hips 11, 12
  CHECK(y(0) == doctest::Approx(257.5));
  CHECK(x(12) == doctest::Approx(155 + i));  // neck: mean of shoulders 5, 6
  CHECK(x(6) == doctest::Approx(185 + i));   // spine2 halfway from pelvis to neck
  CHECK(x(3) == doctest::Approx(215 + i - 15));
  CHECK(x(15) == doctest::Approx(120 + i));  // head: mean of the five face points
  CHECK(x(13) == doctest::Approx(0.5 * (155 + 150) + i));  // left_collar
  CHECK(x(10) == x(7));                      // left_foot = left_ankle
  bool derived = false, spine = false;
  for (const auto& w : warnings) {
    derived |= w.find("derived keypoints COCO-17 lacks") != std::string::npos;
    spine |= w.find("'spine3' missing, interpolated between 'pelvis' and 'neck'") != std::string::npos;
  }
  CHECK(derived);
  CHECK(spine);
}

TEST_CASE("damaged COCO files give clear errors") {
  nlohmann::json r = {{"image_id", 1}, {"keypoints", std::vector<double>(51, 1.0)}};
  CHECK(smf::coco_sequence_from_json(nlohmann::json::array({r}), "ok").keypoints.rows() == 1);
  CHECK(smf::coco_sequence_from_json(nlohmann::json{{"annotations", {r}}}, "ok").keypoints.rows() == 1);
  CHECK(error_of(nlohmann::json::object()).find("without an \"annotations\" list") != std::string::npos);
  CHECK(error_of(nlohmann::json::array()).find("no person keypoint records") != std::string::npos);
  nlohmann::json bad = r;
  bad["keypoints"] = std::vector<double>(50, 1.0);
  CHECK(error_of(nlohmann::json::array({bad})).find("record 0 has 50 keypoint values, COCO-17 needs 51") != std::string::npos);
  bad = r;
  bad["keypoints"][7] = "x";
  CHECK(error_of(nlohmann::json::array({bad})).find("keypoint value 7 is not a number") != std::string::npos);
  bad = r;
  bad.erase("image_id");
  CHECK(error_of(nlohmann::json::array({bad})).find("no integer \"image_id\"") != std::string::npos);
  bad = r;
  bad["keypoints"][2] = 0;  // nose never visible
  CHECK(error_of(nlohmann::json::array({bad})).find("'nose' is missing in every frame") != std::string::npos);
  const smf::test::TempDir scratch("coco", true);
  const std::string p = (scratch.path / "coco.json").string();
  std::ofstream(p) << "[{\"image_id\": 1,";
  CHECK_THROWS_WITH_AS(smf::read_coco_keypoints(p), doctest::Contains("COCO keypoint file is not valid JSON"), std::runtime_error);
}

TEST_CASE("OpenPose BODY_25 frames remap to COCO-17; empty frames are filled in time") {
  // OpenPose keypoint i of frame t at (1000 t + i, 2 i), confidence 0.9.
  auto person = [](int t, double conf, int n) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.insert(v.end(), {1000.0 * t + i, 2.0 * i, conf});
    return nlohmann::json{{"pose_keypoints_2d", v}};
  };
  const smf::test::TempDir scratch("openpose", true);
  const auto dir = scratch.path;
  std::vector<std::string> files;
  const nlohmann::json frames[3] = {{{"people", {person(0, 0.9, 25)}}},
                                    {{"people", nlohmann::json::array()}},
                                    {{"people", {person(5, 0.2, 25), person(2, 0.9, 18)}}}};
  for (int t = 0; t < 3; ++t) {
    files.push_back((dir / ("openpose_" + std::to_string(t) + ".json")).string());
    std::ofstream(files.back()) << frames[t].dump();
  }
  smf::WarningCapture quiet([](const std::string&) {});
  const smf::CocoSequence s = smf::read_openpose_keypoints(files);
  REQUIRE(s.keypoints.rows() == 3);
  CHECK(s.keypoints(0, 2 * 1) == 16);       // left_eye = BODY_25 16
  CHECK(s.keypoints(0, 2 * 11) == 12);      // left_hip = BODY_25 12
  CHECK(s.keypoints(0, 2 * 16 + 1) == 22);  // right_ankle = BODY_25 11, y = 2 * 11
  CHECK(s.keypoints(2, 2 * 11) == 2011);    // frame 2: the confident COCO-18 person, left_hip = 11
  CHECK(s.keypoints(1, 2 * 11) == doctest::Approx(0.5 * (12 + 2011)));  // empty frame: interpolated
  CHECK(s.confidence(1, 0) == 0);
  std::ofstream(files[1]) << nlohmann::json{{"people", {person(1, 0.9, 20)}}}.dump();
  CHECK_THROWS_WITH_AS(smf::read_openpose_keypoints(files), doctest::Contains("has 60 values; expected 75 (BODY_25) or 54"),
                       std::runtime_error);
  std::ofstream(files[1]) << "{\"version\": 1.3}";
  CHECK_THROWS_WITH_AS(smf::read_openpose_keypoints(files), doctest::Contains("\"people\" list"), std::runtime_error);
}

}  // namespace data_coco_test
