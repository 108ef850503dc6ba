#pragma once
// TransformerEncoderLayer, pre-norm (Xiong et al. 2020; stable without warm-up):
//   x = x + attn(norm1(x), key_mask)
//   x = x + linear2(act(linear1(norm2(x))))
// forward_first: the first token's output alone ([..., 1, dim]): its query against every key, and
// the feed-forward on that token only; what the other tokens' outputs would cost is never spent.
#include "smf/nn/activation.hpp"
#include "smf/nn/layer_norm.hpp"
#include "smf/nn/multi_head_attention.hpp"

namespace smf::nn {

struct TransformerEncoderLayerOptions {
  int64_t dim = 0, heads = 1, ff_dim = 0;
  Activation activation = Activation::relu;
  double norm_eps = 1e-5;
  TransformerEncoderLayerOptions(int64_t d, int64_t h, int64_t ff) : dim(d), heads(h), ff_dim(ff) {}
  TransformerEncoderLayerOptions& with_activation(Activation a) { activation = a; return *this; }
  TransformerEncoderLayerOptions& with_norm_eps(double e) { norm_eps = e; return *this; }
};

template <class T>
class TransformerEncoderLayer : public Module<T> {
 public:
  TransformerEncoderLayer(const TransformerEncoderLayerOptions& o, Rng& rng)
      : Module<T>("TransformerEncoderLayer"),
        norm1(LayerNormOptions(o.dim).with_eps(o.norm_eps)),
        attn(MultiHeadAttentionOptions(o.dim, o.heads), rng),
        norm2(LayerNormOptions(o.dim).with_eps(o.norm_eps)),
        linear1(LinearOptions(o.dim, o.ff_dim), rng),
        linear2(LinearOptions(o.ff_dim, o.dim).with_init(Init::xavier_uniform), rng),
        options_(o) {
    this->register_module("norm1", norm1);
    this->register_module("attn", attn);
    this->register_module("norm2", norm2);
    this->register_module("linear1", linear1);
    this->register_module("linear2", linear2);
  }

  // x [..., T, dim] -> [..., T, dim].
  Var<T> forward(const Var<T>& x, const Tensor<T>& key_mask = Tensor<T>()) const {
    Var<T> h = add(x, attn(norm1(x), key_mask));
    return add(h, linear2(activate(linear1(norm2(h)), options_.activation)));
  }
  // x [..., T, dim] -> [..., 1, dim], equal to forward(x)'s first token.
  Var<T> forward_first(const Var<T>& x, const Tensor<T>& key_mask = Tensor<T>()) const {
    if (x.shape().rank() < 2) shape_error("TransformerEncoderLayer", "input must be [..., T, dim], got " + x.shape().str());
    const int token_axis = int(x.shape().rank()) - 2;
    const Var<T> n = norm1(x);
    Var<T> h = add(slice(x, token_axis, 0, 1), attn.attend(slice(n, token_axis, 0, 1), n, key_mask));
    return add(h, linear2(activate(linear1(norm2(h)), options_.activation)));
  }
  Var<T> operator()(const Var<T>& x, const Tensor<T>& key_mask = Tensor<T>()) const { return forward(x, key_mask); }
  const TransformerEncoderLayerOptions& options() const { return options_; }

  LayerNorm<T> norm1;
  MultiHeadAttention<T> attn;
  LayerNorm<T> norm2;
  Linear<T> linear1, linear2;

 private:
  TransformerEncoderLayerOptions options_;
};

}  // namespace smf::nn
