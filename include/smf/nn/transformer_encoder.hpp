#pragma once
// TransformerEncoder: N pre-norm encoder layers, then (by default) a final LayerNorm, which a
// pre-norm stack needs because its residual stream is never normalized otherwise.
#include <memory>

#include "smf/nn/transformer_encoder_layer.hpp"

namespace smf::nn {

struct TransformerEncoderOptions {
  TransformerEncoderLayerOptions layer;
  int64_t num_layers = 1;
  bool final_norm = true;
  TransformerEncoderOptions(const TransformerEncoderLayerOptions& l, int64_t n) : layer(l), num_layers(n) {}
  TransformerEncoderOptions& with_final_norm(bool b) { final_norm = b; return *this; }
};

template <class T>
class TransformerEncoder : public Module<T> {
 public:
  TransformerEncoder(const TransformerEncoderOptions& o, Rng& rng) : Module<T>("TransformerEncoder"), options_(o) {
    if (o.num_layers < 1) throw std::invalid_argument("TransformerEncoder: num_layers must be >= 1");
    for (int64_t i = 0; i < o.num_layers; ++i) {
      layers_.push_back(std::make_unique<TransformerEncoderLayer<T>>(o.layer, rng));
      this->register_module("layers." + std::to_string(i), *layers_.back());
    }
    if (o.final_norm) {
      norm_ = std::make_unique<LayerNorm<T>>(LayerNormOptions(o.layer.dim).with_eps(o.layer.norm_eps));
      this->register_module("norm", *norm_);
    }
  }

  Var<T> forward(Var<T> x, const Tensor<T>& key_mask = Tensor<T>()) const {
    for (auto& l : layers_) x = l->forward(x, key_mask);
    return norm_ ? norm_->forward(x) : x;
  }
  // x [..., T, dim] -> [..., 1, dim], forward(x)'s first token: the last layer computes it alone.
  Var<T> forward_first(Var<T> x, const Tensor<T>& key_mask = Tensor<T>()) const {
    for (size_t i = 0; i + 1 < layers_.size(); ++i) x = layers_[i]->forward(x, key_mask);
    x = layers_.back()->forward_first(x, key_mask);
    return norm_ ? norm_->forward(x) : x;
  }
  Var<T> operator()(const Var<T>& x, const Tensor<T>& key_mask = Tensor<T>()) const { return forward(x, key_mask); }
  TransformerEncoderLayer<T>& layer(std::size_t i) { return *layers_.at(i); }
  std::size_t num_layers() const { return layers_.size(); }
  const TransformerEncoderOptions& options() const { return options_; }

 private:
  TransformerEncoderOptions options_;
  std::vector<std::unique_ptr<TransformerEncoderLayer<T>>> layers_;
  std::unique_ptr<LayerNorm<T>> norm_;
};

}  // namespace smf::nn
