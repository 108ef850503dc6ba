#pragma once
// A keypoint motion from any source the examples take, in the model's units (metres, Y up):
//   read_keypoint_motion(path, options) -> KeypointMotion {keypoints T by K*D, dim D, fps, joints}
//     .bvh   forward kinematics through a joint map (CMU's unless options.joint_map names a JSON
//            map), scaled so that the skeleton's rest pose is options.height tall, resampled to
//            options.fps when > 0. D = 3.
//     .npy   keypoints.npy (T x K x D), used as is (already metres, Y up).
//     .json  COCO-17 (or COCO results) 2D detections in pixels: y flipped to point up and scaled
//            so that frame 0's keypoints span 0.89 * options.height vertically (ankles to head
//            keypoint are about 0.89 of a standing body's height). D = 2.
//     options.frames > 0 keeps the first frames.
//   motion_tensor<T>(motion) -> [T, K, D]
// Errors name the file: unknown extension, --fps or --joint-map where they do not apply, no
// frames, a keypoint count other than 22, non-finite values.
#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "smf/data/formats/bvh.hpp"
#include "smf/data/keypoints/bvh_keypoints.hpp"
#include "smf/data/keypoints/coco.hpp"
#include "smf/data/keypoints/keypoints.hpp"
#include "smf/io/file_extension.hpp"
#include "smf/tensor/tensor.hpp"

namespace smf {

struct MotionOptions {
  std::string joint_map;  // BVH only: a JSON joint map (empty: CMU's)
  double fps = 0;         // BVH only: resample to this rate (0: the file's)
  int64_t frames = 0;     // keep the first frames (0: all)
  double height = 1.7;    // the figure's height in metres (config.character_height)
};

struct KeypointMotion {
  Eigen::MatrixXd keypoints;  // T by K*D (keypoints.hpp layout)
  int dim = 3;
  double fps = 30;            // 0 when the source does not say
  bool joints = false;        // a skeleton's joint centres inside the body (a BVH), not keypoints on its surface
  int64_t num_frames() const { return keypoints.rows(); }
};

inline KeypointMotion read_keypoint_motion(const std::string& path, const MotionOptions& opt = {}) {
  const std::string ext = file_extension(path);
  if (ext != ".bvh" && (opt.fps > 0 || !opt.joint_map.empty()))
    throw std::invalid_argument(path + ": --fps and --joint-map apply to BVH motions only");
  if (opt.fps < 0 || opt.frames < 0 || !(opt.height > 0)) throw std::invalid_argument(path + ": fps and frames must be >= 0, height > 0");
  KeypointMotion m;
  if (ext == ".bvh") {
    BvhClip clip = read_bvh(path);
    if (opt.fps > 0) clip = resample(clip, opt.fps);
    const double h = bvh_rest_height(clip);
    if (!(h > 0)) throw std::invalid_argument(path + ": the skeleton's rest pose has no height");
    m.keypoints = bvh_keypoints(clip, opt.joint_map.empty() ? cmu_joint_map() : read_bvh_joint_map(opt.joint_map), opt.height / h);
    m.dim = 3, m.fps = clip.fps(), m.joints = true;
  } else if (ext == ".npy") {
    m.keypoints = read_keypoints_npy(path, &m.dim);
    m.fps = 0;
  } else if (ext == ".json") {
    Eigen::MatrixXd P = read_coco_as_keypoints22(path);  // T by 44, pixels, y down
    if (P.rows() == 0) throw std::invalid_argument(path + ": no frames");
    double lo = P(0, 1), hi = P(0, 1);
    for (int k = 0; k < kNumKeypoints; ++k) lo = std::min(lo, P(0, 2 * k + 1)), hi = std::max(hi, P(0, 2 * k + 1));
    if (!(hi - lo > 0)) throw std::invalid_argument(path + ": frame 0's keypoints have no vertical extent");
    const double s = 0.89 * opt.height / (hi - lo);
    for (int k = 0; k < kNumKeypoints; ++k) P.col(2 * k) *= s, P.col(2 * k + 1) *= -s;
    m.keypoints = P;
    m.dim = 2, m.fps = 0;
  } else {
    throw std::invalid_argument(path + ": unknown motion format '" + ext + "' (.bvh, .npy keypoints or .json COCO-17)");
  }
  if (m.keypoints.rows() == 0) throw std::invalid_argument(path + ": the motion has no frames");
  if (m.keypoints.cols() != kNumKeypoints * m.dim)
    throw std::invalid_argument(path + ": the motion has " + std::to_string(m.keypoints.cols() / m.dim) + " keypoints, expected " +
                                std::to_string(kNumKeypoints));
  if (!m.keypoints.allFinite()) throw std::invalid_argument(path + ": the motion has NaN or Inf values");
  if (opt.frames > 0 && opt.frames < m.keypoints.rows()) m.keypoints = m.keypoints.topRows(opt.frames).eval();
  return m;
}

template <class T>
Tensor<T> motion_tensor(const KeypointMotion& m) {
  const int64_t n = m.keypoints.rows(), K = m.keypoints.cols() / m.dim;
  Tensor<T> g = Tensor<T>::empty({n, K, int64_t(m.dim)});
  g.matrix(n, K * m.dim) = m.keypoints.cast<T>();
  return g;
}

}  // namespace smf
