#pragma once
// Another plausible annotation of the same mesh, for training a model that does not depend on
// where exactly one annotator put the keypoints (a user's hand annotation, `annotate --auto` or
// `--from` never sit where the generator's do: eval/annotation/end_to_end/).
//   a2 = jittered_annotation(V, F, a, sigma, rng)
// Each keypoint's faces are chosen again around its keypoint moved by a normal offset (sigma per
// axis, mesh units): the faces whose centroid lies within the keypoint's ring radius (the largest
// distance of its faces' centroids from the keypoint) times a factor in [0.8, 1.25], or the
// nearest face when none does (annotation_from_joints). The new ring about the keypoint is not the
// one about the joint it was made around, so even sigma 0 moves a keypoint: by 2.4 cm on average on
// a generated 1200-face human, 3.5 cm with sigma 2 cm (tests/data/annotation_jitter.cpp), about as
// far as `annotate --auto` is from the generator's annotation.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "smf/data/keypoints/keypoint_annotation.hpp"

namespace smf {

// V #V by 3, F #F by 3 the rest mesh; a its annotation; sigma >= 0 in V's units
inline KeypointAnnotation jittered_annotation(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const KeypointAnnotation& a,
                                              double sigma, std::mt19937_64& rng) {
  if (!(sigma >= 0) || !std::isfinite(sigma)) throw std::invalid_argument("jittered_annotation: sigma must be finite and >= 0, got " + std::to_string(sigma));
  validate_keypoint_annotation(a, int(F.rows()), "jittered_annotation");
  const Eigen::MatrixXd K = keypoint_positions(V, F, a);  // 22 by 3
  const Eigen::MatrixXd C = face_centroids(V, F);
  std::normal_distribution<double> offset(0, 1);
  std::uniform_real_distribution<double> factor(0.8, 1.25);
  Eigen::MatrixXd joints = K;
  std::array<double, kNumKeypoints> radii;
  for (int k = 0; k < kNumKeypoints; ++k) {
    double ring = 0;
    for (int f : a.faces[size_t(k)]) ring = std::max(ring, (C.row(f) - K.row(k)).norm());
    radii[size_t(k)] = ring * factor(rng);
    for (int d = 0; d < 3; ++d) joints(k, d) += sigma * offset(rng);
  }
  return annotation_from_joints(V, F, joints, radii);
}

}  // namespace smf
