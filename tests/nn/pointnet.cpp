#include <doctest/doctest.h>

#include "nn_test_util.hpp"

using namespace smf;
using namespace smf::nn;
using smf::test::randn;
using smf::test::Vd;

TEST_CASE("PointNet equals the head MLP over [local, broadcast global max]") {
  Rng rng(12);
  PointNet<double> pn(PointNetOptions(3, 2).with_local({4}).with_global({5}).with_head_hidden({6}), rng);
  test::randomize_parameters(pn);
  auto x = Var<double>::constant(randn({7, 3}));
  auto loc = pn.local(x);
  auto glob = max(pn.global(loc), 0, true);  // [1, 5]
  // The concatenation written out: every point gets [local, global].
  std::vector<Var<double>> rows;
  for (int i = 0; i < 7; ++i) rows.push_back(concat<double>({slice(loc, 0, i, i + 1), glob}, 1));
  auto ref = pn.head(concat(rows, 0));
  auto y = pn(x);
  CHECK(y.shape() == Shape{7, 2});
  CHECK((y.value().array() - ref.value().array()).abs().maxCoeff() < 1e-12);
  // Batched input: each point set is pooled on its own.
  auto xb = randn({2, 7, 3});
  auto yb = pn(Var<double>::constant(xb));
  auto y1 = pn(Var<double>::constant(xb.reshaped({14, 3}))).value();  // pools over both sets: differs
  Tensor<double> second = Tensor<double>::empty({7, 3});
  std::copy(xb.data() + 21, xb.data() + 42, second.data());
  auto y2 = pn(Var<double>::constant(second)).value();
  for (int i = 0; i < 14; ++i) CHECK(yb.value()[14 + i] == doctest::Approx(y2[i]));
  CHECK((Eigen::Map<const Eigen::ArrayXd>(y1.data(), 28) - Eigen::Map<const Eigen::ArrayXd>(yb.value().data(), 28)).abs().maxCoeff() > 1e-6);
  CHECK(pn.named_parameters().front().first == "local.layers.0.weight");
  CHECK_THROWS_WITH_AS(pn(Var<double>::constant(randn({7, 4}))),
                       "PointNet: input must be [N, 3] or [B, N, 3] with N >= 1, got [7, 4]", ShapeError);
}

TEST_CASE("PointNet over a point set in parts: the parts' pooled max, then each part's head") {
  Rng rng(14);
  PointNet<double> pn(PointNetOptions(3, 2).with_local({4}).with_global({5}).with_head_hidden({6}), rng);
  test::randomize_parameters(pn);
  auto x = Var<double>::constant(randn({9, 3}));
  const Tensor<double> whole = pn(x).value();
  auto a = pn.local(slice(x, 0, 0, 4)), b = pn.local(slice(x, 0, 4, 9));
  Tensor<double> glob = pn.pooled(a).value();
  glob.array() = glob.array().max(pn.pooled(b).value().array());
  const auto g = Var<double>::constant(glob);
  const Tensor<double> top = pn.head_from(a, g).value(), bottom = pn.head_from(b, g).value();
  for (int64_t i = 0; i < 8; ++i) CHECK(top[i] == doctest::Approx(whole[i]).epsilon(1e-12));
  for (int64_t i = 0; i < 10; ++i) CHECK(bottom[i] == doctest::Approx(whole[8 + i]).epsilon(1e-12));
  // a part's own pool alone is not the whole's (the test can tell the two apart)
  CHECK((pn.head_from(a, pn.pooled(a)).value().array() - top.array()).abs().maxCoeff() > 1e-9);
  SMF_CHECK_MODULE_GRAD(pn, {randn({4, 3}), randn({1, 5})}, [&](const Vd& v) { return pn.head_from(pn.local(v[0]), v[1]); });
}

TEST_CASE("PointNet passes gradcheck w.r.t. input and parameters (away from max ties)") {
  Rng rng(13);
  PointNet<double> pn(PointNetOptions(3, 2).with_local({4}).with_global({5}).with_head_hidden({4}), rng);
  test::randomize_parameters(pn);
  SMF_CHECK_MODULE_GRAD(pn, {randn({6, 3})}, [&](const Vd& v) { return pn(v[0]); });
  SMF_CHECK_MODULE_GRAD(pn, {randn({2, 5, 3})}, [&](const Vd& v) { return pn(v[0]); });
}
