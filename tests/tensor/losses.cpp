#include <doctest/doctest.h>

#include "support/random_tensor.hpp"

using namespace smf;
using smf::test::randn;
using V = std::vector<Var<double>>;

TEST_CASE("mse and sum_of_squares values") {
  auto a = Var<double>::constant(Tensor<double>::from({2}, {1, 3}));
  auto b = Var<double>::constant(Tensor<double>::from({2}, {0, 1}));
  CHECK(mse(a, b).item() == 2.5);
  CHECK(sum_of_squares(a).item() == 10);
  CHECK_THROWS_WITH_AS(mse(a, Var<double>::constant(Tensor<double>({3}))), "mse: incompatible shapes [2] and [3]", ShapeError);
}

TEST_CASE("losses pass gradcheck") {
  SMF_CHECK_GRAD([](const V& v) { return mse(v[0], v[1]); }, {randn({3, 4}), randn({3, 4})});
  SMF_CHECK_GRAD([](const V& v) { return sum_of_squares(v[0]); }, {randn({3, 4})});
}
