#pragma once
// Activation: the nonlinearity an MLP or feed-forward block applies between its layers.
#include <string>

#include "smf/tensor.hpp"

namespace smf::nn {

enum class Activation { none, relu, gelu, tanh, sigmoid, softplus };

inline const char* activation_name(Activation a) {
  switch (a) {
    case Activation::none: return "none";
    case Activation::relu: return "relu";
    case Activation::gelu: return "gelu";
    case Activation::tanh: return "tanh";
    case Activation::sigmoid: return "sigmoid";
    case Activation::softplus: return "softplus";
  }
  return "?";
}
inline Activation activation_from_name(const std::string& s) {
  for (Activation a : {Activation::none, Activation::relu, Activation::gelu, Activation::tanh, Activation::sigmoid,
                       Activation::softplus})
    if (s == activation_name(a)) return a;
  throw std::invalid_argument("activation_from_name: unknown activation '" + s + "'");
}

template <class T>
Var<T> activate(const Var<T>& x, Activation a) {
  switch (a) {
    case Activation::none: return x;
    case Activation::relu: return relu(x);
    case Activation::gelu: return gelu(x);
    case Activation::tanh: return smf::tanh(x);
    case Activation::sigmoid: return sigmoid(x);
    case Activation::softplus: return softplus(x);
  }
  return x;
}

}  // namespace smf::nn
