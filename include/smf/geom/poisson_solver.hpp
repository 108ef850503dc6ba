#pragma once
// PoissonSolver: vertex positions from per-face Jacobians, factorized once per rest mesh.
//   PoissonSolver solver(rest_mesh);                       builds G, L, the joins, one factorization
//   X = solver.solve(J);                                   J  #F by 9 (as jacobians()) -> #V by 3
//   Xs = solver.solve(std::vector<MatrixXd>{...});         a batch of frames, solved together
//   solver.solve(J, T, X) / solver.solve_adjoint(gX, T, gJ) raw row-major buffers, float or double:
//       J [T, F, 3, 3] with J_f(r, c) at ((t F + f) 3 + r) 3 + c, X [T, V, 3]
// The solution is the least-squares fit of the Jacobians (DESIGN.md, "Poisson"):
//   min_X sum_f A_f |J_f - (G X)_f^T|^2 + eps sum_pairs |(x_i - x_j) - sum_k J_k u_k|^2,
// with the pairs of join_components() tying the connected components together, so the matrix
// K = L + eps S is fixed and every frame's right-hand side is linear in J. With one pair per
// spanning-tree edge the pair terms are met exactly, so eps (the mean diagonal of L) only sets the
// conditioning. The last vertex is pinned, then each frame is centred (vertex mean zero): the
// caller places the result. solve_adjoint is the transpose of solve (for backward): the matrix is
// symmetric, so it reuses the same factor. Calls on one solver are serialized (shared scratch).
// Backends: the Eigen one (SimplicialLDLT + SparseLDLT's multi-column solve) is the default;
// CHOLMOD's (through Eigen's CholmodSupport, when SMF_HAVE_CHOLMOD) are there for comparison,
// see benchmarks/bench_geom.cpp for the measurements behind the default.
#include <Eigen/Sparse>
#include <atomic>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef SMF_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

#include "smf/geom/connected_components.hpp"
#include "smf/geom/cotangent_laplacian.hpp"
#include "smf/geom/face_areas.hpp"
#include "smf/geom/gradient_operator.hpp"
#include "smf/geom/join_components.hpp"
#include "smf/geom/mesh.hpp"
#include "smf/geom/sparse_ldlt.hpp"
#include "smf/tensor/parallel.hpp"

namespace smf {

enum class PoissonBackend { Auto, Eigen, CholmodSimplicial, CholmodSupernodal };

inline bool poisson_backend_available(PoissonBackend b) {
#ifdef SMF_HAVE_CHOLMOD
  (void)b;
  return true;
#else
  return b == PoissonBackend::Auto || b == PoissonBackend::Eigen;
#endif
}

struct PoissonOptions {
  PoissonBackend backend = PoissonBackend::Auto;
};

class PoissonSolver {
 public:
  explicit PoissonSolver(const Mesh& rest, PoissonOptions opt = {}) : nv_(rest.V.rows()), nf_(rest.F.rows()) {
    if (nv_ < 3 || nf_ < 1) throw std::invalid_argument("PoissonSolver: mesh has " + std::to_string(nv_) + " vertices and " + std::to_string(nf_) + " faces");
    if (!poisson_backend_available(opt.backend)) throw std::invalid_argument("PoissonSolver: CHOLMOD backend requested but smf was built without CHOLMOD");
    backend_ = opt.backend == PoissonBackend::Auto ? PoissonBackend::Eigen : opt.backend;
    if (rest.V.cols() != 3 || rest.F.cols() != 3 || !rest.V.allFinite() || rest.F.minCoeff() < 0 || rest.F.maxCoeff() >= nv_)
      throw std::invalid_argument("PoissonSolver: the rest mesh is not valid (#V by 3 finite vertices, #F by 3 indices in range needed; "
                                  "run validate_mesh first)");
    G_ = gradient_operator(rest.V, rest.F);
    A_ = face_areas(rest.V, rest.F);
    L_ = cotangent_laplacian(G_, A_);
    comps_ = connected_components(rest.F, nv_);
    for (Eigen::Index v = 0; v < nv_; ++v)
      if (comps_.vertex[v] < 0) throw std::invalid_argument("PoissonSolver: vertex " + std::to_string(v) + " is in no face (validate the mesh first)");
    pairs_ = join_components(rest.V, rest.F, comps_);
    eps_ = L_.diagonal().mean();
    // Per-face weights A_f grad(phi_i): row f, columns 3i..3i+2.
    W_.resize(nf_, 9);
    for (Eigen::Index f = 0; f < nf_; ++f)
      for (int i = 0; i < 3; ++i)
        for (int d = 0; d < 3; ++d) W_(f, 3 * i + d) = A_[f] * G_.coeff(3 * f + d, rest.F(f, i));
    F_ = rest.F;
    K_ = L_;
    std::vector<Eigen::Triplet<double>> S;
    for (const auto& p : pairs_) {
      S.emplace_back(p.i, p.i, eps_);
      S.emplace_back(p.j, p.j, eps_);
      S.emplace_back(p.i, p.j, -eps_);
      S.emplace_back(p.j, p.i, -eps_);
    }
    Eigen::SparseMatrix<double> Sm(nv_, nv_);
    Sm.setFromTriplets(S.begin(), S.end());
    K_ += Sm;
    factorize();
  }

  Eigen::Index num_vertices() const { return nv_; }
  Eigen::Index num_faces() const { return nf_; }
  int num_components() const { return comps_.count; }
  PoissonBackend backend() const { return backend_; }
  const std::vector<JoinPair>& joins() const { return pairs_; }
  double epsilon() const { return eps_; }
  const Eigen::SparseMatrix<double>& gradient() const { return G_; }        // 3#F by #V
  const Eigen::VectorXd& areas() const { return A_; }                        // #F
  const Eigen::SparseMatrix<double>& laplacian() const { return L_; }        // #V by #V, G^T A G
  const Eigen::SparseMatrix<double>& system_matrix() const { return K_; }    // L + eps S, before pinning
  Eigen::Index pinned_vertex() const { return nv_ - 1; }
  int factorizations() const { return factorizations_; }
  // Factorizations by every PoissonSolver in this process (tests check it does not grow per solve).
  static long total_factorizations() { return counter().load(); }

  // J  [T, F, 3, 3] row-major -> X  [T, V, 3] centred positions.
  template <class S>
  void solve(const S* J, Eigen::Index T, S* X) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto Y = scratch(T);
    Y.setZero();
    const Eigen::Index nf = nf_;
    parallel_for(T, nf * 27, [&](int64_t t) {
      for (Eigen::Index f = 0; f < nf; ++f) {
        const S* Jf = J + (t * nf + f) * 9;
        for (int i = 0; i < 3; ++i) {
          const Eigen::Index row = pos_[size_t(F_(f, i))];
          if (row < 0) continue;
          double* y = Y.data() + row * Y.cols() + 3 * t;
          for (int c = 0; c < 3; ++c)
            y[c] += double(Jf[3 * c]) * W_(f, 3 * i) + double(Jf[3 * c + 1]) * W_(f, 3 * i + 1) + double(Jf[3 * c + 2]) * W_(f, 3 * i + 2);
        }
      }
    });
    for (const auto& p : pairs_)
      for (Eigen::Index t = 0; t < T; ++t) {
        Eigen::Vector3d o = Eigen::Vector3d::Zero();  // predicted offset x_i - x_j
        for (size_t k = 0; k < p.faces.size(); ++k) {
          const S* Jk = J + (t * nf + p.faces[k]) * 9;
          for (int c = 0; c < 3; ++c) o[c] += double(Jk[3 * c]) * p.u[k][0] + double(Jk[3 * c + 1]) * p.u[k][1] + double(Jk[3 * c + 2]) * p.u[k][2];
        }
        add_row(Y, p.i, 3 * t, eps_ * o);
        add_row(Y, p.j, 3 * t, -eps_ * o);
      }
    solve_block(Y);
    // Centre: the pinned vertex (0) counts in the mean.
    const Eigen::RowVectorXd mean = Y.colwise().sum() / double(nv_);
    parallel_for(nv_, 3 * T, [&](int64_t v) {
      const Eigen::Index row = pos_[size_t(v)];
      for (Eigen::Index t = 0; t < T; ++t)
        for (int c = 0; c < 3; ++c) X[(t * nv_ + v) * 3 + c] = S((row < 0 ? 0.0 : Y(row, 3 * t + c)) - mean[3 * t + c]);
    });
  }

  // The transpose of solve: gX  [T, V, 3] -> gJ  [T, F, 3, 3] (overwritten).
  template <class S>
  void solve_adjoint(const S* gX, Eigen::Index T, S* gJ) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto Y = scratch(T);
    Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(3 * T);
    for (Eigen::Index t = 0; t < T; ++t)
      for (Eigen::Index v = 0; v < nv_; ++v)
        for (int c = 0; c < 3; ++c) mean[3 * t + c] += double(gX[(t * nv_ + v) * 3 + c]);
    mean /= double(nv_);
    parallel_for(nv_, 3 * T, [&](int64_t v) {
      const Eigen::Index row = pos_[size_t(v)];
      if (row < 0) return;
      for (Eigen::Index t = 0; t < T; ++t)
        for (int c = 0; c < 3; ++c) Y(row, 3 * t + c) = double(gX[(t * nv_ + v) * 3 + c]) - mean[3 * t + c];
    });
    solve_block(Y);
    const Eigen::Index nf = nf_;
    parallel_for(T, nf * 27, [&](int64_t t) {
      for (Eigen::Index f = 0; f < nf; ++f) {
        double g[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
        for (int i = 0; i < 3; ++i) {
          const Eigen::Index row = pos_[size_t(F_(f, i))];
          if (row < 0) continue;
          const double* y = Y.data() + row * Y.cols() + 3 * t;
          for (int c = 0; c < 3; ++c)
            for (int d = 0; d < 3; ++d) g[3 * c + d] += y[c] * W_(f, 3 * i + d);
        }
        S* out = gJ + (t * nf + f) * 9;
        for (int k = 0; k < 9; ++k) out[k] = S(g[k]);
      }
    });
    for (const auto& p : pairs_)
      for (Eigen::Index t = 0; t < T; ++t) {
        Eigen::Vector3d y = eps_ * (row_of(Y, p.i, 3 * t) - row_of(Y, p.j, 3 * t));
        for (size_t k = 0; k < p.faces.size(); ++k) {
          S* out = gJ + (t * nf + p.faces[k]) * 9;
          for (int c = 0; c < 3; ++c)
            for (int d = 0; d < 3; ++d) out[3 * c + d] += S(y[c] * p.u[k][d]);
        }
      }
  }

  // One frame: J  #F by 9 (row f = J_f row-major) -> #V by 3 centred.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& J) const { return solve(std::vector<Eigen::MatrixXd>{J})[0]; }

  std::vector<Eigen::MatrixXd> solve(const std::vector<Eigen::MatrixXd>& J) const {
    const Eigen::Index T = Eigen::Index(J.size());
    std::vector<double> in(static_cast<size_t>(T * nf_ * 9)), out(size_t(T * nv_ * 3));
    for (Eigen::Index t = 0; t < T; ++t) {
      if (J[size_t(t)].rows() != nf_ || J[size_t(t)].cols() != 9)
        throw std::invalid_argument("PoissonSolver::solve: frame " + std::to_string(t) + " Jacobians are " + std::to_string(J[size_t(t)].rows()) +
                                    " by " + std::to_string(J[size_t(t)].cols()) + ", expected " + std::to_string(nf_) + " by 9");
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>>(in.data() + t * nf_ * 9, nf_, 9) = J[size_t(t)];
    }
    solve(in.data(), T, out.data());
    std::vector<Eigen::MatrixXd> X(static_cast<size_t>(T));
    for (Eigen::Index t = 0; t < T; ++t)
      X[size_t(t)] = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(out.data() + t * nv_ * 3, nv_, 3);
    return X;
  }

 private:
  static std::atomic<long>& counter() {
    static std::atomic<long> c{0};
    return c;
  }

  void factorize() {
    const Eigen::Index n = nv_ - 1;  // the last vertex is pinned
    Eigen::SparseMatrix<double> Kr = K_.topLeftCorner(n, n);
    pos_.assign(size_t(nv_), -1);
    if (backend_ == PoissonBackend::Eigen) {
      ldlt_.compute(Kr);
      for (Eigen::Index v = 0; v < n; ++v) pos_[size_t(v)] = ldlt_.permuted_row(v);
    } else {
#ifdef SMF_HAVE_CHOLMOD
      for (Eigen::Index v = 0; v < n; ++v) pos_[size_t(v)] = v;
      if (backend_ == PoissonBackend::CholmodSimplicial) {
        cholmod_simplicial_ = std::make_unique<Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>>>(Kr);
        if (cholmod_simplicial_->info() != Eigen::Success) throw std::runtime_error("PoissonSolver: CHOLMOD factorization failed");
      } else {
        cholmod_supernodal_ = std::make_unique<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>>>(Kr);
        if (cholmod_supernodal_->info() != Eigen::Success) throw std::runtime_error("PoissonSolver: CHOLMOD factorization failed");
      }
#endif
    }
    ++factorizations_;
    ++counter();
  }

  using Block = Eigen::Map<RowMatrixXd>;

  // Y  (#V - 1) by k, rows in pos_ order, overwritten by K_r^-1 Y.
  void solve_block(Block& Y) const {
    if (backend_ == PoissonBackend::Eigen) {
      ldlt_.solve_permuted_in_place(Y.data(), Y.cols());
      return;
    }
#ifdef SMF_HAVE_CHOLMOD
    Eigen::MatrixXd B = Y;
    if (cholmod_simplicial_) Y = cholmod_simplicial_->solve(B);
    else Y = cholmod_supernodal_->solve(B);
#endif
  }

  // The right-hand-side block, in a buffer that only grows: pages are touched once, not per call.
  Block scratch(Eigen::Index T) const {
    const size_t need = size_t((nv_ - 1) * 3 * T);
    if (buffer_.size() < need) buffer_.resize(need);
    return Block(buffer_.data(), nv_ - 1, 3 * T);
  }
  void add_row(Block& Y, int v, Eigen::Index col, const Eigen::Vector3d& x) const {
    const Eigen::Index row = pos_[size_t(v)];
    if (row >= 0) Y.row(row).segment<3>(col) += x.transpose();
  }
  Eigen::Vector3d row_of(const Block& Y, int v, Eigen::Index col) const {
    const Eigen::Index row = pos_[size_t(v)];
    return row < 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(Y.row(row).segment<3>(col).transpose());
  }

  Eigen::Index nv_, nf_;
  PoissonBackend backend_ = PoissonBackend::Eigen;
  Eigen::SparseMatrix<double> G_, L_, K_;
  Eigen::VectorXd A_;
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> W_;  // #F by 9: A_f grad(phi_i), i-major
  Eigen::MatrixXi F_;
  Components comps_;
  std::vector<JoinPair> pairs_;
  double eps_ = 1;
  std::vector<Eigen::Index> pos_;  // row of each vertex in the solve's block, -1 for the pinned one
  SparseLDLT ldlt_;
#ifdef SMF_HAVE_CHOLMOD
  std::unique_ptr<Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>>> cholmod_simplicial_;
  std::unique_ptr<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>>> cholmod_supernodal_;
#endif
  int factorizations_ = 0;
  mutable std::mutex mutex_;
  mutable std::vector<double> buffer_;
};

}  // namespace smf
