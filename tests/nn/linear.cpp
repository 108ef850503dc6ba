#include <doctest/doctest.h>

#include <type_traits>

#include "nn_test_util.hpp"

using namespace smf;
using namespace smf::nn;
using smf::test::randn;
using smf::test::Vd;

TEST_CASE("Linear computes x W^T + b over the last dimension") {
  Rng rng(3);
  Linear<double> lin(LinearOptions(3, 2), rng);
  lin.weight.mutable_value() = Tensor<double>::from({2, 3}, {1, 2, 3, 4, 5, 6});
  lin.bias.mutable_value() = Tensor<double>::from({2}, {0.5, -1});
  auto y = lin(Var<double>::constant(Tensor<double>::from({1, 1, 3}, {1, 0, -1})));
  CHECK(y.shape() == Shape{1, 1, 2});
  CHECK(y.value()[0] == doctest::Approx(1 - 3 + 0.5));
  CHECK(y.value()[1] == doctest::Approx(4 - 6 - 1));
  CHECK_THROWS_WITH_AS(lin(Var<double>::constant(randn({2, 4}))),
                       "Linear: input's last dimension must equal in; input and weight [2, 4] and [2, 3]", ShapeError);
  CHECK_THROWS_AS(Linear<double>(LinearOptions(0, 2), rng), std::invalid_argument);
}

TEST_CASE("Linear init: Kaiming and Xavier bounds, zero init, same seed same weights") {
  Rng r1(42), r2(42), r3(43);
  Linear<float> a(LinearOptions(256, 128), r1), b(LinearOptions(256, 128), r2), c(LinearOptions(256, 128), r3);
  CHECK((a.weight.value().array() == b.weight.value().array()).all());
  CHECK_FALSE((a.weight.value().array() == c.weight.value().array()).all());
  const float kaiming = std::sqrt(6.0f / 256);
  CHECK(a.weight.value().array().abs().maxCoeff() <= kaiming);
  CHECK(a.weight.value().array().abs().maxCoeff() > 0.9f * kaiming);
  // Uniform(-a, a) has variance a^2 / 3.
  CHECK(a.weight.value().array().square().mean() == doctest::Approx(kaiming * kaiming / 3).epsilon(0.05));
  CHECK((a.bias.value().array() == 0).all());
  Linear<float> x(LinearOptions(256, 128).with_init(Init::xavier_uniform), r1);
  CHECK(x.weight.value().array().abs().maxCoeff() <= std::sqrt(6.0f / 384));
  Linear<float> z(LinearOptions(16, 9).zero_init(), r1);
  CHECK((z.weight.value().array() == 0).all());
  Linear<float> nb(LinearOptions(4, 4).with_bias(false), r1);
  CHECK_FALSE(nb.bias.defined());
  CHECK(nb.named_parameters().size() == 1);
}

TEST_CASE("Linear init draws from smf::Rng itself: the weights do not depend on the standard library") {
  static_assert(std::is_same_v<Rng, smf::Rng>);
  Rng r(7), expected(7);
  Linear<double> a(LinearOptions(5, 3), r);
  const double bound = std::sqrt(6.0 / 5);
  for (int64_t i = 0; i < 15; ++i) CHECK(a.weight.value()[i] == expected.uniform(-bound, bound));
}

TEST_CASE("SkipInitGuard: zeros without drawing, on this thread, while alive, nested") {
  Rng r1(42), r2(42);
  {
    SkipInitGuard outer;
    {
      SkipInitGuard inner;
      Linear<float> skipped(LinearOptions(8, 4), r1);
      CHECK((skipped.weight.value().array() == 0).all());
    }
    CHECK(SkipInitGuard::skipping());  // the inner one restores the outer's state
  }
  CHECK_FALSE(SkipInitGuard::skipping());
  // nothing was drawn: r1 gives what a fresh Rng of the same seed gives
  Linear<float> a(LinearOptions(8, 4), r1), b(LinearOptions(8, 4), r2);
  CHECK((a.weight.value().array() == b.weight.value().array()).all());
  CHECK(a.weight.value().array().abs().maxCoeff() > 0);
}

TEST_CASE("Linear passes gradcheck w.r.t. input, weight and bias") {
  Rng rng(4);
  Linear<double> lin(LinearOptions(5, 3), rng);
  test::randomize_parameters(lin);
  SMF_CHECK_MODULE_GRAD(lin, {randn({2, 4, 5})}, [&](const Vd& v) { return lin(v[0]); });
  Linear<double> nb(LinearOptions(5, 3).with_bias(false), rng);
  SMF_CHECK_MODULE_GRAD(nb, {randn({7, 5})}, [&](const Vd& v) { return nb(v[0]); });
}
