#pragma once
// DeformationModule f_D (paper Eq. 7): per face, MLP([vec(J0_f) 9, z_k (K*D), C_f]) -> 9, ReLU,
// last layer zero-initialized, and J_k = J0 + f_D(...). The first layer is split: its per-face part
// [J0, C] is constant over frames (mesh_part, once per mesh at inference) and its code part is
// shared by all faces of a frame, so the [T, F, hidden] pre-activation is one broadcast add.
// With the skinning prior (config.deformation_prior) the Jacobian input and the residual's base are
// the prior J^S [T, F, 9] of each frame instead of J0: J_k = J^S_k + f_D(J^S_k, z_k, C); its
// first-layer part is then per frame and face (9 inputs: cheap next to the hidden layers).
// With the local corrective (config.corrective_frame) the prior is [J^S | R | S | local bones]
// (skinning_jacobians), f_D sees S and the bones in the face's frame instead of J^S, and its
// output is turned into the world by R: J_k = J^S_k + R_k f_D(S_k, R_k^T bones_k, z_k, C).
#include <numeric>

#include "smf/model/config.hpp"
#include "smf/model/split_linear.hpp"
#include "smf/nn.hpp"

namespace smf {

template <class T>
class DeformationModule : public nn::Module<T> {
 public:
  DeformationModule(const SmfConfig& c, nn::Rng& rng) : nn::Module<T>("DeformationModule"), mlp(options(c), rng), config_(c) {
    this->register_module("mlp", mlp);
  }

  // J0 [F, 9], C [F, c] -> the first layer's per-face part (bias included) [F, hidden0]
  // (without J0's part under the skinning prior, whose Jacobian input changes every frame).
  Var<T> mesh_part(const Var<T>& J0, const Var<T>& C) const {
    if (config_.skinning_prior()) return split_linear_parts(mlp.layer(0), parts(Var<T>(), Var<T>(), C), widths(), 2)[2];
    auto p = split_linear_parts(mlp.layer(0), parts(J0, Var<T>(), C), widths());
    return p[0] + p[2];
  }

  // mesh_part [F, h0], J0 [F, 9], codes z [T, K*D], prior [T, F, P] (skinning_jacobians, P =
  // config.prior_width(); undefined for the rest prior) -> Jacobians J [T, F, 9].
  Var<T> forward(const Var<T>& mesh_part, const Var<T>& J0, const Var<T>& z, const Var<T>& prior = Var<T>()) const {
    if (z.shape().rank() != 2 || z.shape()[1] != config_.motion_dim())
      shape_error("DeformationModule", "codes must be [T, " + std::to_string(config_.motion_dim()) + "], got " + z.shape().str());
    const int64_t F = mesh_part.shape()[0], h0 = mesh_part.shape()[1], T_ = z.shape()[0];
    if (config_.skinning_prior() != prior.defined())
      throw std::invalid_argument(std::string("DeformationModule: ") + (prior.defined() ? "a prior was given to a model without the skinning prior"
                                                                                         : "the skinning prior needs the prior Jacobians"));
    const Shape want{T_, F, config_.prior_width()};
    if (prior.defined() && prior.shape() != want) shape_error("DeformationModule", prior.shape(), want, "prior Jacobians");
    Var<T> motion = split_linear_parts(mlp.layer(0), parts(Var<T>(), z, Var<T>()), widths(), kNoBias)[1];  // [T, h0]
    Var<T> pre = reshape(mesh_part, {1, F, h0}) + reshape(motion, {T_, 1, h0});                     // [T, F, h0]
    if (!prior.defined()) return mlp.forward_from(1, pre) + J0;                                      // [T, F, 9]
    if (!config_.local_corrective()) {
      pre = pre + split_linear_parts(mlp.layer(0), parts(prior, Var<T>(), Var<T>()), widths(), kNoBias)[0];  // + J^S part
      return mlp.forward_from(1, pre) + prior;
    }
    const Var<T> JS = slice(prior, 2, 0, 9), R = slice(prior, 2, 9, 18), S = slice(prior, 2, 18, 27);  // [T, F, 9] each
    auto p = split_linear_parts(mlp.layer(0), parts(S, Var<T>(), Var<T>(), slice(prior, 2, 27, 90)), widths(), kNoBias);
    Var<T> delta = mlp.forward_from(1, pre + p[0] + p[3]);  // [T, F, 9] in the face's frame
    return JS + reshape(matmul(reshape(R, {T_, F, 3, 3}), reshape(delta, {T_, F, 3, 3})), {T_, F, 9});
  }

  nn::MLP<T> mlp;

 private:
  // The first layer's input: [J (or S) 9, z K*D, C c] and, local, [bones in the face's frame 63].
  static std::vector<int64_t> input_widths(const SmfConfig& c) {
    std::vector<int64_t> w{9, c.motion_dim(), c.face_feature_dim};
    if (c.local_corrective()) w.push_back(3 * (c.num_keypoints - 1));
    return w;
  }
  std::vector<int64_t> widths() const { return input_widths(config_); }
  std::vector<Var<T>> parts(const Var<T>& j, const Var<T>& z, const Var<T>& c, const Var<T>& bones = Var<T>()) const {
    if (config_.local_corrective()) return {j, z, c, bones};
    return {j, z, c};
  }
  static nn::MLPOptions options(const SmfConfig& c) {
    const std::vector<int64_t> parts = input_widths(c);
    std::vector<int64_t> w{std::accumulate(parts.begin(), parts.end(), int64_t(0))};
    for (int h : c.fd_hidden) w.push_back(h);
    w.push_back(9);
    return nn::MLPOptions(w).with_zero_last();
  }
  SmfConfig config_;
};

}  // namespace smf
