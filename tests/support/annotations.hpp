#pragma once
// Test annotations on meshes without joints.
#include "smf/data/keypoints/keypoint_annotation.hpp"

namespace smf::test {

// Keypoint k takes faces 7k and 7k + offset (mod the face count): spread over the mesh, distinct.
inline KeypointAnnotation spread_annotation(int num_faces, int offset = 3) {
  KeypointAnnotation a;
  for (int k = 0; k < kNumKeypoints; ++k) a.faces[size_t(k)] = {(7 * k) % num_faces, (7 * k + offset) % num_faces};
  return a;
}

}  // namespace smf::test
