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
//
//   fit_keypoints_to_target_by_joints(S, target_joints, target_rest, turn = true) -> T by 66
//     S              a skeleton's joints (mocap: joint centres inside the body)
//     target_joints  22 by 3 the target's joints at rest (joints_from_annotation)
// The same for a motion measured as joints: the target's joints take the motion's bone directions
// with their own lengths, and each keypoint's offset from its joint turns as the bone leaving the
// joint turned from the target's rest (fit_detail::outgoing_bone); frame 0's lowest foot joint keeps
// the motion's height. (Fitted onto the keypoints themselves, a spine keypoint 6 cm behind its joint
// is set on the mocap spine's line: the trunk 6-8 cm off, the arms 10-14, on smf_v2's evaluation sets;
// by the joints 0.7-1.1 cm, eval/probes/README.md.)
//
//   keypoint_frame(S, t) -> 22 by 3, frame t of S
//
//   fit_keypoints_relative(S, source_rest, target_rest, turn = false) -> T by 66
//     source_rest  22 by 3 keypoints of the motion's own rest pose (the pose it is measured from)
//     target_rest  22 by 3 rest keypoints of the target
//     turn         true: the motion first turned about Y (around its rest pelvis) from its rest
//                  pose's facing to the target's
// The motion as it moves away from its rest pose: the pelvis turned as the motion's hips and spine
// turn (a full rotation), then down the keypoint tree each bone turned as its parent did and swung
// (the least rotation) onto the frame's bone, and stretched as the motion's bone stretches; the
// target's rest bones turned and stretched alike; the pelvis moved by the motion's displacement from its rest,
// scaled by the ratio of the two rest poses' body sizes (fit_detail::body_size): the character performs the
// motion from where it stands. (Not the leg lengths: a mocap skeleton's hip joints and an annotation's hip
// keypoints on the surface of one body give legs 3% apart, sd 1.8% over smf_v2's characters, and the
// stride as much; their body sizes agree to 0.6%: a walk of 4 m then ends 2 cm off, not 12.)
// At the source rest pose it is the target's rest pose, whatever the two annotations' (or a mocap
// skeleton's) conventions; with source_rest == target_rest it is the motion.
// For a target standing as the motion's rest pose does (a T-pose character and a mocap clip's
// T-pose frame): a pose of the target's own in its rest is carried into every frame.
//
//   fit_keypoints_by_joints(S, source_rest, target_joints, target_rest, turn = false) -> T by 66
//     S, source_rest  a skeleton's joints (mocap: joint centres inside the body) and its rest pose
//     target_joints   22 by 3 the target's joints at rest (joints_from_annotation)
//     target_rest     22 by 3 its rest keypoints
// A motion measured as joints onto a target's keypoints, which lie off its joints (rings and balls
// of faces on the surface): the target's joints driven as fit_keypoints_relative drives them, each
// keypoint's offset from its joint turned with the bone leaving the joint (fit_detail::outgoing_bone).
// Bones then pivot where the body's do: on smf_v2's evaluation sets the keypoints land 0.35-0.75 cm
// (mean per motion category) from where the character's own annotation puts them, against
// 0.76-1.41 cm for fit_keypoints_relative onto the keypoints (eval/probes/README.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "smf/data/keypoints/keypoint_skinning.hpp"  // KeypointMatrix
#include "smf/geom/rotation_between.hpp"

namespace smf {

// Frame t of a T by 66 keypoint sequence as 22 by 3 (row k = keypoint k).
inline KeypointMatrix keypoint_frame(const Eigen::MatrixXd& S, Eigen::Index t) {
  KeypointMatrix P;
  for (int k = 0; k < kNumKeypoints; ++k) P.row(k) = S.block<1, 3>(t, 3 * k);
  return P;
}

namespace fit_detail {
// The facing of 22 keypoints (row k = keypoint k) as an angle about Y; throws naming `what` if undefined.
inline double heading(const KeypointMatrix& P, const std::string& what) {
  const Eigen::Vector3d across = (P.row(1) - P.row(2) + P.row(16) - P.row(17)).transpose();  // left - right
  Eigen::Vector3d forward = across.cross(Eigen::Vector3d::UnitY());
  forward.y() = 0;
  if (forward.norm() < 1e-9) throw std::invalid_argument(what + " has no left-right direction on the ground");
  return std::atan2(forward.x(), forward.z());
}
// An orthonormal frame (columns) of the pelvis: across the hips (left - right), up the spine
// orthogonalised, forward; the identity where the hips or the spine have no direction.
inline Eigen::Matrix3d pelvis_frame(const KeypointMatrix& P) {
  const Eigen::Vector3d across = (P.row(1) - P.row(2)).transpose(), up = (P.row(3) - P.row(0)).transpose();
  if (across.norm() < 1e-9) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d x = across.normalized(), y = up - up.dot(x) * x;
  if (y.norm() < 1e-9) return Eigen::Matrix3d::Identity();
  Eigen::Matrix3d F;
  F << x, y.normalized(), x.cross(y.normalized());
  return F;
}
inline double leg_length(const KeypointMatrix& P) {
  return 0.5 * ((P.row(1) - P.row(4)).norm() + (P.row(4) - P.row(7)).norm() + (P.row(2) - P.row(5)).norm() + (P.row(5) - P.row(8)).norm());
}
// The size of a body standing: the rms distance of its trunk's, legs' and head's keypoints (the
// arms left out: two rest poses hold them differently) from their mean. Each keypoint's few cm of
// convention (a joint, a ring's or a patch's centroid) averages out over the 14, where a bone's
// length takes two of them whole.
inline double body_size(const KeypointMatrix& P) {
  constexpr std::array<int, 14> body = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 15};
  Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
  for (int k : body) mean += P.row(k);
  mean /= double(body.size());
  double sum = 0;
  for (int k : body) sum += (P.row(k) - mean).squaredNorm();
  return std::sqrt(sum / double(body.size()));
}
// The bone a keypoint's faces turn with when it is driven by its joint: the one leaving the joint
// along the limb or spine (the pelvis: the root's own turn; an extremity: the bone ending there).
inline const std::array<int, kNumKeypoints>& outgoing_bone() {
  static const std::array<int, kNumKeypoints> bone = {0, 4, 5, 6, 7, 8, 9, 10, 11, 12, 10, 11, 15, 16, 17, 15, 18, 19, 20, 21, 20, 21};
  return bone;
}
// fit_keypoints_to_target and fit_keypoints_to_target_by_joints: the target's joints (its keypoints,
// for the first) along the motion's bones, each keypoint's offset from its joint turned as the bone
// leaving the joint turned from the target's rest.
inline Eigen::MatrixXd to_target(const Eigen::MatrixXd& S, const KeypointMatrix& target_joints, const KeypointMatrix& target_rest, bool turn,
                                 const std::string& what) {
  if (S.cols() != 3 * kNumKeypoints) throw std::invalid_argument(what + ": expected T by 66 3D keypoints, got " + std::to_string(S.cols()) + " columns");
  if (S.rows() == 0) return S;
  if (!S.allFinite() || !target_joints.allFinite() || !target_rest.allFinite()) throw std::invalid_argument(what + ": keypoints hold NaN or Inf");
  const KeypointMatrix first = keypoint_frame(S, 0);
  const double angle = turn ? heading(target_joints, what + ": the target's rest pose") - heading(first, what + ": the motion's frame 0") : 0.0;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double source_leg = leg_length(first);
  const double ratio = source_leg > 1e-9 ? leg_length(target_joints) / source_leg : 1.0;
  const Eigen::RowVector3d p0 = first.row(0);
  const Eigen::Matrix3d rest_frame = pelvis_frame(target_joints);
  const auto& parent = keypoint_parents();
  const auto& bone = outgoing_bone();
  Eigen::MatrixXd out(S.rows(), S.cols());
  double lowest_joint = 1e300;  // frame 0's lowest ankle or foot joint
  std::array<Eigen::Matrix3d, kNumKeypoints> bone_turn;  // each bone's rotation from the target's rest
  for (Eigen::Index t = 0; t < S.rows(); ++t) {
    const KeypointMatrix P = keypoint_frame(S, t);
    KeypointMatrix Q, Pt;
    for (int k = 0; k < kNumKeypoints; ++k) Pt.row(k) = (P.row(k) - p0) * R.transpose();  // turned about frame 0's pelvis
    Q.row(0) = p0 + ratio * Pt.row(0);
    bone_turn[0] = pelvis_frame(Pt) * rest_frame.transpose();
    for (int k = 1; k < kNumKeypoints; ++k) {
      const int p = parent[size_t(k)];
      const Eigen::Vector3d b = (Pt.row(k) - Pt.row(p)).transpose(), rest_bone = (target_joints.row(k) - target_joints.row(p)).transpose();
      const bool defined = b.norm() > 1e-9 && rest_bone.norm() > 1e-9;
      bone_turn[size_t(k)] = defined ? Eigen::Matrix3d(rotation_between(bone_turn[size_t(p)] * rest_bone, b) * bone_turn[size_t(p)]) : bone_turn[size_t(p)];
      Q.row(k) = Q.row(p) + (b.norm() > 1e-9 ? Eigen::RowVector3d(b.normalized().transpose() * rest_bone.norm()) : Eigen::RowVector3d(rest_bone.transpose() * R.transpose()));
    }
    if (t == 0)
      for (int k : {7, 8, 10, 11}) lowest_joint = std::min(lowest_joint, Q(k, 1));
    for (int k = 0; k < kNumKeypoints; ++k)
      out.block<1, 3>(t, 3 * k) = Q.row(k) + (target_rest.row(k) - target_joints.row(k)) * bone_turn[size_t(bone[size_t(k)])].transpose();
  }
  // Feet on the motion's ground: frame 0's lowest ankle or foot joint keeps its height.
  double before = 1e300;
  for (int k : {7, 8, 10, 11}) before = std::min(before, first(k, 1));
  for (int k = 0; k < kNumKeypoints; ++k) out.col(3 * k + 1).array() += before - lowest_joint;
  return out;
}
}  // namespace fit_detail

inline Eigen::MatrixXd fit_keypoints_to_target(const Eigen::MatrixXd& S, const KeypointMatrix& target_rest, bool turn = true) {
  return fit_detail::to_target(S, target_rest, target_rest, turn, "fit_keypoints_to_target");
}

inline Eigen::MatrixXd fit_keypoints_to_target_by_joints(const Eigen::MatrixXd& S, const KeypointMatrix& target_joints, const KeypointMatrix& target_rest,
                                                         bool turn = true) {
  return fit_detail::to_target(S, target_joints, target_rest, turn, "fit_keypoints_to_target_by_joints");
}

namespace fit_detail {
// fit_keypoints_relative and fit_keypoints_by_joints: the target's joints (its keypoints, for the
// first) turned and stretched as the motion's bones turn from its rest, each keypoint's offset from
// its joint turned with the bone leaving the joint.
inline Eigen::MatrixXd relative(const Eigen::MatrixXd& S, const KeypointMatrix& source_rest_in, const KeypointMatrix& target_joints,
                                const KeypointMatrix& target_rest, bool turn, const std::string& what) {
  if (S.cols() != 3 * kNumKeypoints) throw std::invalid_argument(what + ": expected T by 66 3D keypoints, got " + std::to_string(S.cols()) + " columns");
  if (!S.allFinite() || !source_rest_in.allFinite() || !target_joints.allFinite() || !target_rest.allFinite())
    throw std::invalid_argument(what + ": keypoints hold NaN or Inf");
  const double angle = turn ? heading(target_joints, what + ": the target's rest pose") - heading(source_rest_in, what + ": the motion's rest pose") : 0.0;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::RowVector3d c = source_rest_in.row(0);
  auto turned = [&](const KeypointMatrix& P) -> KeypointMatrix { return ((P.rowwise() - c) * R.transpose()).rowwise() + c; };
  const KeypointMatrix source_rest = turned(source_rest_in);
  const double source_size = body_size(source_rest);
  const double ratio = source_size > 1e-9 ? body_size(target_joints) / source_size : 1.0;
  const Eigen::Matrix3d rest_frame = pelvis_frame(source_rest);
  const auto& parent = keypoint_parents();
  const auto& bone = outgoing_bone();
  Eigen::MatrixXd out(S.rows(), S.cols());
  std::array<Eigen::Matrix3d, kNumKeypoints> bone_turn;  // each bone's rotation in this frame
  for (Eigen::Index t = 0; t < S.rows(); ++t) {
    const KeypointMatrix P = turned(keypoint_frame(S, t));
    KeypointMatrix Q;
    Q.row(0) = target_joints.row(0) + ratio * (P.row(0) - source_rest.row(0));
    bone_turn[0] = pelvis_frame(P) * rest_frame.transpose();  // the hips' and spine's turn, twist included
    for (int k = 1; k < kNumKeypoints; ++k) {
      const int p = parent[size_t(k)];
      const Eigen::Vector3d s0 = (source_rest.row(k) - source_rest.row(p)).transpose();
      const Eigen::Vector3d s = (P.row(k) - P.row(p)).transpose();
      const Eigen::Vector3d v0 = (target_joints.row(k) - target_joints.row(p)).transpose();
      // the parent's turn, then the least swing that lays the bone along the frame's; a zero-length
      // bone, at rest or now, turns with its parent and keeps its length
      const Eigen::Matrix3d& base = bone_turn[size_t(p)];
      const bool defined = s0.norm() > 1e-9 && s.norm() > 1e-9;
      bone_turn[size_t(k)] = defined ? Eigen::Matrix3d(rotation_between(base * s0, s) * base) : base;
      const double stretch = defined ? s.norm() / s0.norm() : 1.0;
      Q.row(k) = Q.row(p) + stretch * (bone_turn[size_t(k)] * v0).transpose();
    }
    for (int k = 0; k < kNumKeypoints; ++k)
      out.block<1, 3>(t, 3 * k) = Q.row(k) + (target_rest.row(k) - target_joints.row(k)) * bone_turn[size_t(bone[size_t(k)])].transpose();
  }
  return out;
}
}  // namespace fit_detail

inline Eigen::MatrixXd fit_keypoints_relative(const Eigen::MatrixXd& S, const KeypointMatrix& source_rest, const KeypointMatrix& target_rest,
                                              bool turn = false) {
  return fit_detail::relative(S, source_rest, target_rest, target_rest, turn, "fit_keypoints_relative");
}

inline Eigen::MatrixXd fit_keypoints_by_joints(const Eigen::MatrixXd& S, const KeypointMatrix& source_rest, const KeypointMatrix& target_joints,
                                               const KeypointMatrix& target_rest, bool turn = false) {
  return fit_detail::relative(S, source_rest, target_joints, target_rest, turn, "fit_keypoints_by_joints");
}

}  // namespace smf
