#include <doctest/doctest.h>

#include <cmath>

#include "support/random_tensor.hpp"

using namespace smf;
using smf::test::randn;
using smf::test::uniform;
using V = std::vector<Var<double>>;

TEST_CASE("unary ops match closed forms") {
  auto x = Var<double>::constant(Tensor<double>::from({4}, {-2, -0.5, 0.5, 3}));
  CHECK(relu(x).value()[0] == 0);
  CHECK(relu(x).value()[3] == 3);
  CHECK(leaky_relu(x, 0.1).value()[0] == doctest::Approx(-0.2));
  CHECK(sigmoid(x).value()[2] == doctest::Approx(1 / (1 + std::exp(-0.5))));
  CHECK(softplus(x).value()[3] == doctest::Approx(std::log(1 + std::exp(3.0))));
  CHECK(gelu(x).value()[3] == doctest::Approx(3 * 0.5 * (1 + std::erf(3 / std::sqrt(2.0)))));
  CHECK(tanh(x).value()[1] == doctest::Approx(std::tanh(-0.5)));
  CHECK(abs(x).value()[0] == 2);
  CHECK(pow(abs(x), 3.0).value()[3] == doctest::Approx(27));
  CHECK((-x).value()[3] == -3);
  CHECK((x * 2.0 + 1.0).value()[3] == 7);
  // softplus does not overflow for large inputs
  auto big = Var<float>::constant(Tensor<float>::full({1}, 200.0f));
  CHECK(softplus(big).value()[0] == doctest::Approx(200.0f));
}

TEST_CASE("unary ops pass gradcheck") {
  const Shape s{3, 5};
  SMF_CHECK_GRAD([](const V& v) { return -v[0]; }, {randn(s)});
  SMF_CHECK_GRAD([](const V& v) { return v[0] * 3.0 + 2.0; }, {randn(s)});
  SMF_CHECK_GRAD([](const V& v) { return v[0] / 4.0 - 1.0; }, {randn(s)});
  SMF_CHECK_GRAD([](const V& v) { return exp(v[0]); }, {randn(s)});
  SMF_CHECK_GRAD([](const V& v) { return log(v[0]); }, {uniform(s, 0.2, 3)});
  SMF_CHECK_GRAD([](const V& v) { return sqrt(v[0]); }, {uniform(s, 0.2, 3)});
  SMF_CHECK_GRAD([](const V& v) { return pow(v[0], 2.5); }, {uniform(s, 0.2, 3)});
  SMF_CHECK_GRAD([](const V& v) { return abs(v[0]); }, {randn(s)});
  SMF_CHECK_GRAD([](const V& v) { return relu(v[0]); }, {randn(s)});
  SMF_CHECK_GRAD([](const V& v) { return leaky_relu(v[0], 0.2); }, {randn(s)});
  SMF_CHECK_GRAD([](const V& v) { return gelu(v[0]); }, {randn(s)});
  SMF_CHECK_GRAD([](const V& v) { return tanh(v[0]); }, {randn(s)});
  SMF_CHECK_GRAD([](const V& v) { return sigmoid(v[0]); }, {randn(s)});
  SMF_CHECK_GRAD([](const V& v) { return softplus(v[0]); }, {randn(s, 3.0)});
}

TEST_CASE("gradcheck skips points at a kink instead of failing") {
  auto x = Tensor<double>::from({3}, {0.0, 1.0, -1.0});  // relu's kink at exactly 0
  auto r = gradcheck([](const V& v) { return relu(v[0]); }, {x});
  CHECK(r.ok);
  CHECK(r.skipped_kinks == 1);
  CHECK(r.checked == 2);
}
