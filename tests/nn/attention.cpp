#include <doctest/doctest.h>

#include "nn_test_util.hpp"

using namespace smf;
using namespace smf::nn;
using smf::test::randn;
using smf::test::Vd;

namespace {
// Plain per-head softmax(Q K^T / sqrt(dh)) V, one sequence and one head at a time, three loops.
// q [..., Tq, d], k and v [..., Tk, d], mask [..., Tk].
Tensor<double> naive_attention(const Tensor<double>& q, const Tensor<double>& k, const Tensor<double>& v, int heads,
                               const Tensor<double>& mask) {
  const int64_t Tq = q.shape()[-2], Tk = k.shape()[-2], d = q.shape()[-1], dh = d / heads, B = q.numel() / (Tq * d);
  Tensor<double> out(q.shape());
  for (int64_t b = 0; b < B; ++b)
    for (int h = 0; h < heads; ++h)
      for (int64_t i = 0; i < Tq; ++i) {
        std::vector<double> s(Tk, 0.0), p(Tk, 0.0);
        double mx = -1e300, z = 0;
        for (int64_t j = 0; j < Tk; ++j) {
          for (int64_t c = 0; c < dh; ++c) s[j] += q[(b * Tq + i) * d + h * dh + c] * k[(b * Tk + j) * d + h * dh + c];
          s[j] /= std::sqrt(double(dh));
          if (!mask.defined() || mask[b * Tk + j] != 0) mx = std::max(mx, s[j]);
        }
        for (int64_t j = 0; j < Tk; ++j)
          if (!mask.defined() || mask[b * Tk + j] != 0) z += (p[j] = std::exp(s[j] - mx));
        for (int64_t j = 0; j < Tk; ++j)
          for (int64_t c = 0; c < dh; ++c)
            if (z > 0) out[(b * Tq + i) * d + h * dh + c] += p[j] / z * v[(b * Tk + j) * d + h * dh + c];
      }
  return out;
}
double max_abs_diff(const Tensor<double>& a, const Tensor<double>& b) {
  return (a.array() - b.array()).abs().maxCoeff();
}
Tensor<double> padding_mask(int64_t B, int64_t Tn, std::vector<int64_t> lengths) {
  Tensor<double> m({B, Tn});
  for (int64_t b = 0; b < B; ++b)
    for (int64_t j = 0; j < lengths[b]; ++j) m[b * Tn + j] = 1;
  return m;
}
}  // namespace

TEST_CASE("attention matches a naive per-head reference, with and without a key mask") {
  auto q = randn({3, 5, 8}), k = randn({3, 5, 8}), v = randn({3, 5, 8});
  auto cq = Var<double>::constant(q), ck = Var<double>::constant(k), cv = Var<double>::constant(v);
  for (int heads : {1, 2, 4}) {
    CHECK(max_abs_diff(attention(cq, ck, cv, heads).value(), naive_attention(q, k, v, heads, {})) < 1e-12);
    Tensor<double> mask = padding_mask(3, 5, {5, 3, 1});
    CHECK(max_abs_diff(attention(cq, ck, cv, heads, mask).value(), naive_attention(q, k, v, heads, mask)) < 1e-12);
  }
  // The composed-op version agrees too (it is the benchmark's peer).
  CHECK(max_abs_diff(attention_composed(cq, ck, cv, 2).value(), naive_attention(q, k, v, 2, {})) < 1e-12);
  // Rank 2 (one sequence) and rank 4 (two batch dimensions).
  auto q2 = randn({6, 4});
  auto c2 = Var<double>::constant(q2);
  CHECK(max_abs_diff(attention(c2, c2, c2, 2).value(), naive_attention(q2, q2, q2, 2, {})) < 1e-12);
  auto q4 = randn({2, 3, 4, 6});
  auto c4 = Var<double>::constant(q4);
  CHECK(max_abs_diff(attention(c4, c4, c4, 3).value(), naive_attention(q4, q4, q4, 3, {})) < 1e-12);
  // Fewer queries than keys (a sequence's first token attending to all of it).
  auto qf = randn({3, 2, 8});
  auto cqf = Var<double>::constant(qf);
  for (int heads : {1, 4}) {
    CHECK(max_abs_diff(attention(cqf, ck, cv, heads).value(), naive_attention(qf, k, v, heads, {})) < 1e-12);
    Tensor<double> mask = padding_mask(3, 5, {5, 2, 1});
    CHECK(max_abs_diff(attention(cqf, ck, cv, heads, mask).value(), naive_attention(qf, k, v, heads, mask)) < 1e-12);
  }
}

TEST_CASE("attention passes gradcheck w.r.t. q, k and v, with and without a mask") {
  auto f = [](const Vd& v) { return attention(v[0], v[1], v[2], 2); };
  SMF_CHECK_GRAD(f, {randn({3, 4, 6}), randn({3, 4, 6}), randn({3, 4, 6})});
  Tensor<double> mask = padding_mask(3, 4, {4, 2, 1});
  auto fm = [&](const Vd& v) { return attention(v[0], v[1], v[2], 3, mask); };
  SMF_CHECK_GRAD(fm, {randn({3, 4, 6}), randn({3, 4, 6}), randn({3, 4, 6})});
  // One query per sequence against four keys, with a mask on the keys.
  SMF_CHECK_GRAD(f, {randn({3, 1, 6}), randn({3, 4, 6}), randn({3, 4, 6})});
  SMF_CHECK_GRAD(fm, {randn({3, 1, 6}), randn({3, 4, 6}), randn({3, 4, 6})});
  // q = k = v: one input used three times accumulates three gradients.
  SMF_CHECK_GRAD([](const Vd& v) { return attention(v[0], v[0], v[0], 1); }, {randn({2, 5, 3})});
  // The composed-op version (the benchmark's peer) through its own ops' backward.
  SMF_CHECK_GRAD([](const Vd& v) { return attention_composed(v[0], v[1], v[2], 2); }, {randn({3, 4, 6}), randn({3, 4, 6}), randn({3, 4, 6})});
}

TEST_CASE("attention with every key masked gives zeros, not NaN") {
  auto x = Var<double>::param(randn({2, 3, 4}));
  Tensor<double> mask = padding_mask(2, 3, {0, 3});
  auto y = attention(x, x, x, 2, mask);
  for (int64_t i = 0; i < 12; ++i) CHECK(y.value()[i] == 0.0);
  CHECK(y.value().array().isFinite().all());
  backward(sum_of_squares(y));
  CHECK(x.grad().array().isFinite().all());
  for (int64_t i = 0; i < 12; ++i) CHECK(x.grad()[i] == 0.0);
}

TEST_CASE("attention reports bad shapes with both shapes") {
  auto a = Var<double>::constant(randn({2, 3, 4})), b = Var<double>::constant(randn({2, 3, 5}));
  CHECK_THROWS_WITH_AS(attention(a, b, b, 2), "attention: k must be q's shape but for its token count; q and k [2, 3, 4] and [2, 3, 5]",
                       ShapeError);
  CHECK_THROWS_WITH_AS(attention(a, a, b, 2), "attention: k and v differ: [2, 3, 4] and [2, 3, 5]", ShapeError);
  auto other_lead = Var<double>::constant(randn({3, 3, 4}));
  CHECK_THROWS_AS(attention(a, other_lead, other_lead, 2), ShapeError);
  CHECK_THROWS_WITH_AS(attention(a, a, a, 3), "attention: d = 4 of [2, 3, 4] is not divisible by heads = 3", ShapeError);
  CHECK_THROWS_WITH_AS(attention(a, a, a, 2, Tensor<double>({2, 4})),
                       "attention: key_mask must be k's shape without d; k and key_mask [2, 3, 4] and [2, 4]", ShapeError);
  CHECK_THROWS_AS(attention(Var<double>::constant(randn({4})), a, a, 1), ShapeError);
}
