#include <doctest/doctest.h>

#include "smf/tensor.hpp"

using namespace smf;

TEST_CASE("gradients accumulate where a value is used twice") {
  auto x = Var<double>::param(Tensor<double>::from({2}, {3, -1}));
  auto y = sum(x * x + x);  // d/dx = 2x + 1
  backward(y);
  CHECK(x.grad()[0] == doctest::Approx(7));
  CHECK(x.grad()[1] == doctest::Approx(-1));
}

TEST_CASE("the tape records one node per op and is cleared by backward") {
  tape<double>().clear();
  auto x = Var<double>::param(Tensor<double>::full({4}, 2.0));
  auto c = Var<double>::constant(Tensor<double>::full({4}, 3.0));
  auto y = exp(x * c);
  CHECK(tape<double>().num_nodes() == 2);
  CHECK(tape<double>().bytes() >= 2 * 4 * sizeof(double));
  auto k = c * c;  // constants only: nothing recorded
  CHECK(tape<double>().num_nodes() == 2);
  CHECK(!k.requires_grad());
  backward(sum(y));
  CHECK(tape<double>().num_nodes() == 0);
  CHECK(x.has_grad());  // parameters outlive the tape
}

TEST_CASE("NoGradGuard records nothing and frees intermediates at once") {
  tape<float>().clear();
  auto w = Var<float>::param(Tensor<float>::full({1000}, 1.0f));
  std::weak_ptr<Node<float>> inner;
  {
    NoGradGuard guard;
    Var<float> h = relu(w * 2.0f);
    inner = h.node_ptr();
    auto out = sum(h);
    CHECK(!out.requires_grad());
    CHECK(tape<float>().num_nodes() == 0);
  }
  CHECK(inner.expired());
  auto y = sum(w);  // recording is back on
  CHECK(tape<float>().num_nodes() == 1);
  tape<float>().clear();
}

TEST_CASE("ops chained 3 deep pass gradcheck, and branches that do not reach the loss are skipped") {
  auto f = [](const std::vector<Var<double>>& v) {
    auto unused = exp(v[0]);  // never reaches the output
    return tanh(sigmoid(v[0] * v[1]) + v[1]);
  };
  std::mt19937_64 rng(1);
  auto r = gradcheck(f, {Tensor<double>::randn({3, 4}, rng), Tensor<double>::randn({4}, rng)});
  CHECK_MESSAGE(r.ok, r.report);
}

TEST_CASE("backward needs a scalar loss") {
  auto x = Var<double>::param(Tensor<double>::full({3}, 1.0));
  CHECK_THROWS_WITH_AS(backward(x * 2.0), "backward: the loss must have one element, shape is [3]", ShapeError);
  tape<double>().clear();
}
