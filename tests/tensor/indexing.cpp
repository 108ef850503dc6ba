#include <doctest/doctest.h>

#include "support/random_tensor.hpp"

using namespace smf;
using smf::test::randn;
using V = std::vector<Var<double>>;

TEST_CASE("index_select gathers rows, scatter_add sums them back") {
  auto x = Var<double>::constant(Tensor<double>::from({3, 2}, {0, 1, 10, 11, 20, 21}));
  auto g = index_select(x, {2, 0, 2});
  CHECK(g.shape() == Shape{3, 2});
  CHECK(g.value()[0] == 20);
  CHECK(g.value()[3] == 1);
  auto s = scatter_add(g, {1, 1, 0}, 2);
  CHECK(s.shape() == Shape{2, 2});
  CHECK(s.value()[0] == 20);
  CHECK(s.value()[2] == 20);
  CHECK(s.value()[3] == 22);
  CHECK_THROWS_WITH_AS(index_select(x, {0, 3}), "index_select: index 3 at position 1 out of range [0, 3)", ShapeError);
  CHECK_THROWS_AS(scatter_add(g, {0, 1}, 2), ShapeError);
}

TEST_CASE("index_select and scatter_add pass gradcheck, repeated indices included") {
  SMF_CHECK_GRAD([](const V& v) { return index_select(v[0], {3, 1, 3, 0}); }, {randn({4, 3})});
  SMF_CHECK_GRAD([](const V& v) { return index_select(v[0], {2, 0}, 1); }, {randn({2, 3, 2})});
  SMF_CHECK_GRAD([](const V& v) { return scatter_add(v[0], {0, 2, 0}, 4); }, {randn({3, 2})});
}
