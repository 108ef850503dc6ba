#pragma once
// The SMF training loss (DESIGN.md, "Loss"):
//   L = mean_{k,v} |X_k,v - X^gt_k,v|^2 (both mean-centred per frame)
//     + alpha * mean_{k,f} |(J_k,f - J^gt_k,f) B_f|_F^2
//     + beta * mean_{k>0,v} |(X_k - X_k-1) - (X^gt_k - X^gt_k-1)|^2   (velocity, beta = 0 in the paper)
#include "smf/tensor.hpp"

namespace smf {

// X [W, V, 3] -> each frame minus its vertex mean.
template <class T>
Var<T> centre_frames(const Var<T>& X) {
  return X - mean(X, 1, true);
}

// Mean over frames and vertices of the squared vertex distance; X is centred, X_gt is centred here.
template <class T>
Var<T> vertex_loss(const Var<T>& X, const Var<T>& X_gt) {
  if (X.shape() != X_gt.shape() || X.shape().rank() != 3) shape_error("vertex_loss", X.shape(), X_gt.shape());
  return mse(X, centre_frames(X_gt)) * T(3);
}

// J, J_gt [W, F, 9] (row-major 3x3), bases [F, 3, 2]: mean over frames and faces of |(J - J_gt) B|^2.
template <class T>
Var<T> restricted_jacobian_loss(const Var<T>& J, const Var<T>& J_gt, const Tensor<T>& bases) {
  const Shape& s = J.shape();
  if (s != J_gt.shape() || s.rank() != 3 || s[2] != 9) shape_error("restricted_jacobian_loss", s, J_gt.shape());
  if (bases.shape() != Shape{s[1], 3, 2}) shape_error("restricted_jacobian_loss", s, bases.shape(), "bases must be [F, 3, 2] for");
  const int64_t W = s[0], F = s[1];
  // Per face, the W 3x3 differences stacked as a [3W, 3] block times B_f [3, 2].
  Var<T> D = reshape(permute(reshape(J - J_gt, {W, F, 3, 3}), {1, 0, 2, 3}), {F, 3 * W, 3});
  return sum_of_squares(matmul(D, Var<T>::constant(bases))) * (T(1) / T(W * F));
}

// X [W, V, 3] centred, X_gt centred here: mean over consecutive frame pairs and vertices of the
// squared error of the frame-to-frame displacement (zero for one frame).
template <class T>
Var<T> velocity_loss(const Var<T>& X, const Var<T>& X_gt) {
  if (X.shape() != X_gt.shape() || X.shape().rank() != 3) shape_error("velocity_loss", X.shape(), X_gt.shape());
  const int64_t W = X.shape()[0];
  if (W < 2) return sum_of_squares(X) * T(0);
  const Var<T> D = X - centre_frames(X_gt);                            // [W, V, 3]
  return mse(slice(D, 0, 1, W), slice(D, 0, 0, W - 1)) * T(3);
}

template <class T>
Var<T> smf_loss(const Var<T>& X, const Var<T>& X_gt, const Var<T>& J, const Var<T>& J_gt, const Tensor<T>& bases,
                double jacobian_weight, double velocity_weight = 0) {
  Var<T> L = vertex_loss(X, X_gt) + restricted_jacobian_loss(J, J_gt, bases) * T(jacobian_weight);
  return velocity_weight > 0 ? L + velocity_loss(X, X_gt) * T(velocity_weight) : L;
}

}  // namespace smf
