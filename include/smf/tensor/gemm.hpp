#pragma once
// gemm: the one matrix product behind matmul and linear. Row-major, contiguous operands:
//   C [M, N] (+)= op(A) op(B),  op(A) [M, K], op(B) [K, N]; op transposes when asked.
// float goes to oneDNN's sgemm when smf is built with it (SMF_HAVE_ONEDNN: on this project's
// Zen 5 machine 1.5-2x Eigen's GEMM on the model's shapes; bench_inference's "peer" line prints
// both, eval/speed/inference.txt); double, and every build without oneDNN, to Eigen's GEMM.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <Eigen/Core>
#ifdef SMF_HAVE_ONEDNN
#include <dnnl.h>
#endif

namespace smf {

// Which library computes float products, for benchmark and log headers.
inline std::string gemm_backend() {
#ifdef SMF_HAVE_ONEDNN
  const dnnl_version_t* v = dnnl_version();
  return "oneDNN " + std::to_string(v->major) + "." + std::to_string(v->minor) + "." + std::to_string(v->patch);
#else
  return "Eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION);
#endif
}

namespace detail {

template <class T>
void eigen_gemm(bool trans_a, bool trans_b, int64_t M, int64_t N, int64_t K, const T* A, const T* B, bool accumulate,
                T* C) {
  using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using ConstMap = Eigen::Map<const Mat>;
  Eigen::Map<Mat> c(C, M, N);
  // A stored [M, K] or, transposed, [K, M]; B [K, N] or [N, K].
  ConstMap a(A, trans_a ? K : M, trans_a ? M : K), b(B, trans_b ? N : K, trans_b ? K : N);
  auto product = [&](const auto& x, const auto& y) {
    if (accumulate) c.noalias() += x * y;
    else c.noalias() = x * y;
  };
  if (trans_a && trans_b) product(a.transpose(), b.transpose());
  else if (trans_a) product(a.transpose(), b);
  else if (trans_b) product(a, b.transpose());
  else product(a, b);
}

}  // namespace detail

// C [M, N] = op(A) op(B), or += when accumulate. A, B, C must not overlap.
template <class T>
void gemm(bool trans_a, bool trans_b, int64_t M, int64_t N, int64_t K, const T* A, const T* B, bool accumulate, T* C) {
  if (M == 0 || N == 0) return;
  if (K == 0) {
    if (!accumulate) Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>>(C, M * N).setZero();
    return;
  }
#ifdef SMF_HAVE_ONEDNN
  if constexpr (std::is_same_v<T, float>) {
    const dnnl_status_t status = dnnl_sgemm(trans_a ? 'T' : 'N', trans_b ? 'T' : 'N', M, N, K, 1.0f, A,
                                            trans_a ? M : K, B, trans_b ? K : N, accumulate ? 1.0f : 0.0f, C, N);
    if (status != dnnl_success)
      throw std::runtime_error("gemm: oneDNN sgemm failed (status " + std::to_string(int(status)) + ") on [" +
                               std::to_string(M) + ", " + std::to_string(K) + "] x [" + std::to_string(K) + ", " +
                               std::to_string(N) + "]");
    return;
  }
#endif
  detail::eigen_gemm(trans_a, trans_b, M, N, K, A, B, accumulate, C);
}

}  // namespace smf
