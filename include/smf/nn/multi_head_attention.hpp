#pragma once
// MultiHeadAttention: self-attention over the token axis of x [..., T, d]:
//   out_proj(attention(q_proj(x), k_proj(x), v_proj(x)))
// and attend(queries [..., Tq, d], x): the same for some of x's tokens only (their queries against
// all of x's keys), as when only the first token's output is read.
// with the fused kernel of attention.hpp. Every leading index is its own sequence, so one call
// attends over time for every mesh face at once ([F, W, d]). Projections are Xavier-initialized.
#include "smf/nn/attention.hpp"
#include "smf/nn/linear.hpp"

namespace smf::nn {

struct MultiHeadAttentionOptions {
  int64_t dim = 0, heads = 1;
  bool bias = true;
  MultiHeadAttentionOptions(int64_t d, int64_t h) : dim(d), heads(h) {}
  MultiHeadAttentionOptions& with_bias(bool b) { bias = b; return *this; }
};

template <class T>
class MultiHeadAttention : public Module<T> {
 public:
  MultiHeadAttention(const MultiHeadAttentionOptions& o, Rng& rng)
      : Module<T>("MultiHeadAttention"),
        q_proj(proj(o), rng),
        k_proj(proj(o), rng),
        v_proj(proj(o), rng),
        out_proj(proj(o), rng),
        options_(o) {
    this->register_module("q_proj", q_proj);
    this->register_module("k_proj", k_proj);
    this->register_module("v_proj", v_proj);
    this->register_module("out_proj", out_proj);
  }

  // x [..., T, dim]; key_mask (optional) [..., T], nonzero = attend to that token.
  Var<T> forward(const Var<T>& x, const Tensor<T>& key_mask = Tensor<T>()) const {
    return attend(x, x, key_mask);
  }
  // queries [..., Tq, dim] (typically tokens of x), x [..., T, dim] -> [..., Tq, dim].
  Var<T> attend(const Var<T>& queries, const Var<T>& x, const Tensor<T>& key_mask = Tensor<T>()) const {
    for (const Var<T>* a : {&queries, &x})
      if (a->shape().rank() < 2 || a->shape()[-1] != options_.dim)
        shape_error("MultiHeadAttention", "input must be [..., T, " + std::to_string(options_.dim) + "], got " +
                                              a->shape().str());
    return out_proj(attention(q_proj(queries), k_proj(x), v_proj(x), options_.heads, key_mask));
  }
  Var<T> operator()(const Var<T>& x, const Tensor<T>& key_mask = Tensor<T>()) const { return forward(x, key_mask); }
  const MultiHeadAttentionOptions& options() const { return options_; }

  Linear<T> q_proj, k_proj, v_proj, out_proj;

 private:
  static LinearOptions proj(const MultiHeadAttentionOptions& o) {
    if (o.dim <= 0 || o.heads <= 0 || o.dim % o.heads)
      throw std::invalid_argument("MultiHeadAttention: dim " + std::to_string(o.dim) +
                                  " must be a positive multiple of heads " + std::to_string(o.heads));
    return LinearOptions(o.dim, o.dim).with_bias(o.bias).with_init(Init::xavier_uniform);
  }
  MultiHeadAttentionOptions options_;
};

}  // namespace smf::nn
