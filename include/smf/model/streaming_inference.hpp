#pragma once
// StreamingInference: a trained SmfModel applied to a target mesh and a keypoint motion of any
// length, frame by frame into a FrameSink, with memory flat in the sequence length.
//
// Once per target (InferenceTarget, prepare_inference_target):
//   validate the mesh (degenerate faces dropped: the annotation is renumbered to match), scale it
//   to config.character_height (Y extent) for the network, MeshInputs (WKS, Poisson factor, J0),
//   PointNet features C and f_D's per-face first-layer part, cut into face chunks, and the
//   keypoint-face placement.
// Once per motion: the Kinetic Codes of the whole motion ([T, K*D]: tiny).
// Then window by window (W = config.window frames): the skinning prior's Jacobians of the window
//   (keypoint skinning of the target, when the model has that prior); per face chunk, f_D on the window's codes
//   ([W, chunk, hidden] activations: a whole [W, F, 256] one is ~1 GB at 30k faces) and the
//   temporal module with that chunk's state carried to the next window; every part of f_D and f_C
//   is per face, so chunking faces changes nothing but the memory. One Poisson solve for the
//   window's Jacobians [W, F, 3, 3], placement (placement.hpp), scaling back to the target's units,
//   and each frame to the sink. Nothing per frame is kept.
//
//   StreamingInference<T> inf(model, mesh, annotation, options);
//   inf.run(gamma [T, K, D], sink)                    codes from the model
//   inf.run_codes(z [T, K*D], gamma [T, K, D], sink)  given codes (e.g. blended); gamma places
// Everything runs under NoGradGuard.
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/keypoint_annotation.hpp"
#include "smf/geom/validate_mesh.hpp"
#include "smf/geom/wks.hpp"
#include "smf/model/frame_sink.hpp"
#include "smf/model/placement.hpp"
#include "smf/model/smf_model.hpp"

namespace smf {

struct InferenceOptions {
  // Faces per f_D / temporal pass: bounds the activations ([W, chunk, 256] floats). 1024 against
  // 2048 at 30k faces (bench_inference --face-chunk): default preset peak 478.7 vs 777.4 MB
  // (1 thread), 8.56 vs 8.54 frames/s; fast 23.6 vs 20.7 frames/s (2 threads).
  int64_t face_chunk = 1024;
  std::string wks_cache_dir;  // empty: WKS not cached
  std::string source = "target mesh";  // names the mesh in error messages
  Placement placement = Placement::absolute;  // placement.hpp
};

template <class T>
struct InferenceTarget {
  Mesh rest;                     // validated, the target's own units (what frames are written in)
  double scale = 1.0;            // network units per target unit
  MeshInputs<T> inputs;          // of the scaled rest mesh
  KeypointPlacement placement;   // in network units
  KeypointMatrix rest_keypoints;  // of the scaled rest mesh (its annotation), network units
  std::vector<int64_t> chunk_begin;     // [chunks + 1] face ranges
  std::vector<Var<T>> fd_part, J0;      // per chunk: [chunk, h0], [chunk, 9]
  int64_t num_faces() const { return rest.F.rows(); }
  int64_t num_vertices() const { return rest.V.rows(); }
};

// The annotation of `faces` (indices into the input mesh) after validate_mesh dropped `dropped`.
inline KeypointAnnotation renumber_annotation(const KeypointAnnotation& a, const std::vector<int>& dropped, int input_faces,
                                              const std::string& source) {
  if (dropped.empty()) return a;
  std::vector<int> map(size_t(input_faces), 0);
  for (int f : dropped) map[size_t(f)] = -1;
  for (int f = 0, n = 0; f < input_faces; ++f)
    if (map[size_t(f)] >= 0) map[size_t(f)] = n++;
  KeypointAnnotation out;
  for (int k = 0; k < kNumKeypoints; ++k) {
    for (int f : a.faces[size_t(k)])
      if (map[size_t(f)] >= 0) out.faces[size_t(k)].push_back(map[size_t(f)]);
    if (out.faces[size_t(k)].empty())
      throw std::invalid_argument(source + ": every face annotated for keypoint '" + keypoint_names()[size_t(k)] +
                                  "' is degenerate and was dropped");
  }
  return out;
}

// wks: optional #F by E per-face WKS of the validated mesh (computed, and cached, when null).
template <class T>
InferenceTarget<T> prepare_inference_target(const SmfModel<T>& model, const Mesh& mesh, const KeypointAnnotation& annotation,
                                            const InferenceOptions& opt = {}, const Eigen::MatrixXd* wks = nullptr) {
  const SmfConfig& c = model.config;
  if (opt.face_chunk <= 0) throw std::invalid_argument("StreamingInference: face_chunk must be positive");
  if (c.num_keypoints != kNumKeypoints)
    throw std::invalid_argument("StreamingInference: the model takes " + std::to_string(c.num_keypoints) + " keypoints, annotations have " +
                                std::to_string(kNumKeypoints));
  validate_keypoint_annotation(annotation, int(mesh.F.rows()), opt.source + " annotation");
  InferenceTarget<T> t;
  MeshReport report;
  t.rest = validate_mesh(mesh, opt.source, &report);
  const KeypointAnnotation a = renumber_annotation(annotation, report.dropped_faces, int(mesh.F.rows()), opt.source);
  const double height = t.rest.V.col(1).maxCoeff() - t.rest.V.col(1).minCoeff();
  if (!(height > 0)) throw std::invalid_argument(opt.source + ": the mesh has no height (Y extent 0); Y is up");
  t.scale = c.character_height / height;
  const Mesh scaled{t.rest.V * t.scale, t.rest.F};
  const int64_t F = scaled.F.rows();
  if (wks) {
    if (wks->rows() != F || wks->cols() != c.wks_energies)
      throw std::invalid_argument("StreamingInference: WKS is " + std::to_string(wks->rows()) + " by " + std::to_string(wks->cols()) +
                                  ", expected " + std::to_string(F) + " by " + std::to_string(c.wks_energies));
    t.inputs = make_mesh_inputs<T>(scaled, *wks, nullptr, c.skinning_prior() ? &a : nullptr);
  } else {
    t.inputs = prepare_mesh_inputs<T>(scaled, c, opt.wks_cache_dir, &a);
  }
  t.placement = KeypointPlacement(scaled, a, c.keypoint_dim, opt.placement);
  t.rest_keypoints = keypoint_positions(scaled, a);
  NoGradGuard guard;
  MeshFeatures<T> mf = model.mesh_features(t.inputs);
  for (int64_t b = 0; b < F; b += opt.face_chunk) t.chunk_begin.push_back(b);
  t.chunk_begin.push_back(F);
  for (size_t i = 0; i + 1 < t.chunk_begin.size(); ++i) {
    t.fd_part.push_back(slice(mf.fd_part, 0, t.chunk_begin[i], t.chunk_begin[i + 1]));
    t.J0.push_back(slice(t.inputs.J0, 0, t.chunk_begin[i], t.chunk_begin[i + 1]));
  }
  return t;
}

template <class T>
class StreamingInference {
 public:
  StreamingInference(const SmfModel<T>& model, InferenceTarget<T> target) : model_(model), target_(std::move(target)) {}
  StreamingInference(const SmfModel<T>& model, const Mesh& mesh, const KeypointAnnotation& a, const InferenceOptions& opt = {})
      : StreamingInference(model, prepare_inference_target(model, mesh, a, opt)) {}

  const InferenceTarget<T>& target() const { return target_; }

  // gamma [T, K, D] keypoints (metres, Y up) -> T frames to the sink.
  void run(const Tensor<T>& gamma, const FrameSink& sink) const {
    check_motion(gamma);
    run_codes(model_.motion_codes(gamma), gamma, sink);
  }

  // z [T, K*D] codes (what f_D takes), gamma [T, K, D] the keypoints they stand for (placement).
  void run_codes(const Tensor<T>& z, const Tensor<T>& gamma, const FrameSink& sink) const {
    check_motion(gamma);
    const SmfConfig& c = model_.config;
    const int64_t n = gamma.size(0), KD = c.motion_dim();
    if (z.shape() != Shape{n, KD})
      shape_error("StreamingInference", "codes must be [" + std::to_string(n) + ", " + std::to_string(KD) + "], got " + z.shape().str());
    NoGradGuard guard;
    const int64_t F = target_.num_faces(), V = target_.num_vertices(), W = c.window;
    const size_t chunks = target_.fd_part.size();
    std::vector<TemporalState<T>> state(chunks);
    if (model_.temporal)
      for (size_t i = 0; i < chunks; ++i) state[i] = model_.temporal->initial_state(target_.chunk_begin[i + 1] - target_.chunk_begin[i]);
    const Var<T> codes = Var<T>::constant(z);
    const T* g0 = gamma.data();
    Eigen::MatrixXd out(V, 3);
    for (int64_t start = 0; start < n; start += W) {
      const int64_t w = std::min(W, n - start);
      Var<T> zw = slice(codes, 0, start, start + w);  // [w, K*D]
      Tensor<T> J = Tensor<T>::empty({w, F, 3, 3});
      const Var<T> prior = skinning_jacobians(target_.inputs, g0 + start * KD, w, int(c.keypoint_dim));  // [w, F, 9] or none
      for (size_t i = 0; i < chunks; ++i) {
        const Var<T> prior_chunk = prior.defined() ? slice(prior, 1, target_.chunk_begin[i], target_.chunk_begin[i + 1]) : Var<T>();
        Var<T> Jc = model_.deformation.forward(target_.fd_part[i], target_.J0[i], zw, prior_chunk);  // [w, chunk, 9]
        if (model_.temporal) Jc = model_.temporal->forward(Jc, target_.J0[i], state[i]);
        const int64_t b = target_.chunk_begin[i], m = target_.chunk_begin[i + 1] - b;
        for (int64_t t = 0; t < w; ++t)
          std::copy_n(Jc.value().data() + t * m * 9, m * 9, J.data() + (t * F + b) * 9);
      }
      const Tensor<T> X = poisson_solve(target_.inputs.solver, Var<T>::constant(std::move(J))).value();  // [w, V, 3]
      for (int64_t t = 0; t < w; ++t) {
        ConstMatrixMap<T> Xt(X.data() + t * V * 3, V, 3);
        const Eigen::RowVector3d tau = target_.placement.translation(Xt, g0 + (start + t) * KD, g0);
        out = (Xt.template cast<double>().rowwise() + tau) / target_.scale;
        sink(start + t, out);
      }
    }
  }

 private:
  void check_motion(const Tensor<T>& gamma) const {
    const SmfConfig& c = model_.config;
    const Shape& s = gamma.shape();
    if (s.rank() != 3 || s[0] < 1 || s[1] != c.num_keypoints || s[2] != c.keypoint_dim)
      shape_error("StreamingInference", "the motion must be [T >= 1, " + std::to_string(c.num_keypoints) + ", " +
                                            std::to_string(c.keypoint_dim) + "] keypoints for this model, got " + s.str());
  }

  const SmfModel<T>& model_;
  InferenceTarget<T> target_;
};

}  // namespace smf
