#include <doctest/doctest.h>

#include "nn_test_util.hpp"

using namespace smf;
using namespace smf::nn;
using smf::test::randn;
using smf::test::Vd;

TEST_CASE("MLP builds named layers, zero-initializes its last layer on request") {
  Rng rng(8);
  MLP<float> mlp(MLPOptions({9, 256, 256, 128, 9}).with_zero_last(), rng);
  CHECK(mlp.num_layers() == 4);
  auto np = mlp.named_parameters("f_d.");
  CHECK(np.front().first == "f_d.layers.0.weight");
  CHECK(np.back().first == "f_d.layers.3.bias");
  CHECK((mlp.layer(3).weight.value().array() == 0).all());
  CHECK((mlp.layer(2).weight.value().array() != 0).any());
  auto y = mlp(Var<float>::constant(Tensor<float>::randn({10, 9}, rng)));
  CHECK(y.shape() == Shape{10, 9});
  CHECK((y.value().array() == 0).all());  // a residual head starts as the identity
  CHECK_THROWS_AS(MLP<float>(MLPOptions({3}), rng), std::invalid_argument);
}

TEST_CASE("MLP passes gradcheck w.r.t. input and parameters") {
  Rng rng(9);
  MLP<double> mlp(MLPOptions({3, 6, 5, 2}).with_activation(Activation::tanh), rng);
  test::randomize_parameters(mlp);
  SMF_CHECK_MODULE_GRAD(mlp, {randn({4, 3})}, [&](const Vd& v) { return mlp(v[0]); });
  MLP<double> relu_mlp(MLPOptions({3, 6, 2}).with_activate_last(), rng);
  test::randomize_parameters(relu_mlp);
  SMF_CHECK_MODULE_GRAD(relu_mlp, {randn({2, 3, 3})}, [&](const Vd& v) { return relu_mlp(v[0]); });
}

namespace {
// f(x, y) = sin(2x) cos(2y) on [-1.5, 1.5]^2: points [n, 2] and values [n, 1].
std::pair<Tensor<float>, Tensor<float>> samples(int n, Rng& rng) {
  Tensor<float> x = Tensor<float>::uniform({n, 2}, rng, -1.5f, 1.5f), y({n, 1});
  for (int i = 0; i < n; ++i) y[i] = std::sin(2 * x[2 * i]) * std::cos(2 * x[2 * i + 1]);
  return {x, y};
}
// Trains a fresh MLP from `seed` and returns the loss curve and the held-out MSE.
std::pair<std::vector<float>, float> fit(uint64_t seed, int steps, float* untrained = nullptr) {
  Rng rng(seed);
  MLP<float> mlp(MLPOptions({2, 64, 64, 1}).with_activation(Activation::tanh), rng);
  Adam<float> opt(mlp, AdamOptions().with_lr(1e-2));
  Rng data(99);
  auto [xt, yt] = samples(256, data);
  const auto held = samples(256, data);  // no structured binding: the lambda takes it (C++20 in clang)
  const Tensor<float>& xh = held.first;
  const Tensor<float>& yh = held.second;
  auto held_out = [&] {
    NoGradGuard g;
    return mse(mlp(Var<float>::constant(xh)), Var<float>::constant(yh)).item();
  };
  if (untrained) *untrained = held_out();
  std::vector<float> curve;
  CosineSchedule lr{1e-2, 1e-4, 0, steps};
  for (int s = 0; s < steps; ++s) {
    opt.set_lr(lr(s));
    auto loss = mse(mlp(Var<float>::constant(xt)), Var<float>::constant(yt));
    opt.zero_grad();
    backward(loss);
    opt.step();
    curve.push_back(loss.item());
  }
  return {curve, held_out()};
}
}  // namespace

TEST_CASE("a small MLP fits a 2-D function on held-out points; the same seed gives the same curve") {
  float untrained = 0;
  auto [curve, held] = fit(11, 500, &untrained);
  MESSAGE("MLP fit: held-out MSE untrained " << untrained << ", trained " << held);
  CHECK(untrained > 0.05f);
  CHECK(held < 0.005f);
  auto [curve2, held2] = fit(11, 500);
  CHECK(curve == curve2);
  CHECK(held == held2);
  auto [curve3, held3] = fit(12, 50);  // another seed, another curve
  CHECK(curve3[0] != curve[0]);
}
