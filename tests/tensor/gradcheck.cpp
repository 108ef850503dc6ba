#include <doctest/doctest.h>

#include "support/random_tensor.hpp"

using namespace smf;
using smf::test::randn;
using V = std::vector<Var<double>>;

// A deliberately wrong op: the forward is x^2, the backward claims 3x.
static Var<double> wrong_square(const Var<double>& x) {
  Tensor<double> out = x.value();
  out.array() *= x.value().array();
  return record_op("wrong_square", std::move(out), {x}, [x](const Tensor<double>& g) {
    x.grad().array() += 3.0 * x.value().array() * g.array();
  });
}

TEST_CASE("gradcheck catches a wrong backward and reports the element") {
  auto r = gradcheck([](const V& v) { return wrong_square(v[0]); }, {randn({4})});
  CHECK(!r.ok);
  CHECK(r.report.find("element") != std::string::npos);
}

TEST_CASE("gradcheck catches a wrong gradient when phi is large and the gradient small") {
  // phi ~ 1e4 from a constant offset, the wrong element off by 1e-5: an allowance proportional to
  // |phi| / h (the former floor, 3e-5 here) passed it; the measured error of the difference does not.
  Tensor<double> x = randn({4});
  x.array() *= 1e-5;
  Tensor<double> offset({4});
  offset.array() += 1e4;
  auto r = gradcheck([&](const V& v) { return wrong_square(v[0]) + Var<double>::constant(offset); }, {x});
  CHECK(!r.ok);
  CHECK(r.skipped_noisy == 0);
  auto right = gradcheck([&](const V& v) { return v[0] * v[0] + Var<double>::constant(offset); }, {x});
  CHECK_MESSAGE(right.ok, right.report);
}

TEST_CASE("gradcheck catches a missing gradient") {
  auto r = gradcheck([](const V& v) { return v[0] * v[1].detach(); }, {randn({3}), randn({3})});
  CHECK(!r.ok);
}

TEST_CASE("gradcheck subsamples large inputs") {
  GradcheckOptions opt;
  opt.max_points_per_input = 10;
  auto r = gradcheck([](const V& v) { return tanh(v[0]); }, {randn({50, 40})}, opt);
  CHECK(r.ok);
  CHECK(r.checked == 10);
}

TEST_CASE("gradcheck fails a check that skips most of its points as kinks") {
  // relu at 0: six of ten inputs sit on the kink, the others away from it
  Tensor<double> x({10});
  for (int i = 6; i < 10; ++i) x[i] = 0.5 + 0.1 * i;
  auto r = gradcheck([](const V& v) { return relu(v[0]); }, {x});
  CHECK(r.skipped_kinks == 6);
  CHECK(r.checked == 4);
  CHECK(!r.ok);
  CHECK(r.report.find("6 of 10 points skipped near kinks") != std::string::npos);
  CHECK(r.skipped_noisy == 0);
  for (int i = 0; i < 6; ++i) x[i] = i % 2 ? 0.3 : -0.3;  // off the kink: checked
  CHECK(gradcheck([](const V& v) { return relu(v[0]); }, {x}).ok);
}
