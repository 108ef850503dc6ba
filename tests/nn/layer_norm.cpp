#include <doctest/doctest.h>

#include "nn_test_util.hpp"

using namespace smf;
using namespace smf::nn;
using smf::test::randn;
using smf::test::Vd;

TEST_CASE("LayerNorm starts as plain normalization and checks its input") {
  LayerNorm<double> ln(LayerNormOptions(4));
  auto y = ln(Var<double>::constant(Tensor<double>::from({1, 4}, {1, 2, 3, 4})));
  CHECK(y.value().array().sum() == doctest::Approx(0).epsilon(1e-12));
  CHECK(y.value().array().square().mean() == doctest::Approx(1).epsilon(1e-4));
  CHECK(ln.named_parameters()[0].first == "weight");
  CHECK_THROWS_WITH_AS(ln(Var<double>::constant(randn({2, 3}))),
                       "LayerNorm: input's last dimension must equal dim; input and weight [2, 3] and [4]", ShapeError);
}

TEST_CASE("LayerNorm passes gradcheck w.r.t. input, gamma and beta") {
  LayerNorm<double> ln(LayerNormOptions(5));
  test::randomize_parameters(ln);
  SMF_CHECK_MODULE_GRAD(ln, {randn({3, 2, 5})}, [&](const Vd& v) { return ln(v[0]); });
}
