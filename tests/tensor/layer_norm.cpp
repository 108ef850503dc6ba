#include <doctest/doctest.h>

#include "support/random_tensor.hpp"

using namespace smf;
using smf::test::randn;
using V = std::vector<Var<double>>;

TEST_CASE("layer_norm normalizes each row, then scales and shifts") {
  auto x = Var<double>::constant(Tensor<double>::from({1, 4}, {1, 2, 3, 4}));
  auto g = Var<double>::constant(Tensor<double>::full({4}, 2.0));
  auto b = Var<double>::constant(Tensor<double>::full({4}, 1.0));
  auto y = layer_norm(x, g, b, 0.0);
  const double sd = std::sqrt(1.25);
  CHECK(y.value()[0] == doctest::Approx(2 * (-1.5 / sd) + 1));
  CHECK(y.value()[3] == doctest::Approx(2 * (1.5 / sd) + 1));
  CHECK_THROWS_WITH_AS(layer_norm(x, Var<double>::constant(Tensor<double>({3})), b), "layer_norm: gamma must be [D] for input [1, 4] and [3]", ShapeError);
}

TEST_CASE("layer_norm passes gradcheck w.r.t. input, gamma and beta") {
  SMF_CHECK_GRAD([](const V& v) { return layer_norm(v[0], v[1], v[2]); }, {randn({3, 6}), randn({6}), randn({6})});
  SMF_CHECK_GRAD([](const V& v) { return layer_norm(v[0], v[1], v[2]); }, {randn({2, 2, 5}), randn({5}), randn({5})});
}
