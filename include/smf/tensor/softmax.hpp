#pragma once
// softmax and log_softmax over one axis, numerically stable (the row maximum is subtracted).
#include <cmath>

#include "smf/tensor/parallel.hpp"
#include "smf/tensor/var.hpp"

namespace smf {

namespace detail {
// Visits the n strided elements of each (outer, inner) lane of an axis.
template <class F>
void for_each_lane(const AxisSplit& sp, F f) {
  parallel_for(sp.outer * sp.inner, sp.n, [&](int64_t lane) {
    int64_t o = lane / sp.inner, k = lane % sp.inner;
    f(o * sp.n * sp.inner + k, sp.inner);  // first element, stride
  });
}

template <class T>
Var<T> softmax_impl(const char* name, const Var<T>& x, int axis, bool log_space) {
  axis = normalize_axis(name, axis, x.shape().rank());
  AxisSplit sp = split_at_axis(x.shape(), axis);
  Tensor<T> out = Tensor<T>::empty(x.shape());
  const T* px = x.value().data();
  T* py = out.data();
  const int64_t n = sp.n;
  for_each_lane(sp, [=](int64_t first, int64_t st) {
    T m = -std::numeric_limits<T>::infinity();
    for (int64_t i = 0; i < n; ++i) m = std::max(m, px[first + i * st]);
    T s = 0;
    for (int64_t i = 0; i < n; ++i) s += std::exp(px[first + i * st] - m);
    if (log_space) {
      T ls = m + std::log(s);
      for (int64_t i = 0; i < n; ++i) py[first + i * st] = px[first + i * st] - ls;
    } else {
      T inv = T(1) / s;
      for (int64_t i = 0; i < n; ++i) py[first + i * st] = std::exp(px[first + i * st] - m) * inv;
    }
  });
  return record_op(name, std::move(out), {x}, [x, sp, log_space](const Tensor<T>& g, const Tensor<T>& y) {
    T* gx = x.grad().data();
    const T *pg = g.data(), *py = y.data();
    const int64_t n = sp.n;
    for_each_lane(sp, [=](int64_t first, int64_t st) {
      T dot = 0;  // softmax: sum g*y; log_softmax: sum g
      for (int64_t i = 0; i < n; ++i) dot += log_space ? pg[first + i * st] : pg[first + i * st] * py[first + i * st];
      for (int64_t i = 0; i < n; ++i) {
        int64_t j = first + i * st;
        gx[j] += log_space ? pg[j] - std::exp(py[j]) * dot : py[j] * (pg[j] - dot);
      }
    });
  });
}
}  // namespace detail

template <class T>
Var<T> softmax(const Var<T>& x, int axis = -1) {
  return detail::softmax_impl("softmax", x, axis, false);
}
template <class T>
Var<T> log_softmax(const Var<T>& x, int axis = -1) {
  return detail::softmax_impl("log_softmax", x, axis, true);
}

}  // namespace smf
