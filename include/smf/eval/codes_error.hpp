#pragma once
// The Kinetic Codes' reconstruction error over a data set (the paper's Table 3, examples/evaluate):
// each sequence's whole motion encoded and decoded as inference does it, seen (trained) against
// unseen (held-out motion) sequences, per motion category and over all.
//   std::vector<CodesErrorRow> rows = codes_error_rows(model, loader, dataset_sequence_info(loader));
#include <Eigen/Core>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "smf/data/dataset/dataset_loader.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/eval/evaluation_sets.hpp"
#include "smf/geom/metrics.hpp"
#include "smf/model/evaluation.hpp"
#include "smf/model/smf_model.hpp"

namespace smf {

struct CodesErrorRow {
  std::string split, category;  // "seen" or "unseen"; a motion category or "all"
  CodesReconstruction error;    // sum_distance in cm (a 1.7 m character)
  int sequences = 0;
};

// Rows seen first, then unseen; in each, the categories and "all" in name order. A model without
// Kinetic Codes is an error.
inline std::vector<CodesErrorRow> codes_error_rows(const SmfModel<float>& model, const DatasetLoader& loader,
                                                   const std::map<std::string, DatasetSequenceInfo>& info) {
  if (!model.codes) throw std::invalid_argument("codes_error_rows: the model has no Kinetic Codes");
  const SmfConfig& c = model.config;
  const double cm = 100.0 * 1.7 / c.character_height;  // network units -> cm
  std::map<std::string, double> scale_of;  // character -> the factor that brings it to height 1
  std::map<std::pair<int, std::string>, CodesErrorRow> rows;
  for (const auto& [s, i] : info) {
    if (!i.trained && !i.unseen_motion) continue;
    const Mesh rest = loader.rest(s);
    auto it = scale_of.find(i.character);
    if (it == scale_of.end()) it = scale_of.emplace(i.character, 1.0 / mesh_height(rest.V)).first;
    const double scale = it->second * c.character_height;
    const Eigen::MatrixXd S = read_keypoints_npy(loader.root() + "/" + s + "/keypoints.npy");
    const Eigen::MatrixXd g = model_keypoints(S, scale, c.keypoint_dim);
    const KeypointMatrix rest_kp = keypoint_positions(rest.V * scale, rest.F, loader.annotation(s));
    const Tensor<float> gd = model.displacements(to_tensor<float>(g, {g.rows(), kNumKeypoints, c.keypoint_dim}), &rest_kp);
    const CodesReconstruction r = codes_reconstruction(*model.codes, gd, c.keypoint_dim);
    for (const std::string& cat : {i.category(), std::string("all")}) {
      CodesErrorRow& row = rows[{i.trained ? 0 : 1, cat}];
      row.split = i.trained ? "seen" : "unseen", row.category = cat;
      row.error.add(r), ++row.sequences;
    }
  }
  std::vector<CodesErrorRow> out;
  for (auto& [key, row] : rows) {
    row.error.sum_distance *= cm;
    out.push_back(row);
  }
  return out;
}

}  // namespace smf
