#include "smf/data/keypoints/fit_motion.hpp"

#include <doctest/doctest.h>

#include "smf/data/synth/skeleton.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_fit_motion_test {

using namespace smf;

namespace {
using P22 = Eigen::Matrix<double, kNumKeypoints, 3>;
Eigen::MatrixXd as_rows(const std::vector<P22>& frames) {
  Eigen::MatrixXd S(Eigen::Index(frames.size()), 3 * kNumKeypoints);
  for (size_t t = 0; t < frames.size(); ++t)
    for (int k = 0; k < kNumKeypoints; ++k) S.block<1, 3>(Eigen::Index(t), 3 * k) = frames[t].row(k);
  return S;
}
P22 frame(const Eigen::MatrixXd& S, Eigen::Index t) {
  P22 P;
  for (int k = 0; k < kNumKeypoints; ++k) P.row(k) = S.block<1, 3>(t, 3 * k);
  return P;
}
P22 skeleton_joints(uint64_t seed) {
  // make_skeleton's T-pose of a sampled human: facing +Z, left +X.
  return make_skeleton(sample_body_shape(BodyKind::Human, seed)).joints;
}
// A motion's frame: the left forearm (elbow 18 -> wrist 20) swung 60 degrees up by R (about an axis
// across it: the minimal rotation is that one), the body walked 0.3 m along +Z.
P22 forearm_swung_and_walked(const P22& rest, Eigen::Matrix3d& R) {
  const Eigen::Vector3d axis = Eigen::Vector3d(rest.row(20) - rest.row(18)).cross(Eigen::Vector3d::UnitY()).normalized();
  R = Eigen::AngleAxisd(60 * M_PI / 180, axis).toRotationMatrix();
  P22 moved = rest;
  moved.row(20) = rest.row(18) + (rest.row(20) - rest.row(18)) * R.transpose();
  moved.rowwise() += Eigen::RowVector3d(0, 0, 0.3);
  return moved;
}
}  // namespace

TEST_CASE("fit_keypoints_to_target: the target's own rest pose is left as it is") {
  const P22 rest = skeleton_joints(2);
  const Eigen::MatrixXd S = as_rows({rest, rest});
  CHECK((fit_keypoints_to_target(S, rest) - S).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("fit_keypoints_to_target: another body's motion gets the target's bone lengths and facing") {
  const P22 target = skeleton_joints(2), source = skeleton_joints(9);
  // The source turned 100 degrees about Y and walked 1 m along its own facing.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(100 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  P22 a = source * R.transpose(), b = a;
  b.rowwise() += (R * Eigen::Vector3d(0, 0, 1)).transpose();
  const Eigen::MatrixXd fit = fit_keypoints_to_target(as_rows({a, b}), target);
  const P22 f0 = frame(fit, 0), f1 = frame(fit, 1);
  // Frame 0 stands where the source's pelvis is, facing the target's way (+Z).
  CHECK(f0(0, 0) == doctest::Approx(a(0, 0)));
  CHECK(f0(0, 2) == doctest::Approx(a(0, 2)));
  CHECK(fit_detail::heading(f0, "fit") == doctest::Approx(fit_detail::heading(target, "target")).epsilon(1e-9));
  CHECK(std::abs(fit_detail::heading(f0, "fit")) < 1e-9);
  // Frame 1 walked forward along the target's facing (+Z), scaled by the leg-length ratio.
  const double ratio = fit_detail::leg_length(target) / fit_detail::leg_length(source);
  const Eigen::RowVector3d step = f1.row(0) - f0.row(0);
  CHECK(step.z() == doctest::Approx(ratio).epsilon(1e-9));
  CHECK(std::abs(step.x()) < 1e-9);
  for (const P22* f : {&f0, &f1})
    for (int k = 1; k < kNumKeypoints; ++k) {
      const int p = keypoint_parents()[size_t(k)];
      CHECK((f->row(k) - f->row(p)).norm() == doctest::Approx((target.row(k) - target.row(p)).norm()).epsilon(1e-9));
    }
}

TEST_CASE("fit_keypoints_to_target without the turn: the target's bone lengths, the motion's heading") {
  const P22 target = skeleton_joints(2), source = skeleton_joints(9);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(100 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const P22 a = source * R.transpose();
  const P22 f0 = frame(fit_keypoints_to_target(as_rows({a}), target, false), 0);
  CHECK(fit_detail::heading(f0, "fit") == doctest::Approx(fit_detail::heading(a, "source")).epsilon(1e-9));
  CHECK(std::abs(fit_detail::heading(f0, "fit") - fit_detail::heading(target, "target")) > 1.5);  // 100 degrees off the target's
  const auto& parent = keypoint_parents();
  for (int k = 1; k < kNumKeypoints; ++k)
    CHECK((f0.row(k) - f0.row(parent[size_t(k)])).norm() == doctest::Approx((target.row(k) - target.row(parent[size_t(k)])).norm()));
  CHECK(f0(0, 0) == doctest::Approx(a(0, 0)));
}

TEST_CASE("fit_keypoints_to_target: bad input is named") {
  const P22 rest = skeleton_joints(2);
  CHECK_THROWS_WITH_AS(fit_keypoints_to_target(Eigen::MatrixXd::Zero(3, 44), rest), doctest::Contains("66"), std::invalid_argument);
  Eigen::MatrixXd S = as_rows({rest});
  S(0, 5) = NAN;
  CHECK_THROWS_WITH_AS(fit_keypoints_to_target(S, rest), doctest::Contains("NaN"), std::invalid_argument);
  P22 flat = rest;
  flat.col(0).setZero(), flat.col(2).setZero();  // every keypoint on one vertical line: no facing
  CHECK_THROWS_WITH_AS(fit_keypoints_to_target(as_rows({rest}), flat), doctest::Contains("left-right"), std::invalid_argument);
}

TEST_CASE("fit_keypoints_relative: the motion itself from its own rest, the target's rest at the motion's rest") {
  const P22 source = skeleton_joints(9), target = skeleton_joints(2);
  Eigen::Matrix3d R;
  const P22 moved = forearm_swung_and_walked(source, R);
  const Eigen::MatrixXd S = as_rows({source, moved});
  CHECK((fit_keypoints_relative(S, source, source) - S).cwiseAbs().maxCoeff() < 1e-12);  // its own rest: the motion
  const Eigen::MatrixXd fit = fit_keypoints_relative(S, source, target);
  const P22 f0 = frame(fit, 0), f1 = frame(fit, 1);
  CHECK((f0 - target).cwiseAbs().maxCoeff() < 1e-12);  // the motion's rest: the target's rest
  // the target's forearm swung the same 60 degrees, its other bones as at rest, the pelvis walked
  const Eigen::RowVector3d fore = f1.row(20) - f1.row(18), rest_fore = target.row(20) - target.row(18);
  CHECK((fore - rest_fore * R.transpose()).norm() < 1e-9);
  const double ratio = fit_detail::body_size(target) / fit_detail::body_size(source);
  CHECK((f1.row(0) - target.row(0) - Eigen::RowVector3d(0, 0, 0.3 * ratio)).norm() < 1e-12);
  // the same body annotated otherwise (its hip keypoints 3 cm out and down, on the surface, as an
  // annotation puts them; the legs' lengths 2% and more apart) keeps the motion's stride within 1%
  P22 surface = source;
  for (int k : {1, 2}) surface.row(k) += Eigen::RowVector3d(k == 1 ? 0.03 : -0.03, -0.03, 0);  // metres, left +X
  REQUIRE(std::abs(fit_detail::leg_length(surface) / fit_detail::leg_length(source) - 1) > 0.02);
  CHECK(frame(fit_keypoints_relative(S, source, surface), 1)(0, 2) - surface(0, 2) == doctest::Approx(0.3).epsilon(0.01));
  for (int k : {4, 7, 12, 15, 16, 19})
    CHECK((f1.row(k) - f1.row(keypoint_parents()[size_t(k)]) - (target.row(k) - target.row(keypoint_parents()[size_t(k)]))).norm() < 1e-9);
  // a keypoint on its parent (zero-length bone) keeps the target's rest bone, turned with its parent
  P22 folded = moved;
  folded.row(21) = folded.row(19);  // the right wrist on the right elbow
  const P22 g = frame(fit_keypoints_relative(as_rows({folded}), source, target), 0);
  CHECK((g.row(21) - g.row(19)).norm() == doctest::Approx((target.row(21) - target.row(19)).norm()));
  // turned: a motion whose rest pose faces -X walks along its facing; the target (facing +Z) walks along +Z
  const Eigen::Matrix3d away = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const P22 turned_rest = source * away.transpose();
  const Eigen::RowVector3d facing = (away * Eigen::Vector3d::UnitZ()).transpose();
  P22 stepped = turned_rest;
  stepped.rowwise() += 0.5 * facing;
  const Eigen::MatrixXd walked = fit_keypoints_relative(as_rows({turned_rest, stepped}), turned_rest, target, true);
  CHECK((frame(walked, 0) - target).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((frame(walked, 1).row(0) - target.row(0) - Eigen::RowVector3d(0, 0, 0.5 * ratio)).norm() < 1e-9);
  CHECK_THROWS_WITH_AS(fit_keypoints_relative(Eigen::MatrixXd::Zero(3, 44), source, target), doctest::Contains("66"), std::invalid_argument);
  Eigen::MatrixXd bad = S;
  bad(1, 7) = INFINITY;
  CHECK_THROWS_WITH_AS(fit_keypoints_relative(bad, source, target), doctest::Contains("NaN or Inf"), std::invalid_argument);
}

TEST_CASE("fit_keypoints_by_joints: keypoints off their joints turn with the bone leaving the joint") {
  const P22 source = skeleton_joints(9), joints = skeleton_joints(2);
  // the target's keypoints 3 cm off its joints, each its own way (as rings and balls on a surface lie)
  P22 keypoints = joints;
  for (int k = 0; k < kNumKeypoints; ++k) keypoints.row(k) += 0.03 * Eigen::RowVector3d(std::sin(k), std::cos(2 * k), std::sin(3 * k + 1)).normalized();
  Eigen::Matrix3d R;
  const Eigen::MatrixXd S = as_rows({source, forearm_swung_and_walked(source, R)});
  const Eigen::MatrixXd fit = fit_keypoints_by_joints(S, source, joints, keypoints);
  CHECK((frame(fit, 0) - keypoints).cwiseAbs().maxCoeff() < 1e-12);  // the motion's rest: the target's rest keypoints
  // the target's joints move as fit_keypoints_relative moves them; each keypoint keeps its offset,
  // turned with the bone leaving its joint: the elbow's and the wrist's with the forearm, the
  // shoulder's with the upper arm, which stays
  const P22 moved_joints = frame(fit_keypoints_relative(S, source, joints), 1), f1 = frame(fit, 1);
  for (int k : {18, 20}) CHECK((f1.row(k) - moved_joints.row(k) - (keypoints.row(k) - joints.row(k)) * R.transpose()).norm() < 1e-9);
  for (int k : {0, 7, 16, 19}) CHECK((f1.row(k) - moved_joints.row(k) - (keypoints.row(k) - joints.row(k))).norm() < 1e-9);
  // onto the keypoints alone the elbow's keypoint would stay with the upper arm, 2 sin(30 deg) x 3 cm off
  const P22 onto_keypoints = frame(fit_keypoints_relative(S, source, keypoints), 1);
  CHECK((onto_keypoints.row(18) - f1.row(18)).norm() == doctest::Approx(0.03).epsilon(0.01));
  // joints where the keypoints are: fit_keypoints_relative
  CHECK((fit_keypoints_by_joints(S, source, keypoints, keypoints) - fit_keypoints_relative(S, source, keypoints)).cwiseAbs().maxCoeff() < 1e-12);
  P22 bad = keypoints;
  bad(3, 1) = NAN;
  CHECK_THROWS_WITH_AS(fit_keypoints_by_joints(S, source, joints, bad), doctest::Contains("fit_keypoints_by_joints"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(fit_keypoints_by_joints(Eigen::MatrixXd::Zero(2, 44), source, joints, keypoints), doctest::Contains("66"),
                       std::invalid_argument);
}

TEST_CASE("fit_keypoints_to_target_by_joints: the target's joints along the motion's bones, its keypoints' offsets turned") {
  const P22 joints = skeleton_joints(2), source = skeleton_joints(9);
  P22 keypoints = joints;  // 3 cm off the joints, each its own way
  for (int k = 0; k < kNumKeypoints; ++k) keypoints.row(k) += 0.03 * Eigen::RowVector3d(std::cos(k), std::sin(2 * k + 1), std::cos(3 * k)).normalized();
  // the target's own skeleton as the motion: its rest, then the left forearm swung 60 degrees
  Eigen::Matrix3d R;
  const Eigen::MatrixXd own = as_rows({joints, forearm_swung_and_walked(joints, R)});
  const Eigen::MatrixXd fit = fit_keypoints_to_target_by_joints(own, joints, keypoints);
  CHECK((frame(fit, 0) - keypoints).cwiseAbs().maxCoeff() < 1e-9);
  const P22 f1 = frame(fit, 1), moved = frame(own, 1);
  for (int k : {18, 20}) CHECK((f1.row(k) - moved.row(k) - (keypoints.row(k) - joints.row(k)) * R.transpose()).norm() < 1e-9);
  for (int k : {0, 3, 9, 16, 19}) CHECK((f1.row(k) - moved.row(k) - (keypoints.row(k) - joints.row(k))).norm() < 1e-9);
  // another skeleton's motion: the target's joints take its bone directions with their own lengths,
  // so the keypoints' offsets survive where fitting the keypoints themselves tilts them onto the
  // motion's bones (the pelvis-to-spine keypoint line set on the joints' line)
  const Eigen::MatrixXd other = as_rows({source});
  const P22 g = frame(fit_keypoints_to_target_by_joints(other, joints, keypoints, false), 0);
  const P22 onto_keypoints = frame(fit_keypoints_to_target(other, keypoints, false), 0);
  const Eigen::RowVector3d spine = g.row(3) - g.row(0), keypoint_spine = onto_keypoints.row(3) - onto_keypoints.row(0);
  CHECK((spine - (keypoints.row(3) - keypoints.row(0))).norm() < 0.2 * (keypoints.row(3) - keypoints.row(0)).norm());
  CHECK((keypoint_spine.normalized() - (source.row(3) - source.row(0)).normalized()).norm() < 1e-9);
  // keypoints at their joints: fit_keypoints_to_target
  CHECK((fit_keypoints_to_target_by_joints(other, keypoints, keypoints) - fit_keypoints_to_target(other, keypoints)).cwiseAbs().maxCoeff() < 1e-12);
  P22 bad = keypoints;
  bad(5, 2) = NAN;
  CHECK_THROWS_WITH_AS(fit_keypoints_to_target_by_joints(other, joints, bad), doctest::Contains("fit_keypoints_to_target_by_joints"), std::invalid_argument);
}

}  // namespace data_fit_motion_test
