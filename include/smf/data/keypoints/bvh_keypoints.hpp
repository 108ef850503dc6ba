#pragma once
// The 22 SMPL-order keypoints from a BVH skeleton: a joint map names, per keypoint, the joint (or
// joints, whose positions are averaged) it sits at. A keypoint the map leaves empty is
// interpolated between its neighbours along the SMPL chain, with a warning (keypoints.hpp).
//
// The CMU map (cmu_joint_map) follows the joints' rest positions, not only their names: CMU's
// LowerBack, Neck, LeftShoulder and RightShoulder have zero offsets (they coincide with Hips and
// Spine1), so spine1 = Spine (~0.13 m above the hips), spine2 = Spine1, spine3 = mean of Spine1
// and Neck1, neck = Neck1, and each collar = mean of the *Shoulder joint and the *Arm joint.
//
// Other skeletons: a JSON object {"pelvis": "Hips", "spine3": ["Spine1", "Neck"], ...}; a
// keypoint absent or null is interpolated.
#include <Eigen/Core>
#include <array>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/io/read_json.hpp"
#include "smf/data/formats/bvh.hpp"
#include "smf/data/keypoints/keypoints.hpp"

namespace smf {

struct BvhJointMap {
  std::array<std::vector<std::string>, kNumKeypoints> joints;  // per keypoint; empty = interpolate
};

inline BvhJointMap cmu_joint_map() {
  BvhJointMap m;
  const std::array<std::vector<std::string>, kNumKeypoints> j = {{
      {"Hips"},                      // pelvis
      {"LeftUpLeg"},                 // left_hip
      {"RightUpLeg"},                // right_hip
      {"Spine"},                     // spine1
      {"LeftLeg"},                   // left_knee
      {"RightLeg"},                  // right_knee
      {"Spine1"},                    // spine2
      {"LeftFoot"},                  // left_ankle
      {"RightFoot"},                 // right_ankle
      {"Spine1", "Neck1"},           // spine3
      {"LeftToeBase"},               // left_foot
      {"RightToeBase"},              // right_foot
      {"Neck1"},                     // neck
      {"LeftShoulder", "LeftArm"},   // left_collar
      {"RightShoulder", "RightArm"}, // right_collar
      {"Head"},                      // head
      {"LeftArm"},                   // left_shoulder
      {"RightArm"},                  // right_shoulder
      {"LeftForeArm"},               // left_elbow
      {"RightForeArm"},              // right_elbow
      {"LeftHand"},                  // left_wrist
      {"RightHand"},                 // right_wrist
  }};
  m.joints = j;
  return m;
}

inline BvhJointMap bvh_joint_map_from_json(const nlohmann::json& j, const std::string& source = "joint map") {
  if (!j.is_object()) throw std::runtime_error(source + ": expected a JSON object {keypoint name: joint name(s)}");
  BvhJointMap m;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const int k = find_keypoint(it.key());
    if (k < 0) throw std::runtime_error(source + ": unknown keypoint name '" + it.key() + "'");
    const auto& v = it.value();
    if (v.is_null()) continue;
    if (v.is_string()) {
      m.joints[size_t(k)] = {v.get<std::string>()};
    } else if (v.is_array()) {
      for (const auto& e : v) {
        if (!e.is_string()) throw std::runtime_error(source + ": keypoint '" + it.key() + "': joint names must be strings");
        m.joints[size_t(k)].push_back(e.get<std::string>());
      }
    } else {
      throw std::runtime_error(source + ": keypoint '" + it.key() + "' must map to a joint name or a list of them");
    }
  }
  return m;
}

inline BvhJointMap read_bvh_joint_map(const std::string& path) {
  const nlohmann::json j = read_json_file(path, "joint map");
  return bvh_joint_map_from_json(j, path);
}

// clip   a BVH clip
// map    keypoint -> joint(s); every named joint must exist in the clip
// scale  multiplies positions (e.g. 1.7 / bvh_rest_height(clip) for metres at 1.7 m)
// returns T by 66 keypoint sequence (keypoints.hpp layout)
inline Eigen::MatrixXd bvh_keypoints(const BvhClip& clip, const BvhJointMap& map, double scale = 1.0) {
  std::array<std::vector<int>, kNumKeypoints> index;
  std::array<bool, kNumKeypoints> present{};
  for (int k = 0; k < kNumKeypoints; ++k) {
    for (const auto& name : map.joints[size_t(k)]) {
      const int j = find_bvh_joint(clip, name);
      if (j < 0) {
        std::string all;
        for (const auto& b : clip.joints)
          if (!b.end_site) all += (all.empty() ? "" : ", ") + b.name;
        throw std::runtime_error("bvh_keypoints: keypoint '" + keypoint_names()[size_t(k)] + "' maps to joint '" + name +
                                 "', which the skeleton lacks (joints: " + all + ")");
      }
      index[size_t(k)].push_back(j);
    }
    present[size_t(k)] = !index[size_t(k)].empty();
  }
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(clip.num_frames(), 3 * kNumKeypoints);
  for (int t = 0; t < clip.num_frames(); ++t) {
    const Eigen::MatrixXd P = bvh_global_positions(clip, t);
    for (int k = 0; k < kNumKeypoints; ++k) {
      if (!present[size_t(k)]) continue;
      Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
      for (int j : index[size_t(k)]) s += P.row(j);
      S.block<1, 3>(t, 3 * k) = scale * s / double(index[size_t(k)].size());
    }
  }
  fill_missing_keypoints(S, present, "bvh_keypoints");
  return S;
}

}  // namespace smf
