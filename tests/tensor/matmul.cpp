#include <doctest/doctest.h>

#include <algorithm>

#include "support/random_tensor.hpp"

using namespace smf;
using smf::test::randn;
using V = std::vector<Var<double>>;

TEST_CASE("matmul forward matches a naive triple loop, 2-D and batched") {
  auto a = randn({2, 3, 4}), b = randn({2, 4, 5});
  auto c = matmul(Var<double>::constant(a), Var<double>::constant(b));
  CHECK(c.shape() == Shape{2, 3, 5});
  for (int n = 0; n < 2; ++n)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 5; ++j) {
        double s = 0;
        for (int k = 0; k < 4; ++k) s += a[(n * 3 + i) * 4 + k] * b[(n * 4 + k) * 5 + j];
        CHECK(c.value()[(n * 3 + i) * 5 + j] == doctest::Approx(s));
      }
}

TEST_CASE("matmul and linear pass gradcheck") {
  SMF_CHECK_GRAD([](const V& v) { return matmul(v[0], v[1]); }, {randn({3, 4}), randn({4, 2})});
  SMF_CHECK_GRAD([](const V& v) { return matmul(v[0], v[1]); }, {randn({2, 3, 4}), randn({2, 4, 2})});
  SMF_CHECK_GRAD([](const V& v) { return matmul(v[0], v[1]); }, {randn({2, 2, 3, 4}), randn({4, 2})});
  SMF_CHECK_GRAD([](const V& v) { return linear(v[0], v[1], v[2]); }, {randn({5, 4}), randn({3, 4}), randn({3})});
  SMF_CHECK_GRAD([](const V& v) { return linear(v[0], v[1]); }, {randn({2, 5, 4}), randn({3, 4})});
  SMF_CHECK_GRAD([](const V& v) { return linear_relu(v[0], v[1], v[2]); }, {randn({6, 4}), randn({5, 4}), randn({5})});
  SMF_CHECK_GRAD([](const V& v) { return linear_relu(v[0], v[1]); }, {randn({2, 5, 4}), randn({3, 4})});
}

TEST_CASE("linear and linear_relu over many tiles of rows equal one product, with and without bias") {
  const Tensor<double> x = randn({2, 700, 9}), W = randn({5, 9}), b = randn({5});  // 1400 rows: 6 tiles
  for (bool with_bias : {false, true}) {
    const Var<double> bv = with_bias ? Var<double>::constant(b) : Var<double>();
    const Tensor<double> y = linear(Var<double>::constant(x), Var<double>::constant(W), bv).value();
    const Tensor<double> yr = linear_relu(Var<double>::constant(x), Var<double>::constant(W), bv).value();
    double worst = 0;
    for (int64_t r = 0; r < 1400; ++r)
      for (int64_t o = 0; o < 5; ++o) {
        double want = with_bias ? b[o] : 0.0;
        for (int64_t k = 0; k < 9; ++k) want += x[r * 9 + k] * W[o * 9 + k];
        worst = std::max({worst, std::abs(y[r * 5 + o] - want), std::abs(yr[r * 5 + o] - std::max(want, 0.0))});
      }
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("linear equals x W^T + b") {
  auto x = Tensor<double>::from({1, 2}, {1, 2});
  auto W = Tensor<double>::from({2, 2}, {1, 0, 3, 4});
  auto b = Tensor<double>::from({2}, {0.5, -1});
  auto y = linear(Var<double>::constant(x), Var<double>::constant(W), Var<double>::constant(b));
  CHECK(y.value()[0] == 1.5);
  CHECK(y.value()[1] == 10);
}

TEST_CASE("matmul and linear shape errors name both shapes") {
  auto a = Var<float>::constant(Tensor<float>({3, 4}));
  auto b = Var<float>::constant(Tensor<float>({5, 2}));
  CHECK_THROWS_WITH_AS(matmul(a, b), "matmul: inner dimensions differ: [3, 4] and [5, 2]", ShapeError);
  CHECK_THROWS_WITH_AS(linear(a, b), "linear: input and weight [out, in] do not match: [3, 4] and [5, 2]", ShapeError);
}
