#pragma once
// KineticCodes: the attention autoencoder over keypoint displacements (paper Sec. 3.2).
//   gamma_delta_k = gamma_k - gamma_0                          [B, T, K*D]
//   z = encode(gamma_delta)   per-frame codes, full-sequence self-attention   [B, T, K*D]
//   gamma_hat = decode(z)                                      [B, T, K*D]
// Each half is Linear(K*D -> d) + sinusoidal PE of the frame index, a pre-norm transformer
// encoder, and Linear(d -> K*D). encode_sequence() handles any length: sequences longer than
// kc_chunk frames are encoded in overlapping chunks, cross-faded over the overlap.
#include <algorithm>
#include <vector>

#include "smf/model/config.hpp"
#include "smf/nn.hpp"

namespace smf {

// Linear + PE + transformer encoder + Linear: one half of the autoencoder.
template <class T>
class SequenceCoder : public nn::Module<T> {
 public:
  SequenceCoder(const SmfConfig& c, nn::Rng& rng)
      : nn::Module<T>("SequenceCoder"),
        in_proj(nn::LinearOptions(c.motion_dim(), c.kc_dim), rng),
        pe(nn::PositionalEncodingOptions(c.kc_dim)),
        encoder(nn::TransformerEncoderOptions(nn::TransformerEncoderLayerOptions(c.kc_dim, c.kc_heads, c.kc_ff),
                                              c.kc_layers),
                rng),
        out_proj(nn::LinearOptions(c.kc_dim, c.motion_dim()), rng) {
    this->register_module("in_proj", in_proj);
    this->register_module("encoder", encoder);
    this->register_module("out_proj", out_proj);
  }
  // x [B, T, K*D] -> [B, T, K*D]
  Var<T> forward(const Var<T>& x) const { return out_proj(encoder(pe(in_proj(x)))); }

  nn::Linear<T> in_proj;
  nn::PositionalEncoding<T> pe;
  nn::TransformerEncoder<T> encoder;
  nn::Linear<T> out_proj;
};

template <class T>
class KineticCodes : public nn::Module<T> {
 public:
  KineticCodes(const SmfConfig& c, nn::Rng& rng)
      : nn::Module<T>("KineticCodes"), encoder(c, rng), decoder(c, rng), config_(c) {
    this->register_module("encoder", encoder);
    this->register_module("decoder", decoder);
  }

  Var<T> encode(const Var<T>& gamma_delta) const { return encoder.forward(checked(gamma_delta, "encode")); }
  Var<T> decode(const Var<T>& z) const { return decoder.forward(checked(z, "decode")); }

  // Eq. 6 averaged over sequences and frames: mean_k |gamma_hat_k - gamma_delta_k|^2.
  Var<T> loss(const Var<T>& gamma_delta) const {
    const Shape& s = gamma_delta.shape();
    return mse(decode(encode(gamma_delta)), gamma_delta) * T(s[-1]);
  }

  // One sequence of any length, without gradients: gamma_delta [T, K*D] -> codes [T, K*D].
  Tensor<T> encode_sequence(const Tensor<T>& gamma_delta) const { return chunked(gamma_delta, true); }
  Tensor<T> decode_sequence(const Tensor<T>& z) const { return chunked(z, false); }

  SequenceCoder<T> encoder, decoder;

 private:
  const Var<T>& checked(const Var<T>& x, const char* what) const {
    const Shape& s = x.shape();
    if (s.rank() != 3 || s[-1] != config_.motion_dim())
      shape_error("KineticCodes", std::string(what) + " needs [B, T, " + std::to_string(config_.motion_dim()) +
                                      "] (K * D), got " + s.str());
    return x;
  }

  Tensor<T> chunked(const Tensor<T>& x, bool encoding) const {
    NoGradGuard guard;
    const Shape& s = x.shape();
    if (s.rank() != 2 || s[1] != config_.motion_dim())
      shape_error("KineticCodes", "a sequence must be [T, " + std::to_string(config_.motion_dim()) + "], got " + s.str());
    const int64_t n = s[0], d = s[1], chunk = config_.kc_chunk, overlap = config_.kc_overlap;
    auto run = [&](const Tensor<T>& part) {
      Var<T> v = Var<T>::constant(part.reshaped({1, part.size(0), d}));
      return (encoding ? encode(v) : decode(v)).value();
    };
    if (n <= chunk) return run(x).reshaped({n, d});
    Tensor<T> out({n, d});
    std::vector<T> weight(std::size_t(n), T(0));
    for (int64_t start = 0;; start += chunk - overlap) {
      const int64_t len = std::min(chunk, n - start);
      Var<T> part = slice(Var<T>::constant(x), 0, start, start + len);
      Tensor<T> y = run(part.value());
      for (int64_t t = 0; t < len; ++t) {
        // Linear ramps over the overlaps, so neighbouring chunks cross-fade.
        T w = T(1);
        if (start > 0 && t < overlap) w = T(t + 1) / T(overlap + 1);
        if (start + len < n && t >= len - overlap) w = std::min(w, T(len - t) / T(overlap + 1));
        weight[start + t] += w;
        for (int64_t j = 0; j < d; ++j) out[(start + t) * d + j] += w * y[t * d + j];
      }
      if (start + len >= n) break;
    }
    for (int64_t t = 0; t < n; ++t)
      for (int64_t j = 0; j < d; ++j) out[t * d + j] /= weight[t];
    return out;
  }

  SmfConfig config_;
};

// gamma [T, K, D] keypoints -> gamma_delta [T, K*D], displacements from `origin` [K*D] (null: the
// first frame, paper Eq. 3).
template <class T>
Tensor<T> keypoint_displacements(const Tensor<T>& gamma, const T* origin = nullptr) {
  const Shape& s = gamma.shape();
  if (s.rank() != 3 || s[0] < 1) shape_error("keypoint_displacements", "keypoints must be [T, K, D] with T >= 1, got " + s.str());
  const int64_t T_ = s[0], n = s[1] * s[2];
  if (!origin) origin = gamma.data();
  Tensor<T> d = Tensor<T>::empty({T_, n});
  for (int64_t t = 0; t < T_; ++t)
    for (int64_t j = 0; j < n; ++j) d[t * n + j] = gamma[t * n + j] - origin[j];
  return d;
}

// The origin of displacement_origin "rest": the target's rest keypoints `rest` [K*D] (projected like
// the motion for D = 2) moved so that their root (keypoint 0) is on frame 0's. A motion that starts
// in the target's rest pose starts at zero wherever it stands; its first pose is not lost.
// gamma [T, K, D] -> [K*D]
template <class T>
std::vector<T> rest_origin(const Tensor<T>& gamma, const std::vector<T>& rest) {
  const Shape& s = gamma.shape();
  if (s.rank() != 3 || s[0] < 1 || int64_t(rest.size()) != s[1] * s[2])
    shape_error("rest_origin", "keypoints must be [T >= 1, K, D] with K*D = " + std::to_string(rest.size()) + ", got " + s.str());
  const int64_t K = s[1], D = s[2];
  std::vector<T> o(rest);
  for (int64_t k = 0; k < K; ++k)
    for (int64_t c = 0; c < D; ++c) o[size_t(k * D + c)] += gamma[c] - rest[size_t(c)];
  return o;
}

}  // namespace smf
