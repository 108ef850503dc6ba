#pragma once
// Reductions over one axis (sum, mean, max with argmax routing) and over everything (sum, mean).
#include <limits>

#include "smf/tensor/parallel.hpp"
#include "smf/tensor/var.hpp"

namespace smf {

namespace detail {
// out[o, k] = scale * sum_i x[o, i, k]; backward spreads scale * g back over i.
template <class T>
Var<T> sum_axis_scaled(const char* name, const Var<T>& x, int axis, bool keepdim, T scale) {
  axis = normalize_axis(name, axis, x.shape().rank());
  AxisSplit sp = split_at_axis(x.shape(), axis);
  Tensor<T> out{x.shape().reduced(axis, keepdim)};
  const T* px = x.value().data();
  T* po = out.data();
  parallel_for(sp.outer, sp.n * sp.inner, [=](int64_t o) {
    for (int64_t i = 0; i < sp.n; ++i)
      for (int64_t k = 0; k < sp.inner; ++k) po[o * sp.inner + k] += px[(o * sp.n + i) * sp.inner + k];
    for (int64_t k = 0; k < sp.inner; ++k) po[o * sp.inner + k] *= scale;
  });
  return record_op(name, std::move(out), {x}, [x, sp, scale](const Tensor<T>& g) {
    T* gx = x.grad().data();
    const T* pg = g.data();
    parallel_for(sp.outer, sp.n * sp.inner, [=](int64_t o) {
      for (int64_t i = 0; i < sp.n; ++i)
        for (int64_t k = 0; k < sp.inner; ++k) gx[(o * sp.n + i) * sp.inner + k] += scale * pg[o * sp.inner + k];
    });
  });
}
template <class T>
Var<T> sum_all_scaled(const char* name, const Var<T>& x, T scale) {
  Tensor<T> out = Tensor<T>::scalar(scale * x.value().array().sum());
  return record_op(name, std::move(out), {x}, [x, scale](const Tensor<T>& g) {
    x.grad().array() += scale * g[0];
  });
}
}  // namespace detail

template <class T>
Var<T> sum(const Var<T>& x, int axis, bool keepdim = false) {
  return detail::sum_axis_scaled("sum", x, axis, keepdim, T(1));
}
template <class T>
Var<T> mean(const Var<T>& x, int axis, bool keepdim = false) {
  int64_t n = x.shape()[normalize_axis("mean", axis, x.shape().rank())];
  return detail::sum_axis_scaled("mean", x, axis, keepdim, T(1) / T(n ? n : 1));
}
// Sum of all elements, as a scalar.
template <class T>
Var<T> sum(const Var<T>& x) {
  return detail::sum_all_scaled("sum", x, T(1));
}
template <class T>
Var<T> mean(const Var<T>& x) {
  return detail::sum_all_scaled("mean", x, T(1) / T(x.numel() ? x.numel() : 1));
}

// Maximum over an axis; the gradient goes to the (first) maximal element only.
template <class T>
Var<T> max(const Var<T>& x, int axis, bool keepdim = false) {
  axis = normalize_axis("max", axis, x.shape().rank());
  AxisSplit sp = split_at_axis(x.shape(), axis);
  if (sp.n == 0) shape_error("max", "empty axis in " + x.shape().str());
  Tensor<T> out = Tensor<T>::empty(x.shape().reduced(axis, keepdim));
  std::vector<int64_t> arg(std::size_t(sp.outer * sp.inner));
  const T* px = x.value().data();
  T* po = out.data();
  int64_t* pa = arg.data();
  parallel_for(sp.outer, sp.n * sp.inner, [=](int64_t o) {
    for (int64_t k = 0; k < sp.inner; ++k) {
      int64_t best = 0;
      T v = px[o * sp.n * sp.inner + k];
      for (int64_t i = 1; i < sp.n; ++i) {
        T c = px[(o * sp.n + i) * sp.inner + k];
        if (c > v) v = c, best = i;
      }
      po[o * sp.inner + k] = v;
      pa[o * sp.inner + k] = best;
    }
  });
  return record_op("max", std::move(out), {x}, [x, sp, arg = std::move(arg)](const Tensor<T>& g) {
    T* gx = x.grad().data();
    for (int64_t o = 0; o < sp.outer; ++o)
      for (int64_t k = 0; k < sp.inner; ++k)
        gx[(o * sp.n + arg[o * sp.inner + k]) * sp.inner + k] += g[o * sp.inner + k];
  });
}

}  // namespace smf
