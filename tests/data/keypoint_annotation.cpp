#include "smf/data/keypoint_annotation.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace {

// A strip of 2*n triangles along x: quad i spans x in [i, i+1], y in [0, 1].
smf::Mesh strip(int n) {
  smf::Mesh m;
  m.V.resize(2 * (n + 1), 3);
  for (int i = 0; i <= n; ++i) {
    m.V.row(2 * i) << i, 0, 0;
    m.V.row(2 * i + 1) << i, 1, 0;
  }
  m.F.resize(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    m.F.row(2 * i) << 2 * i, 2 * i + 2, 2 * i + 3;
    m.F.row(2 * i + 1) << 2 * i, 2 * i + 3, 2 * i + 1;
  }
  return m;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("smf_test_ann_" + name)).string();
}

std::string read_error(const std::string& json, int num_faces) {
  const std::string p = temp_path("bad.json");
  std::ofstream(p) << json;
  try {
    smf::read_keypoint_annotation(p, num_faces);
  } catch (const std::runtime_error& e) {
    std::remove(p.c_str());
    return e.what();
  }
  std::remove(p.c_str());
  return "";
}

}  // namespace

TEST_CASE("keypoints are mean face centroids, per frame") {
  const smf::Mesh m = strip(22);
  smf::KeypointAnnotation a;
  for (int k = 0; k < smf::kNumKeypoints; ++k) a.faces[size_t(k)] = {2 * k, 2 * k + 1};  // quad k
  const Eigen::MatrixXd P = smf::keypoint_positions(m.V, m.F, a);
  for (int k = 0; k < smf::kNumKeypoints; ++k) {
    // centroids (k+2/3, 1/3) and (k+1/3, 2/3): mean (k+1/2, 1/2)
    CHECK(P(k, 0) == doctest::Approx(k + 0.5));
    CHECK(P(k, 1) == doctest::Approx(0.5));
  }
  std::vector<Eigen::MatrixXd> frames = {m.V, m.V * 2.0};
  frames[1].col(2).array() += 3.0;
  const Eigen::MatrixXd S = smf::keypoint_sequence(frames, m.F, a);
  CHECK(S.rows() == 2);
  CHECK(S.cols() == 66);
  CHECK(S(1, 3 * 4 + 0) == doctest::Approx(2 * 4.5));
  CHECK(S(1, 3 * 4 + 2) == doctest::Approx(3.0));

  a.faces[3] = {44};
  CHECK_THROWS_WITH_AS(smf::keypoint_positions(m.V, m.F, a), doctest::Contains("'spine1' entry 0: face 44 out of range"),
                       std::runtime_error);
}

TEST_CASE("keypoint annotation JSON round-trip and damaged files") {
  const smf::Mesh m = strip(22);
  smf::KeypointAnnotation a;
  for (int k = 0; k < smf::kNumKeypoints; ++k) a.faces[size_t(k)] = {k, 43 - k};
  const std::string p = temp_path("ok.json");
  smf::write_keypoint_annotation(p, a);
  const smf::KeypointAnnotation b = smf::read_keypoint_annotation(p, int(m.F.rows()));
  CHECK(b.faces == a.faces);
  CHECK(smf::keypoint_annotation_from_json(smf::to_json(a), 44).faces == a.faces);
  CHECK_THROWS_WITH(smf::read_keypoint_annotation(p, 30), doctest::Contains("out of range [0, 30)"));
  std::remove(p.c_str());

  nlohmann::json j = smf::to_json(a);
  CHECK(read_error("{\"pelvis\": [1, 2", 44).find("invalid JSON") != std::string::npos);
  CHECK(read_error("[1, 2]", 44).find("expected a JSON object") != std::string::npos);
  j.erase("neck");
  CHECK(read_error(j.dump(), 44).find("'neck' is missing") != std::string::npos);
  j["neck"] = nlohmann::json::array();
  CHECK(read_error(j.dump(), 44).find("'neck' has no faces") != std::string::npos);
  j["neck"] = {1, "two"};
  CHECK(read_error(j.dump(), 44).find("'neck' entry 1 is not an integer") != std::string::npos);
  j["neck"] = {1};
  j["tail"] = {1};
  CHECK(read_error(j.dump(), 44).find("unknown keypoint name 'tail'") != std::string::npos);
}

TEST_CASE("annotation from joints takes the faces within the radius, at least one") {
  const smf::Mesh m = strip(22);
  Eigen::MatrixXd joints(22, 3);
  for (int k = 0; k < 22; ++k) joints.row(k) << k + 0.5, 0.5, 0.2;
  smf::KeypointAnnotation a = smf::annotation_from_joints(m.V, m.F, joints, 0.5);
  for (int k = 0; k < 22; ++k) {
    CHECK(a.faces[size_t(k)] == std::vector<int>{2 * k, 2 * k + 1});
  }
  const Eigen::MatrixXd P = smf::keypoint_positions(m.V, m.F, a);
  CHECK((P.leftCols(2) - joints.leftCols(2)).cwiseAbs().maxCoeff() < 1e-12);

  joints.row(0) << -5, 0, 0;  // far from the mesh: the nearest face only
  a = smf::annotation_from_joints(m.V, m.F, joints, 0.5);
  CHECK(a.faces[0] == std::vector<int>{1});
  CHECK_THROWS_AS(smf::annotation_from_joints(m.V, m.F, joints.topRows(21), 0.5), std::invalid_argument);
}
