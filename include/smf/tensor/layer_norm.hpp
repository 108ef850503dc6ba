#pragma once
// Fused layer normalization over the last dimension: y = (x - mean) / sqrt(var + eps) * gamma + beta.
// The forward keeps each row's mean and 1/std for the backward.
#include <cmath>

#include <Eigen/Core>

#include "smf/tensor/parallel.hpp"
#include "smf/tensor/var.hpp"

namespace smf {

// x [..., D], gamma [D], beta [D].
template <class T>
Var<T> layer_norm(const Var<T>& x, const Var<T>& gamma, const Var<T>& beta, T eps = T(1e-5)) {
  const Shape& s = x.shape();
  if (s.rank() < 1) shape_error("layer_norm", "needs rank >= 1, got " + s.str());
  const int64_t D = s[-1], rows = s.numel() / (D ? D : 1);
  if (gamma.shape() != Shape{D}) shape_error("layer_norm", s, gamma.shape(), "gamma must be [D] for input");
  if (beta.shape() != Shape{D}) shape_error("layer_norm", s, beta.shape(), "beta must be [D] for input");
  Tensor<T> out = Tensor<T>::empty(s);
  Tensor<T> stats = Tensor<T>::empty(Shape{rows, 2});  // mean, 1/std per row
  const T *px = x.value().data(), *pgam = gamma.value().data(), *pbet = beta.value().data();
  T *py = out.data(), *pst = stats.data();
  parallel_for(rows, D, [=](int64_t r) {
    const T* xr = px + r * D;
    // Eigen's reductions: vectorized, with several accumulators (a plain loop is one add chain).
    const Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>> row(xr, D);
    const T mu = row.sum() / T(D);
    const T var = (row - mu).square().sum();
    const T rstd = T(1) / std::sqrt(var / T(D) + eps);
    for (int64_t j = 0; j < D; ++j) py[r * D + j] = (xr[j] - mu) * rstd * pgam[j] + pbet[j];
    pst[2 * r] = mu, pst[2 * r + 1] = rstd;
  });
  return record_op("layer_norm", std::move(out), {x, gamma, beta},
                   [x, gamma, beta, stats = std::move(stats), rows, D](const Tensor<T>& g) {
    const T *px = x.value().data(), *pgam = gamma.value().data(), *pg = g.data(), *pst = stats.data();
    if (x.requires_grad()) {
      T* gx = x.grad().data();
      parallel_for(rows, D, [=](int64_t r) {
        const T mu = pst[2 * r], rstd = pst[2 * r + 1];
        T sum_dy = 0, sum_dy_xhat = 0;  // dy = g * gamma
        for (int64_t j = 0; j < D; ++j) {
          T dy = pg[r * D + j] * pgam[j], xhat = (px[r * D + j] - mu) * rstd;
          sum_dy += dy, sum_dy_xhat += dy * xhat;
        }
        for (int64_t j = 0; j < D; ++j) {
          T dy = pg[r * D + j] * pgam[j], xhat = (px[r * D + j] - mu) * rstd;
          gx[r * D + j] += rstd * (dy - (sum_dy + xhat * sum_dy_xhat) / T(D));
        }
      });
    }
    if (gamma.requires_grad() || beta.requires_grad()) {
      T* gg = gamma.requires_grad() ? gamma.grad().data() : nullptr;
      T* gb = beta.requires_grad() ? beta.grad().data() : nullptr;
      for (int64_t r = 0; r < rows; ++r)
        for (int64_t j = 0; j < D; ++j) {
          if (gg) gg[j] += pg[r * D + j] * (px[r * D + j] - pst[2 * r]) * pst[2 * r + 1];
          if (gb) gb[j] += pg[r * D + j];
        }
    }
  });
}

}  // namespace smf
