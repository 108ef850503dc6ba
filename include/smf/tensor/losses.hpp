#pragma once
// Fused losses: mean squared error and sum of squares.
#include "smf/tensor/var.hpp"

namespace smf {

// mean((a - b)^2) over all elements; a and b must have the same shape.
template <class T>
Var<T> mse(const Var<T>& a, const Var<T>& b) {
  if (a.shape() != b.shape()) shape_error("mse", a.shape(), b.shape());
  const T inv_n = T(1) / T(a.numel() ? a.numel() : 1);
  Tensor<T> out = Tensor<T>::scalar((a.value().array() - b.value().array()).square().sum() * inv_n);
  return record_op("mse", std::move(out), {a, b}, [a, b, inv_n](const Tensor<T>& g) {
    const T c = T(2) * inv_n * g[0];
    if (a.requires_grad()) a.grad().array() += c * (a.value().array() - b.value().array());
    if (b.requires_grad()) b.grad().array() -= c * (a.value().array() - b.value().array());
  });
}

// sum(x^2) over all elements.
template <class T>
Var<T> sum_of_squares(const Var<T>& x) {
  Tensor<T> out = Tensor<T>::scalar(x.value().array().square().sum());
  return record_op("sum_of_squares", std::move(out), {x}, [x](const Tensor<T>& g) {
    x.grad().array() += T(2) * g[0] * x.value().array();
  });
}

}  // namespace smf
