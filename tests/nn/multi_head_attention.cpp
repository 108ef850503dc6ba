#include <doctest/doctest.h>

#include "nn_test_util.hpp"

using namespace smf;
using namespace smf::nn;
using smf::test::randn;
using smf::test::Vd;

TEST_CASE("MultiHeadAttention names its projections and checks its input") {
  Rng rng(5);
  MultiHeadAttention<double> mha(MultiHeadAttentionOptions(8, 2), rng);
  auto np = mha.named_parameters("attn.");
  REQUIRE(np.size() == 8);
  CHECK(np[0].first == "attn.q_proj.weight");
  CHECK(np[7].first == "attn.out_proj.bias");
  CHECK_THROWS_WITH_AS(mha(Var<double>::constant(randn({3, 4, 6}))),
                       "MultiHeadAttention: input must be [..., T, 8], got [3, 4, 6]", ShapeError);
  CHECK_THROWS_AS(MultiHeadAttention<double>(MultiHeadAttentionOptions(6, 4), rng), std::invalid_argument);
}

TEST_CASE("MultiHeadAttention equals out_proj(attention(q_proj x, k_proj x, v_proj x))") {
  Rng rng(6);
  MultiHeadAttention<double> mha(MultiHeadAttentionOptions(6, 3), rng);
  auto x = Var<double>::constant(randn({4, 5, 6}));
  auto ref = mha.out_proj(attention(mha.q_proj(x), mha.k_proj(x), mha.v_proj(x), 3));
  CHECK((mha(x).value().array() - ref.value().array()).abs().maxCoeff() < 1e-14);
}

TEST_CASE("MultiHeadAttention passes gradcheck w.r.t. input and parameters, with and without mask") {
  Rng rng(7);
  MultiHeadAttention<double> mha(MultiHeadAttentionOptions(4, 2), rng);
  test::randomize_parameters(mha);
  SMF_CHECK_MODULE_GRAD(mha, {randn({2, 3, 4})}, [&](const Vd& v) { return mha(v[0]); });
  Tensor<double> mask = Tensor<double>::from({2, 3}, {1, 1, 0, 1, 0, 0});
  SMF_CHECK_MODULE_GRAD(mha, {randn({2, 3, 4})}, [&](const Vd& v) { return mha(v[0], mask); });
}

TEST_CASE("MultiHeadAttention::attend: some tokens' queries against all keys, and its gradcheck") {
  Rng rng(8);
  MultiHeadAttention<double> mha(MultiHeadAttentionOptions(4, 2), rng);
  test::randomize_parameters(mha);
  auto x = Var<double>::constant(randn({3, 5, 4}));
  auto first = mha.attend(slice(x, 1, 0, 1), x);  // [3, 1, 4]
  REQUIRE(first.shape() == Shape{3, 1, 4});
  CHECK((first.value().array() - slice(mha(x), 1, 0, 1).value().array()).abs().maxCoeff() < 1e-14);
  SMF_CHECK_MODULE_GRAD(mha, {randn({2, 1, 4}), randn({2, 3, 4})}, [&](const Vd& v) { return mha.attend(v[0], v[1]); });
  CHECK_THROWS_WITH_AS(mha.attend(Var<double>::constant(randn({3, 1, 6})), x),
                       "MultiHeadAttention: input must be [..., T, 4], got [3, 1, 6]", ShapeError);
}
