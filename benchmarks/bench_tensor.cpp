// Engine micro-benchmarks. Each op is gradient-checked at a small size first, then timed at the
// sizes the model uses: forward, and forward + backward. The fused linear is compared with raw
// Eigen GEMM of the same size in the same run; the tape's per-op overhead is timed on 1-element
// tensors against the same ops under NoGradGuard.
#include <cstdio>
#include <random>

#include "bench_timer.hpp"
#include "smf/tensor.hpp"

using namespace smf;
using bench::median_seconds;
using V = std::vector<Var<double>>;

static void check_gradients() {
  std::mt19937_64 rng(3);
  auto r = [&](Shape s) { return Tensor<double>::randn(s, rng); };
  bench::require(gradcheck([](const V& v) { return linear(v[0], v[1], v[2]); }, {r({6, 5}), r({4, 5}), r({4})}).ok,
                 "linear", gradcheck([](const V& v) { return linear(v[0], v[1], v[2]); }, {r({6, 5}), r({4, 5}), r({4})}).report);
  auto sm = gradcheck([](const V& v) { return softmax(v[0]); }, {r({6, 8})});
  bench::require(sm.ok, "softmax", sm.report);
  auto ln = gradcheck([](const V& v) { return layer_norm(v[0], v[1], v[2]); }, {r({6, 8}), r({8}), r({8})});
  bench::require(ln.ok, "layer_norm", ln.report);
  auto ad = gradcheck([](const V& v) { return v[0] + v[1]; }, {r({4}), r({4})});
  bench::require(ad.ok, "add", ad.report);
}

int main() {
  check_gradients();
  std::mt19937_64 rng(1);
  const int64_t N = 30000, IN = 256, OUT = 256;
#ifdef EIGEN_USE_BLAS
  std::printf("products through an external BLAS (EIGEN_USE_BLAS)\n");
#endif
#ifdef _OPENMP
  std::printf("OpenMP threads: %d (Eigen: %d)\n", omp_get_max_threads(), Eigen::nbThreads());
#endif

  // --- linear vs raw Eigen GEMM ---
  auto x = Var<float>::param(Tensor<float>::randn({N, IN}, rng));
  auto W = Var<float>::param(Tensor<float>::randn({OUT, IN}, rng, 0.05f));
  auto b = Var<float>::param(Tensor<float>::randn({OUT}, rng));
  MatrixRM<float> X = x.value().matrix(), Wm = W.value().matrix(), Y(N, OUT);
  const double flops = 2.0 * N * IN * OUT;
  double t_gemm = 0, t_lin = 0;
  for (int round = 0; round < 3; ++round) {  // interleaved, so both see the same machine
    t_gemm += median_seconds([&] { Y.noalias() = X * Wm.transpose(); }, 7);
    t_lin += median_seconds([&] {
      NoGradGuard g;
      auto y = linear(x, W, b);
    }, 7);
  }
  double t_lin_fb = median_seconds([&] {
    for (auto* p : {&x, &W, &b}) p->zero_grad();
    backward(sum(linear(x, W, b)));
  }, 5);
  std::printf("linear %ldx%ld -> %ld  forward %.2f ms (%.1f GFLOP/s), raw Eigen GEMM %.2f ms (%.1f GFLOP/s): ratio %.2f\n",
              long(N), long(IN), long(OUT), 1e3 * t_lin / 3, 3 * flops / t_lin / 1e9, 1e3 * t_gemm / 3,
              3 * flops / t_gemm / 1e9, t_gemm / t_lin);
  std::printf("linear forward+backward %.2f ms (%.1f GFLOP/s)\n", 1e3 * t_lin_fb, 3 * flops / t_lin_fb / 1e9);

  // --- softmax 30000 x 32, layer_norm 30000 x 256 ---
  auto s = Var<float>::param(Tensor<float>::randn({N, 32}, rng));
  double t_sm = median_seconds([&] { NoGradGuard g; auto y = softmax(s); });
  double t_sm_fb = median_seconds([&] { s.zero_grad(); backward(sum(softmax(s) * s)); });
  std::printf("softmax %ldx32  forward %.3f ms, forward+backward %.3f ms\n", long(N), 1e3 * t_sm, 1e3 * t_sm_fb);
  auto gam = Var<float>::param(Tensor<float>::full({IN}, 1.f)), bet = Var<float>::param(Tensor<float>({IN}));
  double t_ln = median_seconds([&] { NoGradGuard g; auto y = layer_norm(x, gam, bet); });
  double t_ln_fb = median_seconds([&] { x.zero_grad(); backward(sum(layer_norm(x, gam, bet) * x)); });
  std::printf("layer_norm %ldx%ld  forward %.3f ms (%.1f GB/s), forward+backward %.3f ms\n", long(N), long(IN),
              1e3 * t_ln, 2.0 * N * IN * 4 / t_ln / 1e9, 1e3 * t_ln_fb);

  // --- tape overhead per op on 1-element tensors ---
  const int ops = 100000;
  auto a = Var<float>::param(Tensor<float>::full({1}, 1.f));
  auto c = Var<float>::constant(Tensor<float>::full({1}, 1.0001f));
  auto chain = [&] {
    Var<float> h = a;
    for (int i = 0; i < ops; ++i) h = h * c;
    return h;
  };
  double t_nograd = median_seconds([&] { NoGradGuard g; auto h = chain(); }, 5);
  double t_record = median_seconds([&] { auto h = chain(); tape<float>().clear(); }, 5);
  double t_full = median_seconds([&] { a.zero_grad(); backward(sum(chain())); }, 5);
  std::printf("tape: %.3f us/op recorded, %.3f us/op without grad, overhead %.3f us/op; "
              "forward+backward %.3f us/op\n",
              1e6 * t_record / ops, 1e6 * t_nograd / ops, 1e6 * (t_record - t_nograd) / ops, 1e6 * t_full / ops);
  return 0;
}
