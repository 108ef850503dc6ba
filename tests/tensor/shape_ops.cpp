#include <doctest/doctest.h>

#include "support/random_tensor.hpp"

using namespace smf;
using smf::test::randn;
using V = std::vector<Var<double>>;

TEST_CASE("reshape, permute, transpose move data as expected") {
  auto x = Var<double>::constant(Tensor<double>::from({2, 3}, {0, 1, 2, 3, 4, 5}));
  CHECK(reshape(x, {3, -1}).shape() == Shape{3, 2});
  auto t = transpose(x);
  CHECK(t.shape() == Shape{3, 2});
  CHECK(t.value()[1] == 3);  // t[0][1] = x[1][0]
  auto y = Var<double>::constant(randn({2, 3, 4}));
  auto p = permute(y, {2, 0, 1});
  CHECK(p.shape() == Shape{4, 2, 3});
  CHECK(p.value()[(3 * 2 + 1) * 3 + 2] == y.value()[(1 * 3 + 2) * 4 + 3]);
  CHECK_THROWS_AS(reshape(x, {4, -1}), ShapeError);
  CHECK_THROWS_AS(permute(x, {0, 0}), ShapeError);
}

TEST_CASE("slice, concat and stack") {
  auto x = Var<double>::constant(Tensor<double>::from({2, 3}, {0, 1, 2, 3, 4, 5}));
  auto s = slice(x, 1, 1, 3);
  CHECK(s.shape() == Shape{2, 2});
  CHECK(s.value()[2] == 4);
  auto c = concat<double>({x, s}, 1);
  CHECK(c.shape() == Shape{2, 5});
  CHECK(c.value()[5 + 3] == 4);
  auto st = stack<double>({x, x}, 1);
  CHECK(st.shape() == Shape{2, 2, 3});
  CHECK(st.value()[3 + 2] == 2);
  CHECK_THROWS_WITH_AS(concat<double>({x, Var<double>::constant(Tensor<double>({3, 1}))}, 1),
                       "concat: shapes differ outside the axis: [2, 3] and [3, 1]", ShapeError);
  CHECK_THROWS_AS(slice(x, 1, 2, 4), ShapeError);
}

TEST_CASE("shape ops pass gradcheck") {
  SMF_CHECK_GRAD([](const V& v) { return reshape(v[0], {4, -1}) * 2.0; }, {randn({2, 6})});
  SMF_CHECK_GRAD([](const V& v) { return permute(v[0], {1, 3, 0, 2}); }, {randn({2, 3, 2, 4})});
  SMF_CHECK_GRAD([](const V& v) { return transpose(v[0], 0, 2); }, {randn({2, 3, 4})});
  SMF_CHECK_GRAD([](const V& v) { return slice(v[0], 1, 1, 3); }, {randn({2, 4, 3})});
  SMF_CHECK_GRAD([](const V& v) { return concat<double>({v[0], v[1], v[0]}, 1); }, {randn({2, 3}), randn({2, 2})});
  SMF_CHECK_GRAD([](const V& v) { return stack<double>({v[0], v[1]}, 0); }, {randn({2, 3}), randn({2, 3})});
  SMF_CHECK_GRAD([](const V& v) { return stack<double>({v[0], v[1]}, 2); }, {randn({2, 3}), randn({2, 3})});
}
