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
  // a motion: the source's left forearm (elbow 18 -> wrist 20) swung 60 degrees up (about an axis
  // across it: the minimal rotation is that one), walked 0.3 m
  P22 moved = source;
  const Eigen::Vector3d axis = Eigen::Vector3d(source.row(20) - source.row(18)).cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(60 * M_PI / 180, axis).toRotationMatrix();
  moved.row(20) = source.row(18) + (source.row(20) - source.row(18)) * R.transpose();
  moved.rowwise() += Eigen::RowVector3d(0, 0, 0.3);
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

}  // namespace data_fit_motion_test
