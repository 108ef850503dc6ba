#pragma once
// MLP: Linear layers through widths {in, h1, ..., out}, the activation between them (and after the
// last one only with activate_last, for feature extractors such as PointNet's shared MLP).
// zero_last starts the output at exactly zero (residual heads: J = J0 + MLP(...)).
#include <memory>

#include "smf/nn/activation.hpp"
#include "smf/nn/linear.hpp"

namespace smf::nn {

struct MLPOptions {
  std::vector<int64_t> widths;  // at least {in, out}
  Activation activation = Activation::relu;
  bool activate_last = false;
  bool zero_last = false;
  Init init = Init::kaiming_uniform;
  explicit MLPOptions(std::vector<int64_t> w) : widths(std::move(w)) {}
  MLPOptions& with_activation(Activation a) { activation = a; return *this; }
  MLPOptions& with_activate_last(bool b = true) { activate_last = b; return *this; }
  MLPOptions& with_zero_last(bool b = true) { zero_last = b; return *this; }
  MLPOptions& with_init(Init i) { init = i; return *this; }
};

template <class T>
class MLP : public Module<T> {
 public:
  MLP(const MLPOptions& o, Rng& rng) : Module<T>("MLP"), options_(o) {
    if (o.widths.size() < 2) throw std::invalid_argument("MLP: needs at least two widths {in, out}");
    for (std::size_t i = 0; i + 1 < o.widths.size(); ++i) {
      const bool last = i + 2 == o.widths.size();
      LinearOptions lo(o.widths[i], o.widths[i + 1]);
      lo.init = last && o.zero_last ? Init::zeros : o.init;
      layers_.push_back(std::make_unique<Linear<T>>(lo, rng));
      this->register_module("layers." + std::to_string(i), *layers_.back());
    }
  }

  Var<T> forward(const Var<T>& x) const { return forward_from(0, x); }
  Var<T> operator()(const Var<T>& x) const { return forward(x); }
  // Runs layers first.. on h, which is layer `first`'s input (or, for first > 0, the output of
  // layer first-1 before its activation: the activation is applied here).
  Var<T> forward_from(std::size_t first, Var<T> h) const {
    if (first > 0) h = activate(h, options_.activation);
    for (std::size_t i = first; i < layers_.size(); ++i) {
      const bool activated = i + 1 < layers_.size() || options_.activate_last;
      if (activated && options_.activation == Activation::relu) {
        h = layers_[i]->forward_relu(h);  // the ReLU fused into the layer's product
        continue;
      }
      h = layers_[i]->forward(h);
      if (activated) h = activate(h, options_.activation);
    }
    return h;
  }

  std::size_t num_layers() const { return layers_.size(); }
  Linear<T>& layer(std::size_t i) { return *layers_.at(i); }
  const Linear<T>& layer(std::size_t i) const { return *layers_.at(i); }
  const MLPOptions& options() const { return options_; }

 private:
  MLPOptions options_;
  std::vector<std::unique_ptr<Linear<T>>> layers_;
};

}  // namespace smf::nn
