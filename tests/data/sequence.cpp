#include "smf/data/dataset/sequence.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_sequence_test {

using namespace smf;
namespace fs = std::filesystem;

namespace {
using smf::test::TempDir;
const Character& test_character() {
  static const Character ch = make_character(sample_body_shape(BodyKind::Human, 21), {1200, 21, true}, "human_21");
  return ch;
}
}  // namespace

TEST_CASE("animate: frames follow the skeleton and keypoints come from the annotation") {
  const Character& ch = test_character();
  const KeypointAnnotation ann = character_annotation(ch);
  const Motion m = procedural_motion("jumping_jacks", ch.skeleton, 20, 30, 2);
  const Sequence s = animate(ch, m, ann);
  REQUIRE(s.num_frames() == 20);
  REQUIRE(s.keypoints.rows() == 20);
  for (int t = 0; t < 20; ++t) {
    // each keypoint (mean face centroid) stays near its posed joint
    const PosedSkeleton ps = forward_kinematics(ch.skeleton, m.poses[size_t(t)]);
    const Eigen::MatrixXd k = keypoint_frame(s.keypoints, t);
    CHECK(((k - ps.joints).rowwise().norm().maxCoeff()) < 0.07 * ch.skeleton.shape.height);
    // ... and equals the annotation applied to the frame
    CHECK((k - keypoint_positions(s.frames[size_t(t)], ch.rest.F, ann)).norm() < 1e-12);
    // the joints are the posed skeleton's, as mocap would measure them
    CHECK((keypoint_frame(s.joints, t) - ps.joints).norm() < 1e-12);
  }
  CHECK((s.rest_joints - ch.rest_joints).norm() == 0);
  // the identity pose reproduces the rest mesh
  Motion rest = m;
  rest.poses.assign(1, Pose());
  CHECK((animate(ch, rest, ann).frames[0] - ch.rest.V).norm() < 1e-10);
}

TEST_CASE("a sequence round-trips through disk") {
  TempDir dir("sequence_roundtrip", true);
  const Character& ch = test_character();
  const Sequence s = animate(ch, procedural_motion("walk", ch.skeleton, 12, 24, 3), character_annotation(ch));
  write_sequence(dir.path.string() + "/seq", s);
  const Sequence r = read_sequence(dir.path.string() + "/seq");
  CHECK(r.fps == 24);
  CHECK(r.category == "walk");
  CHECK(r.character == "human_21");
  CHECK(r.source == "procedural");
  CHECK(r.extra["kind"] == "human");
  CHECK(r.rest.F == s.rest.F);
  CHECK((r.rest.V - s.rest.V).cwiseAbs().maxCoeff() < 1e-5);  // OBJ read in float precision
  REQUIRE(r.num_frames() == 12);
  for (int t = 0; t < 12; ++t) CHECK((r.frames[size_t(t)] - s.frames[size_t(t)]).cwiseAbs().maxCoeff() < 1e-5);
  CHECK((r.keypoints - s.keypoints).cwiseAbs().maxCoeff() < 1e-5);
  REQUIRE(r.joints.rows() == 12);
  CHECK((r.joints - s.joints).cwiseAbs().maxCoeff() < 1e-5);
  CHECK((r.rest_joints - s.rest_joints).cwiseAbs().maxCoeff() < 1e-12);
  CHECK_FALSE(r.extra.contains("rest_joints"));
  for (int k = 0; k < kNumKeypoints; ++k) CHECK(r.annotation.faces[size_t(k)] == s.annotation.faces[size_t(k)]);
  CHECK_FALSE(smf::test::has_temporary(dir.path / "seq" / "frames.npy"));
}

TEST_CASE("damaged sequence files give clear errors") {
  TempDir dir("sequence_damaged", true);
  const Character& ch = test_character();
  const Sequence s = animate(ch, procedural_motion("squat", ch.skeleton, 6, 30, 3), character_annotation(ch));
  const std::string seq = dir.path.string() + "/seq";
  auto fresh = [&] {
    fs::remove_all(seq);
    write_sequence(seq, s);
  };
  fresh();
  fs::resize_file(seq + "/frames.npy", fs::file_size(seq + "/frames.npy") - 100);
  CHECK_THROWS_WITH(read_sequence(seq), doctest::Contains("frames.npy"));
  fresh();
  fs::remove(seq + "/keypoints.npy");
  CHECK_THROWS_WITH(read_sequence(seq), doctest::Contains("keypoints.npy"));
  fresh();
  {  // frames for another mesh
    std::vector<float> z(6 * 10 * 3, 0.f);
    write_npy<float>(seq + "/frames.npy", z.data(), {6, 10, 3});
  }
  CHECK_THROWS_WITH(read_sequence(seq), doctest::Contains("frames.npy: shape must be (6, "));
  fresh();
  auto edit_meta = [&](const std::function<void(nlohmann::json&)>& f) {
    std::ifstream in(seq + "/meta.json");
    nlohmann::json j;
    in >> j;
    f(j);
    std::ofstream(seq + "/meta.json") << j.dump();
  };
  edit_meta([](nlohmann::json& j) { j.erase("fps"); });
  CHECK_THROWS_WITH(read_sequence(seq), doctest::Contains("missing field 'fps'"));
  fresh();
  edit_meta([](nlohmann::json& j) { j["annotation"]["head"] = {999999}; });
  CHECK_THROWS_WITH(read_sequence(seq), doctest::Contains("head"));
  fresh();
  std::ofstream(seq + "/meta.json") << "{\"fps\": 30,";
  CHECK_THROWS_WITH(read_sequence(seq), doctest::Contains("not valid JSON"));
  fresh();
  edit_meta([](nlohmann::json& j) { j["frames"] = 7; });
  CHECK_THROWS_WITH(read_sequence(seq), doctest::Contains("frames.npy"));
  fresh();
  fs::remove(seq + "/joints.npy");
  CHECK_THROWS_WITH(read_sequence(seq), doctest::Contains("joints.npy: missing"));
  fresh();
  edit_meta([](nlohmann::json& j) { j["rest_joints"][4] = {0.1, "x", 0.2}; });
  CHECK_THROWS_WITH(read_sequence(seq), doctest::Contains("'rest_joints' row 4 must be 3 finite numbers"));
  fresh();
  write_keypoints_npy(seq + "/joints.npy", s.joints.topRows(5), 3);
  CHECK_THROWS_WITH(read_sequence(seq), doctest::Contains("joints.npy: shape must be (6, 22, 3)"));
  fresh();  // a sequence without joints (an MD2's) writes neither and reads back without
  Sequence no_joints = s;
  no_joints.joints.resize(0, 0);
  fs::remove_all(seq);
  write_sequence(seq, no_joints);
  CHECK_FALSE(fs::exists(seq + "/joints.npy"));
  CHECK(read_sequence(seq).joints.size() == 0);
}

}  // namespace data_sequence_test
