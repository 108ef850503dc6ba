#pragma once
// laplace_eigenpairs(V, F, k) -> the k smallest non-zero eigenpairs of L phi = lambda M phi
// (cotangent L, lumped mass M), by shift-invert Lanczos (Spectra) on M^-1/2 L M^-1/2 with a small
// negative shift and an LDL^T factor. A mesh of c connected components has c zero eigenvalues;
// they are all skipped. An eigenvalue repeated exactly (identical parts) may be returned fewer
// times than its multiplicity (the next one then follows): Lanczos sees copies only through round-off. values ascending (#k), vectors #V by k, M-orthonormal (phi^T M phi = I).
// Throws std::invalid_argument when the mesh has too few vertices for k, std::runtime_error when
// the iteration does not converge.
#include <Spectra/SymEigsShiftSolver.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "smf/geom/connected_components.hpp"
#include "smf/geom/cotangent_laplacian.hpp"
#include "smf/geom/mass_matrix.hpp"

namespace smf {

struct Eigenpairs {
  Eigen::VectorXd values;   // k, ascending, all > 0
  Eigen::MatrixXd vectors;  // #V by k
};

namespace detail {
// (A - sigma I)^-1 for Spectra, through one sparse LDL^T.
class ShiftInvertLDLT {
 public:
  using Scalar = double;
  explicit ShiftInvertLDLT(const Eigen::SparseMatrix<double>& A) : A_(A) {}
  Eigen::Index rows() const { return A_.rows(); }
  Eigen::Index cols() const { return A_.cols(); }
  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> I(A_.rows(), A_.cols());
    I.setIdentity();
    ldlt_.compute(A_ - sigma * I);
    if (ldlt_.info() != Eigen::Success) throw std::runtime_error("laplace_eigenpairs: factorization of the shifted Laplacian failed");
  }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<const Eigen::VectorXd> in(x, A_.rows());
    Eigen::Map<Eigen::VectorXd>(y, A_.rows()) = ldlt_.solve(in);
  }

 private:
  const Eigen::SparseMatrix<double>& A_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
};
}  // namespace detail

inline Eigenpairs laplace_eigenpairs(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int k) {
  const Eigen::Index n = V.rows();
  const int c = connected_components(F, n).count;
  const Eigen::Index nev = k + c, ncv = std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * nev + 1, nev + 20));
  if (k < 1 || nev + 1 > n)
    throw std::invalid_argument("laplace_eigenpairs: mesh with " + std::to_string(n) + " vertices and " + std::to_string(c) +
                                " component(s) is too small for k = " + std::to_string(k) + " eigenpairs (needs more than " +
                                std::to_string(nev + 1) + " vertices)");
  const Eigen::VectorXd M = lumped_mass(V, F);
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(M[i] > 0)) throw std::invalid_argument("laplace_eigenpairs: vertex " + std::to_string(i) + " has no area (validate the mesh first)");
  const Eigen::VectorXd s = M.cwiseSqrt().cwiseInverse();
  const Eigen::SparseMatrix<double> A = s.asDiagonal() * cotangent_laplacian(V, F) * s.asDiagonal();
  // The shift sits below 0 by a small fraction of the typical eigenvalue scale (mean diagonal).
  const double sigma = -1e-4 * A.diagonal().mean() / double(n);
  detail::ShiftInvertLDLT op(A);
  Spectra::SymEigsShiftSolver<detail::ShiftInvertLDLT> eigs(op, nev, ncv, sigma);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw std::runtime_error("laplace_eigenpairs: Lanczos iteration did not converge for k = " + std::to_string(k));
  const Eigen::VectorXd vals = eigs.eigenvalues();
  const Eigen::MatrixXd vecs = eigs.eigenvectors();
  std::vector<Eigen::Index> order(static_cast<size_t>(vals.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return vals[a] < vals[b]; });
  // The components' zero eigenvalues are skipped by value, not by count: Lanczos from one start
  // vector finds copies of an exactly repeated eigenvalue (identical parts) only through round-off,
  // so it may return fewer than c zeros; the nev = k + c values then still hold k non-zero ones.
  const double zero = 1e-10 * A.diagonal().mean();
  size_t first = 0;
  while (first < size_t(c) && vals[order[first]] < zero) ++first;
  Eigenpairs out;
  out.values.resize(k);
  out.vectors.resize(n, k);
  for (int i = 0; i < k; ++i) {
    out.values[i] = vals[order[first + size_t(i)]];
    out.vectors.col(i) = s.asDiagonal() * vecs.col(order[first + size_t(i)]);
  }
  return out;
}

}  // namespace smf
