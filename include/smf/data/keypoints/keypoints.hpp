#pragma once
// The 22 body keypoints every motion source and character shares, in SMPL order, and the
// layout of a keypoint sequence: a T by K*D matrix whose row t is [x0 y0 (z0) x1 y1 (z1) ...],
// i.e. the C-order T×K×D array stored in keypoints.npy.
#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/io/npy.hpp"
#include "smf/io/warning.hpp"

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

// The keypoint on the other side of the body (left <-> right; the spine, neck and head are their own).
inline const std::array<int, kNumKeypoints>& keypoint_mirror() {
  static const std::array<int, kNumKeypoints> mirror = {0, 2, 1, 3, 5, 4, 6, 8, 7, 9, 11,
                                                        10, 12, 14, 13, 15, 17, 16, 19, 18, 21, 20};
  return mirror;
}

// The child that continues each keypoint's chain away from the pelvis (-1 at the ends: feet, head,
// wrists); used to interpolate a keypoint a source lacks between its neighbours.
inline const std::array<int, kNumKeypoints>& keypoint_chain_children() {
  static const std::array<int, kNumKeypoints> children = {3, 4, 5, 6, 7, 8, 9, 10, 11, 12, -1,
                                                          -1, 15, 16, 17, -1, 18, 19, 20, 21, -1, -1};
  return children;
}

// Fill the keypoints a source lacks: a missing keypoint lies on the segment from its nearest
// present ancestor a (m steps up) to its nearest present chain descendant d (n steps down), at
// a + (d - a) m / (m + n); a missing pelvis (also as an ancestor) is the mean of the hips. Each
// filled keypoint is reported once through warn(), naming `source`. Throws when one cannot be
// derived (a chain end, or a chain with nothing present further along it).
// S        T by 22*D keypoint sequence (columns of missing keypoints are overwritten)
// present  which keypoints hold data
inline void fill_missing_keypoints(Eigen::MatrixXd& S, const std::array<bool, kNumKeypoints>& present,
                                   const std::string& source) {
  if (S.cols() % kNumKeypoints != 0) throw std::invalid_argument(source + ": fill_missing_keypoints needs 22*D columns");
  const int D = int(S.cols() / kNumKeypoints);
  const auto& names = keypoint_names();
  const auto& parents = keypoint_parents();
  const auto& children = keypoint_chain_children();
  const bool hips = present[1] && present[2];
  const Eigen::MatrixXd given = S;
  auto block = [&](int k) { return given.middleCols(k * D, D); };
  const Eigen::MatrixXd pelvis = present[0] ? Eigen::MatrixXd(block(0)) : hips ? Eigen::MatrixXd(0.5 * (block(1) + block(2)))
                                                                             : Eigen::MatrixXd();
  for (int k = 0; k < kNumKeypoints; ++k) {
    if (present[size_t(k)]) continue;
    if (k == 0) {
      if (!hips) throw std::runtime_error(source + ": keypoint 'pelvis' is missing and cannot be derived without both hips");
      S.middleCols(0, D) = pelvis;
      warn(source + ": keypoint 'pelvis' missing, derived as the mean of the hips");
      continue;
    }
    int a = k, m = 0;
    while (a > 0 && !present[size_t(a)]) a = parents[size_t(a)], ++m;
    int d = k, n = 0;
    while (d >= 0 && !present[size_t(d)]) d = children[size_t(d)], ++n;
    if (d < 0)
      throw std::runtime_error(source + ": keypoint '" + names[size_t(k)] +
                               "' is missing and cannot be interpolated (nothing present further along its chain)");
    if (a == 0 && !present[0] && !hips)
      throw std::runtime_error(source + ": keypoint '" + names[size_t(k)] + "' is missing, and so are the pelvis and a hip");
    const Eigen::MatrixXd pa = a == 0 ? pelvis : Eigen::MatrixXd(block(a));
    S.middleCols(k * D, D) = pa + (block(d) - pa) * (double(m) / double(m + n));
    warn(source + ": keypoint '" + names[size_t(k)] + "' missing, interpolated between '" + names[size_t(a)] +
         "' and '" + names[size_t(d)] + "'");
  }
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
