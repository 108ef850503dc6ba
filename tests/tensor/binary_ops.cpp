#include <doctest/doctest.h>

#include "support/random_tensor.hpp"

using namespace smf;
using smf::test::randn;
using V = std::vector<Var<double>>;

TEST_CASE("binary ops: forward values and broadcast shapes") {
  auto a = Var<double>::constant(Tensor<double>::from({2, 1}, {1, 2}));
  auto b = Var<double>::constant(Tensor<double>::from({3}, {10, 20, 30}));
  auto c = a + b;
  CHECK(c.shape() == Shape{2, 3});
  CHECK(c.value()[5] == 32);
  CHECK((a * b).value()[4] == 40);
  CHECK((b / a).value()[3] == 5);
  CHECK((a - b).value()[0] == -9);
}

TEST_CASE("binary ops pass gradcheck, same shape and broadcast") {
  const std::vector<std::pair<Shape, Shape>> cases = {
      {{3, 4}, {3, 4}}, {{3, 4}, {4}}, {{2, 1, 4}, {3, 1}}, {{5}, {}}, {{2, 3, 2, 2}, {1, 3, 1, 2}}};
  for (const auto& shapes : cases) {
    const Shape &sa = shapes.first, &sb = shapes.second;  // not a structured binding: CAPTURE's lambda takes it (C++20 in clang)
    CAPTURE(sa.str());
    CAPTURE(sb.str());
    SMF_CHECK_GRAD([](const V& v) { return v[0] + v[1]; }, {randn(sa), randn(sb)});
    SMF_CHECK_GRAD([](const V& v) { return v[0] - v[1]; }, {randn(sa), randn(sb)});
    SMF_CHECK_GRAD([](const V& v) { return v[0] * v[1]; }, {randn(sa), randn(sb)});
    SMF_CHECK_GRAD([](const V& v) { return v[0] / v[1]; }, {randn(sa), smf::test::uniform(sb, 0.5, 2.0)});
  }
}

TEST_CASE("a value used on both sides of an op gets both gradients") {
  SMF_CHECK_GRAD([](const V& v) { return v[0] * v[0] - v[0] / (v[0] * v[0] + 2.0); }, {randn({6})});
}

TEST_CASE("a broadcast mismatch names the op and both shapes") {
  auto a = Var<float>::constant(Tensor<float>({2, 3}));
  auto b = Var<float>::constant(Tensor<float>({2}));
  CHECK_THROWS_WITH_AS(a * b, "mul: cannot broadcast shapes [2, 3] and [2]", ShapeError);
}
