#pragma once
// matmul (2-D, and batched over leading dimensions) and the fused linear layer x * W^T + b,
// with or without the ReLU after it.
// Products go to gemm (gemm.hpp: oneDNN for float when built with it, else Eigen).
#include <algorithm>

#include "smf/tensor/gemm.hpp"
#include "smf/tensor/parallel.hpp"
#include "smf/tensor/var.hpp"

namespace smf {

// a [..., M, K] times b [..., K, N] -> [..., M, N]. b is either 2-D (shared by every batch, the
// product then runs as one GEMM over all rows of a) or has exactly a's leading dimensions.
template <class T>
Var<T> matmul(const Var<T>& a, const Var<T>& b) {
  const Shape &sa = a.shape(), &sb = b.shape();
  if (sa.rank() < 2 || sb.rank() < 2) shape_error("matmul", sa, sb, "needs rank >= 2, got");
  const int64_t M = sa[-2], K = sa[-1], N = sb[-1];
  if (sb[-2] != K) shape_error("matmul", sa, sb, "inner dimensions differ:");
  const bool shared_b = sb.rank() == 2;
  if (!shared_b && sa.rank() != sb.rank()) shape_error("matmul", sa, sb, "batch ranks differ:");
  for (int i = 0; !shared_b && i < sa.rank() - 2; ++i)
    if (sa[i] != sb[i]) shape_error("matmul", sa, sb, "batch dimensions differ:");
  std::vector<int64_t> od = sa.dims();
  od.back() = N;
  Tensor<T> out = Tensor<T>::empty(Shape(od));
  const int64_t batch = sa.numel() / (M * K == 0 ? 1 : M * K);

  if (shared_b) {
    gemm(false, false, batch * M, N, K, a.value().data(), b.value().data(), false, out.data());
  } else {
    const T *pa = a.value().data(), *pb = b.value().data();
    T* po = out.data();
    parallel_for(batch, M * K * N, [=](int64_t i) {
      gemm(false, false, M, N, K, pa + i * M * K, pb + i * K * N, false, po + i * M * N);
    });
  }
  return record_op("matmul", std::move(out), {a, b}, [=](const Tensor<T>& g) {
    const T *pa = a.value().data(), *pb = b.value().data(), *pg = g.data();
    T* ga = a.requires_grad() ? a.grad().data() : nullptr;
    T* gb = b.requires_grad() ? b.grad().data() : nullptr;
    if (shared_b) {
      if (ga) gemm(false, true, batch * M, K, N, pg, pb, true, ga);  // dA += G B^T
      if (gb) gemm(true, false, K, N, batch * M, pa, pg, true, gb);  // dB += A^T G
      return;
    }
    parallel_for(batch, M * K * N, [=](int64_t i) {
      if (ga) gemm(false, true, M, K, N, pg + i * M * N, pb + i * K * N, true, ga + i * M * K);
      if (gb) gemm(true, false, K, N, M, pa + i * M * K, pg + i * M * N, true, gb + i * K * N);
    });
  });
}

namespace detail {

// Rows of x per tile of the linear layer's forward: a [256, out] output tile stays in L2 from
// the product to the epilogue that adds the bias and applies the ReLU.
constexpr int64_t kLinearTileRows = 256;

// Y [rows, out] = act(x [rows, in] W^T + b), act = ReLU or identity, one tile of rows at a time
// (tiles side by side on the threads; the single-tile case lets gemm use the threads itself).
template <class T>
void linear_forward(const T* x, const T* W, const T* b, int64_t rows, int64_t in, int64_t out, bool relu, T* y) {
  const int64_t tiles = (rows + kLinearTileRows - 1) / kLinearTileRows;
  parallel_for(tiles, kLinearTileRows * in * out, [=](int64_t t) {
    const int64_t r0 = t * kLinearTileRows, n = std::min(kLinearTileRows, rows - r0);
    T* yt = y + r0 * out;
    gemm(false, true, n, out, in, x + r0 * in, W, false, yt);
    if (!b && !relu) return;
    // The epilogue, one pass over the tile while it is in cache: bias, then ReLU.
    for (int64_t r = 0; r < n; ++r) {
      T* yr = yt + r * out;
      if (b && relu)
        for (int64_t j = 0; j < out; ++j) yr[j] = std::max(yr[j] + b[j], T(0));
      else if (b)
        for (int64_t j = 0; j < out; ++j) yr[j] += b[j];
      else
        for (int64_t j = 0; j < out; ++j) yr[j] = std::max(yr[j], T(0));
    }
  });
}

template <class T>
Var<T> linear(const char* name, const Var<T>& x, const Var<T>& W, const Var<T>& b, bool relu) {
  const Shape &sx = x.shape(), &sw = W.shape();
  if (sx.rank() < 1 || sw.rank() != 2 || sx[-1] != sw[1])
    shape_error(name, sx, sw, "input and weight [out, in] do not match:");
  const bool has_bias = b.defined();
  const int64_t in = sw[1], outf = sw[0], rows = sx.numel() / (in ? in : 1);
  if (has_bias && (b.shape().rank() != 1 || b.shape()[0] != outf))
    shape_error(name, sw, b.shape(), "bias must be [out] for weight");
  std::vector<int64_t> od = sx.dims();
  od.back() = outf;
  Tensor<T> out = Tensor<T>::empty(Shape(od));
  linear_forward(x.value().data(), W.value().data(), has_bias ? b.value().data() : nullptr, rows, in, outf, relu,
                 out.data());
  std::vector<Var<T>> inputs{x, W};
  if (has_bias) inputs.push_back(b);
  return record_op(name, std::move(out), inputs, [=](const Tensor<T>& g_out, const Tensor<T>& y) {
    // Through the ReLU: the gradient where the output is positive, zero elsewhere.
    Tensor<T> masked;
    if (relu) {
      masked = Tensor<T>::empty(y.shape());
      const T *py = y.data(), *pg = g_out.data();
      T* pm = masked.data();
      parallel_for(rows * outf, 1, [=](int64_t i) { pm[i] = py[i] > T(0) ? pg[i] : T(0); });
    }
    const Tensor<T>& g = relu ? masked : g_out;
    bool acc;
    if (x.requires_grad()) {
      T* gx = x.grad_buffer(acc).data();
      gemm(false, false, rows, in, outf, g.data(), W.value().data(), acc, gx);  // dx (+)= G W
    }
    if (W.requires_grad()) {
      T* gw = W.grad_buffer(acc).data();
      gemm(true, false, outf, in, rows, g.data(), x.value().data(), acc, gw);  // dW (+)= G^T x
    }
    if (has_bias && b.requires_grad()) {
      auto G = g.matrix(rows, outf);
      auto gb = b.grad_buffer(acc).matrix(1, outf);
      if (acc) gb += G.colwise().sum();
      else gb = G.colwise().sum();
    }
  });
}

}  // namespace detail

// x [..., in] times W [out, in] transposed, plus b [out] (b may be undefined: no bias).
template <class T>
Var<T> linear(const Var<T>& x, const Var<T>& W, const Var<T>& b = Var<T>()) {
  return detail::linear("linear", x, W, b, false);
}

// relu(linear(x, W, b)) as one op: the ReLU runs on each output tile as the product leaves it
// (no second pass over the output, no pre-activation kept for backward).
template <class T>
Var<T> linear_relu(const Var<T>& x, const Var<T>& W, const Var<T>& b = Var<T>()) {
  return detail::linear("linear_relu", x, W, b, true);
}

}  // namespace smf
