#pragma once
// Ops that move data without arithmetic: reshape, permute/transpose, slice, concat, stack.
// Axis ops work on the [outer, n, inner] view of their axis (split_at_axis).
#include <algorithm>
#include <cstring>
#include <numeric>

#include "smf/tensor/var.hpp"

namespace smf {

// Same elements, new shape; one dimension may be -1 (inferred).
template <class T>
Var<T> reshape(const Var<T>& x, std::vector<int64_t> dims) {
  int64_t known = 1;
  int infer = -1;
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (dims[i] == -1) {
      if (infer >= 0) shape_error("reshape", "more than one -1 in the new shape");
      infer = int(i);
    } else {
      known *= dims[i];
    }
  }
  if (infer >= 0) {
    if (known == 0 || x.numel() % known) shape_error("reshape", "cannot infer -1 for " + x.shape().str());
    dims[infer] = x.numel() / known;
  }
  Shape s(dims);
  if (s.numel() != x.numel()) shape_error("reshape", x.shape(), s, "element count differs between");
  return record_op("reshape", x.value().reshaped(s), {x}, [x](const Tensor<T>& g) {
    x.accumulate_grad(g.reshaped(x.shape()));
  });
}

namespace detail {
// out[perm-ordered index] = in[index]; with accumulate, adds the permuted in into out (backward).
template <class T>
void permute_copy(const T* in, const Shape& in_shape, const std::vector<int>& perm, T* out, bool inverse) {
  const int r = in_shape.rank();
  int64_t in_stride[4] = {0, 0, 0, 0}, st = 1;
  for (int i = r - 1; i >= 0; --i) in_stride[i] = st, st *= in_shape[i];
  int64_t od[4] = {1, 1, 1, 1}, os[4] = {0, 0, 0, 0};  // output dims and matching input strides
  for (int i = 0; i < r; ++i) od[4 - r + i] = in_shape[perm[i]], os[4 - r + i] = in_stride[perm[i]];
  int64_t o = 0;
  for (int64_t a = 0; a < od[0]; ++a)
    for (int64_t b = 0; b < od[1]; ++b)
      for (int64_t c = 0; c < od[2]; ++c)
        for (int64_t d = 0; d < od[3]; ++d, ++o) {
          int64_t i = a * os[0] + b * os[1] + c * os[2] + d * os[3];
          if (inverse) out[i] += in[o];
          else out[o] = in[i];
        }
}
}  // namespace detail

// Output dimension i is input dimension perm[i].
template <class T>
Var<T> permute(const Var<T>& x, const std::vector<int>& perm) {
  const Shape& s = x.shape();
  std::vector<int> seen(s.rank(), 0);
  if (int(perm.size()) != s.rank()) shape_error("permute", "permutation size differs from rank of " + s.str());
  std::vector<int64_t> od(s.rank());
  for (int i = 0; i < s.rank(); ++i) {
    int p = perm[i];
    if (p < 0 || p >= s.rank() || seen[p]++) shape_error("permute", "invalid permutation for " + s.str());
    od[i] = s[p];
  }
  Tensor<T> out = Tensor<T>::empty(Shape(od));
  detail::permute_copy(x.value().data(), s, perm, out.data(), false);
  return record_op("permute", std::move(out), {x}, [x, perm](const Tensor<T>& g) {
    detail::permute_copy(g.data(), x.shape(), perm, x.grad().data(), true);
  });
}

template <class T>
Var<T> transpose(const Var<T>& x, int d0 = -2, int d1 = -1) {
  const int r = x.shape().rank();
  std::vector<int> perm(r);
  std::iota(perm.begin(), perm.end(), 0);
  std::swap(perm[normalize_axis("transpose", d0, r)], perm[normalize_axis("transpose", d1, r)]);
  return permute(x, perm);
}

// Elements [start, end) along axis.
template <class T>
Var<T> slice(const Var<T>& x, int axis, int64_t start, int64_t end) {
  const Shape& s = x.shape();
  axis = normalize_axis("slice", axis, s.rank());
  if (start < 0 || end > s[axis] || start > end)
    shape_error("slice", "range [" + std::to_string(start) + ", " + std::to_string(end) +
                             ") out of bounds for axis " + std::to_string(axis) + " of " + s.str());
  AxisSplit sp = split_at_axis(s, axis);
  const int64_t m = end - start;
  std::vector<int64_t> od = s.dims();
  od[axis] = m;
  Tensor<T> out = Tensor<T>::empty(Shape(od));
  for (int64_t o = 0; o < sp.outer; ++o)
    std::memcpy(out.data() + o * m * sp.inner, x.value().data() + (o * sp.n + start) * sp.inner,
                sizeof(T) * m * sp.inner);
  return record_op("slice", std::move(out), {x}, [x, sp, m, start](const Tensor<T>& g) {
    T* gx = x.grad().data();
    for (int64_t o = 0; o < sp.outer; ++o) {
      const T* src = g.data() + o * m * sp.inner;
      T* dst = gx + (o * sp.n + start) * sp.inner;
      for (int64_t i = 0; i < m * sp.inner; ++i) dst[i] += src[i];
    }
  });
}

namespace detail {
// Joins xs along `axis` of their [outer, n_i, inner] views into `out_shape`.
template <class T>
Var<T> join(const char* name, const std::vector<Var<T>>& xs, const std::vector<int64_t>& n, int64_t outer,
            int64_t inner, const Shape& out_shape) {
  Tensor<T> out = Tensor<T>::empty(out_shape);
  const int64_t total = std::accumulate(n.begin(), n.end(), int64_t(0));
  std::vector<int64_t> offset(xs.size(), 0);
  for (std::size_t k = 1; k < xs.size(); ++k) offset[k] = offset[k - 1] + n[k - 1];
  for (std::size_t k = 0; k < xs.size(); ++k)
    for (int64_t o = 0; o < outer; ++o)
      std::memcpy(out.data() + (o * total + offset[k]) * inner, xs[k].value().data() + o * n[k] * inner,
                  sizeof(T) * n[k] * inner);
  return record_op(name, std::move(out), xs, [xs, n, offset, outer, inner, total](const Tensor<T>& g) {
    for (std::size_t k = 0; k < xs.size(); ++k) {
      if (!xs[k].requires_grad()) continue;
      T* gx = xs[k].grad().data();
      for (int64_t o = 0; o < outer; ++o) {
        const T* src = g.data() + (o * total + offset[k]) * inner;
        for (int64_t i = 0; i < n[k] * inner; ++i) gx[o * n[k] * inner + i] += src[i];
      }
    }
  });
}
}  // namespace detail

// Joins tensors along an existing axis; all other dimensions must agree.
template <class T>
Var<T> concat(const std::vector<Var<T>>& xs, int axis) {
  if (xs.empty()) shape_error("concat", "no inputs");
  const Shape& s0 = xs[0].shape();
  axis = normalize_axis("concat", axis, s0.rank());
  std::vector<int64_t> n;
  std::vector<int64_t> od = s0.dims();
  od[axis] = 0;
  for (const Var<T>& x : xs) {
    const Shape& s = x.shape();
    bool ok = s.rank() == s0.rank();
    for (int i = 0; ok && i < s.rank(); ++i) ok = i == axis || s[i] == s0[i];
    if (!ok) shape_error("concat", s0, s, "shapes differ outside the axis:");
    n.push_back(s[axis]);
    od[axis] += s[axis];
  }
  AxisSplit sp = split_at_axis(s0, axis);
  return detail::join("concat", xs, n, sp.outer, sp.inner, Shape(od));
}

// Joins equally shaped tensors along a new axis.
template <class T>
Var<T> stack(const std::vector<Var<T>>& xs, int axis) {
  if (xs.empty()) shape_error("stack", "no inputs");
  const Shape& s0 = xs[0].shape();
  axis = normalize_axis("stack", axis, s0.rank() + 1);
  for (const Var<T>& x : xs)
    if (x.shape() != s0) shape_error("stack", s0, x.shape(), "shapes differ:");
  std::vector<int64_t> od = s0.dims();
  od.insert(od.begin() + axis, int64_t(xs.size()));
  AxisSplit sp = split_at_axis(Shape(od), axis);  // each input is one slot along the new axis
  return detail::join("stack", xs, std::vector<int64_t>(xs.size(), 1), sp.outer, sp.inner, Shape(od));
}

}  // namespace smf
