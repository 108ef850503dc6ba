#pragma once
// How far the radius rule's keypoints move when their joints move, per unit of the move: the
// largest of the six moves by `step` along the axes, each ball by the rule at its moved joint
// (depth_radii). A ball that reaches across the body and grazes a far surface (the trunk's, at the
// belly) takes or drops many faces for a small move, so its keypoint jumps when the joint found lies
// a little off: on A-poses of seeds 41-80 under `annotate --auto`, keypoints moving 3 or more per
// unit held 16 of the 19 errors over 4 cm (eval/probes/sensitivity.cpp).
//   keypoint_sensitivity(V, F, joints, scale, pad, step, used = {}) -> 22 ratios (0: the faces stay)
//     V #V by 3, F #F by 3 faces, joints 22 by 3; scale, pad and used as depth_radii's; step > 0,
//     in the mesh's units
#include <array>
#include <stdexcept>
#include <vector>

#include "smf/data/keypoints/keypoint_annotation.hpp"

namespace smf {

inline std::array<double, kNumKeypoints> keypoint_sensitivity(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixXd& joints,
                                                              double scale, double pad, double step, const std::vector<char>& used = {}) {
  if (!(step > 0)) throw std::invalid_argument("keypoint_sensitivity: step must be > 0");
  auto keypoints_at = [&](const Eigen::MatrixXd& J) {
    return keypoint_positions(V, F, annotation_from_joints(V, F, J, depth_radii(V, J, scale, pad, used)));
  };
  const Eigen::MatrixXd P = keypoints_at(joints);  // 22 by 3
  std::array<double, kNumKeypoints> ratio{};
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {-1.0, 1.0}) {
      Eigen::MatrixXd moved = joints;
      moved.col(axis).array() += sign * step;
      const Eigen::VectorXd shift = (keypoints_at(moved) - P).rowwise().norm();
      for (int k = 0; k < kNumKeypoints; ++k) ratio[size_t(k)] = std::max(ratio[size_t(k)], shift(k) / step);
    }
  return ratio;
}

}  // namespace smf
