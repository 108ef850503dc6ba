#pragma once
// StreamingInference: a trained SmfModel applied to a target mesh and a keypoint motion of any
// length, frame by frame into a FrameSink, with memory flat in the sequence length.
//
// Once per target (InferenceTarget, prepare_inference_target):
//   validate the mesh (degenerate faces dropped: the annotation is renumbered to match), scale it
//   to config.character_height (Y extent) for the network, MeshInputs (WKS, Poisson factor, J0),
//   PointNet features C chunk by chunk (SmfModel::chunk_features), and the keypoint-face placement.
//   f_D's per-face first-layer part is taken from C again for each block of frames (not kept).
// Once per motion: the Kinetic Codes of the whole motion ([T, K*D]: tiny).
// Then window by window (W = config.window frames): the skinning prior's Jacobians of the window
//   (keypoint skinning of the target, when the model has that prior); per face chunk, f_D on the window's codes
//   ([W, chunk, hidden] activations: a whole [W, F, 256] one is ~1 GB at 30k faces) and the
//   temporal module with that chunk's state carried to the next window; every part of f_D and f_C
//   is per face, so chunking faces changes nothing but the memory. By default two chains of
//   temporal windows, the second shifted by W/2, are cross-faded (run_cross_faded) so that no
//   window edge shows. One Poisson solve per window (or half window) of Jacobians [w, F, 3, 3],
//   placement (placement.hpp), scaling back to the target's units, and each frame to the sink.
//   Nothing per frame is kept.
//
//   StreamingInference<T> inf(model, mesh, annotation, options);
//   inf.run(gamma [T, K, D], sink)                    codes from the model
//   inf.run_codes(z [T, K*D], gamma [T, K, D], sink)  given codes (e.g. blended); gamma places
// Everything runs under NoGradGuard.
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/geom/validate_mesh.hpp"
#include "smf/geom/wks.hpp"
#include "smf/model/frame_sink.hpp"
#include "smf/model/placement.hpp"
#include "smf/model/smf_model.hpp"

namespace smf {

struct InferenceOptions {
  // Faces per f_D / temporal pass: bounds the activations ([W, chunk, 256] floats). 512 against
  // 1024 at 30k faces (bench_inference --face-chunk, 2026-12-21): peak 159.4 vs 165.0 MB (fast),
  // 180.5 vs 200.3 (default; 1 thread, 100 frames), frames/s within 2% (2 threads, two rounds);
  // 256 lost a third of the speed.
  int64_t face_chunk = 512;
  // Rows (frames x faces of a chunk) per f_D pass: bounds f_D's [rows, hidden] activations within
  // a chunk's frames. 0: 2^20 floats (4 MB) per activation of f_D's widest layer, i.e. 8192 rows
  // for `fast` (128 wide), 4096 for default (256): against 8192 for default, 186.4 -> 170.6 MB
  // peak at 30k faces (2 threads) at the same frames/s; 4096 for `fast` cost it 3%.
  int64_t fd_rows = 0;
  std::string wks_cache_dir;  // empty: WKS not cached
  std::string source = "target mesh";  // names the mesh in error messages
  Placement placement = Placement::absolute;  // placement.hpp
  // Two chains of temporal windows, shifted by half a window and cross-faded (run_cross_faded):
  // no step at the window edges. false: one chain, as the model's forward_window runs.
  bool cross_fade_windows = true;
};

template <class T>
struct InferenceTarget {
  Mesh rest;                     // validated, the target's own units (what frames are written in)
  double scale = 1.0;            // network units per target unit
  MeshInputs<T> inputs;          // of the scaled rest mesh
  KeypointPlacement placement;   // in network units
  KeypointMatrix rest_keypoints;  // of the scaled rest mesh (its annotation), network units
  std::vector<int64_t> chunk_begin;     // [chunks + 1] face ranges
  std::vector<Var<T>> features, J0;     // per chunk: PointNet's per-face features [chunk, c], J0 [chunk, 9]
  bool cross_fade_windows = true;       // InferenceOptions
  int64_t fd_rows = 8192;               // InferenceOptions' (0 resolved)
  int64_t num_faces() const { return rest.F.rows(); }
  int64_t num_vertices() const { return rest.V.rows(); }
};

// wks: optional #F by E per-face WKS of the validated mesh (computed, and cached, when null).
template <class T>
InferenceTarget<T> prepare_inference_target(const SmfModel<T>& model, const Mesh& mesh, const KeypointAnnotation& annotation,
                                            const InferenceOptions& opt = {}, const Eigen::MatrixXd* wks = nullptr) {
  const SmfConfig& c = model.config;
  if (opt.face_chunk <= 0) throw std::invalid_argument("StreamingInference: face_chunk must be positive");
  if (opt.fd_rows < 0) throw std::invalid_argument("StreamingInference: fd_rows must be positive (or 0: from f_D's widths)");
  if (c.num_keypoints != kNumKeypoints)
    throw std::invalid_argument("StreamingInference: the model takes " + std::to_string(c.num_keypoints) + " keypoints, annotations have " +
                                std::to_string(kNumKeypoints));
  validate_keypoint_annotation(annotation, int(mesh.F.rows()), opt.source + " annotation");
  InferenceTarget<T> t;
  MeshReport report;
  t.rest = validate_mesh(mesh, opt.source, &report);
  const KeypointAnnotation a = renumber_annotation(annotation, report.dropped_faces, int(mesh.F.rows()), opt.source);
  const double height = mesh_height(t.rest.V);
  if (!(height > 0)) throw std::invalid_argument(opt.source + ": the mesh has no height (Y extent 0); Y is up");
  t.scale = c.character_height / height;
  const Mesh scaled{t.rest.V * t.scale, t.rest.F};
  const int64_t F = scaled.F.rows();
  if (wks) {
    if (wks->rows() != F || wks->cols() != c.wks_energies)
      throw std::invalid_argument("StreamingInference: WKS is " + std::to_string(wks->rows()) + " by " + std::to_string(wks->cols()) +
                                  ", expected " + std::to_string(F) + " by " + std::to_string(c.wks_energies));
    t.inputs = make_mesh_inputs<T>(scaled, *wks, nullptr, c.skinning_prior() ? &a : nullptr, c.bones_seen());
  } else {
    t.inputs = prepare_mesh_inputs<T>(scaled, c, opt.wks_cache_dir, &a);
  }
  model.apply_skinning_weights(t.inputs);
  t.placement = KeypointPlacement(scaled, a, c.keypoint_dim, opt.placement);
  t.rest_keypoints = keypoint_positions(scaled, a);
  t.cross_fade_windows = opt.cross_fade_windows;
  t.fd_rows = opt.fd_rows > 0 ? opt.fd_rows : (int64_t(1) << 20) / *std::max_element(c.fd_hidden.begin(), c.fd_hidden.end());
  NoGradGuard guard;
  for (int64_t b = 0; b < F; b += opt.face_chunk) t.chunk_begin.push_back(b);
  t.chunk_begin.push_back(F);
  t.features = model.chunk_features(t.inputs, t.chunk_begin);
  for (size_t i = 0; i + 1 < t.chunk_begin.size(); ++i) t.J0.push_back(slice(t.inputs.J0, 0, t.chunk_begin[i], t.chunk_begin[i + 1]));
  // The preprocessing's blocks (the WKS, PointNet's activations) are of sizes the frames never ask
  // for: cached, they would stay resident for the whole motion.
  BufferPool::local().release_cached();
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
    run_codes(model_.motion_codes(gamma, &target_.rest_keypoints), gamma, sink);
  }

  // z [T, K*D] codes (what f_D takes), gamma [T, K, D] the keypoints they stand for (placement).
  void run_codes(const Tensor<T>& z, const Tensor<T>& gamma, const FrameSink& sink) const {
    check_motion(gamma);
    const SmfConfig& c = model_.config;
    const int64_t n = gamma.size(0), KD = c.motion_dim();
    if (z.shape() != Shape{n, KD})
      shape_error("StreamingInference", "codes must be [" + std::to_string(n) + ", " + std::to_string(KD) + "], got " + z.shape().str());
    NoGradGuard guard;
    const Var<T> codes = Var<T>::constant(z);
    // the temporal module's motion input (config.temporal_motion_input): the displacements
    const Var<T> delta = c.temporal_motion_input ? Var<T>::constant(model_.displacements(gamma, &target_.rest_keypoints)) : Var<T>();
    auto motion = [&](int64_t start, int64_t len) { return delta.defined() ? slice(delta, 0, start, start + len) : Var<T>(); };
    if (model_.temporal && target_.cross_fade_windows && c.window >= 2 && c.window % 2 == 0)
      return run_cross_faded(codes, gamma.data(), n, sink, motion);
    std::vector<TemporalState<T>> state = initial_states();
    Tensor<T> smoothed;  // config.corrective_smoothing's filtered correction of the last frame
    for (int64_t start = 0; start < n; start += c.window) {
      const int64_t w = std::min(int64_t(c.window), n - start);
      Var<T> prior;
      Tensor<T> J = deform(codes, gamma.data(), start, w, prior);  // [w, F, 9]
      if (model_.temporal)
        for (size_t i = 0; i < state.size(); ++i) {
          const Tensor<T> Jc = take_chunk(J, i);
          add_chunk(J, i, model_.temporal->forward(Var<T>::constant(Jc), target_.J0[i], state[i], motion(start, w)).value(), Jc, nullptr);
        }
      emit(J, prior, gamma.data(), start, sink, smoothed);
    }
  }

 private:
  // The temporal module's windows restart (window_state reset) or change their E_C input every W
  // frames, which shows as a step in the correctives. Two chains of windows, the second shifted by
  // H = W/2, each run exactly as in training (consecutive windows, state carried along its chain);
  // every frame's correctives are the chains' mean weighted by a triangle over each window
  // (1 at its middle, 1/W at its ends), so no window edge shows. Frames [0, H) have
  // the first chain only. f_D runs once per frame; the temporal module twice.
  template <class Motion>
  void run_cross_faded(const Var<T>& codes, const T* g0, int64_t n, const FrameSink& sink, const Motion& motion) const {
    const int64_t H = model_.config.window / 2, blocks = (n + H - 1) / H;
    std::vector<TemporalState<T>> state[2] = {initial_states(), initial_states()};
    Tensor<T> smoothed;  // as in run_codes
    // The prior is not kept with its block but taken again when the block is emitted: two blocks
    // live hold J and the correctives only (4 of [H, F, 9], not 6).
    struct Block {
      int64_t start = 0;
      Tensor<T> J, corr;  // [len, F, 9] f_D's Jacobians, weighted correctives
      std::vector<T> weight;  // [len] sum of the weights
    };
    auto block = [&](int64_t b) {
      Block k;
      k.start = b * H;
      Var<T> prior;
      k.J = deform(codes, g0, k.start, std::min(H, n - k.start), prior);
      prior = Var<T>();  // freed before corr is made, so that corr takes its pool block
      k.corr = Tensor<T>(k.J.shape());
      k.weight.assign(size_t(k.J.size(0)), T(0));
      return k;
    };
    // The window that starts at block a and runs over b (null at the end of the motion), a face
    // chunk at a time: the chunk's frames are gathered from both blocks and its weighted
    // correctives go straight back into them (no window-sized copy of J or of the correctives).
    auto window = [&](Block& a, Block* b) {
      const int64_t la = a.J.size(0), lb = b ? b->J.size(0) : 0, F = target_.num_faces();
      std::vector<T> w(size_t(la + lb));
      for (int64_t u = 0; u < la + lb; ++u) w[size_t(u)] = std::min(T(u) + T(0.5), T(2 * H - u) - T(0.5)) / T(H);
      auto frame_of = [&](int64_t u) -> std::pair<Block*, int64_t> { return u < la ? std::make_pair(&a, u) : std::make_pair(b, u - la); };
      std::vector<TemporalState<T>>& chain = state[(a.start / H) % 2];
      for (size_t i = 0; i < chain.size(); ++i) {
        const int64_t c0 = target_.chunk_begin[i], m = target_.chunk_begin[i + 1] - c0;
        Tensor<T> Jc = Tensor<T>::empty({la + lb, m, 9});
        for (int64_t u = 0; u < la + lb; ++u) {
          const auto [k, v] = frame_of(u);
          std::copy_n(k->J.data() + (v * F + c0) * 9, m * 9, Jc.data() + u * m * 9);
        }
        const Tensor<T> out = model_.temporal->forward(Var<T>::constant(Jc), target_.J0[i], chain[i], motion(a.start, la + lb)).value();
        for (int64_t u = 0; u < la + lb; ++u) {
          const auto [k, v] = frame_of(u);
          const T s = w[size_t(u)], *po = out.data() + u * m * 9, *pj = Jc.data() + u * m * 9;
          T* corr = k->corr.data() + (v * F + c0) * 9;
          for (int64_t j = 0; j < m * 9; ++j) corr[j] += s * (po[j] - pj[j]);
        }
      }
      for (int64_t u = 0; u < la + lb; ++u) {
        const auto [k, v] = frame_of(u);
        k->weight[size_t(v)] += w[size_t(u)];
      }
    };
    auto finish = [&](Block& k) {
      const int64_t F9 = target_.num_faces() * 9, len = k.J.size(0);
      for (int64_t v = 0; v < len; ++v)
        for (int64_t j = 0; j < F9; ++j) k.J[v * F9 + j] += k.corr[v * F9 + j] / k.weight[size_t(v)];
      k.corr = Tensor<T>();
      emit(k.J, prior_of(g0, k.start, len), g0, k.start, sink, smoothed);
    };
    Block prev = block(0);
    for (int64_t b = 1; b < blocks; ++b) {
      // The last block is shorter than H, so none of its buffers is of a size the pool holds:
      // let the cached ones go rather than keep both sizes resident.
      if (n - b * H < H) BufferPool::local().release_cached();
      Block cur = block(b);
      window(prev, &cur);  // prev's last window: both its windows are in
      finish(prev);
      prev = std::move(cur);
    }
    window(prev, nullptr);
    finish(prev);
  }

  std::vector<TemporalState<T>> initial_states() const {
    std::vector<TemporalState<T>> s(target_.features.size());
    if (model_.temporal)
      for (size_t i = 0; i < s.size(); ++i) {
        s[i] = model_.temporal->initial_state(target_.chunk_begin[i + 1] - target_.chunk_begin[i]);
        s[i].keep_encoded = true;  // E_C's [chunk, enc] instead of the [chunk, W, 9] correctives
      }
    return s;
  }

  // f_D's Jacobians [w, F, 9] of frames [start, start + w), face chunk by face chunk; prior: the
  // frames' skinning prior (skinning_jacobians; undefined for the rest prior).
  Tensor<T> deform(const Var<T>& codes, const T* g0, int64_t start, int64_t w, Var<T>& prior) const {
    const int64_t F = target_.num_faces();
    const Var<T> zw = slice(codes, 0, start, start + w);  // [w, K*D]
    prior = prior_of(g0, start, w);
    Tensor<T> J = Tensor<T>::empty({w, F, 9});
    for (size_t i = 0; i < target_.features.size(); ++i) {
      const int64_t b = target_.chunk_begin[i], m = target_.chunk_begin[i + 1] - b;
      // f_D's per-face part [m, h0], taken again for each block: kept, it would be [F, h0] resident
      // (30 MB at 30k faces, default) for a [m, c] x [c, h0] product per chunk and block.
      const Var<T> part = model_.deformation.mesh_part(target_.J0[i], target_.features[i]);
      const int64_t step = std::max<int64_t>(1, target_.fd_rows / m);  // frames per pass
      const Var<T> prior_chunk = prior.defined() ? slice(prior, 1, b, b + m) : Var<T>();  // [w, m, P]
      for (int64_t t0 = 0; t0 < w; t0 += step) {
        const int64_t n = std::min(step, w - t0);
        const Var<T> prior_part = prior_chunk.defined() && n < w ? slice(prior_chunk, 0, t0, t0 + n) : prior_chunk;
        const Tensor<T> Jc = model_.deformation.forward(part, target_.J0[i], slice(zw, 0, t0, t0 + n), prior_part).value();  // [n, m, 9]
        for (int64_t t = 0; t < n; ++t) std::copy_n(Jc.data() + t * m * 9, m * 9, J.data() + ((t0 + t) * F + b) * 9);
      }
    }
    return J;
  }

  // The skinning prior [w, F, P] of frames [start, start + w) (skinning_jacobians; undefined for the rest prior).
  Var<T> prior_of(const T* g0, int64_t start, int64_t w) const {
    const SmfConfig& c = model_.config;
    return skinning_jacobians(target_.inputs, g0 + start * c.motion_dim(), w, int(c.keypoint_dim), c.local_corrective());
  }

  // Face chunk i of J [w, F, 9] -> [w, chunk, 9].
  Tensor<T> take_chunk(const Tensor<T>& J, size_t i) const {
    const int64_t w = J.size(0), F = J.size(1), b = target_.chunk_begin[i], m = target_.chunk_begin[i + 1] - b;
    Tensor<T> out = Tensor<T>::empty({w, m, 9});
    for (int64_t t = 0; t < w; ++t) std::copy_n(J.data() + (t * F + b) * 9, m * 9, out.data() + t * m * 9);
    return out;
  }

  // Chunk i of `into` [w, F, 9] += weight[t] * (out - in) [w, chunk, 9] (the correctives; weight null: 1).
  void add_chunk(Tensor<T>& into, size_t i, const Tensor<T>& out, const Tensor<T>& in, const std::vector<T>* weight) const {
    const int64_t w = into.size(0), F = into.size(1), b = target_.chunk_begin[i], m = target_.chunk_begin[i + 1] - b;
    for (int64_t t = 0; t < w; ++t) {
      const T s = weight ? (*weight)[size_t(t)] : T(1);
      for (int64_t j = 0; j < m * 9; ++j) into[(t * F + b) * 9 + j] += s * (out[t * m * 9 + j] - in[t * m * 9 + j]);
    }
  }

  // The corrected Jacobians J [w, F, 9] of frames [start, start + w) and their prior: the rest
  // gate and the corrective's filter (in place, correct_in_place), one Poisson solve, placement,
  // the target's units, each frame to the sink. J is overwritten.
  // smoothed [F, 9]: the filtered correction of the frame before `start` (empty before the first)
  void emit(Tensor<T>& J, const Var<T>& prior, const T* g0, int64_t start, const FrameSink& sink, Tensor<T>& smoothed) const {
    const int64_t w = J.size(0), V = target_.num_vertices(), KD = model_.config.motion_dim();
    if (prior.defined()) correct_in_place(J, prior, smoothed);
    Tensor<T> X = Tensor<T>::empty({w, V, 3});
    target_.inputs.solver->solve(J.data(), w, X.data());  // J [w, F, 3, 3] as poisson_solve takes it
    Eigen::MatrixXd out(V, 3);
    for (int64_t t = 0; t < w; ++t) {
      ConstMatrixMap<T> Xt(X.data() + t * V * 3, V, 3);
      const Eigen::RowVector3d tau = target_.placement.translation(Xt, g0 + (start + t) * KD, g0);
      out = (Xt.template cast<double>().rowwise() + tau) / target_.scale;
      sink(start + t, out);
    }
  }

  // J [w, F, 9] -> J^S + c in place, with J^S the prior's Jacobians [w, F, 9 of P] and c the
  // correction J - J^S: times the rest gate g (SmfModel::gate_correction's, config.rest_gate) and
  // config.corrective_scale, then filtered over frames (config.corrective_smoothing a: c_s(t) = a c_s(t-1) + (1 - a) c(t) from
  // c_s(0) = c(0); `smoothed` [F, 9] carries c_s from window to window).
  void correct_in_place(Tensor<T>& J, const Var<T>& prior, Tensor<T>& smoothed) const {
    const SmfConfig& c = model_.config;
    const bool gate = c.rest_gate > 0, smooth = c.corrective_smoothing > 0, scale = c.corrective_scale != 1;
    if (!gate && !smooth && !scale) return;
    const int64_t w = J.size(0), F = J.size(1), F9 = F * 9, P = prior.shape()[2];
    const Tensor<T> sliced = P == 9 ? Tensor<T>() : slice(prior, 2, 0, 9).value();  // the local corrective's J^S part
    const Tensor<T>& JS = P == 9 ? prior.value() : sliced;
    const Tensor<T> g = gate ? model_.rest_gate(JS, target_.inputs.J0.value()).value() : Tensor<T>();  // [w, F, 1]
    const T a = T(c.corrective_smoothing), s = T(c.corrective_scale);
    const bool first = smooth && smoothed.numel() != F9;  // the motion's first frame
    if (first) smoothed = Tensor<T>::empty({F, 9});
    for (int64_t t = 0; t < w; ++t)
      for (int64_t j = 0; j < F9; ++j) {
        const int64_t i = t * F9 + j;
        T corr = J[i] - JS[i];
        if (gate) corr *= g[t * F + j / 9];
        if (scale) corr *= s;
        if (smooth) corr = smoothed[j] = (first && t == 0 ? corr : a * smoothed[j] + (T(1) - a) * corr);
        J[i] = JS[i] + corr;
      }
  }

  void check_motion(const Tensor<T>& gamma) const {
    const SmfConfig& c = model_.config;
    const Shape& s = gamma.shape();
    if (s.rank() != 3 || s[0] < 1 || s[1] != c.num_keypoints || s[2] != c.keypoint_dim)
      shape_error("StreamingInference", "the motion must be [T >= 1, " + std::to_string(c.num_keypoints) + ", " +
                                            std::to_string(c.keypoint_dim) + "] keypoints for this model, got " + s.str());
    // Units: frame 0's keypoints span about the figure's height (1.2-1.5 x standing, 0.5 x curled
    // up); a span 5 x larger or 10 x smaller is another unit (centimetres, the mesh's own units).
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(s[2], 1e300), hi = -lo;
    for (int64_t k = 0; k < s[1]; ++k)
      for (int64_t d = 0; d < s[2]; ++d)
        lo[d] = std::min(lo[d], double(gamma[k * s[2] + d])), hi[d] = std::max(hi[d], double(gamma[k * s[2] + d]));
    const double span = (hi - lo).norm(), factor = span / c.character_height;
    if (!std::isfinite(span) || factor > 5 || factor < 0.1) {
      // A target lying down is scaled by its Y extent: say so.
      const std::string lying = lying_down_note(target_.rest.V, "the target mesh");
      throw std::invalid_argument("StreamingInference: the motion's frame 0 keypoints span " + std::to_string(span) +
                                  " (diagonal), " + std::to_string(factor) + " x the model's " + std::to_string(c.character_height) +
                                  " m figure: keypoints must be in metres, Y up (a .bvh is scaled to the figure; scale .npy keypoints)" +
                                  (lying.empty() ? "" : "; " + lying));
    }
  }

  const SmfModel<T>& model_;
  InferenceTarget<T> target_;
};

}  // namespace smf
