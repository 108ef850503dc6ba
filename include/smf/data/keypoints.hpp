#pragma once
// The 22 body keypoints every motion source and character shares, in SMPL order, and the
// layout of a keypoint sequence: a T by K*D matrix whose row t is [x0 y0 (z0) x1 y1 (z1) ...],
// i.e. the C-order T×K×D array stored in keypoints.npy.
#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/npy.hpp"

namespace smf {

constexpr int kNumKeypoints = 22;

// The names, index = keypoint id.
inline const std::array<std::string, kNumKeypoints>& keypoint_names() {
  static const std::array<std::string, kNumKeypoints> names = {
      "pelvis",     "left_hip",      "right_hip",      "spine1",       "left_knee",   "right_knee",
      "spine2",     "left_ankle",    "right_ankle",    "spine3",       "left_foot",   "right_foot",
      "neck",       "left_collar",   "right_collar",   "head",         "left_shoulder", "right_shoulder",
      "left_elbow", "right_elbow",   "left_wrist",     "right_wrist"};
  return names;
}

// SMPL kinematic tree: parent keypoint of each keypoint (-1 for the pelvis).
inline const std::array<int, kNumKeypoints>& keypoint_parents() {
  static const std::array<int, kNumKeypoints> parents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7,
                                                         8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19};
  return parents;
}

// Index of a keypoint name, or -1 when it is not one of the 22.
inline int find_keypoint(const std::string& name) {
  const auto& names = keypoint_names();
  for (int k = 0; k < kNumKeypoints; ++k)
    if (names[size_t(k)] == name) return k;
  return -1;
}

// Index of a keypoint name; throws std::invalid_argument listing the valid names otherwise.
inline int keypoint_index(const std::string& name) {
  const int k = find_keypoint(name);
  if (k >= 0) return k;
  std::string all;
  for (const auto& n : keypoint_names()) all += (all.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown keypoint '" + name + "' (expected one of: " + all + ")");
}

// Frame t of a T by K*D sequence as a K by D matrix.
inline Eigen::MatrixXd keypoint_frame(const Eigen::MatrixXd& sequence, int t, int D = 3) {
  if (D <= 0 || sequence.cols() % D != 0 || t < 0 || t >= sequence.rows())
    throw std::invalid_argument("keypoint_frame: frame " + std::to_string(t) + " / dimension " + std::to_string(D) +
                                " does not fit a " + std::to_string(sequence.rows()) + " by " +
                                std::to_string(sequence.cols()) + " sequence");
  const Eigen::RowVectorXd row = sequence.row(t);
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      row.data(), sequence.cols() / D, D);
}

// Write a T by K*D sequence as keypoints.npy (float32, shape T×K×D).
inline void write_keypoints_npy(const std::string& path, const Eigen::MatrixXd& sequence, int D = 3) {
  if (D <= 0 || sequence.cols() % D != 0)
    throw std::invalid_argument(path + ": keypoint sequence has " + std::to_string(sequence.cols()) +
                                " columns, not a multiple of D = " + std::to_string(D));
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> f = sequence.cast<float>();
  write_npy<float>(path, f.data(), {int64_t(f.rows()), int64_t(f.cols() / D), int64_t(D)});
}

// Read keypoints.npy (T×K×D, any float dtype) as a T by K*D sequence; D is returned in *D.
inline Eigen::MatrixXd read_keypoints_npy(const std::string& path, int* D = nullptr) {
  const NpyArray a = read_npy(path);
  if (a.rank() != 3 || (a.shape[2] != 2 && a.shape[2] != 3))
    throw std::runtime_error(path + ": keypoints must be a T×K×D array with D = 2 or 3");
  if (D) *D = int(a.shape[2]);
  return npy_to_matrix(a, a.shape[0] > 0 ? a.shape[0] : 1).topRows(a.shape[0]);
}

}  // namespace smf
