#pragma once
// A 3D keypoint motion brought to a target character: the motion's bone directions with the
// target's bone lengths, and its initial heading turned to the target's facing.
//
//   fit_keypoints_to_target(S, target_rest, turn = true) -> T by 66
//     S            T by 66 keypoints of the motion (keypoints.hpp layout, Y up)
//     target_rest  22 by 3 rest keypoints of the target (its annotation on its rest mesh), same units
//     turn         false: the motion keeps its own heading (an evaluation against meshes that kept it)
// Heading: a body's facing is (left - right) x up over the hips and shoulders, on the ground
// plane; every frame is turned about Y (around frame 0's pelvis) by the angle from the motion's
// frame-0 facing to the target's. Proportions: from the pelvis out along the keypoint tree, each
// keypoint sits at its parent plus the target's rest bone length along the motion's (turned) bone
// direction; a zero-length bone of the motion takes the target's rest direction (turned with its
// parent's chain). The pelvis path is the motion's, its displacements from frame 0 scaled by the
// ratio of the target's to the motion's leg length (hip to ankle), and the whole motion is shifted
// vertically so frame 0's lowest foot keypoint stays where the motion had it.
// Mocap played on a character of other proportions then neither stretches its limbs nor faces away.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "smf/data/keypoints/keypoint_skinning.hpp"  // KeypointMatrix

namespace smf {

namespace fit_detail {
// The facing of 22 keypoints (row k = keypoint k) as an angle about Y; throws if undefined.
inline double heading(const KeypointMatrix& P, const std::string& what) {
  const Eigen::Vector3d across = (P.row(1) - P.row(2) + P.row(16) - P.row(17)).transpose();  // left - right
  Eigen::Vector3d forward = across.cross(Eigen::Vector3d::UnitY());
  forward.y() = 0;
  if (forward.norm() < 1e-9) throw std::invalid_argument("fit_keypoints_to_target: " + what + " has no left-right direction on the ground");
  return std::atan2(forward.x(), forward.z());
}
inline double leg_length(const KeypointMatrix& P) {
  return 0.5 * ((P.row(1) - P.row(4)).norm() + (P.row(4) - P.row(7)).norm() + (P.row(2) - P.row(5)).norm() + (P.row(5) - P.row(8)).norm());
}
}  // namespace fit_detail

inline Eigen::MatrixXd fit_keypoints_to_target(const Eigen::MatrixXd& S, const KeypointMatrix& target_rest, bool turn = true) {
  if (S.cols() != 3 * kNumKeypoints)
    throw std::invalid_argument("fit_keypoints_to_target: expected T by 66 3D keypoints, got " + std::to_string(S.cols()) + " columns");
  if (S.rows() == 0) return S;
  if (!S.allFinite() || !target_rest.allFinite()) throw std::invalid_argument("fit_keypoints_to_target: keypoints hold NaN or Inf");
  auto frame = [&](Eigen::Index t) {
    KeypointMatrix P;
    for (int k = 0; k < kNumKeypoints; ++k) P.row(k) = S.block<1, 3>(t, 3 * k);
    return P;
  };
  const KeypointMatrix first = frame(0);
  const double angle = turn ? fit_detail::heading(target_rest, "the target's rest pose") - fit_detail::heading(first, "the motion's frame 0") : 0.0;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double source_leg = fit_detail::leg_length(first);
  const double ratio = source_leg > 1e-9 ? fit_detail::leg_length(target_rest) / source_leg : 1.0;
  const Eigen::RowVector3d p0 = first.row(0);
  const auto& parent = keypoint_parents();
  Eigen::MatrixXd out(S.rows(), S.cols());
  for (Eigen::Index t = 0; t < S.rows(); ++t) {
    const KeypointMatrix P = frame(t);
    KeypointMatrix Q;
    Q.row(0) = p0 + ratio * ((P.row(0) - p0) * R.transpose());
    for (int k = 1; k < kNumKeypoints; ++k) {
      const int p = parent[size_t(k)];
      const Eigen::RowVector3d bone = (P.row(k) - P.row(p)) * R.transpose();
      const Eigen::RowVector3d rest_bone = target_rest.row(k) - target_rest.row(p);
      Q.row(k) = Q.row(p) + (bone.norm() > 1e-9 ? Eigen::RowVector3d(bone.normalized() * rest_bone.norm()) : Eigen::RowVector3d(rest_bone * R.transpose()));
    }
    for (int k = 0; k < kNumKeypoints; ++k) out.block<1, 3>(t, 3 * k) = Q.row(k);
  }
  // Feet on the motion's ground: frame 0's lowest ankle or foot keypoint keeps its height.
  double before = 1e300, after = 1e300;
  for (int k : {7, 8, 10, 11}) before = std::min(before, first(k, 1)), after = std::min(after, out(0, 3 * k + 1));
  for (int k = 0; k < kNumKeypoints; ++k) out.col(3 * k + 1).array() += before - after;
  return out;
}

}  // namespace smf
