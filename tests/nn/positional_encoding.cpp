#include <doctest/doctest.h>

#include "nn_test_util.hpp"

using namespace smf;
using namespace smf::nn;

TEST_CASE("sinusoidal_encoding follows sin/cos pairs with geometric frequencies") {
  auto pe = sinusoidal_encoding<double>(3, 6);
  REQUIRE(pe.shape() == Shape{3, 6});
  for (int c = 0; c < 6; ++c) CHECK(pe[c] == doctest::Approx(c % 2 ? 1.0 : 0.0));  // t = 0
  const double w1 = std::pow(10000.0, -2.0 / 6);
  CHECK(pe[2 * 6 + 0] == doctest::Approx(std::sin(2.0)));
  CHECK(pe[2 * 6 + 1] == doctest::Approx(std::cos(2.0)));
  CHECK(pe[2 * 6 + 2] == doctest::Approx(std::sin(2.0 * w1)));
  CHECK(pe[2 * 6 + 3] == doctest::Approx(std::cos(2.0 * w1)));
  // Fractional positions and offsets agree with the integer grid.
  auto frac = sinusoidal_encoding<double>({2.0, 0.5}, 6);
  for (int c = 0; c < 6; ++c) CHECK(frac[c] == doctest::Approx(pe[12 + c]));
  auto off = sinusoidal_encoding<double>(1, 6, 2.0);
  for (int c = 0; c < 6; ++c) CHECK(off[c] == doctest::Approx(pe[12 + c]));
  // Odd dim: the last channel is a sine.
  CHECK(sinusoidal_encoding<double>(2, 5)[5 + 4] == doctest::Approx(std::sin(std::pow(10000.0, -4.0 / 5))));
}

TEST_CASE("PositionalEncoding adds the encoding along the token axis of every sequence") {
  PositionalEncoding<double> pe(PositionalEncodingOptions(4));
  CHECK(pe.named_parameters().empty());
  auto x = Var<double>::param(test::randn({2, 3, 4}));
  auto y = pe(x, 5.0);
  auto enc = sinusoidal_encoding<double>(3, 4, 5.0);
  for (int b = 0; b < 2; ++b)
    for (int i = 0; i < 12; ++i) CHECK(y.value()[b * 12 + i] == doctest::Approx(x.value()[b * 12 + i] + enc[i]));
  SMF_CHECK_GRAD([&](const test::Vd& v) { return pe(v[0]); }, {test::randn({2, 3, 4})});
  CHECK_THROWS_WITH_AS(pe(Var<double>::constant(test::randn({3, 5}))),
                       "PositionalEncoding: input must be [..., T, 4], got [3, 5]", ShapeError);
}
