#pragma once
// What an evaluation compares: a trained model, or a baseline (the rest pose, keypoint skinning),
// made ready once per target and then run on keypoint sequences.
//   Predictor p = Predictor::from_checkpoint(name, path);  or  Predictor::of_baseline(Baseline::...)
//   PreparedPredictor r = prepare_predictor(p, target, inference_options);
//   run_predictor(r, S, sink);   S T by 66 keypoints in target units; sink(t, #V by 3 frame)
//   aligned_frames(pred, gt, centred, depth_from_truth) -> the two frames as the metrics see them
#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>

#include "smf/eval/evaluation_target.hpp"
#include "smf/model/evaluation.hpp"
#include "smf/model/model_checkpoint.hpp"
#include "smf/model/streaming_inference.hpp"

namespace smf {

// A row of the tables: a model, or a baseline (model == nullptr).
struct Predictor {
  std::string name, path;
  std::unique_ptr<SmfModel<float>> model;
  Baseline baseline = Baseline::rest_pose;

  static Predictor from_checkpoint(const std::string& name, const std::string& path) {
    Predictor p;
    p.name = name, p.path = path, p.model = load_model_checkpoint(path);
    return p;
  }
  static Predictor of_baseline(Baseline b) {
    Predictor p;
    p.name = baseline_name(b), p.baseline = b;
    return p;
  }

  // One line for a report: the checkpoint and its configuration, or how the baseline works.
  std::string describe() const {
    if (!model && baseline == Baseline::rest_pose) return "the rest mesh, placed by the keypoints, never deformed";
    if (!model) return std::string("linear blend skinning driven by the 3D keypoints: bones along the keypoint tree, per-joint rotation from the ") +
                       "keypoints (Kabsch at pelvis and chest, minimal rotation along the limbs), weights by inverse distance to the "
                       "rest bones (data/keypoints/keypoint_skinning.hpp)" +
                       std::string(baseline == Baseline::keypoint_skinning_seen ? ", each vertex's bones only those it sees through the body "
                                                                                  "(the mesh's winding number as the solid)" : "");
    const SmfConfig& c = model->config;
    return path + " (" + std::to_string(c.keypoint_dim) + "D keypoints, Kinetic Codes " + (c.use_kinetic_codes ? "on" : "off") +
           ", temporal module " + (c.use_temporal ? "on" : "off") + ", deformation prior " + c.deformation_prior +
           (c.local_corrective() ? ", corrective in each face's frame" : "") + (c.learned_skinning_weights() ? ", learned skinning weights" : "") +
           (c.bones_seen() ? ", bones seen through the body" : "") + ")";
  }
};

// One predictor made ready for one target.
struct PreparedPredictor {
  std::unique_ptr<StreamingInference<float>> inference;
  std::unique_ptr<BaselineMotion> baseline;
  double scale = 1;  // network units per target unit
  int dim = 3;       // keypoint dimension the predictor takes
};

// The target's one-time work (features, WKS, factorization) for p; io.source is set to the target's name.
inline PreparedPredictor prepare_predictor(const Predictor& p, const EvaluationTarget& t, const InferenceOptions& io) {
  PreparedPredictor r;
  if (p.model) {
    InferenceOptions o = io;
    o.source = t.name;
    auto target = prepare_inference_target(*p.model, t.rest, t.annotation, o);
    if (target.rest.V.rows() != t.rest.V.rows() || target.rest.F.rows() != t.rest.F.rows())
      throw std::logic_error(t.name + ": validating the validated mesh changed it");
    r.scale = target.scale, r.dim = p.model->config.keypoint_dim;
    r.inference = std::make_unique<StreamingInference<float>>(*p.model, std::move(target));
  } else {
    r.scale = 1.7 / mesh_height(t.rest.V);
    r.baseline = std::make_unique<BaselineMotion>(t.rest, t.annotation, r.scale, 3, io.placement, p.baseline);
  }
  return r;
}

// Runs r on keypoints S (T by 66, target units, 3D; projected for a 2D model); each predicted
// frame (target units, validated vertex order) goes to sink.
inline void run_predictor(const PreparedPredictor& r, const Eigen::MatrixXd& S, const FrameSink& sink) {
  const Eigen::MatrixXd g = model_keypoints(S, r.scale, r.dim);
  if (r.inference) r.inference->run(to_tensor<float>(g, {g.rows(), kNumKeypoints, r.dim}), sink);
  else r.baseline->run(g, sink);
}

// centred: both frames moved to their vertex mean first (placement left out of L2-V and L2-dV, as
// the trainer's validation measures; L2-J and L2-N do not see translation). depth_from_truth (2D
// keypoints, which hold no depth): pred moved along z so that its vertex mean's depth is gt's,
// else a walk towards the camera is metres off however well the body moves.
inline std::pair<Eigen::MatrixXd, Eigen::MatrixXd> aligned_frames(const Eigen::MatrixXd& pred, const Eigen::MatrixXd& gt, bool centred,
                                                                 bool depth_from_truth) {
  if (centred) return {pred.rowwise() - pred.colwise().mean(), gt.rowwise() - gt.colwise().mean()};
  if (!depth_from_truth) return {pred, gt};
  Eigen::MatrixXd p = pred;
  p.col(2).array() += gt.col(2).mean() - pred.col(2).mean();
  return {p, gt};
}

}  // namespace smf
