#pragma once
// SmfModel: the whole pipeline of paper Sec. 3, window by window.
//   codes      = motion_codes(gamma, rest keypoints)  Kinetic Codes of the whole motion [T, K*D]
//                (or gamma-delta itself without them: the ablation)
//   features   = mesh_features(mesh)                  PointNet C [F, c] and f_D's per-face part
//   out        = forward_window(mesh, features, codes of the window, state)
//                J = f_D(J0, z, C) [W, F, 9]; with the temporal module J += J^C (state carries);
//                with config.rest_gate, J = J^S + g (J - J^S), g the rest gate of the prior (config.hpp)
//                X = Poisson(J) [W, V, 3], centred
//   skinning   = learned skinning weights (config.skinning_weights "learned"), applied to a mesh's
//                inputs once (apply_skinning_weights) before any window
// Stage 0 trains `skin_weights` alone, stage 1 `codes` alone; stage 2 trains the rest with both frozen.
#include <memory>

#include "smf/data/keypoints/projection.hpp"
#include "smf/geom/poisson_solve.hpp"
#include "smf/model/config.hpp"
#include "smf/model/deformation_module.hpp"
#include "smf/model/kinetic_codes.hpp"
#include "smf/model/mesh_inputs.hpp"
#include "smf/model/skinning_weight_net.hpp"
#include "smf/model/temporal_module.hpp"
#include "smf/nn.hpp"

namespace smf {

template <class T>
struct MeshFeatures {
  Var<T> C;          // [F, c] PointNet per-face features
  Var<T> fd_part;    // [F, h0] f_D's first layer on [J0, C]
};

template <class T>
struct WindowOutput {
  Var<T> J;  // [W, F, 9] final Jacobians
  Var<T> X;  // [W, V, 3] centred vertices
};

template <class T>
class SmfModel : public nn::Module<T> {
 public:
  explicit SmfModel(const SmfConfig& c) : SmfModel(c, *std::make_unique<nn::Rng>(c.seed)) {}
  SmfModel(const SmfConfig& c, nn::Rng& rng)
      : nn::Module<T>("SmfModel"),
        config(validated(c)),
        codes(c.use_kinetic_codes ? std::make_unique<KineticCodes<T>>(c, rng) : nullptr),
        features(nn::PointNetOptions(c.face_input_dim(), c.face_feature_dim)
                     .with_local({c.pn_local})
                     .with_global({c.pn_global})
                     .with_head_hidden({c.pn_hidden}),
                 rng),
        deformation(c, rng),
        temporal(c.use_temporal ? std::make_unique<TemporalModule<T>>(c, rng) : nullptr),
        skin_weights(c.learned_skinning_weights() ? std::make_unique<SkinningWeightNet<T>>(c.sw_hidden, c.sw_smoothing, rng, c.sw_mirror) : nullptr) {
    if (codes) this->register_module("codes", *codes);
    this->register_module("features", features);
    this->register_module("deformation", deformation);
    if (temporal) this->register_module("temporal", *temporal);
    if (skin_weights) this->register_module("skin_weights", *skin_weights);
  }

  // With learned skinning weights, m's skinning prior takes them (and PointNet's per-face weights
  // follow); idempotent: the net always starts from the keypoint skinning's own weights.
  void apply_skinning_weights(MeshInputs<T>& m) const {
    if (skin_weights && m.skinning) set_skinning_weights(skin_weights->weights(m.rest, m.skinning->with_own_weights()), m);
  }
  // m's skinning prior and PointNet's per-face weights take W (#V by 22 vertex weights, rows summing
  // to 1; also the trainer's cross-fitted folds).
  static void set_skinning_weights(const Eigen::MatrixXd& W, MeshInputs<T>& m) {
    if (!m.skinning) return;
    auto ks = std::make_shared<KeypointSkinning>(*m.skinning);
    ks->set_weights(W);
    const Eigen::MatrixXd Wf = ks->face_weights();
    Tensor<T>& in = m.face_inputs.mutable_value();
    const int64_t F = m.num_faces(), C = in.shape()[1];
    for (int64_t f = 0; f < F; ++f)
      for (int j = 0; j < kNumKeypoints; ++j) in[f * C + C - kNumKeypoints + j] = T(Wf(f, j));
    m.skinning = std::move(ks);
  }

  // gamma [T, K, D] -> gamma-delta [T, K*D] from config.displacement_origin. rest: the target's rest
  // keypoints (network units), which "rest" needs; projected here for D = 2.
  Tensor<T> displacements(const Tensor<T>& gamma, const KeypointMatrix* rest = nullptr) const {
    check_keypoints(gamma);
    if (config.displacement_origin == "first_frame") return keypoint_displacements(gamma);
    if (!rest) throw std::invalid_argument("SmfModel: displacement_origin 'rest' needs the target's rest keypoints");
    Eigen::MatrixXd r(1, 3 * kNumKeypoints);  // keypoints.hpp layout
    for (int k = 0; k < kNumKeypoints; ++k) r.block<1, 3>(0, 3 * k) = rest->row(k);
    if (config.keypoint_dim == 2) r = project_orthographic(r);
    std::vector<T> row(size_t(r.size()));
    for (Eigen::Index j = 0; j < r.size(); ++j) row[size_t(j)] = T(r(j));
    return keypoint_displacements(gamma, rest_origin(gamma, row).data());
  }

  // gamma [T, K, D] -> the per-frame motion representation z [T, K*D], no gradients.
  Tensor<T> motion_codes(const Tensor<T>& gamma, const KeypointMatrix* rest = nullptr) const {
    Tensor<T> delta = displacements(gamma, rest);
    return codes ? codes->encode_sequence(delta) : delta;
  }

  MeshFeatures<T> mesh_features(const MeshInputs<T>& m) const {
    check_face_inputs(m);
    Var<T> C = features(m.face_inputs);
    return {C, deformation.mesh_part(m.J0, C)};
  }

  // mesh_features(m).C's rows [chunk_begin[i], chunk_begin[i + 1]) for each face chunk i, without
  // gradients (inference): PointNet's global feature pooled chunk by chunk, then each chunk's
  // head, so that no [F, hidden] activation is ever whole. f_D's per-face part of a chunk is
  // deformation.mesh_part(J0 of the chunk, C of the chunk).
  std::vector<Var<T>> chunk_features(const MeshInputs<T>& m, const std::vector<int64_t>& chunk_begin) const {
    check_face_inputs(m);
    NoGradGuard guard;
    const size_t n = chunk_begin.size() - 1;
    std::vector<Var<T>> loc(n), C;
    Tensor<T> glob;  // [1, ng]
    for (size_t i = 0; i < n; ++i) {
      loc[i] = features.local(slice(m.face_inputs, 0, chunk_begin[i], chunk_begin[i + 1]));
      const Tensor<T> g = features.pooled(loc[i]).value();
      if (i == 0) glob = g;
      else glob.array() = glob.array().max(g.array());
    }
    for (size_t i = 0; i < n; ++i) {
      C.push_back(features.head_from(loc[i], Var<T>::constant(glob)));
      loc[i] = Var<T>();
    }
    return C;
  }

  TemporalState<T> initial_state(const MeshInputs<T>& m) const {
    return temporal ? temporal->initial_state(m.num_faces()) : TemporalState<T>{};
  }

  // z [W, K*D] for one window -> its Jacobians and centred vertices. prior [W, F, 9]: the
  // skinning prior's Jacobians of the window (skinning_jacobians), undefined for the rest prior.
  // delta [W, K*D]: the window's keypoint displacements (displacements()), which the temporal
  // module takes with config.temporal_motion_input (z itself without Kinetic Codes).
  WindowOutput<T> forward_window(const MeshInputs<T>& m, const MeshFeatures<T>& mf, const Var<T>& z,
                                 TemporalState<T>& state, const Var<T>& prior = Var<T>(), const Var<T>& delta = Var<T>()) const {
    Var<T> J = deformation.forward(mf.fd_part, m.J0, z, prior);  // [W, F, 9]
    if (temporal) J = temporal->forward(J, m.J0, state, delta.defined() || codes ? delta : z);
    J = gate_correction(J, prior, m.J0.value());
    const int64_t W = J.shape()[0], F = J.shape()[1];
    Var<T> X = poisson_solve(m.solver, reshape(J, {W, F, 3, 3}));
    return {J, X};
  }

  // J [W, F, 9] the corrected Jacobians, prior [W, F, P] (skinning_jacobians), J0 [F, 9] ->
  // J^S + g (J - J^S) with config.rest_gate and a skinning prior, else J. Inference applies it too.
  Var<T> gate_correction(const Var<T>& J, const Var<T>& prior, const Tensor<T>& J0) const {
    if (!(config.rest_gate > 0) || !prior.defined()) return J;
    const Var<T> JS = config.local_corrective() ? slice(prior, 2, 0, 9) : prior;
    return JS + mul(rest_gate(JS.value(), J0), J - JS);
  }

  // JS [W, F, 9] the prior's Jacobians, J0 [F, 9] -> g [W, F, 1] (config.rest_gate), no gradients.
  Var<T> rest_gate(const Tensor<T>& JS, const Tensor<T>& J0) const {
    const int64_t W = JS.shape()[0], F = JS.shape()[1];
    const double e2 = config.rest_gate * config.rest_gate;
    Tensor<T> g = Tensor<T>::empty({W, F, 1});
    for (int64_t t = 0; t < W; ++t)
      for (int64_t f = 0; f < F; ++f) {
        double d2 = 0;
        for (int i = 0; i < 9; ++i) {
          const double d = double(JS[(t * F + f) * 9 + i]) - double(J0[f * 9 + i]);
          d2 += d * d;
        }
        g[t * F + f] = T(d2 / (d2 + e2));
      }
    return Var<T>::constant(std::move(g));
  }

  void check_face_inputs(const MeshInputs<T>& m) const {
    if (m.face_inputs.shape()[1] != config.face_input_dim())
      shape_error("SmfModel", "mesh inputs have " + std::to_string(m.face_inputs.shape()[1]) +
                                  " features per face, the model takes " + std::to_string(config.face_input_dim()));
  }

  // Parameters trained in stage 2 (everything but the Kinetic Codes and the skinning weights).
  static bool is_motion_field_parameter(const std::string& name) {
    return name.rfind("codes.", 0) != 0 && name.rfind("skin_weights.", 0) != 0;
  }
  std::vector<Var<T>> motion_field_parameters() const {
    std::vector<Var<T>> p;
    for (auto& np : this->named_parameters())
      if (is_motion_field_parameter(np.first)) p.push_back(np.second);
    return p;
  }

  const SmfConfig config;
  std::unique_ptr<KineticCodes<T>> codes;
  nn::PointNet<T> features;
  DeformationModule<T> deformation;
  std::unique_ptr<TemporalModule<T>> temporal;
  std::unique_ptr<SkinningWeightNet<T>> skin_weights;

 private:
  static SmfConfig validated(const SmfConfig& c) {
    c.validate();
    return c;
  }
  void check_keypoints(const Tensor<T>& gamma) const {
    const Shape& s = gamma.shape();
    if (s.rank() != 3 || s[1] != config.num_keypoints || s[2] != config.keypoint_dim)
      shape_error("SmfModel", "keypoints must be [T, " + std::to_string(config.num_keypoints) + ", " +
                                  std::to_string(config.keypoint_dim) + "], got " + s.str());
  }
};

}  // namespace smf
