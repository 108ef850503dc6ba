#include <doctest/doctest.h>

#include "support/random_tensor.hpp"

using namespace smf;
using smf::test::randn;
using V = std::vector<Var<double>>;

TEST_CASE("sum, mean and max over an axis") {
  auto x = Var<double>::constant(Tensor<double>::from({2, 3}, {1, 5, 3, -4, -2, -6}));
  CHECK(sum(x, 1).value()[0] == 9);
  CHECK(sum(x, 0, true).shape() == Shape{1, 3});
  CHECK(mean(x, 1).value()[1] == -4);
  CHECK(max(x, 1).value()[0] == 5);
  CHECK(max(x, 0).value()[2] == 3);
  CHECK(sum(x).item() == -3);
  CHECK(mean(x).item() == -0.5);
}

TEST_CASE("reductions pass gradcheck; max routes the gradient to its argmax") {
  SMF_CHECK_GRAD([](const V& v) { return sum(v[0], 1); }, {randn({2, 3, 4})});
  SMF_CHECK_GRAD([](const V& v) { return mean(v[0], -1, true); }, {randn({2, 3, 4})});
  SMF_CHECK_GRAD([](const V& v) { return sum(v[0]); }, {randn({2, 3})});
  SMF_CHECK_GRAD([](const V& v) { return mean(v[0]); }, {randn({2, 3})});
  SMF_CHECK_GRAD([](const V& v) { return max(v[0], 0); }, {randn({5, 3})});
  SMF_CHECK_GRAD([](const V& v) { return max(v[0], 1); }, {randn({2, 5, 3})});
  auto x = Var<double>::param(Tensor<double>::from({3}, {1, 7, 2}));
  backward(max(x, 0));
  CHECK(x.grad()[1] == 1);
  CHECK(x.grad()[0] == 0);
}
