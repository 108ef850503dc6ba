#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "smf/tensor/gemm.hpp"

using namespace smf;

namespace {

// C [M, N] (+)= op(A) op(B) by three loops, in double.
template <class T>
std::vector<double> naive(bool ta, bool tb, int64_t M, int64_t N, int64_t K, const std::vector<T>& A,
                          const std::vector<T>& B, bool accumulate, const std::vector<T>& C0) {
  std::vector<double> C(size_t(M * N));
  for (int64_t i = 0; i < M; ++i)
    for (int64_t j = 0; j < N; ++j) {
      double s = accumulate ? double(C0[size_t(i * N + j)]) : 0.0;
      for (int64_t k = 0; k < K; ++k)
        s += double(ta ? A[size_t(k * M + i)] : A[size_t(i * K + k)]) * double(tb ? B[size_t(j * K + k)] : B[size_t(k * N + j)]);
      C[size_t(i * N + j)] = s;
    }
  return C;
}

template <class T>
void check_all_forms(int64_t M, int64_t N, int64_t K, double tolerance) {
  std::mt19937 gen(7);
  std::normal_distribution<double> normal;
  auto random = [&](int64_t n) {
    std::vector<T> v(static_cast<size_t>(n));
    for (T& x : v) x = T(normal(gen));
    return v;
  };
  for (bool ta : {false, true})
    for (bool tb : {false, true})
      for (bool accumulate : {false, true}) {
        CAPTURE(ta); CAPTURE(tb); CAPTURE(accumulate);
        const std::vector<T> A = random(M * K), B = random(K * N), C0 = random(M * N);
        std::vector<T> C = C0;
        gemm(ta, tb, M, N, K, A.data(), B.data(), accumulate, C.data());
        const std::vector<double> want = naive(ta, tb, M, N, K, A, B, accumulate, C0);
        double worst = 0;
        for (size_t i = 0; i < want.size(); ++i) worst = std::max(worst, std::abs(double(C[i]) - want[i]));
        CHECK(worst <= tolerance * std::sqrt(double(K + 1)));
      }
}

}  // namespace

TEST_CASE("gemm matches three loops in every transpose form, writing and accumulating") {
  MESSAGE("float products: " << gemm_backend());
  check_all_forms<double>(7, 5, 3, 1e-12);
  check_all_forms<double>(33, 17, 65, 1e-12);
  check_all_forms<float>(7, 5, 3, 1e-5);
  check_all_forms<float>(300, 70, 257, 1e-5);  // past the backends' blocking sizes
}

TEST_CASE("gemm with an empty inner dimension writes zeros, or leaves C when accumulating") {
  std::vector<float> C{1, 2, 3, 4, 5, 6};
  gemm<float>(false, false, 2, 3, 0, nullptr, nullptr, true, C.data());
  CHECK(C == std::vector<float>{1, 2, 3, 4, 5, 6});
  gemm<float>(false, false, 2, 3, 0, nullptr, nullptr, false, C.data());
  CHECK(C == std::vector<float>(6, 0.0f));
}
