#pragma once
// joints_from_annotation(V, F, annotation) -> where each keypoint's joint lies inside the body, read
// back from its faces by the depth-radius rule (joint_from_faces, searched inside the body about the keypoint), the
// rule that made the generated characters', `annotate --auto`'s and `--from`'s annotations. A keypoint
// whose faces are no ball of the rule (a hand annotation's patch) keeps its own position.
// A skeleton's motion (mocap joints) drives a character through them: fit_keypoints_by_joints.
#include <Eigen/Core>
#include <array>
#include <stdexcept>

#include "smf/data/keypoints/joint_from_faces.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/keypoints/keypoint_skinning.hpp"  // KeypointMatrix
#include "smf/data/keypoints/keypoints.hpp"
#include "smf/geom/mesh.hpp"  // mesh_height

namespace smf {

struct AnnotationJoints {
  KeypointMatrix joints;                 // 22 by 3
  std::array<double, kNumKeypoints> jaccard{};  // how well the joint's ball takes the keypoint's faces (0..1)
  std::array<bool, kNumKeypoints> read{};       // false: no ball of the rule takes them; the keypoint's position kept
};

// V           #V by 3 rest vertices (Y up)
// F           #F by 3 faces
// annotation  its 22 keypoints' faces
inline AnnotationJoints joints_from_annotation(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const KeypointAnnotation& annotation) {
  if (V.rows() == 0 || V.cols() != 3 || F.cols() != 3) throw std::invalid_argument("joints_from_annotation: V must be #V by 3 and F #F by 3");
  const double height = mesh_height(V);
  if (!(height > 0)) throw std::invalid_argument("joints_from_annotation: the mesh has no height along Y");
  const KeypointMatrix keypoints = keypoint_positions(V, F, annotation);
  const WindingNumber solid(V, F);  // joints inside the body only
  AnnotationJoints out;
  out.joints = keypoints;
  for (int k = 0; k < kNumKeypoints; ++k) {
    const JointFromFaces j = joint_from_faces(V, F, annotation.faces[size_t(k)], keypoints.row(k), height, {}, kDepthRadiusScale, &solid);
    out.jaccard[size_t(k)] = j.jaccard;
    out.read[size_t(k)] = j.jaccard >= kRuleJaccard;
    if (out.read[size_t(k)]) out.joints.row(k) = j.joint;
  }
  return out;
}

}  // namespace smf
