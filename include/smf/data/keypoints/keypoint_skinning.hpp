#pragma once
// KeypointSkinning: linear blend skinning driven by the 22 keypoints alone, with no rig. It is the
// method a user would otherwise reach for (the baseline of every evaluation table), and the prior
// whose Jacobians SMF's deformation module corrects (SmfConfig::deformation_prior = "skinning").
//
// The skeleton is the keypoint tree (keypoint_parents) at the rest keypoints, which come from the
// annotation on the rest mesh. Joint j drives the bones to its children (a leaf: a stub continuing
// its parent bone), with data/synth/skinning.hpp's weights (inverse distance^4 to the bones, smoothed
// over the mesh, 4 largest; with bones_seen only the bones a vertex sees through the body). Per frame, from the keypoints g alone:
//   a joint with 2+ children (pelvis, spine3): the rotation that best aligns its rest child
//     directions with the current ones (Kabsch): this carries the body's heading and lean;
//   a joint with 1 child: the minimal rotation taking R_parent * (rest bone) onto the current bone,
//     composed with R_parent (keypoints do not say how a limb twists: it inherits its parent's);
//   a leaf: its parent's rotation;
// and vertex x goes to sum_j w_j (R_j (x - r_j) + g_j). Held at the rest keypoints it returns
// the rest mesh exactly. A zero-length bone (a keypoint on its parent, as a quadruped's ankle and
// foot can be) gives no direction: its joint keeps its parent's rotation.
//
// 2D keypoints (x, y) say nothing about depth; lift_keypoints() gives each bone the depth offset
// that keeps its rest length, with the sign of its rest depth offset (exact at the rest pose).
//
//   KeypointSkinning ks(rest, annotation);
//   ks.deform(g)          #V by 3, g = 66 values (22 x 3, keypoints.hpp layout)
//   ks.lift(g2)           22 by 3 from 44 values (2D)
//   ks.face_weights()     #F by 22, the mean of each face's vertex weights
//   ks.set_weights(W)     other weights (#V by 22), e.g. learned ones; ks.with_own_weights() undoes it
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/keypoints/keypoints.hpp"
#include "smf/data/synth/skinning.hpp"
#include "smf/geom/winding_number.hpp"
#include "smf/geom/rotation_between.hpp"

namespace smf {

using KeypointMatrix = Eigen::Matrix<double, kNumKeypoints, 3>;  // 22 by 3

// Global joint rotations of the keypoint tree posed at g, against the rest keypoints r.
inline std::array<Eigen::Matrix3d, kNumKeypoints> keypoint_rotations(const KeypointMatrix& r, const KeypointMatrix& g) {
  const auto& parent = keypoint_parents();
  std::array<std::vector<int>, kNumKeypoints> children;
  for (int k = 1; k < kNumKeypoints; ++k) children[size_t(parent[size_t(k)])].push_back(k);
  std::array<Eigen::Matrix3d, kNumKeypoints> R;
  for (int j = 0; j < kNumKeypoints; ++j) {  // parents precede children in SMPL order
    const Eigen::Matrix3d up = parent[size_t(j)] < 0 ? Eigen::Matrix3d::Identity() : R[size_t(parent[size_t(j)])];
    const auto& ch = children[size_t(j)];
    if (ch.size() >= 2) {
      Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
      for (int c : ch) {
        const Eigen::Vector3d a = (r.row(c) - r.row(j)).transpose(), b = (g.row(c) - g.row(j)).transpose();
        if (a.norm() > 1e-12 && b.norm() > 1e-12) H += b.normalized() * a.normalized().transpose();
      }
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
      D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
      R[size_t(j)] = svd.matrixU() * D * svd.matrixV().transpose();
    } else if (ch.size() == 1) {
      const Eigen::Vector3d a = up * (r.row(ch[0]) - r.row(j)).transpose(), b = (g.row(ch[0]) - g.row(j)).transpose();
      R[size_t(j)] = a.norm() > 1e-12 && b.norm() > 1e-12 ? Eigen::Matrix3d(rotation_between(a, b) * up)
                                                          : up;
    } else {
      R[size_t(j)] = up;
    }
  }
  return R;
}

class KeypointSkinning {
 public:
  KeypointSkinning() = default;
  // rest  the mesh in its rest pose; a  its keypoint annotation (faces of rest); bones_seen: see below
  KeypointSkinning(const Mesh& rest, const KeypointAnnotation& a, bool bones_seen = false)
      : KeypointSkinning(rest, KeypointMatrix(keypoint_positions(rest, a)), bones_seen) {}
  // rest_keypoints  22 by 3, in the mesh's frame. bones_seen: a vertex weights only the bones it
  // sees through the body, as the generator's skinning does with its solid (an inner thigh does not
  // follow the other leg); the mesh's generalized winding number (geom/winding_number.hpp) is the
  // solid, so that open seams and overlapping parts are inside too. Otherwise every bone near it.
  KeypointSkinning(const Mesh& rest, const KeypointMatrix& rest_keypoints, bool bones_seen = false)
      : rest_V_(rest.V), F_(rest.F), bones_seen_(bones_seen) {
    skeleton_.joints = rest_keypoints;
    if (!rest_keypoints.allFinite()) throw std::invalid_argument("KeypointSkinning: rest keypoints hold NaN or Inf");
    if (bones_seen) {
      const WindingNumber wn(rest.V, rest.F);
      own_W_ = skinning_weights(rest, skeleton_, [&wn](const Eigen::Vector3d& p) { return 0.5 - wn(p); });
    } else {
      own_W_ = skinning_weights(rest, skeleton_);
    }
    W_ = own_W_;
  }
  // The same skinning with the weights it computed itself (after set_weights: before it).
  KeypointSkinning with_own_weights() const {
    KeypointSkinning ks = *this;
    ks.W_ = own_W_;
    return ks;
  }

  // g  66 values (22 keypoints x 3) of one frame -> #V by 3
  template <class S>
  Eigen::MatrixXd deform(const S* g) const { return deform(posed_keypoints(g, 3)); }
  Eigen::MatrixXd deform(const KeypointMatrix& g) const {
    if (!g.allFinite()) throw std::invalid_argument("KeypointSkinning: keypoints hold NaN or Inf");
    PosedSkeleton posed;
    posed.rotation = keypoint_rotations(skeleton_.joints, g);
    posed.joints = g;
    return linear_blend_skinning(rest_V_, W_, skeleton_, posed);
  }

  // g2  44 values (22 keypoints x 2: x, y) -> 22 by 3: z from the rest bone lengths and depth signs,
  // the pelvis at its rest depth.
  template <class S>
  KeypointMatrix lift(const S* g2) const {
    const auto& parent = keypoint_parents();
    const KeypointMatrix& r = skeleton_.joints;
    KeypointMatrix P;
    for (int k = 0; k < kNumKeypoints; ++k) {
      P(k, 0) = double(g2[2 * k]), P(k, 1) = double(g2[2 * k + 1]);
      if (k == 0) {
        P(0, 2) = r(0, 2);
        continue;
      }
      const int p = parent[size_t(k)];
      const double L2 = (r.row(k) - r.row(p)).squaredNorm();
      const double xy2 = (P.row(k).head<2>() - P.row(p).head<2>()).squaredNorm();
      const double dz_rest = r(k, 2) - r(p, 2);
      P(k, 2) = P(p, 2) + (dz_rest < 0 ? -1.0 : 1.0) * std::sqrt(std::max(L2 - xy2, 0.0));
    }
    return P;
  }

  // One frame of D-dimensional keypoints as 22 by 3 (D = 2 lifted).
  template <class S>
  KeypointMatrix posed_keypoints(const S* g, int D) const {
    if (D == 2) return lift(g);
    if (D != 3) throw std::invalid_argument("KeypointSkinning: keypoints must be 2D or 3D, got " + std::to_string(D) + "D");
    KeypointMatrix P;
    for (int k = 0; k < kNumKeypoints; ++k)
      for (int c = 0; c < 3; ++c) P(k, c) = double(g[3 * k + c]);
    return P;
  }
  // One frame of D-dimensional keypoints (D = 2 lifted) -> #V by 3.
  template <class S>
  Eigen::MatrixXd deform(const S* g, int D) const { return deform(posed_keypoints(g, D)); }

  // Replaces the weights (#V by 22, rows summing to 1), e.g. by learned ones (model/skinning_weight_net.hpp).
  void set_weights(const Eigen::MatrixXd& W) {
    if (W.rows() != rest_V_.rows() || W.cols() != kNumKeypoints)
      throw std::invalid_argument("KeypointSkinning::set_weights: weights are " + std::to_string(W.rows()) + "x" + std::to_string(W.cols()) +
                                  ", expected " + std::to_string(rest_V_.rows()) + "x22");
    for (Eigen::Index v = 0; v < W.rows(); ++v)
      if (!W.row(v).allFinite() || (W.row(v).array() < 0).any() || std::abs(W.row(v).sum() - 1) > 1e-4)
        throw std::invalid_argument("KeypointSkinning::set_weights: row " + std::to_string(v) + " is not finite, non-negative and summing to 1");
    W_ = W;
  }

  const Eigen::MatrixXd& weights() const { return W_; }  // #V by 22
  bool bones_seen() const { return bones_seen_; }
  const KeypointMatrix& rest_keypoints() const { return skeleton_.joints; }
  const Skeleton& skeleton() const { return skeleton_; }  // the keypoint tree at the rest keypoints
  const Eigen::MatrixXd& rest_vertices() const { return rest_V_; }
  Eigen::MatrixXd face_weights() const {                 // #F by 22
    Eigen::MatrixXd Wf(F_.rows(), kNumKeypoints);
    for (Eigen::Index f = 0; f < F_.rows(); ++f) Wf.row(f) = (W_.row(F_(f, 0)) + W_.row(F_(f, 1)) + W_.row(F_(f, 2))) / 3.0;
    return Wf;
  }

 private:
  Eigen::MatrixXd rest_V_;
  Eigen::MatrixXi F_;
  Skeleton skeleton_;
  bool bones_seen_ = false;
  Eigen::MatrixXd own_W_, W_;
};

}  // namespace smf
