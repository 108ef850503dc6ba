#pragma once
// LayerNorm over the last dimension (the engine's fused layer_norm), gamma = 1 and beta = 0 at init.
#include "smf/nn/module.hpp"

namespace smf::nn {

struct LayerNormOptions {
  int64_t dim = 0;
  double eps = 1e-5;
  explicit LayerNormOptions(int64_t d) : dim(d) {}
  LayerNormOptions& with_eps(double e) { eps = e; return *this; }
};

template <class T>
class LayerNorm : public Module<T> {
 public:
  explicit LayerNorm(const LayerNormOptions& o) : Module<T>("LayerNorm"), options_(o) {
    if (o.dim <= 0) throw std::invalid_argument("LayerNorm: dim must be positive, got " + std::to_string(o.dim));
    weight = make_parameter(Tensor<T>::full(Shape{o.dim}, T(1)));  // gamma [dim]
    bias = make_parameter(Tensor<T>::zeros(Shape{o.dim}));         // beta [dim]
    this->register_parameter("weight", weight);
    this->register_parameter("bias", bias);
  }
  Var<T> forward(const Var<T>& x) const {
    if (x.shape().rank() < 1 || x.shape()[-1] != options_.dim)
      shape_error("LayerNorm", x.shape(), weight.shape(), "input's last dimension must equal dim; input and weight");
    return layer_norm(x, weight, bias, T(options_.eps));
  }
  Var<T> operator()(const Var<T>& x) const { return forward(x); }
  const LayerNormOptions& options() const { return options_; }

  Var<T> weight, bias;

 private:
  LayerNormOptions options_;
};

}  // namespace smf::nn
