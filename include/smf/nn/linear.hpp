#pragma once
// Linear: y = x W^T + b over the last dimension of x [..., in] -> [..., out], one GEMM for all rows
// (the engine's fused linear op). Weight [out, in], bias [out] (zero at init).
#include "smf/nn/init.hpp"
#include "smf/nn/module.hpp"

namespace smf::nn {

struct LinearOptions {
  int64_t in = 0, out = 0;
  bool bias = true;
  Init init = Init::kaiming_uniform;
  LinearOptions(int64_t in_features, int64_t out_features) : in(in_features), out(out_features) {}
  LinearOptions& with_bias(bool b) { bias = b; return *this; }
  LinearOptions& with_init(Init i) { init = i; return *this; }
  LinearOptions& zero_init() { init = Init::zeros; return *this; }
};

template <class T>
class Linear : public Module<T> {
 public:
  Linear(const LinearOptions& o, Rng& rng) : Module<T>("Linear"), options_(o) {
    if (o.in <= 0 || o.out <= 0)
      throw std::invalid_argument("Linear: in and out must be positive, got in=" + std::to_string(o.in) +
                                  " out=" + std::to_string(o.out));
    weight = make_parameter(init_weight<T>(o.init, o.out, o.in, rng));  // [out, in]
    this->register_parameter("weight", weight);
    if (o.bias) {
      bias = make_parameter(Tensor<T>::zeros(Shape{o.out}));  // [out]
      this->register_parameter("bias", bias);
    }
  }

  Var<T> forward(const Var<T>& x) const {
    check_input(x);
    return linear(x, weight, bias);
  }
  // relu(forward(x)), fused (linear_relu).
  Var<T> forward_relu(const Var<T>& x) const {
    check_input(x);
    return linear_relu(x, weight, bias);
  }
  Var<T> operator()(const Var<T>& x) const { return forward(x); }
  const LinearOptions& options() const { return options_; }

  Var<T> weight, bias;  // bias undefined without bias

 private:
  void check_input(const Var<T>& x) const {
    if (x.shape().rank() < 1 || x.shape()[-1] != options_.in)
      shape_error("Linear", x.shape(), weight.shape(), "input's last dimension must equal in; input and weight");
  }
  LinearOptions options_;
};

}  // namespace smf::nn
