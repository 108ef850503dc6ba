#pragma once
// The picture of where methods fail on one sequence: per shown frame the ground truth, then each
// method's prediction coloured by its per-vertex error (green 0 to red 2 cm), the mean error in
// each label (evaluate --render).
//   write_error_sheet_png(path, title, F, cm, shown, truth, names, pred)
//     shown[i] frame numbers; truth[i] #V by 3; pred[p][i] #V by 3, aligned as compared
//     (aligned_frames); cm target units -> cm
#include <Eigen/Core>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "smf/data/formats/preview.hpp"

namespace smf {

inline void write_error_sheet_png(const std::string& path, const std::string& title, const Eigen::MatrixXi& F, double cm,
                                  const std::vector<int64_t>& shown, const std::vector<Eigen::MatrixXd>& truth,
                                  const std::vector<std::string>& names, const std::vector<std::vector<Eigen::MatrixXd>>& pred) {
  if (truth.size() != shown.size() || pred.size() != names.size())
    throw std::invalid_argument("write_error_sheet_png: " + std::to_string(shown.size()) + " frames shown, " + std::to_string(truth.size()) +
                                " truth frames, " + std::to_string(names.size()) + " names, " + std::to_string(pred.size()) + " methods");
  std::vector<Eigen::MatrixXd> frames;
  std::vector<int64_t> numbers;
  PreviewOptions o;
  o.cell = 180, o.error_max = 2.0, o.title = title + ": vertex error, green 0 to red 2 cm";
  for (size_t i = 0; i < shown.size(); ++i) {
    frames.push_back(truth[i]), numbers.push_back(shown[i]);
    o.labels.push_back("truth, frame " + std::to_string(shown[i])), o.vertex_errors.emplace_back();
    for (size_t p = 0; p < names.size(); ++p) {
      if (pred[p].size() != shown.size())
        throw std::invalid_argument("write_error_sheet_png: " + names[p] + " has " + std::to_string(pred[p].size()) + " frames, " +
                                    std::to_string(shown.size()) + " are shown");
      const Eigen::VectorXd e = cm * (pred[p][i] - truth[i]).rowwise().norm();
      char label[160];
      std::snprintf(label, sizeof label, "%.2f cm %s", e.mean(), names[p].c_str());  // the figure first: a long name is cut
      frames.push_back(pred[p][i]), numbers.push_back(shown[i]), o.labels.push_back(label), o.vertex_errors.push_back(e);
    }
  }
  write_preview_png(path, F, frames, numbers, {}, o);
}

}  // namespace smf
