#pragma once
// Savitzky–Golay smoothing over time: each column of a T by N signal (e.g. a keypoint sequence)
// is replaced by a least-squares polynomial of degree `order` fitted over `window` frames. Near
// the ends the first/last full window is fitted and evaluated off-centre (SciPy's mode "interp"),
// so polynomials of degree <= order pass through unchanged everywhere. A sequence shorter than
// the window is smoothed with the longest odd window it holds (order capped below it).
#include <Eigen/Core>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smf {

// window x window matrix: row p holds the weights that evaluate the window's fit at sample p.
inline Eigen::MatrixXd savitzky_golay_weights(int window, int order) {
  if (window < 1 || window % 2 == 0) throw std::invalid_argument("savitzky_golay: window must be odd and >= 1, got " + std::to_string(window));
  if (order < 0 || order >= window)
    throw std::invalid_argument("savitzky_golay: order must be in [0, window), got " + std::to_string(order));
  const int h = window / 2;
  Eigen::MatrixXd A(window, order + 1);
  for (int i = 0; i < window; ++i)
    for (int j = 0; j <= order; ++j) A(i, j) = std::pow(double(i - h) / std::max(h, 1), j);  // scaled for conditioning
  // Hat matrix A (A^T A)^-1 A^T via QR: Q Q^T.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(window, order + 1);
  return Q * Q.transpose();
}

// S  T by N signal; returns T by N
inline Eigen::MatrixXd savitzky_golay(const Eigen::MatrixXd& S, int window, int order) {
  savitzky_golay_weights(window, order);  // validate the arguments as given
  const int T = int(S.rows());
  if (T <= 1) return S;
  if (window > T) {
    window = T % 2 == 1 ? T : T - 1;
    order = std::min(order, window - 1);
  }
  const Eigen::MatrixXd W = savitzky_golay_weights(window, order);
  const int h = window / 2;
  Eigen::MatrixXd out(S.rows(), S.cols());
  for (int t = 0; t < T; ++t) {
    const int start = std::clamp(t - h, 0, T - window);
    out.row(t) = W.row(t - start) * S.middleRows(start, window);
  }
  return out;
}

}  // namespace smf
