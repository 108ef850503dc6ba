#pragma once
// DeformationModule f_D (paper Eq. 7): per face, MLP([vec(J0_f) 9, z_k (K*D), C_f]) -> 9, ReLU,
// last layer zero-initialized, and J_k = J0 + f_D(...). The first layer is split: its per-face part
// [J0, C] is constant over frames (mesh_part, once per mesh at inference) and its code part is
// shared by all faces of a frame, so the [T, F, hidden] pre-activation is one broadcast add.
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

  // J0 [F, 9], C [F, c] -> the first layer's per-face part (bias included) [F, hidden0].
  Var<T> mesh_part(const Var<T>& J0, const Var<T>& C) const {
    auto p = split_linear_parts(mlp.layer(0), {J0, Var<T>(), C}, widths());
    return p[0] + p[2];
  }

  // mesh_part [F, h0], J0 [F, 9], codes z [T, K*D] -> Jacobians J [T, F, 9].
  Var<T> forward(const Var<T>& mesh_part, const Var<T>& J0, const Var<T>& z) const {
    if (z.shape().rank() != 2 || z.shape()[1] != config_.motion_dim())
      shape_error("DeformationModule", "codes must be [T, " + std::to_string(config_.motion_dim()) + "], got " + z.shape().str());
    const int64_t F = mesh_part.shape()[0], h0 = mesh_part.shape()[1], T_ = z.shape()[0];
    Var<T> motion = split_linear_parts(mlp.layer(0), {Var<T>(), z, Var<T>()}, widths(), 3)[1];  // [T, h0]
    Var<T> pre = reshape(mesh_part, {1, F, h0}) + reshape(motion, {T_, 1, h0});                // [T, F, h0]
    return mlp.forward_from(1, pre) + J0;                                                       // [T, F, 9]
  }

  nn::MLP<T> mlp;

 private:
  std::vector<int64_t> widths() const { return {9, config_.motion_dim(), config_.face_feature_dim}; }
  static nn::MLPOptions options(const SmfConfig& c) {
    std::vector<int64_t> w{9 + c.motion_dim() + c.face_feature_dim};
    for (int h : c.fd_hidden) w.push_back(h);
    w.push_back(9);
    return nn::MLPOptions(w).with_zero_last();
  }
  SmfConfig config_;
};

}  // namespace smf
