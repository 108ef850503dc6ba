#pragma once
// attention: fused multi-head scaled dot-product attention, softmax(Q K^T / sqrt(dh)) V per head,
// as one tape op. q is [..., Tq, d], k and v [..., Tk, d] with the same leading dimensions and
// d = heads * dh; head h owns channels [h*dh, (h+1)*dh) of every token. Tq = Tk is self-attention;
// Tq < Tk lets a few queries (a sequence's first token, when only it is read) attend to all keys.
// Every leading index b is one independent sequence (a mesh face, a batch element), and the
// (b, head) pairs run in parallel.
//
// The forward keeps only each row's log-sum-exp; the backward recomputes the probabilities
// (as flash attention does), so the tape holds O(Tq) per head instead of O(Tq Tk):
//   P = exp(S - lse),  dV = P^T dO,  dP = dO V^T,  dS = P * (dP - rowsum(dO * O)),
//   dQ = dS K / sqrt(dh),  dK = dS^T Q / sqrt(dh).
//
// key_mask (optional, [..., Tk], k's shape without its last dimension): key j of sequence b takes
// part iff key_mask[b, j] != 0 (a key padding mask). A query whose keys are all masked gets a zero
// output and zero gradients, never NaN.
#include <cmath>
#include <limits>
#include <vector>

#include "smf/tensor.hpp"

namespace smf::nn {

namespace detail {
template <class T>
using HeadMap = Eigen::Map<MatrixRM<T>, 0, Eigen::OuterStride<>>;
template <class T>
using ConstHeadMap = Eigen::Map<const MatrixRM<T>, 0, Eigen::OuterStride<>>;

// Per-thread scratch that only grows, so the hot loop never allocates.
template <class T>
MatrixRM<T>& attention_scratch(int which, int64_t rows, int64_t cols) {
  thread_local MatrixRM<T> buf[2];
  MatrixRM<T>& m = buf[which];
  if (m.rows() != rows || m.cols() != cols) m.resize(rows, cols);
  return m;
}
// Below this size a head's products run as Eigen's coefficient-wise (lazy) product, which skips
// the GEMM's packing; above it the blocked GEMM wins.
constexpr int64_t kSmallAttention = 64;
}  // namespace detail

template <class T>
Var<T> attention(const Var<T>& q, const Var<T>& k, const Var<T>& v, int64_t heads,
                 const Tensor<T>& key_mask = Tensor<T>()) {
  const Shape& s = q.shape();
  const Shape& sk = k.shape();
  if (s.rank() < 2) shape_error("attention", "q must be [..., T, d], got " + s.str());
  if (v.shape() != sk) shape_error("attention", sk, v.shape(), "k and v differ:");
  bool same = sk.rank() == s.rank() && sk[-1] == s[-1];  // all but the token axis
  for (int i = 0; same && i + 2 < s.rank(); ++i) same = sk[i] == s[i];
  if (!same) shape_error("attention", s, sk, "k must be q's shape but for its token count; q and k");
  const int64_t Tq = s[-2], Tk = sk[-2], d = s[-1];
  if (heads <= 0 || d % heads)
    shape_error("attention", "d = " + std::to_string(d) + " of " + s.str() + " is not divisible by heads = " +
                                 std::to_string(heads));
  const int64_t dh = d / heads, B = Tq * d != 0 ? s.numel() / (Tq * d) : 0;
  const bool masked = key_mask.defined();
  if (masked) {
    std::vector<int64_t> md = sk.dims();
    md.pop_back();
    if (key_mask.shape() != Shape(md)) shape_error("attention", sk, key_mask.shape(), "key_mask must be k's shape without d; k and key_mask");
  }
  const T scale = T(1) / std::sqrt(T(dh));
  const bool small = Tq <= detail::kSmallAttention && Tk <= detail::kSmallAttention && dh <= detail::kSmallAttention;
  auto product = [small](auto&& dst, const auto& a, const auto& b) {
    if (small) dst = a.lazyProduct(b);
    else dst.noalias() = a * b;
  };
  auto add_product = [small](auto&& dst, const auto& a, const auto& b) {
    if (small) dst += a.lazyProduct(b);
    else dst.noalias() += a * b;
  };
  const T neg_inf = -std::numeric_limits<T>::infinity();

  Tensor<T> out = Tensor<T>::empty(s);
  Tensor<T> lse = Tensor<T>::empty(Shape{B, heads, Tq});  // log-sum-exp of each row's scores
  {
    const T *pq = q.value().data(), *pk = k.value().data(), *pv = v.value().data();
    const T* pm = masked ? key_mask.data() : nullptr;
    T *po = out.data(), *pl = lse.data();
    parallel_for(B * heads, Tq * Tk * dh, [=](int64_t bh) {
      const int64_t b = bh / heads, h = bh % heads, off = b * Tq * d + h * dh, off_k = b * Tk * d + h * dh;
      const Eigen::OuterStride<> st(d);
      detail::ConstHeadMap<T> Q(pq + off, Tq, dh, st), K(pk + off_k, Tk, dh, st), V(pv + off_k, Tk, dh, st);
      detail::HeadMap<T> O(po + off, Tq, dh, st);
      MatrixRM<T>& S = detail::attention_scratch<T>(0, Tq, Tk);  // [Tq, Tk] scores, then probabilities
      product(S, scale * Q, K.transpose());
      if (pm)
        for (int64_t j = 0; j < Tk; ++j)
          if (pm[b * Tk + j] == T(0)) S.col(j).setConstant(neg_inf);
      T* l = pl + bh * Tq;
      for (int64_t i = 0; i < Tq; ++i) {
        auto row = S.row(i).array();
        const T m = row.maxCoeff();
        if (m == neg_inf) {  // every key masked: zero output, and lse = +inf zeroes P in the backward
          row.setZero();
          l[i] = std::numeric_limits<T>::infinity();
          continue;
        }
        row = (row - m).exp();  // Eigen's vectorized exp
        const T sum = row.sum();
        row *= T(1) / sum;
        l[i] = m + std::log(sum);
      }
      product(O, S, V);
    });
  }

  return record_op("attention", std::move(out), {q, k, v},
                   [q, k, v, heads, key_mask, lse = std::move(lse), B, Tq, Tk, d, dh, scale, product, add_product](const Tensor<T>& g,
                                                                                            const Tensor<T>& o) {
    const T *pq = q.value().data(), *pk = k.value().data(), *pv = v.value().data(), *pg = g.data(), *po = o.data();
    const T *pl = lse.data(), *pm = key_mask.defined() ? key_mask.data() : nullptr;
    // Gradients are taken (allocated) here, outside the parallel loop.
    T* gq = q.requires_grad() ? q.grad().data() : nullptr;
    T* gk = k.requires_grad() ? k.grad().data() : nullptr;
    T* gv = v.requires_grad() ? v.grad().data() : nullptr;
    parallel_for(B * heads, Tq * Tk * dh, [=](int64_t bh) {
      const int64_t b = bh / heads, h = bh % heads, off = b * Tq * d + h * dh, off_k = b * Tk * d + h * dh;
      const Eigen::OuterStride<> st(d);
      detail::ConstHeadMap<T> Q(pq + off, Tq, dh, st), K(pk + off_k, Tk, dh, st), V(pv + off_k, Tk, dh, st),
          G(pg + off, Tq, dh, st), O(po + off, Tq, dh, st);
      MatrixRM<T>& P = detail::attention_scratch<T>(0, Tq, Tk);
      MatrixRM<T>& dS = detail::attention_scratch<T>(1, Tq, Tk);
      product(P, scale * Q, K.transpose());
      P.array().colwise() -= Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>(pl + bh * Tq, Tq);
      P.array() = P.array().exp();
      if (pm)
        for (int64_t j = 0; j < Tk; ++j)
          if (pm[b * Tk + j] == T(0)) P.col(j).setZero();
      if (gv) {
        detail::HeadMap<T> dV(gv + off_k, Tk, dh, st);
        add_product(dV, P.transpose(), G);
      }
      if (!gq && !gk) return;
      product(dS, G, V.transpose());  // dP
      for (int64_t i = 0; i < Tq; ++i) {
        const T Di = G.row(i).dot(O.row(i));
        T *ds = dS.data() + i * Tk, *p = P.data() + i * Tk;
        for (int64_t j = 0; j < Tk; ++j) ds[j] = p[j] * (ds[j] - Di) * scale;
      }
      if (gq) {
        detail::HeadMap<T> dQ(gq + off, Tq, dh, st);
        add_product(dQ, dS, K);
      }
      if (gk) {
        detail::HeadMap<T> dK(gk + off_k, Tk, dh, st);
        add_product(dK, dS.transpose(), Q);
      }
    });
  });
}

// The same attention composed from generic engine ops (reshape, permute, batched matmul,
// softmax): the reference the fused kernel is tested and benchmarked against. Without a mask.
template <class T>
Var<T> attention_composed(const Var<T>& q, const Var<T>& k, const Var<T>& v, int64_t heads) {
  const Shape& s = q.shape();
  if (s.rank() < 2 || k.shape() != s || v.shape() != s || s[-1] % heads)
    shape_error("attention_composed", s, k.shape(), "q, k, v must be equal [..., T, heads * dh];");
  const int64_t Tn = s[-2], d = s[-1], dh = d / heads, B = s.numel() / (Tn * d);
  auto split = [&](const Var<T>& x) { return permute(reshape(x, {B, Tn, heads, dh}), {0, 2, 1, 3}); };  // [B,H,T,dh]
  Var<T> Q = split(q), K = split(k), V = split(v);
  Var<T> S = mul_scalar(matmul(Q, transpose(K)), T(1) / std::sqrt(T(dh)));  // [B,H,T,T]
  Var<T> O = matmul(softmax(S, -1), V);                                      // [B,H,T,dh]
  return reshape(permute(O, {0, 2, 1, 3}), s.dims());
}

}  // namespace smf::nn
