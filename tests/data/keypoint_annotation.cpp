#include "smf/data/keypoints/keypoint_annotation.hpp"

#include "smf/data/formats/md2.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "support/test_models.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_keypoint_annotation_test {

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
  static const smf::test::TempDir dir("keypoint_annotation", true);  // removed when the tests end
  return (dir.path / name).string();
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
  CHECK(read_error("{\"pelvis\": [1, 2", 44).find("keypoint annotation is not valid JSON") != std::string::npos);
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

TEST_CASE("depth_radii: each joint's radius from its distance to the nearest (used) vertex") {
  const smf::Mesh m = strip(22);  // vertices at (i, 0 or 1, 0)
  Eigen::MatrixXd joints(22, 3);
  for (int k = 0; k < 22; ++k) joints.row(k) << k, 0, 0.1 * (k + 1);  // above vertex (k, 0, 0)
  const auto radii = smf::depth_radii(m.V, joints, 2.0, 0.5);
  for (int k = 0; k < 22; ++k) CHECK(radii[size_t(k)] == doctest::Approx(2.0 * 0.1 * (k + 1) + 0.5));
  std::vector<char> used(size_t(m.V.rows()), 1);
  used[0] = 0;  // joint 0 then measures to (0, 1, 0) or (1, 0, 0): sqrt(1 + 0.01)
  CHECK(smf::depth_radii(m.V, joints, 1.0, 0.0, used)[0] == doctest::Approx(std::sqrt(1.01)));
  CHECK_THROWS_WITH_AS(smf::depth_radii(m.V, joints.topRows(3), 1.0, 0.0), doctest::Contains("joints must be 22 by 3, got 3 by 3"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(smf::depth_radii(m.V, joints, 1.0, 0.0, std::vector<char>(3, 1)), doctest::Contains("3 vertex flags for 46 vertices"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(smf::depth_radii(m.V, joints, 1.0, 0.0, std::vector<char>(46, 0)), doctest::Contains("no vertex"), std::invalid_argument);
}

TEST_CASE("per-keypoint radii and hand-placed joints from JSON") {
  const smf::Mesh m = strip(22);
  nlohmann::json j;
  for (int k = 0; k < 22; ++k) j[smf::keypoint_names()[size_t(k)]] = {k + 0.5, 0.5, 0.2};
  j["head"] = {{"position", {15.5, 0.5, 0.2}}, {"radius", 1.2}};
  const smf::KeypointJoints kj = smf::keypoint_joints_from_json(j, 0.5);
  CHECK(kj.radii[0] == 0.5);
  CHECK(kj.radii[15] == 1.2);
  CHECK(kj.positions(3, 0) == 3.5);
  const smf::KeypointAnnotation a = smf::annotation_from_joints(m.V, m.F, kj.positions, kj.radii);
  CHECK(a.faces[14].size() == 2);
  CHECK(a.faces[15].size() == 6);  // quads 14..16 have centroids within 1.2
  j["head"] = {{"radius", 1.2}};
  CHECK_THROWS_WITH_AS(smf::keypoint_joints_from_json(j, 0.5, "j.json"), doctest::Contains("j.json: keypoint 'head' has no \"position\""),
                       std::runtime_error);
  j["head"] = {1, 2};
  CHECK_THROWS_WITH_AS(smf::keypoint_joints_from_json(j, 0.5), doctest::Contains("needs a position [x, y, z]"), std::runtime_error);
  j.erase("head");
  CHECK_THROWS_WITH_AS(smf::keypoint_joints_from_json(j, 0.5), doctest::Contains("'head' is missing"), std::runtime_error);
}

TEST_CASE("the shipped MD2 annotations (sydney, faerie): reproducible and following all 198 frames") {
  for (const std::string name : {"sydney", "faerie"}) {
    CAPTURE(name);
    const smf::Md2Model md2 = smf::read_md2(assimp_model("MD2/" + name + ".md2"));
    const std::string dir = std::string(SMF_SOURCE_DIR) + "/data/annotations/";
    const smf::KeypointAnnotation shipped = smf::read_keypoint_annotation(dir + name + ".json", int(md2.F.rows()));
    // The documented recipe (README.md there) gives exactly the shipped file.
    const smf::KeypointJoints kj = smf::read_keypoint_joints(dir + name + "_joints.json", 0.06);
    const smf::Mesh rest = md2.rest();
    const smf::KeypointAnnotation by_radius = smf::annotation_from_joints(rest.V, rest.F, kj.positions, kj.radii);
    CHECK(smf::coherent_annotation(by_radius, kj.positions, md2.frames, md2.F).faces == shipped.faces);
    const Eigen::MatrixXd P0 = smf::keypoint_positions(rest, shipped);
    CHECK((P0 - kj.positions).rowwise().norm().maxCoeff() < 0.06);
    const Eigen::MatrixXd S = smf::keypoint_sequence(md2.frames, md2.F, shipped);
    REQUIRE(S.rows() == 198);
    CHECK(S.allFinite());
    // Upright in every standing and running frame; the shin keeps its length within 20%.
    const double shin0 = (P0.row(4) - P0.row(7)).norm();
    for (const char* anim : {"stand", "run"}) {
      const smf::Md2Animation& a = md2.animations[size_t(md2.find_animation(anim))];
      for (int t = a.first; t < a.first + a.count; ++t) {
        const Eigen::MatrixXd K = smf::keypoint_frame(S, t);
        CAPTURE(t);
        CHECK(K(15, 1) > K(12, 1));
        CHECK(K(12, 1) > K(0, 1));
        CHECK(K(0, 1) > K(7, 1));
        CHECK(K(0, 1) > K(8, 1));
        CHECK((K.row(4) - K.row(7)).norm() == doctest::Approx(shin0).epsilon(0.2));
      }
    }
    // No keypoint leaves the body in any frame (a face set spanning both feet would, once they part).
    double worst = 0;
    for (int t = 0; t < md2.num_frames(); ++t) {
      const Eigen::MatrixXd K = smf::keypoint_frame(S, t);
      for (int k = 0; k < smf::kNumKeypoints; ++k)
        worst = std::max(worst, std::sqrt((md2.frames[size_t(t)].rowwise() - K.row(k)).rowwise().squaredNorm().minCoeff()));
    }
    CHECK(worst < 0.1);
    // Nor does a face set spread: its farthest face from the keypoint stays within 10 cm of the rest's.
    for (int k = 0; k < smf::kNumKeypoints; ++k) {
      auto spread = [&](const Eigen::MatrixXd& V) {
        const Eigen::RowVector3d p = smf::keypoint_positions(V, md2.F, shipped).row(k);
        double r = 0;
        for (int f : shipped.faces[size_t(k)]) r = std::max(r, (smf::annotation_detail::centroid(V, md2.F, f) - p).norm());
        return r;
      };
      const double r0 = spread(rest.V);
      double r = 0;
      for (const Eigen::MatrixXd& V : md2.frames) r = std::max(r, spread(V));
      CAPTURE(smf::keypoint_names()[size_t(k)]);
      CHECK(r < r0 + 0.1);
    }
  }
}

TEST_CASE("coherent_annotation keeps the faces that move with the keypoint") {
  // Three triangles near the origin: 0 and 1 move together, 2 parts from them in frame 1.
  Eigen::MatrixXd V0(9, 3);
  V0 << 0, 0, 0, 0.01, 0, 0, 0, 0.01, 0,  //
      0.02, 0, 0, 0.03, 0, 0, 0.02, 0.01, 0,  //
      0, -0.02, 0, 0.01, -0.02, 0, 0, -0.01, 0;
  Eigen::MatrixXi F(3, 3);
  F << 0, 1, 2, 3, 4, 5, 6, 7, 8;
  Eigen::MatrixXd V1 = V0;
  V1.topRows(6).rowwise() += Eigen::RowVector3d(0.5, 0, 0);  // 0 and 1 translate; 2 stays: 0.5 m apart
  Eigen::MatrixXd joints = Eigen::MatrixXd::Zero(smf::kNumKeypoints, 3);
  const smf::KeypointAnnotation a = smf::annotation_from_joints(V0, F, joints, 0.05);
  REQUIRE(a.faces[0] == std::vector<int>{0, 1, 2});
  const smf::KeypointAnnotation c = smf::coherent_annotation(a, joints, {V0, V1}, F);
  CHECK(c.faces[0] == std::vector<int>{0, 1});  // the core (face 0, nearest the joint) and its partner
  CHECK(smf::coherent_annotation(a, joints, {V0}, F).faces == a.faces);  // no motion: nothing parts
  joints(0, 1) = -0.02;  // core face 2: faces 0 and 1 part from it
  CHECK(smf::coherent_annotation(smf::annotation_from_joints(V0, F, joints, 0.05), joints, {V0, V1}, F).faces[0] == std::vector<int>{2});
  CHECK_THROWS_WITH_AS(smf::coherent_annotation(a, joints, {}, F), doctest::Contains("no frames"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(smf::coherent_annotation(a, joints, {V0, Eigen::MatrixXd(V0.topRows(V0.rows() - 1))}, F),
                       doctest::Contains("frame 1 is"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(smf::coherent_annotation(a, joints, {V0}, F, -1.0), doctest::Contains("tolerance"), std::invalid_argument);
}

}  // namespace data_keypoint_annotation_test
