#pragma once
// COCO-17 2D keypoints (what HRNet, MMPose, Detectron2 and OpenPose's COCO mode write) mapped
// onto the 22 SMPL-order keypoints.
//
// Files read: the COCO results format (a JSON array of {"image_id", "keypoints": [x, y, v] * 17,
// "score"}) or the dataset format (an object whose "annotations" hold the same records). One
// frame per distinct image_id, in ascending order; with several people in a frame the one with
// the highest score (else the most visible keypoints) is kept. A keypoint with v = 0 (or, in the
// results format, v <= `min_confidence`, default 0) is missing in that frame and is interpolated linearly
// in time from the nearest frames that have it. OpenPose's per-frame files (BODY_25 or COCO-18)
// are read too, remapped to COCO-17.
//
// The 12 limb keypoints map directly. COCO lacks the rest, so they are derived (and reported
// once through warn()): pelvis = mean of the hips, neck = mean of the shoulders, head = mean of
// nose, eyes and ears, collars = midpoint of neck and shoulder, spine1..3 at 1/4, 2/4, 3/4 from
// pelvis to neck, feet = the ankles (COCO-17 has no toes).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/io/read_json.hpp"
#include "smf/data/keypoints/keypoints.hpp"
#include "smf/io/warning.hpp"

namespace smf {

constexpr int kNumCocoKeypoints = 17;

inline const std::array<std::string, kNumCocoKeypoints>& coco_keypoint_names() {
  static const std::array<std::string, kNumCocoKeypoints> names = {
      "nose",       "left_eye",    "right_eye",  "left_ear",   "right_ear",  "left_shoulder",
      "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",
      "right_hip",  "left_knee",   "right_knee", "left_ankle", "right_ankle"};
  return names;
}

struct CocoSequence {
  Eigen::MatrixXd keypoints;   // T by 34 pixel coordinates (x right, y down), gaps filled
  Eigen::MatrixXd confidence;  // T by 17 visibility / score per keypoint as read (0 where missing)
  std::vector<int64_t> image_ids;  // [frame]
};

// Map a COCO-17 sequence (T by 34) to the 22 keypoints (T by 44); see the header comment.
inline Eigen::MatrixXd coco17_to_keypoints22(const Eigen::MatrixXd& coco, const std::string& source = "COCO-17") {
  if (coco.cols() != 2 * kNumCocoKeypoints)
    throw std::invalid_argument(source + ": expected T by 34 COCO-17 keypoints, got " + std::to_string(coco.cols()) + " columns");
  auto c = [&](int j) { return coco.middleCols(2 * j, 2); };
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(coco.rows(), 2 * kNumKeypoints);
  auto set = [&](int k, const Eigen::MatrixXd& v) { S.middleCols(2 * k, 2) = v; };
  // Direct: SMPL index <- COCO index.
  const int direct[12][2] = {{1, 11}, {2, 12}, {4, 13}, {5, 14}, {7, 15}, {8, 16},
                             {16, 5}, {17, 6}, {18, 7}, {19, 8}, {20, 9}, {21, 10}};
  for (const auto& d : direct) set(d[0], c(d[1]));
  const Eigen::MatrixXd neck = 0.5 * (c(5) + c(6));
  set(0, 0.5 * (c(11) + c(12)));
  set(12, neck);
  set(15, (c(0) + c(1) + c(2) + c(3) + c(4)) / 5.0);
  set(13, 0.5 * (neck + c(5)));
  set(14, 0.5 * (neck + c(6)));
  set(10, c(15));
  set(11, c(16));
  warn(source + ": derived keypoints COCO-17 lacks: pelvis (mean of hips), neck (mean of shoulders), head (mean of "
                "nose, eyes, ears), collars (neck-shoulder midpoints), feet (= ankles)");
  std::array<bool, kNumKeypoints> present;
  present.fill(true);
  present[3] = present[6] = present[9] = false;  // spine1..3 along pelvis -> neck
  fill_missing_keypoints(S, present, source);
  return S;
}

// Fill each keypoint's frames with confidence <= min_confidence: linear in time between the
// nearest frames that have it, held at the ends; reported through warn(). Throws when a keypoint
// is missing in every frame.
inline void fill_coco_gaps(CocoSequence& s, double min_confidence, const std::string& source) {
  const Eigen::Index T = s.keypoints.rows();
  for (int k = 0; k < kNumCocoKeypoints; ++k) {
    std::vector<Eigen::Index> have;
    for (Eigen::Index f = 0; f < T; ++f)
      if (s.confidence(f, k) > min_confidence) have.push_back(f);
    if (have.empty())
      throw std::runtime_error(source + ": COCO keypoint '" + coco_keypoint_names()[size_t(k)] + "' is missing in every frame");
    if (Eigen::Index(have.size()) < T)
      warn(source + ": COCO keypoint '" + coco_keypoint_names()[size_t(k)] + "' missing in " +
           std::to_string(T - Eigen::Index(have.size())) + " of " + std::to_string(T) + " frames: interpolated in time");
    size_t n = 0;
    for (Eigen::Index f = 0; f < T; ++f) {
      while (n + 1 < have.size() && have[n + 1] <= f) ++n;
      const Eigen::Index a = have[n];
      if (a == f) continue;
      const Eigen::Index b = (f > a && n + 1 < have.size()) ? have[n + 1] : a;
      const double w = b == a ? 0.0 : double(f - a) / double(b - a);
      s.keypoints.block<1, 2>(f, 2 * k) = (1 - w) * s.keypoints.block<1, 2>(a, 2 * k) + w * s.keypoints.block<1, 2>(b, 2 * k);
    }
  }
}

// Parse COCO keypoint JSON (results or dataset format) into a per-frame COCO-17 sequence.
inline CocoSequence coco_sequence_from_json(const nlohmann::json& j, const std::string& source,
                                            double min_confidence = 0.0) {
  const nlohmann::json* records = &j;
  if (j.is_object()) {
    if (!j.contains("annotations")) throw std::runtime_error(source + ": JSON object without an \"annotations\" list");
    records = &j["annotations"];
  }
  if (!records->is_array()) throw std::runtime_error(source + ": expected a list of keypoint records");
  struct Pick {
    double score;
    size_t record;
  };
  std::map<int64_t, Pick> best;
  for (size_t r = 0; r < records->size(); ++r) {
    const auto& a = (*records)[r];
    const std::string where = source + ": record " + std::to_string(r);
    if (!a.is_object() || !a.contains("keypoints") || !a["keypoints"].is_array())
      throw std::runtime_error(where + " has no \"keypoints\" list");
    if (a["keypoints"].size() != 3 * kNumCocoKeypoints)
      throw std::runtime_error(where + " has " + std::to_string(a["keypoints"].size()) +
                               " keypoint values, COCO-17 needs 51 (x, y, v per keypoint)");
    if (!a.contains("image_id") || !a["image_id"].is_number_integer())
      throw std::runtime_error(where + " has no integer \"image_id\"");
    if (a.contains("category_id") && a["category_id"].is_number_integer() && a["category_id"].get<int>() != 1) continue;
    double score = 0;
    if (a.contains("score") && a["score"].is_number()) score = 1e6 + a["score"].get<double>();
    else
      for (int k = 0; k < kNumCocoKeypoints; ++k)
        if (a["keypoints"][size_t(3 * k + 2)].is_number() && a["keypoints"][size_t(3 * k + 2)].get<double>() > 0) score += 1;
    const int64_t id = a["image_id"].get<int64_t>();
    auto it = best.find(id);
    if (it == best.end() || score > it->second.score) best[id] = {score, r};
  }
  if (best.empty()) throw std::runtime_error(source + ": no person keypoint records");
  const Eigen::Index T = Eigen::Index(best.size());
  CocoSequence s;
  s.keypoints = Eigen::MatrixXd::Zero(T, 2 * kNumCocoKeypoints);
  s.confidence = Eigen::MatrixXd::Zero(T, kNumCocoKeypoints);
  Eigen::Index t = 0;
  for (const auto& [id, pick] : best) {
    const auto& kp = (*records)[pick.record]["keypoints"];
    for (int k = 0; k < kNumCocoKeypoints; ++k)
      for (int c = 0; c < 3; ++c) {
        const auto& v = kp[size_t(3 * k + c)];
        if (!v.is_number())
          throw std::runtime_error(source + ": record " + std::to_string(pick.record) + " keypoint value " +
                                   std::to_string(3 * k + c) + " is not a number");
        const double x = v.get<double>();
        if (!std::isfinite(x))
          throw std::runtime_error(source + ": record " + std::to_string(pick.record) + " keypoint value " +
                                   std::to_string(3 * k + c) + " is not finite");
        if (c < 2) s.keypoints(t, 2 * k + c) = x;
        else s.confidence(t, k) = x;
      }
    s.image_ids.push_back(id);
    ++t;
  }
  fill_coco_gaps(s, min_confidence, source);
  return s;
}

inline CocoSequence read_coco_keypoints(const std::string& path, double min_confidence = 0.0) {
  const nlohmann::json j = read_json_file(path, "COCO keypoint file");
  return coco_sequence_from_json(j, path, min_confidence);
}

// The 22 keypoints of a COCO file: T by 44, pixels.
inline Eigen::MatrixXd read_coco_as_keypoints22(const std::string& path, double min_confidence = 0.0) {
  return coco17_to_keypoints22(read_coco_keypoints(path, min_confidence).keypoints, path);
}

// OpenPose's per-frame JSON ({"people": [{"pose_keypoints_2d": [x, y, c, ...]}]}), one file per
// frame in the given order, BODY_25 (75 values) or COCO-18 (54 values) remapped to COCO-17;
// the most confident person of each frame is kept; a frame with nobody has every keypoint missing.
inline CocoSequence read_openpose_keypoints(const std::vector<std::string>& frame_files, double min_confidence = 0.0) {
  // COCO-17 index -> OpenPose index, per layout.
  static const int body25[kNumCocoKeypoints] = {0, 16, 15, 18, 17, 5, 2, 6, 3, 7, 4, 12, 9, 13, 10, 14, 11};
  static const int coco18[kNumCocoKeypoints] = {0, 15, 14, 17, 16, 5, 2, 6, 3, 7, 4, 11, 8, 12, 9, 13, 10};
  if (frame_files.empty()) throw std::invalid_argument("read_openpose_keypoints: no frame files");
  const Eigen::Index T = Eigen::Index(frame_files.size());
  CocoSequence s;
  s.keypoints = Eigen::MatrixXd::Zero(T, 2 * kNumCocoKeypoints);
  s.confidence = Eigen::MatrixXd::Zero(T, kNumCocoKeypoints);
  for (Eigen::Index t = 0; t < T; ++t) {
    const std::string& path = frame_files[size_t(t)];
    const nlohmann::json j = read_json_file(path, "OpenPose keypoint file");
    if (!j.is_object() || !j.contains("people") || !j["people"].is_array())
      throw std::runtime_error(path + ": expected an OpenPose object with a \"people\" list");
    s.image_ids.push_back(int64_t(t));
    double best = -1;
    for (size_t p = 0; p < j["people"].size(); ++p) {
      const auto& person = j["people"][p];
      if (!person.contains("pose_keypoints_2d") || !person["pose_keypoints_2d"].is_array())
        throw std::runtime_error(path + ": person " + std::to_string(p) + " has no \"pose_keypoints_2d\" list");
      const auto& kp = person["pose_keypoints_2d"];
      const int* map = kp.size() == 75 ? body25 : kp.size() == 54 ? coco18 : nullptr;
      if (!map)
        throw std::runtime_error(path + ": person " + std::to_string(p) + " has " + std::to_string(kp.size()) +
                                 " values; expected 75 (BODY_25) or 54 (COCO-18)");
      for (const auto& v : kp)
        if (!v.is_number()) throw std::runtime_error(path + ": person " + std::to_string(p) + ": a keypoint value is not a number");
      double score = 0;
      for (int k = 0; k < kNumCocoKeypoints; ++k) score += kp[size_t(3 * map[k] + 2)].get<double>();
      if (score <= best) continue;
      best = score;
      for (int k = 0; k < kNumCocoKeypoints; ++k) {
        s.keypoints(t, 2 * k) = kp[size_t(3 * map[k])].get<double>();
        s.keypoints(t, 2 * k + 1) = kp[size_t(3 * map[k] + 1)].get<double>();
        s.confidence(t, k) = kp[size_t(3 * map[k] + 2)].get<double>();
      }
    }
  }
  fill_coco_gaps(s, min_confidence, frame_files.front());
  return s;
}

}  // namespace smf
