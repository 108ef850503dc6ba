#pragma once
// The ablation variants of the tiny preset: no Kinetic Codes, no temporal module, 2D keypoints.
#include <vector>

#include "smf/model/config.hpp"

namespace smf::test {

inline std::vector<smf::SmfConfig> tiny_ablations() {
  std::vector<smf::SmfConfig> v(3, smf::SmfConfig::preset("tiny"));
  v[0].use_kinetic_codes = false;
  v[1].use_temporal = false;
  v[2].keypoint_dim = 2;
  return v;
}

}  // namespace smf::test
