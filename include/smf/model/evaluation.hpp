#pragma once
// Evaluation helpers (examples/evaluate, DESIGN.md "Metrics"): metrics streamed frame by frame,
// frame-weighted totals over sequences, the model's keypoint input from a mesh's keypoints, the
// rest-pose baseline and the Kinetic Codes reconstruction error.
//   StreamingMetrics m(rest, scale); m.add(pred, gt) per frame; m.result()
//                         -> SequenceMetrics, equal to sequence_metrics() on the same frames, but
//                            nothing per frame is kept except the four numbers
//   MetricsTotal t; t.add(sequence metrics); t.v() ...  frame-weighted means over sequences
//   model_keypoints(S, scale, D)     T by 66 keypoints (mesh units) -> T by K*D in network units,
//                                    scaled, and projected orthographically for D = 2: the same
//                                    input TrainingData builds
//   BaselineMotion(rest, annotation, scale, D, placement, kind).run(gamma, sink)
//                                    the rest pose held still, or the keypoint skinning, placed
//                                    in every frame exactly as StreamingInference places its
//                                    predictions
//   codes_reconstruction(codes, gd, D) -> mean keypoint distance |decode(encode(gd)) - gd|
#include <Eigen/Core>
#include <string>
#include <vector>

#include <memory>

#include "smf/data/keypoints/keypoint_skinning.hpp"
#include "smf/data/keypoints/projection.hpp"
#include "smf/geom/metrics.hpp"
#include "smf/model/frame_sink.hpp"
#include "smf/model/kinetic_codes.hpp"
#include "smf/model/placement.hpp"

namespace smf {

class StreamingMetrics {
 public:
  // rest  the shared topology (G and bases); scale multiplies L2-V and L2-dV (centimetre_scale)
  StreamingMetrics(const Mesh& rest, double scale)
      : F_(rest.F), G_(gradient_operator(rest.V, rest.F)), bases_(face_bases(rest.V, rest.F)), scale_(scale), num_vertices_(rest.V.rows()) {}

  void add(const Eigen::MatrixXd& pred, const Eigen::MatrixXd& gt) {
    for (const auto* X : {&pred, &gt})
      if (X->rows() != num_vertices_ || X->cols() != 3)
        throw std::invalid_argument("StreamingMetrics: frame " + std::to_string(v_.size()) + " is " + std::to_string(X->rows()) + " by " +
                                    std::to_string(X->cols()) + ", expected " + std::to_string(num_vertices_) + " by 3");
    v_.push_back(scale_ * l2_v(pred, gt));
    j_.push_back(l2_j(G_, bases_, pred, gt));
    n_.push_back(l2_n(F_, pred, gt));
    if (prev_pred_.size() != 0) dv_.push_back(scale_ * l2_dv(prev_pred_, pred, prev_gt_, gt));
    prev_pred_ = pred, prev_gt_ = gt;
  }

  int64_t frames() const { return int64_t(v_.size()); }

  SequenceMetrics result() const {
    if (v_.empty()) throw std::logic_error("StreamingMetrics: no frames were added");
    auto vec = [](const std::vector<double>& x) { return Eigen::Map<const Eigen::VectorXd>(x.data(), Eigen::Index(x.size())).eval(); };
    SequenceMetrics m;
    m.v = vec(v_), m.dv = vec(dv_), m.j = vec(j_), m.n = vec(n_);
    m.mean_v = m.v.mean(), m.mean_j = m.j.mean(), m.mean_n = m.n.mean();
    m.mean_dv = dv_.empty() ? 0.0 : m.dv.mean();
    return m;
  }

 private:
  Eigen::MatrixXi F_;
  Eigen::SparseMatrix<double> G_;
  Eigen::MatrixXd bases_, prev_pred_, prev_gt_;
  double scale_;
  Eigen::Index num_vertices_;
  std::vector<double> v_, dv_, j_, n_;
};

// Frame-weighted means over sequences (L2-dV over frame pairs), so a set's numbers are the mean
// over all its frames, not over sequences of different lengths.
struct MetricsTotal {
  double sum_v = 0, sum_dv = 0, sum_j = 0, sum_n = 0;
  int64_t frames = 0, pairs = 0, sequences = 0;

  void add(const SequenceMetrics& m) {
    sum_v += m.v.sum(), sum_j += m.j.sum(), sum_n += m.n.sum(), sum_dv += m.dv.sum();
    frames += m.v.size(), pairs += m.dv.size(), ++sequences;
  }
  void add(const MetricsTotal& o) {
    sum_v += o.sum_v, sum_dv += o.sum_dv, sum_j += o.sum_j, sum_n += o.sum_n;
    frames += o.frames, pairs += o.pairs, sequences += o.sequences;
  }
  double v() const { return frames ? sum_v / double(frames) : NAN; }
  double dv() const { return pairs ? sum_dv / double(pairs) : NAN; }
  double j() const { return frames ? sum_j / double(frames) : NAN; }
  double n() const { return frames ? sum_n / double(frames) : NAN; }
};

// S  T by 66 keypoints in the mesh's units; scale  network units per mesh unit; D  2 or 3
inline Eigen::MatrixXd model_keypoints(const Eigen::MatrixXd& S, double scale, int D) {
  if (S.cols() != 3 * kNumKeypoints)
    throw std::invalid_argument("model_keypoints: expected T by " + std::to_string(3 * kNumKeypoints) + " 3D keypoints, got " +
                                std::to_string(S.cols()) + " columns");
  if (D != 2 && D != 3) throw std::invalid_argument("model_keypoints: keypoint dimension must be 2 or 3, got " + std::to_string(D));
  const Eigen::MatrixXd scaled = S * scale;
  return D == 3 ? scaled : project_orthographic(scaled);
}

// The two methods a user has without a trained model, placed by the keypoints (placement.hpp)
// exactly as StreamingInference places a prediction:
//   rest_pose          the rest mesh held still: the floor of a method that moves the body but
//                      never deforms it;
//   keypoint_skinning  linear blend skinning driven by the keypoints (data/keypoints/keypoint_skinning.hpp;
//                      2D keypoints lifted with the rest bone lengths).
// keypoint_skinning_seen: its vertices follow only the bones they see through the body (keypoint_skinning.hpp).
enum class Baseline { rest_pose, keypoint_skinning, keypoint_skinning_seen };

inline const char* baseline_name(Baseline b) {
  return b == Baseline::rest_pose ? "rest pose (no motion)" : b == Baseline::keypoint_skinning ? "keypoint skinning" : "keypoint skinning, bones seen";
}

class BaselineMotion {
 public:
  // rest, annotation  the target (validated); scale  network units per target unit; D  of gamma
  BaselineMotion(const Mesh& rest, const KeypointAnnotation& a, double scale, int D, Placement mode = Placement::absolute,
                 Baseline kind = Baseline::rest_pose)
      : rest_(rest), scale_(scale), placement_(Mesh{rest.V * scale, rest.F}, a, D, mode) {
    if (kind != Baseline::rest_pose)
      skinning_ = std::make_unique<KeypointSkinning>(Mesh{rest.V * scale, rest.F}, a, kind == Baseline::keypoint_skinning_seen);
  }

  // gamma  T by K*D keypoints in network units
  void run(const Eigen::MatrixXd& gamma, const FrameSink& sink) const {
    const int D = placement_.keypoint_dim();
    if (gamma.cols() != kNumKeypoints * D)
      throw std::invalid_argument("BaselineMotion: expected " + std::to_string(kNumKeypoints * D) + " keypoint values per frame, got " +
                                  std::to_string(gamma.cols()));
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> g = gamma;  // rows contiguous
    const Eigen::MatrixXd still = rest_.V * scale_;
    for (Eigen::Index t = 0; t < g.rows(); ++t) {
      const double* gt = g.data() + t * g.cols();
      const Eigen::MatrixXd X = skinning_ ? skinning_->deform(gt, D) : still;
      const Eigen::RowVector3d tau = placement_.translation(X, gt, g.data());
      sink(t, (X.rowwise() + tau) / scale_);
    }
  }

 private:
  Mesh rest_;
  double scale_;
  KeypointPlacement placement_;
  std::unique_ptr<KeypointSkinning> skinning_;
};

struct CodesReconstruction {
  double sum_distance = 0;  // over frames and keypoints, network units
  int64_t count = 0;        // frames * keypoints
  void add(const CodesReconstruction& o) { sum_distance += o.sum_distance, count += o.count; }
  double mean() const { return count ? sum_distance / double(count) : NAN; }
};

// gd [T, K*D] keypoint displacements (SmfModel::displacements) of D-dimensional keypoints, through
// the autoencoder as inference encodes a whole motion (encode_sequence), compared per keypoint.
template <class T>
CodesReconstruction codes_reconstruction(const KineticCodes<T>& codes, const Tensor<T>& gd, int64_t D) {
  if (gd.shape().rank() != 2 || D < 1 || gd.size(1) % D) shape_error("codes_reconstruction", "displacements must be [T, K*D], got " + gd.shape().str());
  const Tensor<T> rec = codes.decode_sequence(codes.encode_sequence(gd));
  const int64_t n = gd.size(0), K = gd.size(1) / D;
  CodesReconstruction r;
  for (int64_t t = 0; t < n; ++t)
    for (int64_t k = 0; k < K; ++k) {
      double s = 0;
      for (int64_t c = 0; c < D; ++c) {
        const double e = double(rec[(t * K + k) * D + c]) - double(gd[(t * K + k) * D + c]);
        s += e * e;
      }
      r.sum_distance += std::sqrt(s);
    }
  r.count = n * K;
  return r;
}

}  // namespace smf
