#pragma once
// matmul (2-D, and batched over leading dimensions) and the fused linear layer x * W^T + b.
// Products go to Eigen's GEMM (parallel through OpenMP when it is on).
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
    out.matrix(batch * M, N).noalias() = a.value().matrix(batch * M, K) * b.value().matrix(K, N);
  } else {
    const T *pa = a.value().data(), *pb = b.value().data();
    T* po = out.data();
    parallel_for(batch, M * K * N, [=](int64_t i) {
      MatrixMap<T>(po + i * M * N, M, N).noalias() =
          ConstMatrixMap<T>(pa + i * M * K, M, K) * ConstMatrixMap<T>(pb + i * K * N, K, N);
    });
  }
  return record_op("matmul", std::move(out), {a, b}, [=](const Tensor<T>& g) {
    if (shared_b) {
      auto G = g.matrix(batch * M, N);
      if (a.requires_grad()) a.grad().matrix(batch * M, K).noalias() += G * b.value().matrix(K, N).transpose();
      if (b.requires_grad()) b.grad().matrix(K, N).noalias() += a.value().matrix(batch * M, K).transpose() * G;
      return;
    }
    const T *pa = a.value().data(), *pb = b.value().data(), *pg = g.data();
    T* ga = a.requires_grad() ? a.grad().data() : nullptr;
    T* gb = b.requires_grad() ? b.grad().data() : nullptr;
    parallel_for(batch, M * K * N, [=](int64_t i) {
      ConstMatrixMap<T> G(pg + i * M * N, M, N);
      if (ga) MatrixMap<T>(ga + i * M * K, M, K).noalias() += G * ConstMatrixMap<T>(pb + i * K * N, K, N).transpose();
      if (gb) MatrixMap<T>(gb + i * K * N, K, N).noalias() += ConstMatrixMap<T>(pa + i * M * K, M, K).transpose() * G;
    });
  });
}

// x [..., in] times W [out, in] transposed, plus b [out] (b may be undefined: no bias).
// One GEMM over all rows of x, the bias added in the same pass over the output.
template <class T>
Var<T> linear(const Var<T>& x, const Var<T>& W, const Var<T>& b = Var<T>()) {
  const Shape &sx = x.shape(), &sw = W.shape();
  if (sx.rank() < 1 || sw.rank() != 2 || sx[-1] != sw[1])
    shape_error("linear", sx, sw, "input and weight [out, in] do not match:");
  const bool has_bias = b.defined();
  const int64_t in = sw[1], outf = sw[0], rows = sx.numel() / (in ? in : 1);
  if (has_bias && (b.shape().rank() != 1 || b.shape()[0] != outf))
    shape_error("linear", sw, b.shape(), "bias must be [out] for weight");
  std::vector<int64_t> od = sx.dims();
  od.back() = outf;
  Tensor<T> out = Tensor<T>::empty(Shape(od));
  auto Y = out.matrix(rows, outf);
  Y.noalias() = x.value().matrix(rows, in) * W.value().matrix().transpose();
  if (has_bias) {
    auto bias = b.value().matrix(1, outf);
    T* py = out.data();
    parallel_for(rows, outf, [&](int64_t r) { MatrixMap<T>(py + r * outf, 1, outf) += bias; });
  }
  std::vector<Var<T>> inputs{x, W};
  if (has_bias) inputs.push_back(b);
  return record_op("linear", std::move(out), inputs, [=](const Tensor<T>& g) {
    auto G = g.matrix(rows, outf);
    bool acc;
    if (x.requires_grad()) {
      auto gx = x.grad_buffer(acc).matrix(rows, in);
      if (acc) gx.noalias() += G * W.value().matrix();
      else gx.noalias() = G * W.value().matrix();
    }
    if (W.requires_grad()) {
      auto gw = W.grad_buffer(acc).matrix();
      if (acc) gw.noalias() += G.transpose() * x.value().matrix(rows, in);
      else gw.noalias() = G.transpose() * x.value().matrix(rows, in);
    }
    if (has_bias && b.requires_grad()) {
      auto gb = b.grad_buffer(acc).matrix(1, outf);
      if (acc) gb += G.colwise().sum();
      else gb = G.colwise().sum();
    }
  });
}

}  // namespace smf
