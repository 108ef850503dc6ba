#include "smf/data/synth/rest_pose.hpp"

#include <doctest/doctest.h>

#include "smf/data/dataset/sequence.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "support/meshes.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_rest_pose_test {

using namespace smf;

namespace {
// The angle at joint b between the bones to a and c, degrees.
double angle(const Eigen::MatrixXd& P, int a, int b, int c) {
  const Eigen::Vector3d u = (P.row(a) - P.row(b)).transpose(), v = (P.row(c) - P.row(b)).transpose();
  return std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0)) * 180 / 3.14159265358979323846;
}
}  // namespace

TEST_CASE("posed_at_rest: the T-pose changes nothing; an idle pose lowers the arms and bends the limbs") {
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 3), {1200, 3, true}, "h");
  const Character same = posed_at_rest(ch, Pose());
  CHECK((same.rest.V - ch.rest.V).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((same.rest_joints - ch.skeleton.joints).cwiseAbs().maxCoeff() < 1e-12);
  double min_elbow = 180, max_elbow = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    INFO("seed " << seed);
    const Character posed = posed_at_rest(ch, sample_rest_pose(BodyKind::Human, seed));
    CHECK(posed.rest.F == ch.rest.F);
    CHECK((posed.bind.V - ch.bind.V).cwiseAbs().maxCoeff() == 0);  // motions still skin the T-pose
    CHECK(posed.skeleton.joints == ch.skeleton.joints);
    const auto& J = posed.rest_joints;
    for (int side = 0; side < 2; ++side) {
      CHECK(J(18 + side, 1) < J(16 + side, 1) - 0.05);  // the upper arms lowered (a forearm may point up)
      const double elbow = angle(J, 16 + side, 18 + side, 20 + side), knee = angle(J, 1 + side, 4 + side, 7 + side);
      CHECK(elbow >= 34);  // at most 145 degrees of flexion
      CHECK(knee >= 125);  // at most 45 degrees (the T-pose knee is a little bent)
      min_elbow = std::min(min_elbow, elbow), max_elbow = std::max(max_elbow, elbow);
    }
    // The annotation follows the pose: its keypoints sit near the posed joints.
    const Eigen::MatrixXd K = keypoint_positions(posed.rest, character_annotation(posed));
    CHECK((K - Eigen::MatrixXd(J)).rowwise().norm().maxCoeff() < 0.1 * ch.skeleton.shape.height);
    // Still one closed surface (skinning may fold a bent elbow's inside, never tear it).
    const auto r = smf::test::check_mesh(posed.rest);
    CHECK(r.edges_ok);
    CHECK(r.degenerate == 0);
  }
  CHECK(min_elbow < 80);  // the draws span bent and almost straight arms
  CHECK(max_elbow > 160);
}

TEST_CASE("sample_a_pose: arms 35-55 degrees below the T-pose's, elbows and knees almost straight") {
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 3), {1200, 3, true}, "h");
  const double pi = 3.14159265358979323846;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    INFO("seed " << seed);
    const Character posed = posed_at_rest(ch, sample_a_pose(seed));
    const auto& J = posed.rest_joints;
    for (int side = 0; side < 2; ++side) {
      // the upper arm's drop below the T-pose's (whose arms are level), degrees
      const Eigen::RowVector3d arm = J.row(18 + side) - J.row(16 + side), bind = ch.skeleton.joints.row(18 + side) - ch.skeleton.joints.row(16 + side);
      const double drop = (std::asin(-arm.y() / arm.norm()) - std::asin(-bind.y() / bind.norm())) * 180 / pi;
      CHECK(drop >= 34.9);
      CHECK(drop <= 55.1);
      const double straight = angle(ch.skeleton.joints, 16 + side, 18 + side, 20 + side);
      CHECK(angle(J, 16 + side, 18 + side, 20 + side) >= straight - 20.1);  // elbows bent 0-20 degrees
      CHECK(angle(J, 1 + side, 4 + side, 7 + side) == doctest::Approx(angle(ch.skeleton.joints, 1 + side, 4 + side, 7 + side)));
    }
    const auto r = smf::test::check_mesh(posed.rest);
    CHECK(r.edges_ok);
    CHECK(r.degenerate == 0);
  }
}

TEST_CASE("posed_at_rest: a motion poses the bind skeleton, so the rest pose as a motion frame returns the rest surface") {
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 5), {900, 5, true}, "h");
  const Pose p = sample_rest_pose(BodyKind::Human, 8);
  const Character posed = posed_at_rest(ch, p);
  Motion m;
  m.poses = {Pose(), p};
  const Sequence s = animate(posed, m, character_annotation(posed));
  CHECK((s.frames[0] - ch.rest.V).cwiseAbs().maxCoeff() < 1e-12);    // the T-pose frame: the bind surface
  CHECK((s.frames[1] - posed.rest.V).cwiseAbs().maxCoeff() < 1e-12); // the rest pose frame: the rest surface
  CHECK((s.frames[0] - posed.rest.V).rowwise().norm().maxCoeff() > 0.2);
  // Quadrupeds: a small change of their standing pose, the same surface and skeleton.
  const Character q = make_character(sample_body_shape(BodyKind::Quadruped, 2), {900, 2, true}, "q");
  const Character qp = posed_at_rest(q, sample_rest_pose(BodyKind::Quadruped, 2));
  const double moved = (qp.rest.V - q.rest.V).rowwise().norm().maxCoeff();
  CHECK(moved > 0.01);
  CHECK(moved < 0.3 * q.skeleton.shape.height);
}

}  // namespace data_rest_pose_test
