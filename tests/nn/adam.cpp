#include <doctest/doctest.h>

#include "nn_test_util.hpp"

using namespace smf;
using namespace smf::nn;

namespace {
// One parameter p, loss = sum(c * p): the gradient is c at every step, so Adam's trajectory can be
// written out by hand.
std::vector<double> reference_adam(double p, double c, double lr, double wd, bool decoupled, int steps) {
  const double b1 = 0.9, b2 = 0.999, eps = 1e-8;
  double m = 0, v = 0;
  std::vector<double> out;
  for (int t = 1; t <= steps; ++t) {
    double g = c + (decoupled ? 0 : wd * p);
    m = b1 * m + (1 - b1) * g;
    v = b2 * v + (1 - b2) * g * g;
    double mh = m / (1 - std::pow(b1, t)), vh = v / (1 - std::pow(b2, t));
    p -= lr * (mh / (std::sqrt(vh) + eps) + (decoupled ? wd * p : 0));
    out.push_back(p);
  }
  return out;
}
std::vector<double> run_adam(double p0, double c, const AdamOptions& o, int steps) {
  auto p = Var<double>::param(Tensor<double>::full({1}, p0));
  Adam<double> opt({{"p", p}}, o);
  std::vector<double> out;
  for (int t = 0; t < steps; ++t) {
    opt.zero_grad();
    backward(sum(mul(p, Var<double>::constant(Tensor<double>::full({1}, c)))));
    opt.step();
    out.push_back(p.value()[0]);
  }
  return out;
}
}  // namespace

TEST_CASE("Adam and AdamW follow the written-out update with bias correction") {
  auto adam = run_adam(1.5, 0.3, AdamOptions().with_lr(0.1).with_weight_decay(0.2), 5);
  auto ref = reference_adam(1.5, 0.3, 0.1, 0.2, false, 5);
  for (int i = 0; i < 5; ++i) CHECK(adam[i] == doctest::Approx(ref[i]).epsilon(1e-12));
  auto adamw = run_adam(1.5, 0.3, AdamWOptions(0.1, 0.2), 5);
  auto refw = reference_adam(1.5, 0.3, 0.1, 0.2, true, 5);
  for (int i = 0; i < 5; ++i) CHECK(adamw[i] == doctest::Approx(refw[i]).epsilon(1e-12));
  CHECK(adam[4] != doctest::Approx(adamw[4]));
  // The first step moves by lr whatever the gradient's scale (bias correction).
  CHECK(run_adam(0, 1e-3, AdamOptions().with_lr(0.01), 1)[0] == doctest::Approx(-0.01).epsilon(1e-4));
}

TEST_CASE("Adam leaves parameters without a gradient alone and reports its state") {
  auto a = Var<double>::param(Tensor<double>::full({2}, 1.0)), b = Var<double>::param(Tensor<double>::full({3}, 1.0));
  Adam<double> opt({{"a", a}, {"b", b}});
  backward(sum(a));
  opt.step();
  CHECK(a.value()[0] < 1.0);
  CHECK(b.value()[0] == 1.0);
  CHECK(opt.step_count() == 1);
  auto st = opt.state_tensors();
  REQUIRE(st.size() == 4);
  CHECK(st[0].first == "m.a");
  CHECK(st[3].first == "v.b");
  CHECK(opt.state_config()["step"] == 1);
  CHECK_THROWS_WITH(opt.load_state(opt.state_config(), {st[0], st[1], st[2]}), "Adam::load_state: moment 'v.b' is missing");
}

TEST_CASE("learning-rate schedules") {
  CosineSchedule cos{1e-3, 1e-5, 10, 110};
  CHECK(cos(0) == doctest::Approx(1e-4));
  CHECK(cos(9) == doctest::Approx(1e-3));
  CHECK(cos(10) == doctest::Approx(1e-3));
  CHECK(cos(60) == doctest::Approx(0.5 * (1e-3 + 1e-5)));
  CHECK(cos(110) == doctest::Approx(1e-5));
  CHECK(cos(1000) == doctest::Approx(1e-5));
  StepSchedule st{1e-3, 0.5, 100};
  CHECK(st(99) == doctest::Approx(1e-3));
  CHECK(st(100) == doctest::Approx(5e-4));
  CHECK(st(250) == doctest::Approx(2.5e-4));
}

TEST_CASE("clip_grad_norm returns the pre-clip norm and scales gradients to max_norm") {
  auto a = Var<double>::param(Tensor<double>::zeros({2})), b = Var<double>::param(Tensor<double>::zeros({1}));
  auto c = Var<double>::param(Tensor<double>::zeros({1}));  // no gradient: counts as zero
  a.grad() = Tensor<double>::from({2}, {3, 0});
  b.grad() = Tensor<double>::from({1}, {4});
  CHECK(clip_grad_norm<double>({a, b, c}, 10.0) == doctest::Approx(5));
  CHECK(a.grad()[0] == 3);  // under the limit: untouched
  CHECK(clip_grad_norm<double>({a, b, c}, 1.0) == doctest::Approx(5));
  CHECK(a.grad()[0] == doctest::Approx(0.6));
  CHECK(b.grad()[0] == doctest::Approx(0.8));
  CHECK_FALSE(c.has_grad());
  CHECK(clip_grad_norm<double>({a, b}, 1.0) == doctest::Approx(1));
}

TEST_CASE("finiteness checks name the parameter whose gradient is NaN or Inf") {
  Rng rng(20);
  MLP<double> mlp(MLPOptions({2, 3, 1}), rng);
  backward(sum(mlp(Var<double>::constant(test::randn({4, 2})))));
  CHECK(all_finite(mlp.parameters()));
  CHECK(nonfinite_gradients(mlp).empty());
  mlp.layer(1).weight.grad()[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(all_finite(mlp.parameters()));
  CHECK(nonfinite_gradients(mlp, "f_d.") == std::vector<std::string>{"f_d.layers.1.weight"});
  CHECK(nonfinite_parameters(mlp).empty());
  mlp.layer(0).bias.mutable_value()[1] = std::numeric_limits<double>::infinity();
  CHECK(nonfinite_parameters(mlp) == std::vector<std::string>{"layers.0.bias"});
  CHECK(std::isnan(clip_grad_norm(mlp.parameters(), 1.0)));
}
