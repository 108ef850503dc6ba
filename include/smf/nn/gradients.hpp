#pragma once
// Gradient utilities for the trainer: global-norm clipping, and finiteness checks that name the
// offending parameter (and so its module, through the hierarchical name).
#include <cmath>
#include <string>
#include <vector>

#include "smf/nn/module.hpp"

namespace smf::nn {

// Scales every gradient by max_norm / norm when the global L2 norm exceeds max_norm. Returns the
// norm before clipping (NaN/Inf passes through unchanged, so the caller can see it). Parameters
// without a gradient count as zero.
template <class T>
double clip_grad_norm(const std::vector<Var<T>>& params, double max_norm) {
  double sq = 0;
  for (const Var<T>& p : params)
    if (p.has_grad()) sq += p.grad().array().template cast<double>().square().sum();
  const double norm = std::sqrt(sq);
  if (std::isfinite(norm) && norm > max_norm && norm > 0) {
    const T c = T(max_norm / norm);
    for (const Var<T>& p : params)
      if (p.has_grad()) p.grad().array() *= c;
  }
  return norm;
}

template <class T>
bool all_finite(const Tensor<T>& t) {
  return !t.defined() || t.array().isFinite().all();
}
// True when every parameter's value and gradient (where there is one) are finite.
template <class T>
bool all_finite(const std::vector<Var<T>>& params) {
  for (const Var<T>& p : params)
    if (!all_finite(p.value()) || (p.has_grad() && !all_finite(p.grad()))) return false;
  return true;
}
// Names (e.g. "temporal.f_c.layers.1.weight") of the parameters whose gradient holds NaN or Inf.
template <class T>
std::vector<std::string> nonfinite_gradients(const Module<T>& m, const std::string& prefix = "") {
  std::vector<std::string> bad;
  for (auto& np : m.named_parameters(prefix))
    if (np.second.has_grad() && !all_finite(np.second.grad())) bad.push_back(np.first);
  return bad;
}
// Names of the parameters whose value holds NaN or Inf.
template <class T>
std::vector<std::string> nonfinite_parameters(const Module<T>& m, const std::string& prefix = "") {
  std::vector<std::string> bad;
  for (auto& np : m.named_parameters(prefix))
    if (!all_finite(np.second.value())) bad.push_back(np.first);
  return bad;
}

}  // namespace smf::nn
