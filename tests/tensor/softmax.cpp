#include <doctest/doctest.h>

#include <cmath>

#include "support/random_tensor.hpp"

using namespace smf;
using smf::test::randn;
using V = std::vector<Var<double>>;

TEST_CASE("softmax rows sum to one and survive large inputs") {
  auto x = Var<double>::constant(Tensor<double>::from({2, 3}, {1, 2, 3, 1000, 1000, 1000}));
  auto y = softmax(x);
  CHECK(y.value()[0] + y.value()[1] + y.value()[2] == doctest::Approx(1));
  CHECK(y.value()[2] == doctest::Approx(std::exp(1.0) / (1 + std::exp(1.0) + std::exp(-1.0)) * std::exp(0.0)));
  CHECK(y.value()[4] == doctest::Approx(1.0 / 3));
  auto l = log_softmax(x);
  CHECK(l.value()[3] == doctest::Approx(-std::log(3.0)));
  CHECK(std::isfinite(l.value()[5]));
}

TEST_CASE("softmax and log_softmax pass gradcheck over any axis") {
  SMF_CHECK_GRAD([](const V& v) { return softmax(v[0]); }, {randn({3, 5})});
  SMF_CHECK_GRAD([](const V& v) { return softmax(v[0], 1); }, {randn({2, 4, 3})});
  SMF_CHECK_GRAD([](const V& v) { return log_softmax(v[0]); }, {randn({3, 5})});
  SMF_CHECK_GRAD([](const V& v) { return log_softmax(v[0], 0); }, {randn({4, 3})});
}
