#pragma once
// TrainingData: the sequences of a dataset folder (dataset.hpp layout) ready for SMF training:
//   data = TrainingData(loader, sequence names, config, wks_cache_dir)
//   data.sequence(i)                  name, character, frame count, keypoints gamma [T, K, D]
//   data.character(c).inputs          MeshInputs, one per distinct rest mesh (one factorization)
//   data.displacements(model, i)      gamma-delta [T, K*D] (config.displacement_origin)
//   data.compute_codes(model)         z [T, K*D] per sequence from the frozen Kinetic Codes, cached
//   data.apply_skinning_weights(model) the model's learned skinning weights in every prior
//   data.frames(i, t0, n)             those frames, scaled, each #V by 3
//   data.targets(i, t0, n)            X_gt [n, V, 3] and J_gt [n, F, 9] of frames [t0, t0 + n),
//                                     streamed from frames.npy (only those rows are read)
//   data.prior(i, t0, n)              the skinning prior's Jacobians [n, F, 9] of those frames
//                                     (undefined for the rest prior)
//   data.add_annotation_variants(sequences, count, sigma_cm, seed)
//                                     count other annotations of their characters (annotation_jitter.hpp),
//                                     each a character of its own, and the sequences again with each
// Every character is scaled to config.character_height (its rest bounding-box height along y),
// with its frames and keypoints, so the network sees one scale and errors are in the metric's
// 1.7 m convention. A non-finite frame or keypoint is reported naming the sequence and frame.
#include <map>
#include <string>
#include <vector>

#include "smf/data/dataset/dataset_loader.hpp"
#include "smf/data/keypoints/annotation_jitter.hpp"
#include "smf/data/keypoints/projection.hpp"
#include "smf/geom/mesh_hash.hpp"
#include "smf/geom/wks.hpp"
#include "smf/model/mesh_inputs.hpp"
#include "smf/model/smf_model.hpp"

namespace smf {

struct TrainingCharacter {
  std::string name;
  double scale = 1;            // applied to the rest mesh, frames and keypoints
  MeshInputs<float> inputs;    // of the scaled rest mesh
  KeypointMatrix rest_keypoints;   // of the scaled rest mesh (its annotation)
  KeypointAnnotation annotation;
};

struct TrainingSequence {
  std::string name;
  int character = 0;      // index into TrainingData::character()
  int frames = 0;         // T
  Tensor<float> gamma;    // [T, K, D] keypoints (scaled; projected when D = 2)
  Eigen::MatrixXd keypoints3d;  // T by 66, scaled, never projected: skinning weights are fitted to 3D motion
  Tensor<float> codes;    // [T, K*D] motion codes z (after compute_codes)
  Tensor<float> delta;    // [T, K*D] keypoint displacements gamma-delta (after compute_codes)
};

struct WindowTargets {
  Tensor<float> X;  // [n, V, 3] scaled frames
  Tensor<float> J;  // [n, F, 9] their Jacobians w.r.t. the rest mesh
};

// The height used for scaling: the rest mesh's extent along y.
inline double rest_height(const Mesh& m) {
  const double h = mesh_height(m.V);
  if (!(h > 0)) throw std::invalid_argument("rest mesh has no extent along y");
  return h;
}

class TrainingData {
 public:
  TrainingData(const DatasetLoader& loader, const std::vector<std::string>& names, const SmfConfig& config,
               const std::string& wks_cache_dir = "")
      : loader_(loader), config_(config), wks_cache_dir_(wks_cache_dir) {
    std::map<uint64_t, int> by_hash;
    for (const std::string& name : names) {
      const std::string where = loader.root() + "/" + name;
      TrainingSequence s;
      s.name = name;
      const nlohmann::json meta = loader.meta(name);
      s.frames = meta["frames"].get<int>();
      Mesh rest = loader.rest(name);
      const uint64_t h = mesh_hash(rest);
      auto it = by_hash.find(h);
      if (it == by_hash.end()) {
        it = by_hash.emplace(h, int(characters_.size())).first;
        const KeypointAnnotation a = loader.annotation(name);
        characters_.push_back(make_character(meta["character"].get<std::string>(), rest, a, wks_cache_dir, where));
      }
      s.character = it->second;
      const double scale = characters_[size_t(s.character)].scale;
      int D = 0;
      Eigen::MatrixXd S = read_keypoints_npy(where + "/keypoints.npy", &D);
      if (S.rows() != s.frames || D != 3)
        throw std::runtime_error(where + "/keypoints.npy: expected " + std::to_string(s.frames) + " frames of 3D keypoints");
      for (Eigen::Index t = 0; t < S.rows(); ++t)
        if (!S.row(t).allFinite())
          throw std::runtime_error(where + "/keypoints.npy: frame " + std::to_string(t) + " holds NaN or Inf");
      set_keypoints(s, S * scale, where);
      sequences_.push_back(std::move(s));
    }
  }

  // count other annotations of the characters of sequences `of` (jittered_annotation, sigma_cm per
  // axis at 1.7 m; drawn from seed), each a character of its own, and each of those sequences again
  // with each of them, its keypoints taken from its frames through it: a model trained on them does
  // not depend on where exactly one annotator put the keypoints. Call before compute_codes.
  // Returns the new sequences' indices.
  std::vector<int> add_annotation_variants(const std::vector<int>& of, int count, double sigma_cm, uint64_t seed) {
    if (count < 0 || !(sigma_cm >= 0) || !std::isfinite(sigma_cm))
      throw std::invalid_argument("add_annotation_variants: count " + std::to_string(count) + " and sigma " + std::to_string(sigma_cm) +
                                  " cm must be >= 0");
    std::mt19937_64 rng(seed);
    std::map<int, std::vector<int>> variants;  // character -> its variants
    std::vector<int> added;
    for (int i : of) {
      const TrainingSequence s = sequence(i);  // a copy: sequences_ grows
      const std::string where = loader_.root() + "/" + s.name;
      auto it = variants.find(s.character);
      if (it == variants.end()) {
        it = variants.emplace(s.character, std::vector<int>()).first;
        const std::string name = character(s.character).name;  // copies: characters_ grows
        const KeypointAnnotation own = character(s.character).annotation;
        const Mesh rest = loader_.rest(s.name);
        const double sigma = sigma_cm / 170 * config_.character_height / character(s.character).scale;  // mesh units
        for (int v = 0; v < count; ++v) {
          const KeypointAnnotation a = jittered_annotation(rest.V, rest.F, own, sigma, rng);
          it->second.push_back(int(characters_.size()));
          characters_.push_back(make_character(name + "~" + std::to_string(v + 1), rest, a, wks_cache_dir_, where));
        }
      }
      const std::vector<Eigen::MatrixXd> X = frames(i, 0, s.frames);  // scaled
      for (int c : it->second) {
        TrainingSequence t;
        t.name = s.name, t.character = c, t.frames = s.frames;
        set_keypoints(t, keypoint_sequence(X, character(c).inputs.rest.F, character(c).annotation), where);
        added.push_back(int(sequences_.size()));
        sequences_.push_back(std::move(t));
      }
    }
    return added;
  }

  int size() const { return int(sequences_.size()); }
  const TrainingSequence& sequence(int i) const { return sequences_.at(size_t(i)); }
  int num_characters() const { return int(characters_.size()); }
  const TrainingCharacter& character(int c) const { return characters_.at(size_t(c)); }
  const MeshInputs<float>& inputs(int i) const { return character(sequence(i).character).inputs; }
  // gamma-delta [T, K*D] of sequence i as the model takes it (config.displacement_origin).
  Tensor<float> displacements(const SmfModel<float>& model, int i) const {
    return model.displacements(sequence(i).gamma, &character(sequence(i).character).rest_keypoints);
  }

  // Every character's skinning prior with the model's learned weights (SmfModel::apply_skinning_weights).
  void apply_skinning_weights(const SmfModel<float>& model) {
    for (auto& ch : characters_) model.apply_skinning_weights(ch.inputs);
  }
  // Character c's prior with other vertex weights (#V by 22): the trainer's cross-fitted folds.
  void set_skinning_weights(int c, const Eigen::MatrixXd& W) { SmfModel<float>::set_skinning_weights(W, characters_.at(size_t(c)).inputs); }

  // z of every sequence from the model's (frozen) Kinetic Codes, or gamma-delta without them;
  // gamma-delta itself beside it (the temporal module's motion input).
  void compute_codes(const SmfModel<float>& model) {
    for (auto& s : sequences_) {
      s.delta = model.displacements(s.gamma, &character(s.character).rest_keypoints);
      s.codes = model.codes ? model.codes->encode_sequence(s.delta) : s.delta;
    }
  }

  Var<float> prior(int i, int t0, int n) const {
    const TrainingSequence& s = sequence(i);
    if (t0 < 0 || n < 0 || t0 + n > s.frames) throw std::out_of_range("TrainingData::prior: frames outside the sequence " + s.name);
    return skinning_jacobians(inputs(i), s.gamma.data() + int64_t(t0) * config_.motion_dim(), n, config_.keypoint_dim, config_.local_corrective());
  }

  // The rest pose of character c held still for n frames: keypoints gamma [n, K, D] (projected for
  // D = 2) and targets X = rest, J = J0. Training on it keeps the model's answer to "no motion"
  // the rest mesh (the identity test).
  std::pair<Tensor<float>, WindowTargets> rest_window(int c, int n) const {
    const TrainingCharacter& ch = character(c);
    Eigen::MatrixXd S(1, 3 * kNumKeypoints);
    for (int k = 0; k < kNumKeypoints; ++k) S.block<1, 3>(0, 3 * k) = ch.rest_keypoints.row(k);
    if (config_.keypoint_dim == 2) S = project_orthographic(S);
    const int64_t V = ch.inputs.num_vertices(), F = ch.inputs.num_faces(), KD = S.cols();
    Tensor<float> gamma = Tensor<float>::empty({n, config_.num_keypoints, config_.keypoint_dim});
    WindowTargets out{Tensor<float>::empty({n, V, 3}), Tensor<float>::empty({n, F, 9})};
    for (int t = 0; t < n; ++t) {
      for (int64_t j = 0; j < KD; ++j) gamma[t * KD + j] = float(S(0, j));
      for (int64_t v = 0; v < V; ++v)
        for (int d = 0; d < 3; ++d) out.X[(t * V + v) * 3 + d] = float(ch.inputs.rest.V(v, d));
      std::copy_n(ch.inputs.J0.value().data(), F * 9, out.J.data() + t * F * 9);
    }
    return {std::move(gamma), std::move(out)};
  }

  // Frames [t0, t0 + n) of sequence i, scaled (each #V by 3), streamed from frames.npy.
  std::vector<Eigen::MatrixXd> frames(int i, int t0, int n) const {
    const TrainingSequence& s = sequence(i);
    SequenceWindow w = loader_.window(s.name, t0, n);
    for (int t = 0; t < n; ++t) {
      Eigen::MatrixXd& X = w.frames[size_t(t)];
      X *= character(s.character).scale;
      if (!X.allFinite())
        throw std::runtime_error(loader_.root() + "/" + s.name + "/frames.npy: frame " + std::to_string(t0 + t) + " holds NaN or Inf");
    }
    return std::move(w.frames);
  }

  WindowTargets targets(int i, int t0, int n) const {
    const TrainingCharacter& ch = character(sequence(i).character);
    const std::vector<Eigen::MatrixXd> frames_in = frames(i, t0, n);
    const int64_t V = ch.inputs.num_vertices(), F = ch.inputs.num_faces();
    WindowTargets out{Tensor<float>::empty({n, V, 3}), Tensor<float>::empty({n, F, 9})};
    for (int t = 0; t < n; ++t) {
      const Eigen::MatrixXd& X = frames_in[size_t(t)];
      const Eigen::MatrixXd J = jacobians(ch.inputs.solver->gradient(), X);  // F x 9
      for (int64_t v = 0; v < V; ++v)
        for (int c = 0; c < 3; ++c) out.X[(t * V + v) * 3 + c] = float(X(v, c));
      for (int64_t f = 0; f < F; ++f)
        for (int c = 0; c < 9; ++c) out.J[(t * F + f) * 9 + c] = float(J(f, c));
    }
    return out;
  }

 private:
  TrainingCharacter make_character(const std::string& name, Mesh rest, const KeypointAnnotation& a, const std::string& cache_dir,
                                   const std::string& where) const {
    TrainingCharacter ch;
    ch.name = name;
    try {
      ch.scale = config_.character_height / rest_height(rest);
    } catch (const std::exception& e) {
      throw std::runtime_error(where + "/rest.obj: " + e.what());
    }
    rest.V *= ch.scale;
    ch.rest_keypoints = keypoint_positions(rest, a);
    ch.annotation = a;
    WksOptions wo;
    wo.k = config_.wks_eigenpairs;
    wo.energies = config_.wks_energies;
    wo.cache_dir = cache_dir;
    if (!cache_dir.empty()) std::filesystem::create_directories(cache_dir);
    ch.inputs = make_mesh_inputs<float>(rest, face_wks(rest, wo), nullptr, config_.skinning_prior() ? &a : nullptr, config_.bones_seen());
    return ch;
  }

  // s's keypoints from S (T by 66, scaled): gamma projected for a 2D model.
  void set_keypoints(TrainingSequence& s, Eigen::MatrixXd S, const std::string& where) const {
    s.keypoints3d = S;
    if (config_.keypoint_dim == 2) S = project_orthographic(S);
    if (config_.num_keypoints * config_.keypoint_dim != S.cols())
      throw std::runtime_error(where + ": " + std::to_string(S.cols()) + " keypoint values per frame, the model takes " +
                               std::to_string(config_.motion_dim()));
    s.gamma = to_tensor<float>(S, {S.rows(), config_.num_keypoints, config_.keypoint_dim});
  }

  DatasetLoader loader_;
  SmfConfig config_;
  std::string wks_cache_dir_;
  std::vector<TrainingCharacter> characters_;
  std::vector<TrainingSequence> sequences_;
};

}  // namespace smf
