#pragma once
// SparseLDLT: a sparse symmetric positive definite factorization P K P^T = L D L^T (Eigen's
// SimplicialLDLT with AMD ordering) with a solve for many right-hand sides at once. Eigen's own
// solve walks the factor once per column; this one walks it once for all columns of a row-major
// block, so each factor entry drives a contiguous multi-column AXPY, and splits the columns over
// OpenMP threads. solve_in_place is const and thread-safe (the permutation scratch is per call).
//   SparseLDLT ldlt(K);                      K  n by n sparse SPD (both triangles or lower)
//   ldlt.solve_in_place(B);                  B  n by k row-major, overwritten by K^-1 B
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace smf {

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class SparseLDLT {
 public:
  SparseLDLT() = default;
  explicit SparseLDLT(const Eigen::SparseMatrix<double>& K) { compute(K); }

  void compute(const Eigen::SparseMatrix<double>& K) {
    if (K.rows() != K.cols() || K.rows() == 0)
      throw std::invalid_argument("SparseLDLT: matrix is " + std::to_string(K.rows()) + " by " + std::to_string(K.cols()) + ", need square, non-empty");
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt(K);
    if (ldlt.info() != Eigen::Success) throw std::runtime_error("SparseLDLT: factorization failed (matrix not positive definite?)");
    const Eigen::VectorXd D = ldlt.vectorD();
    for (Eigen::Index i = 0; i < D.size(); ++i)
      if (!(D[i] > 0)) throw std::runtime_error("SparseLDLT: pivot " + std::to_string(i) + " is " + std::to_string(D[i]) + ", matrix not positive definite");
    // Keep the strictly lower part (the unit diagonal is implicit).
    L_ = ldlt.matrixL().nestedExpression();
    L_.prune([](Eigen::Index row, Eigen::Index col, double) { return row > col; });
    L_.makeCompressed();
    inv_d_ = D.cwiseInverse();
    perm_.resize(size_t(K.rows()));
    // Row i of P B is row perm_[i] of B.
    const auto& P = ldlt.permutationP();
    for (Eigen::Index i = 0; i < K.rows(); ++i) perm_[size_t(P.size() ? P.indices()[i] : int(i))] = int(i);
    inv_perm_.resize(perm_.size());
    for (size_t i = 0; i < perm_.size(); ++i) inv_perm_[size_t(perm_[i])] = int(i);
  }

  Eigen::Index rows() const { return L_.rows(); }
  Eigen::Index nonzeros() const { return L_.nonZeros(); }

  // B  n by k row-major, overwritten by K^-1 B.
  void solve_in_place(RowMatrixXd& B) const {
    check_rows(B);
    RowMatrixXd Y(B.rows(), B.cols());
    for (Eigen::Index i = 0; i < B.rows(); ++i) Y.row(i) = B.row(perm_[size_t(i)]);
    solve_permuted_in_place(Y);
    for (Eigen::Index i = 0; i < B.rows(); ++i) B.row(perm_[size_t(i)]) = Y.row(i);
  }

  // The fill-reducing order: row i of the original system is row permuted_row(i) of the factor's.
  // Callers that assemble right-hand sides directly in that order skip two copies.
  Eigen::Index permuted_row(Eigen::Index i) const { return inv_perm_[size_t(i)]; }

  // Y  n by k row-major with rows in the factor's order, overwritten by the solution (same order).
  void solve_permuted_in_place(RowMatrixXd& Y) const {
    check_rows(Y);
    solve_permuted_in_place(Y.data(), Y.cols());
  }
  // The same on a raw row-major block of rows() rows and k columns (for callers' reused buffers).
  void solve_permuted_in_place(double* Y, Eigen::Index k) const {
    // Column blocks per thread: each thread runs the whole triangular sweep on its own columns.
    // Small systems stay serial: starting threads would cost more than the sweep.
#ifdef _OPENMP
    const int threads = std::max(1, std::min<int>(omp_get_max_threads(), int(k / 8)));
    if (threads > 1 && L_.nonZeros() * k >= (int64_t(1) << 20)) {
#pragma omp parallel num_threads(threads)
      {
        const int t = omp_get_thread_num(), nt = omp_get_num_threads();
        const Eigen::Index c0 = k * t / nt, c1 = k * (t + 1) / nt;
        sweep(Y + c0, k, c1 - c0);
      }
      return;
    }
#endif
    sweep(Y, k, k);
  }

  // Solve L D L^T y = y on columns [0, w) of the row-major block at Y (row stride ld). Narrow
  // blocks go through fixed-width kernels (a runtime-width inner loop costs more than the
  // arithmetic when w is 1..8); wide ones through the runtime-width loop, which vectorizes.
  void sweep(double* Y, Eigen::Index ld, Eigen::Index w) const {
    if (w >= 24) return sweep_wide(Y, ld, w);
    while (w >= 8) {
      sweep_fixed<8>(Y, ld);
      Y += 8, w -= 8;
    }
    switch (w) {
      case 7: sweep_fixed<7>(Y, ld); break;
      case 6: sweep_fixed<6>(Y, ld); break;
      case 5: sweep_fixed<5>(Y, ld); break;
      case 4: sweep_fixed<4>(Y, ld); break;
      case 3: sweep_fixed<3>(Y, ld); break;
      case 2: sweep_fixed<2>(Y, ld); break;
      case 1: sweep_fixed<1>(Y, ld); break;
      default: break;
    }
  }

  template <int W>
  void sweep_fixed(double* Y, Eigen::Index ld) const {
    const Eigen::Index n = L_.rows();
    const int* outer = L_.outerIndexPtr();
    const int* inner = L_.innerIndexPtr();
    const double* val = L_.valuePtr();
    for (Eigen::Index j = 0; j < n; ++j) {  // L y = b: column j pushes y_j into the rows below
      double a[W];
      for (int c = 0; c < W; ++c) a[c] = Y[j * ld + c];
      for (int p = outer[j]; p < outer[j + 1]; ++p) {
        double* yi = Y + Eigen::Index(inner[p]) * ld;
        const double l = val[p];
        for (int c = 0; c < W; ++c) yi[c] -= l * a[c];
      }
    }
    for (Eigen::Index j = 0; j < n; ++j)
      for (int c = 0; c < W; ++c) Y[j * ld + c] *= inv_d_[j];
    for (Eigen::Index j = n - 1; j >= 0; --j) {  // L^T x = y: dot products, two accumulators
      double a[W], b[W];
      for (int c = 0; c < W; ++c) a[c] = Y[j * ld + c], b[c] = 0;
      int p = outer[j];
      for (; p + 1 < outer[j + 1]; p += 2) {
        const double *y0 = Y + Eigen::Index(inner[p]) * ld, *y1 = Y + Eigen::Index(inner[p + 1]) * ld;
        const double l0 = val[p], l1 = val[p + 1];
        for (int c = 0; c < W; ++c) a[c] -= l0 * y0[c], b[c] -= l1 * y1[c];
      }
      if (p < outer[j + 1]) {
        const double* y0 = Y + Eigen::Index(inner[p]) * ld;
        for (int c = 0; c < W; ++c) a[c] -= val[p] * y0[c];
      }
      for (int c = 0; c < W; ++c) Y[j * ld + c] = a[c] + b[c];
    }
  }

  void sweep_wide(double* Y, Eigen::Index ld, Eigen::Index w) const {
    const Eigen::Index n = L_.rows();
    const int* outer = L_.outerIndexPtr();
    const int* inner = L_.innerIndexPtr();
    const double* val = L_.valuePtr();
    for (Eigen::Index j = 0; j < n; ++j) {
      const double* yj = Y + j * ld;
      for (int p = outer[j]; p < outer[j + 1]; ++p) {
        double* yi = Y + Eigen::Index(inner[p]) * ld;
        const double l = val[p];
        for (Eigen::Index c = 0; c < w; ++c) yi[c] -= l * yj[c];
      }
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      double* yj = Y + j * ld;
      const double d = inv_d_[j];
      for (Eigen::Index c = 0; c < w; ++c) yj[c] *= d;
    }
    for (Eigen::Index j = n - 1; j >= 0; --j) {
      double* yj = Y + j * ld;
      for (int p = outer[j]; p < outer[j + 1]; ++p) {
        const double* yi = Y + Eigen::Index(inner[p]) * ld;
        const double l = val[p];
        for (Eigen::Index c = 0; c < w; ++c) yj[c] -= l * yi[c];
      }
    }
  }

  void check_rows(const RowMatrixXd& B) const {
    if (B.rows() != L_.rows())
      throw std::invalid_argument("SparseLDLT::solve: right-hand side has " + std::to_string(B.rows()) + " rows, expected " + std::to_string(L_.rows()));
  }

  Eigen::SparseMatrix<double> L_;  // strictly lower part of the unit lower factor, CSC
  Eigen::VectorXd inv_d_;
  std::vector<int> perm_;      // row i of the factor's order is row perm_[i] of the original
  std::vector<int> inv_perm_;  // and back
};

}  // namespace smf
