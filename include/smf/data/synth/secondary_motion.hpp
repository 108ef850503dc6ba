#pragma once
// Soft-tissue secondary motion for generated sequences: each vertex lags its skinned path like a
// damped spring, so the ground truth depends on the motion's history and not only on the pose
// (real bodies do this; linear blend skinning alone makes every frame a function of its pose,
// and then a temporal model has nothing to learn that a per-frame one cannot).
//   w = flesh_weights(rest, skeleton)      #V in [0, 1]: (distance to the nearest bone / the
//                                          largest such distance)^2, so bellies and thighs move
//                                          and hands, feet and joints hardly do
//   add_secondary_motion(frames, w, fps, options)
//                                          per vertex o'' = -w0^2 o - 2 z w0 o' - s'' (s the
//                                          skinned path), semi-implicit Euler at the frame rate,
//                                          o = o' = 0 at frame 0 and s'' = 0 at frames 0 and 1
//                                          (the motion is taken as already under way);
//                                          frame t becomes s_t + amplitude w o_t
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/synth/skeleton.hpp"
#include "smf/data/synth/skinning.hpp"
#include "smf/geom/mesh.hpp"

namespace smf {

struct SecondaryMotionOptions {
  double amplitude = 0;    // 0: off; 1: the full spring offset at the fleshiest vertex
  double frequency = 3.0;  // Hz, the spring's natural frequency
  double damping = 0.3;    // damping ratio (1 critical)
};

inline void check_secondary_motion(const SecondaryMotionOptions& o, double fps) {
  auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };  // false for NaN
  if (!in(o.amplitude, 0, 10)) throw std::invalid_argument("secondary motion: amplitude " + std::to_string(o.amplitude) + " outside [0, 10]");
  if (!in(o.damping, 0, 10)) throw std::invalid_argument("secondary motion: damping " + std::to_string(o.damping) + " outside [0, 10]");
  if (!(o.frequency > 0) || !(fps > 0) || 2 * M_PI * o.frequency / fps > 1)  // the Euler step stays well inside its stable range
    throw std::invalid_argument("secondary motion: frequency " + std::to_string(o.frequency) + " Hz must be in (0, fps / 2 pi] at " +
                                std::to_string(fps) + " fps");
}

// rest   the character's rest surface; skel  its rest skeleton -> #V flesh weights in [0, 1]
inline Eigen::VectorXd flesh_weights(const Mesh& rest, const Skeleton& skel) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> bones;
  for (int j = 0; j < kSkeletonJoints; ++j)
    for (const auto& b : joint_bones(skel, j)) bones.push_back(b);
  Eigen::VectorXd d(rest.num_vertices());
  Eigen::Vector3d q;
  for (int v = 0; v < rest.num_vertices(); ++v) d(v) = nearest_bone_point(bones, rest.V.row(v).transpose(), q);
  const double dmax = d.size() ? d.maxCoeff() : 0;
  return dmax > 0 ? Eigen::VectorXd((d / dmax).array().square()) : Eigen::VectorXd::Zero(d.size());
}

// frames  T skinned frames, each #V by 3 (changed in place); weights  #V flesh weights
inline void add_secondary_motion(std::vector<Eigen::MatrixXd>& frames, const Eigen::VectorXd& weights, double fps,
                                 const SecondaryMotionOptions& o) {
  check_secondary_motion(o, fps);
  if (o.amplitude == 0 || frames.empty()) return;
  const Eigen::Index V = frames[0].rows();
  if (weights.size() != V) throw std::invalid_argument("add_secondary_motion: " + std::to_string(weights.size()) + " weights for " + std::to_string(V) + " vertices");
  for (size_t t = 0; t < frames.size(); ++t)
    if (frames[t].rows() != V || frames[t].cols() != 3)
      throw std::invalid_argument("add_secondary_motion: frame " + std::to_string(t) + " is not " + std::to_string(V) + " by 3");
  const double dt = 1 / fps, w0 = 2 * M_PI * o.frequency;
  Eigen::MatrixXd offset = Eigen::MatrixXd::Zero(V, 3), velocity = offset;
  Eigen::MatrixXd prev = frames[0], prev2 = frames[0];  // the skinned path two frames back
  for (size_t t = 1; t < frames.size(); ++t) {
    const Eigen::MatrixXd skinned = frames[t];
    const Eigen::MatrixXd accel = t < 2 ? Eigen::MatrixXd::Zero(V, 3) : Eigen::MatrixXd((skinned - 2 * prev + prev2) / (dt * dt));
    velocity += dt * (-w0 * w0 * offset - 2 * o.damping * w0 * velocity - accel);
    offset += dt * velocity;
    frames[t] = skinned + o.amplitude * (weights.asDiagonal() * offset);
    prev2 = prev, prev = skinned;
  }
}

}  // namespace smf
