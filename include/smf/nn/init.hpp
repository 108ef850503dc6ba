#pragma once
// Parameter initializers, all drawn from a caller-owned Rng so a seed fixes every weight.
#include <cmath>

#include "smf/nn/module.hpp"

namespace smf::nn {

enum class Init {
  kaiming_uniform,  // U(-a, a), a = sqrt(6 / fan_in): keeps activations' scale through ReLU layers
  xavier_uniform,   // U(-a, a), a = sqrt(6 / (fan_in + fan_out)): for linear/tanh/attention maps
  zeros,            // for last layers that must start as the identity of a residual (J = J0 + 0)
};

inline const char* init_name(Init i) {
  switch (i) {
    case Init::kaiming_uniform: return "kaiming_uniform";
    case Init::xavier_uniform: return "xavier_uniform";
    case Init::zeros: return "zeros";
  }
  return "?";
}

// While one is alive on this thread, init_weight gives zeros and draws nothing from its Rng: for a
// model whose every parameter is about to be read from a file (load_model_checkpoint), where the
// random draws were most of the load time (0.8 s of an ASan build's checkpoint fuzzing run).
class SkipInitGuard {
 public:
  SkipInitGuard() : previous_(active()) { active() = true; }
  ~SkipInitGuard() { active() = previous_; }
  SkipInitGuard(const SkipInitGuard&) = delete;
  SkipInitGuard& operator=(const SkipInitGuard&) = delete;
  static bool skipping() { return active(); }

 private:
  static bool& active() {
    thread_local bool on = false;
    return on;
  }
  bool previous_;
};

// A [fan_out, fan_in] weight.
template <class T>
Tensor<T> init_weight(Init init, int64_t fan_out, int64_t fan_in, Rng& rng) {
  const Shape s{fan_out, fan_in};
  if (SkipInitGuard::skipping()) return Tensor<T>::zeros(s);
  switch (init) {
    case Init::kaiming_uniform: {
      const T a = T(std::sqrt(6.0 / double(std::max<int64_t>(fan_in, 1))));
      return Tensor<T>::uniform(s, rng, -a, a);
    }
    case Init::xavier_uniform: {
      const T a = T(std::sqrt(6.0 / double(std::max<int64_t>(fan_in + fan_out, 1))));
      return Tensor<T>::uniform(s, rng, -a, a);
    }
    case Init::zeros: return Tensor<T>::zeros(s);
  }
  return Tensor<T>::zeros(s);
}

}  // namespace smf::nn
