#pragma once
// index_select (gather of slices along an axis) and scatter_add (its adjoint), with index checks.
#include <cstring>
#include <vector>

#include "smf/tensor/var.hpp"

namespace smf {

namespace detail {
inline void check_indices(const char* op, const std::vector<int>& idx, int64_t n) {
  for (std::size_t i = 0; i < idx.size(); ++i)
    if (idx[i] < 0 || idx[i] >= n)
      shape_error(op, "index " + std::to_string(idx[i]) + " at position " + std::to_string(i) +
                          " out of range [0, " + std::to_string(n) + ")");
}
// dst slot idx[i] += src slot i (both in [outer, *, inner] layout).
template <class T>
void scatter_slots(const T* src, const std::vector<int>& idx, int64_t outer, int64_t inner, int64_t n_dst, T* dst) {
  const int64_t m = int64_t(idx.size());
  for (int64_t o = 0; o < outer; ++o)
    for (int64_t i = 0; i < m; ++i) {
      const T* s = src + (o * m + i) * inner;
      T* d = dst + (o * n_dst + idx[i]) * inner;
      for (int64_t k = 0; k < inner; ++k) d[k] += s[k];
    }
}
template <class T>
void gather_slots(const T* src, const std::vector<int>& idx, int64_t outer, int64_t inner, int64_t n_src, T* dst) {
  const int64_t m = int64_t(idx.size());
  for (int64_t o = 0; o < outer; ++o)
    for (int64_t i = 0; i < m; ++i)
      std::memcpy(dst + (o * m + i) * inner, src + (o * n_src + idx[i]) * inner, sizeof(T) * inner);
}
}  // namespace detail

// out[..., i, ...] = x[..., idx[i], ...] along axis (rows when axis = 0).
template <class T>
Var<T> index_select(const Var<T>& x, const std::vector<int>& idx, int axis = 0) {
  const Shape& s = x.shape();
  axis = normalize_axis("index_select", axis, s.rank());
  detail::check_indices("index_select", idx, s[axis]);
  AxisSplit sp = split_at_axis(s, axis);
  std::vector<int64_t> od = s.dims();
  od[axis] = int64_t(idx.size());
  Tensor<T> out = Tensor<T>::empty(Shape(od));
  detail::gather_slots(x.value().data(), idx, sp.outer, sp.inner, sp.n, out.data());
  return record_op("index_select", std::move(out), {x}, [x, idx, sp](const Tensor<T>& g) {
    detail::scatter_slots(g.data(), idx, sp.outer, sp.inner, sp.n, x.grad().data());
  });
}

// out has `num_slots` along axis, zero except out[..., idx[i], ...] += src[..., i, ...].
template <class T>
Var<T> scatter_add(const Var<T>& src, const std::vector<int>& idx, int64_t num_slots, int axis = 0) {
  const Shape& s = src.shape();
  axis = normalize_axis("scatter_add", axis, s.rank());
  if (int64_t(idx.size()) != s[axis])
    shape_error("scatter_add", "index count " + std::to_string(idx.size()) + " differs from axis " +
                                   std::to_string(axis) + " of " + s.str());
  detail::check_indices("scatter_add", idx, num_slots);
  AxisSplit sp = split_at_axis(s, axis);
  std::vector<int64_t> od = s.dims();
  od[axis] = num_slots;
  Tensor<T> out{Shape(od)};
  detail::scatter_slots(src.value().data(), idx, sp.outer, sp.inner, num_slots, out.data());
  return record_op("scatter_add", std::move(out), {src}, [src, idx, sp, num_slots](const Tensor<T>& g) {
    Tensor<T> gs = Tensor<T>::empty(src.shape());
    detail::gather_slots(g.data(), idx, sp.outer, sp.inner, num_slots, gs.data());
    src.accumulate_grad(std::move(gs));
  });
}

}  // namespace smf
