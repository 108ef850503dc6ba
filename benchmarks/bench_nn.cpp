// Benchmarks of the nn layer: fused multi-head attention against the same attention composed
// from generic ops (both forward + backward, same run), the MHA module, PointNet over 30k faces
// and an Adam step over 1M parameters. Each is preceded by a gradcheck (or reference check) at a
// small size. Times are medians over repetitions.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "smf/nn.hpp"

using namespace smf;
using namespace smf::nn;

namespace {
double median_ms(int reps, const std::function<void()>& f) {
  f();  // warm-up: first-touch pages, pool buffers
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    auto a = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}
void require(bool ok, const std::string& what) {
  std::printf("check: %-60s %s\n", what.c_str(), ok ? "ok" : "FAILED");
  if (!ok) std::exit(1);
}
using Vd = std::vector<Var<double>>;

void bench_attention(int64_t B, int64_t Tn, int64_t d, int64_t H, int reps) {
  Rng rng(1);
  Tensor<float> q = Tensor<float>::randn({B, Tn, d}, rng), k = Tensor<float>::randn({B, Tn, d}, rng),
                v = Tensor<float>::randn({B, Tn, d}, rng);
  auto run = [&](bool fused) {
    auto Q = Var<float>::param(q), K = Var<float>::param(k), V = Var<float>::param(v);
    Var<float> o = fused ? attention(Q, K, V, H) : attention_composed(Q, K, V, H);
    backward(o, Tensor<float>::full(o.shape(), 1.0f));
  };
  const double tf = median_ms(reps, [&] { run(true); });
  const double tc = median_ms(reps, [&] { run(false); });
  // Nominal FLOPs: forward 2 products of T*T*dh per head (x2 for multiply-add), backward twice that.
  const double gflop = 3.0 * 4.0 * double(B) * H * Tn * Tn * (d / H) * 1e-9;
  std::printf("attention fwd+bwd  B=%-6lld T=%-4lld d=%-4lld heads=%lld: fused %8.2f ms (%6.1f GFLOP/s, %.2f Mtokens/s), "
              "composed %8.2f ms, composed/fused %.2fx\n",
              (long long)B, (long long)Tn, (long long)d, (long long)H, tf, gflop / (tf * 1e-3),
              B * Tn / (tf * 1e-3) * 1e-6, tc, tc / tf);
  // The whole module (projections + fused attention + output projection).
  MultiHeadAttention<float> mha(MultiHeadAttentionOptions(d, H), rng);
  const double tm = median_ms(reps, [&] {
    auto x = Var<float>::param(q);
    backward(sum(mha(x)));
  });
  NoGradGuard g;
  const double tinf = median_ms(reps, [&] { mha(Var<float>::constant(q)); });
  std::printf("MultiHeadAttention module fwd+bwd %8.2f ms, inference fwd %8.2f ms\n", tm, tinf);
}
}  // namespace

// Usage: bench_nn [section...] with sections attention, pointnet, adam (default: all).
int main(int argc, char** argv) {
  std::vector<std::string> only(argv + 1, argv + argc);
  auto want = [&](const char* s) { return only.empty() || std::find(only.begin(), only.end(), s) != only.end(); };
  std::printf("bench_nn (median times; OMP threads as set by the environment)\n");
  // --- checks at small sizes ---
  {
    GradcheckResult r = gradcheck([](const Vd& v) { return attention(v[0], v[1], v[2], 2); },
                                  {Tensor<double>::randn({3, 4, 6}, *new Rng(2)), Tensor<double>::randn({3, 4, 6}, *new Rng(3)),
                                   Tensor<double>::randn({3, 4, 6}, *new Rng(4))});
    require(r.ok, "gradcheck attention [3, 4, 6], 2 heads (" + std::to_string(r.max_error) + ")");
    Rng rng(5);
    auto a = Tensor<double>::randn({3, 4, 6}, rng);
    auto ca = Var<double>::constant(a);
    double diff = (attention(ca, ca, ca, 2).value().array() - attention_composed(ca, ca, ca, 2).value().array()).abs().maxCoeff();
    require(diff < 1e-12, "fused attention == composed attention");
    PointNet<double> pn(PointNetOptions(5, 3).with_local({4}).with_global({6}).with_head_hidden({4}), rng);
    std::vector<Var<double>> orig = pn.parameters();
    std::vector<Tensor<double>> in{Tensor<double>::randn({6, 5}, rng)};
    for (auto& p : orig) in.push_back(Tensor<double>::randn(p.shape(), rng, 0.5));
    GradcheckResult rp = gradcheck(
        [&](const Vd& v) {
          pn.set_parameters(Vd(v.begin() + 1, v.end()));
          return pn(v[0]);
        },
        in);
    pn.set_parameters(orig);
    require(rp.ok, "gradcheck PointNet [6, 5] w.r.t. input and parameters");
    // Adam against its written-out update for one parameter.
    auto p = Var<double>::param(Tensor<double>::full({1}, 1.0));
    Adam<double> opt({{"p", p}}, AdamOptions().with_lr(0.1));
    p.grad() = Tensor<double>::full({1}, 0.5);
    opt.step();
    require(std::abs(p.value()[0] - (1.0 - 0.1 * 1.0 / (1.0 + 1e-8 / 0.5))) < 1e-12, "Adam first step == lr * g / (|g| + eps)");
  }
  // --- attention: the temporal encoders' hot path and the Kinetic Codes' long sequence ---
  if (want("attention")) {
    bench_attention(30000, 32, 32, 2, 5);
    bench_attention(1, 512, 128, 4, 7);
  }
  // --- PointNet over 30k faces: [centroid 3, normal 3, WKS 16] -> 32 ---
  if (want("pointnet")) {
    Rng rng(6);
    PointNet<float> pn(PointNetOptions(22, 32), rng);
    Tensor<float> x = Tensor<float>::randn({30000, 22}, rng);
    const double tb = median_ms(5, [&] {
      Var<float> y = pn(Var<float>::constant(x));
      backward(sum(y));
    });
    NoGradGuard g;
    const double tf = median_ms(5, [&] { pn(Var<float>::constant(x)); });
    const double gflop = 2.0 * 30000 * (22 * 64 + 64 * 128 + 192 * 128 + 128 * 32) * 1e-9;
    std::printf("PointNet 30000 faces x 22 -> 32: fwd+bwd %8.2f ms, inference fwd %8.2f ms (%6.1f GFLOP/s)\n", tb, tf,
                gflop / (tf * 1e-3));
  }
  // --- Adam over 1M parameters ---
  if (want("adam")) {
    Rng rng(7);
    std::vector<std::pair<std::string, Var<float>>> params;
    for (int i = 0; i < 4; ++i) {
      auto p = Var<float>::param(Tensor<float>::randn({512, 512}, rng));
      p.grad() = Tensor<float>::randn({512, 512}, rng);
      params.push_back({"p" + std::to_string(i), p});
    }
    Adam<float> opt(params, AdamWOptions(1e-3, 1e-2));
    const double t = median_ms(21, [&] { opt.step(); });
    const double n = 4.0 * 512 * 512;
    std::printf("AdamW step over %.2fM parameters: %8.3f ms (%.1f GB/s of p, g, m, v traffic)\n", n * 1e-6, t,
                n * 4 * 5 / (t * 1e-3) * 1e-9);
  }
  return 0;
}
