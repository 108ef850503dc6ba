#pragma once
// Streams a dataset (dataset.hpp layout) without holding it in memory: lists the sequences of a
// split and reads one sequence's window [t0, t0 + W) of frames and keypoints, reading only that
// slice of each .npy file (by offset from its header).
#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/keypoints/keypoints.hpp"
#include "smf/io/npy.hpp"
#include "smf/data/dataset/sequence.hpp"
#include "smf/geom/read_obj.hpp"
#include "smf/io/read_json.hpp"

namespace smf {

// W consecutive frames of one sequence.
struct SequenceWindow {
  int t0 = 0;
  std::vector<Eigen::MatrixXd> frames;  // W poses, #V by 3
  Eigen::MatrixXd keypoints;            // W by 66
};

class DatasetLoader {
 public:
  explicit DatasetLoader(std::string root) : root_(std::move(root)) {
    const std::string path = root_ + "/split.json";
    split_ = read_json_file(path, "the data set's split (not a dataset folder?)");
    if (!split_.is_object()) throw std::runtime_error(path + ": expected a JSON object");
    for (const char* by : {"by_motion", "by_character"})
      for (const char* part : {"train", "test"})
        if (!split_.contains(by) || !split_[by].contains(part) || !split_[by][part].is_array())
          throw std::runtime_error(path + ": missing list '" + by + "." + part + "'");
  }

  const std::string& root() const { return root_; }
  const nlohmann::json& split() const { return split_; }

  // The soft tissue's secondary motion the data set was made with (amplitude 0: none), so that
  // sequences generated beside it (evaluate's) match it.
  SecondaryMotionOptions secondary_motion() const {
    SecondaryMotionOptions o;
    if (!split_.contains("secondary_motion")) return o;
    const nlohmann::json& j = split_["secondary_motion"];
    try {
      o.amplitude = j.at("amplitude").get<double>(), o.frequency = j.at("frequency").get<double>(), o.damping = j.at("damping").get<double>();
    } catch (const std::exception& e) {
      throw std::runtime_error(root_ + "/split.json: 'secondary_motion' needs numbers amplitude, frequency, damping (" + e.what() + ")");
    }
    return o;
  }

  // split "train" or "test"; by "motion" (held-out categories) or "character"
  std::vector<std::string> sequences(const std::string& split, const std::string& by = "motion") const {
    if (split != "train" && split != "test") throw std::invalid_argument("DatasetLoader::sequences: split must be 'train' or 'test', got '" + split + "'");
    if (by != "motion" && by != "character") throw std::invalid_argument("DatasetLoader::sequences: by must be 'motion' or 'character', got '" + by + "'");
    std::vector<std::string> out;
    for (const auto& s : split_["by_" + by][split]) {
      if (!s.is_string()) throw std::runtime_error(root_ + "/split.json: sequence names must be strings");
      out.push_back(s.get<std::string>());
    }
    return out;
  }

  nlohmann::json meta(const std::string& seq) const { return read_sequence_meta(dir(seq)); }
  int num_frames(const std::string& seq) const { return meta(seq)["frames"].get<int>(); }

  Mesh rest(const std::string& seq) const {
    ValidateOptions quiet;
    quiet.quiet = true;
    return read_obj(dir(seq) + "/rest.obj", nullptr, quiet);
  }
  KeypointAnnotation annotation(const std::string& seq) const {
    const nlohmann::json m = meta(seq);
    return keypoint_annotation_from_json(m["annotation"], m["faces"].get<int>(), dir(seq) + "/meta.json annotation");
  }

  // The skeleton's joints of a generated sequence, T by 66, and where they stand at its rest mesh,
  // 22 by 3 (sequence.hpp); throw naming the file for a sequence without them (an MD2's, or a data
  // set made before they were written).
  Eigen::MatrixXd joints(const std::string& seq) const { return read_sequence_joints(dir(seq), num_frames(seq)); }
  KeypointMatrix rest_joints(const std::string& seq) const {
    const nlohmann::json m = meta(seq);
    if (!m.contains("rest_joints"))
      throw std::runtime_error(dir(seq) + "/meta.json: no 'rest_joints' (an MD2's sequence, or a data set made before 2026-12-25: make it again)");
    return rest_joints_from_json(m["rest_joints"], dir(seq) + "/meta.json");
  }

  // Frames and keypoints [t0, t0 + W): only those bytes are read.
  SequenceWindow window(const std::string& seq, int t0, int W) const {
    const nlohmann::json m = meta(seq);
    const int64_t T = m["frames"].get<int64_t>(), V = m["vertices"].get<int64_t>();
    if (t0 < 0 || W < 1 || t0 + W > T)
      throw std::out_of_range(seq + ": window [" + std::to_string(t0) + ", " + std::to_string(t0 + W) + ") outside the sequence's " +
                              std::to_string(T) + " frames");
    std::vector<int64_t> fs, ks;
    const std::vector<float> f = read_npy_rows_f32(dir(seq) + "/frames.npy", t0, W, &fs);
    if (fs.size() != 3 || fs[0] != T || fs[1] != V || fs[2] != 3)
      throw std::runtime_error(dir(seq) + "/frames.npy: shape must be (" + std::to_string(T) + ", " + std::to_string(V) + ", 3) as meta.json says");
    const std::vector<float> k = read_npy_rows_f32(dir(seq) + "/keypoints.npy", t0, W, &ks);
    if (ks.size() != 3 || ks[0] != T || ks[1] != kNumKeypoints || ks[2] != 3)
      throw std::runtime_error(dir(seq) + "/keypoints.npy: shape must be (" + std::to_string(T) + ", 22, 3) as meta.json says");
    SequenceWindow w;
    w.t0 = t0;
    w.frames.resize(size_t(W));
    for (int t = 0; t < W; ++t)
      w.frames[size_t(t)] = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(f.data() + size_t(t) * size_t(V) * 3, V, 3).cast<double>();
    w.keypoints = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(k.data(), W, 3 * kNumKeypoints).cast<double>();
    return w;
  }

 private:
  std::string dir(const std::string& seq) const {
    if (seq.empty() || seq.find('/') != std::string::npos || seq.find("..") != std::string::npos)
      throw std::invalid_argument("DatasetLoader: bad sequence name '" + seq + "'");
    return root_ + "/" + seq;
  }
  std::string root_;
  nlohmann::json split_;
};

}  // namespace smf
