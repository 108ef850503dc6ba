#include "smf/data/formats/bvh.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/test_models.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_bvh_test {

namespace {

const std::string kThree = std::string(SMF_TEST_DATA_DIR) + "/files/three_joints.bvh";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string temp_bvh(const std::string& text) {
  static const smf::test::TempDir dir("bvh", true);  // removed when the tests end
  const std::string p = (dir.path / "damaged.bvh").string();
  std::ofstream(p) << text;
  return p;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  const std::string p = temp_bvh(text);
  try {
    smf::read_bvh(p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

void check_row(const Eigen::MatrixXd& P, int j, double x, double y, double z) {
  CAPTURE(j);
  CHECK(P(j, 0) == doctest::Approx(x).epsilon(1e-12));
  CHECK(P(j, 1) == doctest::Approx(y).epsilon(1e-12));
  CHECK(P(j, 2) == doctest::Approx(z).epsilon(1e-12));
}

}  // namespace

TEST_CASE("BVH hierarchy of a hand-written 3-joint file") {
  const smf::BvhClip c = smf::read_bvh(kThree);
  REQUIRE(c.num_joints() == 4);
  CHECK(c.joints[0].name == "Root");
  CHECK(c.joints[0].parent == -1);
  CHECK(c.joints[1].channels == std::vector<std::string>{"Zrotation", "Yrotation", "Xrotation"});
  CHECK(c.joints[2].parent == 1);
  CHECK(c.joints[2].offset == Eigen::Vector3d(1, 0, 0));
  CHECK(c.joints[3].end_site);
  CHECK(c.joints[3].name == "Lower_end");
  CHECK(c.joints[3].channels.empty());
  CHECK(c.num_frames() == 6);
  CHECK(c.frame_time == 0.5);
  CHECK(c.local_translation.empty());
  CHECK(smf::find_bvh_joint(c, "Lower") == 2);
  CHECK(smf::bvh_rest_height(c) == doctest::Approx(2.0));
}

TEST_CASE("BVH forward kinematics matches closed-form positions, per channel order") {
  // Rz90: (x,y,z) -> (-y,x,z); Ry90: -> (z,y,-x); Rx90: -> (x,-z,y).
  const smf::BvhClip c = smf::read_bvh(kThree);
  Eigen::MatrixXd P = smf::bvh_global_positions(c, 0);
  check_row(P, 1, 0, 2, 0);
  check_row(P, 3, 1, 2, 3);
  P = smf::bvh_global_positions(c, 1);  // root at (1,2,3), turned Rz90
  check_row(P, 0, 1, 2, 3);
  check_row(P, 1, -1, 2, 3);
  check_row(P, 2, -1, 3, 3);
  check_row(P, 3, -1, 3, 6);
  P = smf::bvh_global_positions(c, 2);  // Upper Ry90, Lower Rx90
  check_row(P, 2, 0, 2, -1);
  check_row(P, 3, 0, -1, -1);
  P = smf::bvh_global_positions(c, 3);  // Upper "Z Y X" = Rz90 Ry90 (Ry90 Rz90 would put Lower at (0,3,0))
  check_row(P, 2, 0, 2, -1);
  check_row(P, 3, 0, 5, -1);
  P = smf::bvh_global_positions(c, 4);  // Lower "X Z Y" = Rx90 Rz90
  check_row(P, 3, 1, -1, 0);
  P = smf::bvh_global_positions(c, 5);  // root "Z X Y" = Rz90 Rx90
  check_row(P, 1, 0, 0, 2);
  check_row(P, 2, 0, 1, 2);
  check_row(P, 3, 3, 1, 2);
  const smf::BvhPose pose = smf::bvh_forward_kinematics(c, 5);
  CHECK((pose.rotation[3] * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(0, 1, 0)).norm() < 1e-12);
  CHECK_THROWS_AS(smf::bvh_global_positions(c, 6), std::out_of_range);
}

TEST_CASE("BVH resampling slerps rotations and lerps translation") {
  const smf::BvhClip c = smf::read_bvh(kThree);
  const smf::BvhClip r = smf::resample(c, 4.0);  // 2.5 s at 4 fps
  CHECK(r.num_frames() == 11);
  CHECK(r.frame_time == 0.25);
  const Eigen::MatrixXd P = smf::bvh_global_positions(r, 1);  // halfway to frame 1: Rz45, root (0.5,1,1.5)
  const double h = std::sqrt(2.0);
  check_row(P, 0, 0.5, 1, 1.5);
  check_row(P, 1, 0.5 - h, 1 + h, 1.5);
  const Eigen::MatrixXd Q = smf::bvh_global_positions(r, 2);
  const Eigen::MatrixXd Q0 = smf::bvh_global_positions(c, 1);
  CHECK((Q - Q0).norm() < 1e-12);
  CHECK(smf::resample(c, 2.0).num_frames() == 6);
  CHECK_THROWS_AS(smf::resample(c, 0.0), std::invalid_argument);
}

TEST_CASE("BVH tolerates a wrong frame count and a cut last row, with warnings") {
  const std::string good = slurp(kThree);
  std::vector<std::string> warnings;
  smf::WarningCapture capture([&](const std::string& w) { warnings.push_back(w); });
  smf::BvhClip c = smf::read_bvh(temp_bvh(replaced(good, "Frames: 6", "Frames: 10")));
  CHECK(c.num_frames() == 6);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("header says 10 frames, the file has 6 rows") != std::string::npos);
  warnings.clear();
  c = smf::read_bvh(temp_bvh(replaced(good, "0 0 0 90 90 0 0 0 0 0 0 0", "0 0 0 90 90")));
  CHECK(c.num_frames() == 5);
  CHECK(warnings.size() == 2);  // the dropped row and the count
}

TEST_CASE("damaged BVH files give clear errors naming file and line") {
  const std::string good = slurp(kThree);
  std::string e = error_of(replaced(good, "Xrotation Zrotation", "Wrotation Zrotation"));
  CHECK(e.find("damaged.bvh:13: unknown channel 'Wrotation'") != std::string::npos);
  e = error_of(good.substr(0, good.find("End Site")));
  CHECK(e.find("unexpected end of hierarchy") != std::string::npos);
  e = error_of(replaced(good, "0 0 0 0 0 0 0 90 0 90 0 0", "0 0 0 0 0 0 0 9x0 0 90 0 0"));
  CHECK(e.find(":26: bad number in frame 2 at column 8") != std::string::npos);
  e = error_of(replaced(good, "0 0 0 0 0 0 0 90 0 90 0 0", "0 0 0 0 0 0 0 90 0"));
  CHECK(e.find(":26: frame 2 has 9 values, the hierarchy has 12 channels") != std::string::npos);
  e = error_of(replaced(good, "OFFSET 1 0 0", "OFFSET 1 0"));
  CHECK(e.find(":13: expected a number for OFFSET, found 'CHANNELS'") != std::string::npos);
  e = error_of(replaced(good, "Frame Time: 0.5", "Frame Time: -1"));
  CHECK(e.find("bad frame time") != std::string::npos);
  e = error_of(good.substr(0, good.find("MOTION")));
  CHECK(e.find("no MOTION section") != std::string::npos);
  e = error_of(replaced(good, "CHANNELS 3 Zrotation", "CHANNELS 99 Zrotation"));
  CHECK(e.find("channel count must be 0..6") != std::string::npos);
  e = error_of("");
  CHECK(e.find("no HIERARCHY") != std::string::npos);
  e = error_of(std::string(2000, '{'));
  CHECK(e.find("expected 'HIERARCHY'") != std::string::npos);
  std::string deep = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n";
  for (int i = 0; i < 1000; ++i) deep += "JOINT j { OFFSET 0 0 0\n";
  CHECK(error_of(deep).find("nested deeper than") != std::string::npos);
  CHECK_THROWS_WITH_AS(smf::read_bvh("/nonexistent.bvh"), doctest::Contains("cannot open"), std::runtime_error);
}

TEST_CASE("CMU 01_01 loads: 2752 frames, 31 joints") {
  const std::string path = assimp_model("BVH/01_01.bvh");
  smf::WarningCapture quiet([](const std::string&) {});
  const smf::BvhClip c = smf::read_bvh(path);
  CHECK(c.num_frames() == 2752);
  int joints = 0;
  for (const auto& j : c.joints) joints += !j.end_site;
  CHECK(joints == 31);
  CHECK(c.frame_time == doctest::Approx(1.0 / 120.0).epsilon(1e-3));
  // Upright: the head above the hips above the feet, in every 100th frame.
  const int hips = smf::find_bvh_joint(c, "Hips"), head = smf::find_bvh_joint(c, "Head"),
            foot = smf::find_bvh_joint(c, "LeftFoot");
  for (int t = 0; t < c.num_frames(); t += 100) {
    const Eigen::MatrixXd P = smf::bvh_global_positions(c, t);
    CHECK(P(head, 1) > P(hips, 1));
    CHECK(P(hips, 1) > P(foot, 1));
  }
  const double scale = 1.7 / smf::bvh_rest_height(c);
  CHECK(scale > 0.03);
  CHECK(scale < 0.1);
  CHECK(smf::resample(c, 30.0).num_frames() == 688);  // 2751 / 120 s * 30 + 1
}

TEST_CASE("BVH position channels on a child joint replace its offset") {
  const std::string text =
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n"
      " JOINT B\n {\n  OFFSET 0 1 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "  End Site\n  {\n   OFFSET 1 0 0\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n"
      "0 0 0 0 1 0 0 0 0\n90 0 0 0 3 0 0 0 0\n";
  const smf::BvhClip c = smf::read_bvh(temp_bvh(text));
  REQUIRE(c.local_translation.size() == 2);
  check_row(smf::bvh_global_positions(c, 0), 1, 0, 1, 0);
  Eigen::MatrixXd P = smf::bvh_global_positions(c, 1);  // root Rz90: B at Rz90 (0,3,0) = (-3,0,0)
  check_row(P, 1, -3, 0, 0);
  check_row(P, 2, -3, 1, 0);
  P = smf::bvh_global_positions(smf::resample(c, 20.0), 1);  // halfway: Rz45, B at Rz45 (0,2,0)
  check_row(P, 1, -std::sqrt(2.0), std::sqrt(2.0), 0);
}

TEST_CASE("a real BVH with ZXY channel order and a wrong frame count (Boxing_Toes)") {
  const std::string path = assimp_model("BVH/Boxing_Toes.bvh");
  std::vector<std::string> warnings;
  smf::WarningCapture capture([&](const std::string& w) { warnings.push_back(w); });
  const smf::BvhClip c = smf::read_bvh(path);
  CHECK(c.num_frames() == 3070);  // the header says 3069
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("header says 3069 frames, the file has 3070 rows") != std::string::npos);
  CHECK(c.frame_time == doctest::Approx(0.01));
  CHECK(c.joints[1].channels == std::vector<std::string>{"Zrotation", "Xrotation", "Yrotation"});
  int joints = 0;
  for (const auto& j : c.joints) joints += !j.end_site;
  CHECK(joints == 21);
  const Eigen::MatrixXd R = smf::bvh_rest_positions(c);
  for (int t = 0; t < c.num_frames(); t += 300) {
    const Eigen::MatrixXd P = smf::bvh_global_positions(c, t);
    // Rigid bones: every joint keeps its distance to its parent.
    for (int j = 1; j < c.num_joints(); ++j) {
      const int p = c.joints[size_t(j)].parent;
      CHECK((P.row(j) - P.row(p)).norm() == doctest::Approx((R.row(j) - R.row(p)).norm()).epsilon(1e-9));
    }
  }
}

}  // namespace data_bvh_test
