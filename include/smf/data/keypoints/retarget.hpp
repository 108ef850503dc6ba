#pragma once
// Mocap retargeting: a BVH clip's joint rotations transferred onto a procedural skeleton through
// a keypoint -> BVH joint map (bvh_keypoints.hpp), with the rest-pose difference accounted for.
//
// Keypoint k is driven by the BVH joint b(k) whose rotation places k's chain child (the parent of
// the child's mapped joint), the pelvis by the BVH root, a chain end by its own joint. A rest
// alignment A_k turns the BVH rest bone direction into ours (for the pelvis, the best rotation of
// its three child directions), and our global rotation is Q_k = G_b(k) A_k^T: our bone then points
// where the BVH bone points in every frame, whatever the two rest poses. Root motion is the BVH
// root's, scaled by the ratio of leg lengths (which also converts the units).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/formats/bvh.hpp"
#include "smf/data/keypoints/bvh_keypoints.hpp"
#include "smf/data/keypoints/keypoints.hpp"
#include "smf/data/synth/motion.hpp"
#include "smf/data/synth/skeleton.hpp"
#include "smf/geom/rotation_between.hpp"

namespace smf {

// clip    BVH clip (resample() it to the wanted fps first)
// map     keypoint -> BVH joints; all 22 must be mapped
// skel    target skeleton
// start, frames  the window of the clip to transfer (frames < 0: to the end)
inline Motion retarget_bvh(const BvhClip& clip, const BvhJointMap& map, const Skeleton& skel, int start = 0, int frames = -1) {
  if (clip.num_frames() == 0) throw std::invalid_argument("retarget_bvh: the clip has no frames");
  if (frames < 0) frames = clip.num_frames() - start;
  if (start < 0 || frames < 1 || start + frames > clip.num_frames())
    throw std::invalid_argument("retarget_bvh: window [" + std::to_string(start) + ", " + std::to_string(start + frames) +
                                ") outside the clip's " + std::to_string(clip.num_frames()) + " frames");
  const auto& chain = keypoint_chain_children();
  const auto& parent = keypoint_parents();
  std::array<std::vector<int>, kNumKeypoints> joints;
  for (int k = 0; k < kNumKeypoints; ++k) {
    if (map.joints[size_t(k)].empty())
      throw std::invalid_argument("retarget_bvh: the joint map leaves keypoint '" + keypoint_names()[size_t(k)] + "' unmapped");
    for (const auto& n : map.joints[size_t(k)]) {
      const int j = find_bvh_joint(clip, n);
      if (j < 0) throw std::invalid_argument("retarget_bvh: the clip has no joint '" + n + "' (mapped to " + keypoint_names()[size_t(k)] + ")");
      joints[size_t(k)].push_back(j);
    }
  }
  auto keypoints_of = [&](const Eigen::MatrixXd& P) {
    Eigen::Matrix<double, kNumKeypoints, 3> K;
    for (int k = 0; k < kNumKeypoints; ++k) {
      K.row(k).setZero();
      for (int j : joints[size_t(k)]) K.row(k) += P.row(j) / double(joints[size_t(k)].size());
    }
    return K;
  };
  const Eigen::MatrixXd rest_all = bvh_rest_positions(clip);
  const Eigen::Matrix<double, kNumKeypoints, 3> rest = keypoints_of(rest_all);
  const auto& J = skel.joints;

  std::array<int, kNumKeypoints> driver;
  std::array<Eigen::Matrix3d, kNumKeypoints> align;
  for (int k = 0; k < kNumKeypoints; ++k) {
    const int c = chain[size_t(k)];
    if (k == 0) {
      driver[0] = joints[0][0];
      // Kabsch: the rotation taking the BVH pelvis-to-{hips, spine1} directions onto ours.
      Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
      for (int ch : {1, 2, 3}) {
        const Eigen::Vector3d w = (rest.row(ch) - rest.row(0)).transpose().normalized();
        const Eigen::Vector3d u = (J.row(ch) - J.row(0)).transpose().normalized();
        H += u * w.transpose();
      }
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
      D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
      align[0] = svd.matrixU() * D * svd.matrixV().transpose();
    } else if (c >= 0) {
      const int b = clip.joints[size_t(joints[size_t(c)][0])].parent;
      driver[size_t(k)] = b >= 0 ? b : joints[size_t(k)][0];
      const Eigen::Vector3d w = (rest.row(c) - rest.row(k)).transpose(), u = (J.row(c) - J.row(k)).transpose();
      if (w.norm() < 1e-9 || u.norm() < 1e-9)
        throw std::invalid_argument("retarget_bvh: zero-length rest bone at keypoint '" + keypoint_names()[size_t(k)] + "'");
      align[size_t(k)] = rotation_between(w, u);
    } else {
      driver[size_t(k)] = joints[size_t(k)][0];
      align[size_t(k)] = align[size_t(parent[size_t(k)])];
    }
  }
  const double bvh_leg = (rest.row(1) - rest.row(4)).norm() + (rest.row(4) - rest.row(7)).norm();
  if (bvh_leg < 1e-9) throw std::invalid_argument("retarget_bvh: the clip's rest legs have zero length");
  const double scale = skel.leg_length() / bvh_leg;
  const double standing = rest(0, 1) - rest_all.col(1).minCoeff();  // BVH pelvis height over its lowest joint

  Motion m;
  m.source = "bvh";
  m.category = "mocap";
  m.fps = clip.fps();
  m.poses.resize(size_t(frames));
  Eigen::Vector3d start_root = Eigen::Vector3d::Zero();
  for (int t = 0; t < frames; ++t) {
    const BvhPose bp = bvh_forward_kinematics(clip, start + t);
    const Eigen::Vector3d root = keypoints_of(bp.position).row(0).transpose();
    if (t == 0) start_root = root;
    std::array<Eigen::Matrix3d, kNumKeypoints> Q;
    Pose& p = m.poses[size_t(t)];
    for (int k = 0; k < kNumKeypoints; ++k) {
      Q[size_t(k)] = bp.rotation[size_t(driver[size_t(k)])] * align[size_t(k)].transpose();
      p.rotation[size_t(k)] = k == 0 ? Q[0] : Eigen::Matrix3d(Q[size_t(parent[size_t(k)])].transpose() * Q[size_t(k)]);
    }
    p.root_translation = Eigen::Vector3d(scale * (root.x() - start_root.x()), scale * (root.y() - standing),
                                         scale * (root.z() - start_root.z()));
  }
  return m;
}

}  // namespace smf
