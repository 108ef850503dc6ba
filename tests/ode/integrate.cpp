#include <doctest/doctest.h>

#include <cmath>

#include "smf/ode.hpp"
#include "support/random_tensor.hpp"

using namespace smf;
using smf::test::randn;
using V = std::vector<Var<double>>;

static double decay_error(ode::Method m, int steps) {
  NoGradGuard guard;
  auto h0 = Var<double>::constant(Tensor<double>::full({1}, 1.0));
  auto states = ode::integrate(m, [](const Var<double>& h, double) { return -h; }, h0, 0.0, 1.0 / steps, steps);
  return std::abs(states.back().item() - std::exp(-1.0));
}

TEST_CASE("integrators converge at their order on h' = -h") {
  // Halving dt divides the error by 2^order.
  CHECK(decay_error(ode::Method::euler, 20) / decay_error(ode::Method::euler, 40) == doctest::Approx(2).epsilon(0.05));
  CHECK(decay_error(ode::Method::midpoint, 20) / decay_error(ode::Method::midpoint, 40) == doctest::Approx(4).epsilon(0.05));
  CHECK(decay_error(ode::Method::rk4, 20) / decay_error(ode::Method::rk4, 40) == doctest::Approx(16).epsilon(0.05));
  CHECK(decay_error(ode::Method::rk4, 10) < 1e-6);
}

TEST_CASE("the field's time argument advances by dt") {
  NoGradGuard guard;
  auto h0 = Var<double>::constant(Tensor<double>::full({1}, 0.0));
  // h' = 2t integrates exactly with the midpoint rule: h(1) = 1.
  auto f = [](const Var<double>& h, double t) { return h * 0.0 + 2 * t; };
  CHECK(ode::integrate(ode::Method::midpoint, f, h0, 0.0, 0.1, 10).back().item() == doctest::Approx(1.0));
}

// A small MLP field h' = W2 tanh(W1 [h, c] + b1), conditioned on c.
static Var<double> field(const V& p, const Var<double>& h, double t) {
  auto x = concat<double>({h, p[4]}, 1);
  return linear(tanh(linear(x, p[1], p[2]) + t), p[3]);
}

TEST_CASE("gradients through a 10-step integration pass gradcheck, for every method") {
  for (auto m : {ode::Method::euler, ode::Method::midpoint, ode::Method::rk4}) {
    CAPTURE(ode::to_string(m));
    auto f = [m](const V& p) {
      auto states = ode::integrate(m, [&](const Var<double>& h, double t) { return field(p, h, t); }, p[0], 0.0, 0.1, 10);
      return states.back();
    };
    // h0 [2, 3], W1 [4, 5] (3 state + 2 condition), b1 [4], W2 [3, 4], condition [2, 2]
    SMF_CHECK_GRAD(f, {randn({2, 3}), randn({4, 5}, 0.5), randn({4}), randn({3, 4}, 0.5), randn({2, 2})});
  }
}

TEST_CASE("integrate_each visits the states integrate returns, in order, and passes gradcheck") {
  const V p{Var<double>::constant(randn({2, 3})), Var<double>::constant(randn({4, 5}, 0.5)), Var<double>::constant(randn({4})),
            Var<double>::constant(randn({3, 4}, 0.5)), Var<double>::constant(randn({2, 2}))};
  auto rate = [&](const Var<double>& h, double t) { return field(p, h, t); };
  const auto states = ode::integrate(ode::Method::rk4, rate, p[0], 0.0, 0.1, 6);
  int visits = 0;
  const Var<double> last = ode::integrate_each(ode::Method::rk4, rate, p[0], 0.0, 0.1, 6, [&](int k, const Var<double>& h) {
    CHECK(k == ++visits);
    CHECK((h.value().array() - states[size_t(k - 1)].value().array()).abs().maxCoeff() == 0.0);
  });
  CHECK(visits == 6);
  CHECK((last.value().array() - states.back().value().array()).abs().maxCoeff() == 0.0);
  // the visited states' sum (as the temporal module projects each one) through the steps' backward
  auto f = [](const V& q) {
    Var<double> total;
    ode::integrate_each(ode::Method::euler, [&](const Var<double>& h, double t) { return field(q, h, t); }, q[0], 0.0, 0.1, 5,
                        [&](int, const Var<double>& h) { total = total.defined() ? total + h : h; });
    return total;
  };
  SMF_CHECK_GRAD(f, {randn({2, 3}), randn({4, 5}, 0.5), randn({4}), randn({3, 4}, 0.5), randn({2, 2})});
}

TEST_CASE("with a truncation horizon, the gradient is that of the last segment from its (fixed) start, which passes gradcheck") {
  // 8 steps, horizon 3: the state is cut before steps 3 and 6, so the output's gradient is the one
  // of steps 6-7 started from h_6 held fixed.
  const double dt = 0.1;
  for (auto m : {ode::Method::euler, ode::Method::rk4}) {
    CAPTURE(ode::to_string(m));
    V p{Var<double>::param(randn({2, 3})), Var<double>::param(randn({4, 5}, 0.5)), Var<double>::param(randn({4})),
        Var<double>::param(randn({3, 4}, 0.5)), Var<double>::param(randn({2, 2}))};
    const Tensor<double> R = randn({2, 3});
    auto rate = [&](const V& q) { return [&q](const Var<double>& h, double t) { return field(q, h, t); }; };
    std::vector<Var<double>> states = ode::integrate(m, rate(p), p[0], 0.0, dt, 8, 3);
    backward(states.back(), R);
    CHECK(!p[0].has_grad());
    std::vector<Tensor<double>> truncated;
    for (size_t i = 1; i < p.size(); ++i) truncated.push_back(p[i].grad());
    const Tensor<double> h6 = states[5].value();
    // The last segment alone, from h_6 as a constant: the same gradients, and they are right.
    auto segment = [&](const V& q) {
      V all{Var<double>::constant(h6), q[0], q[1], q[2], q[3]};
      return ode::integrate(m, rate(all), all[0], 6 * dt, dt, 2).back();
    };
    V q;
    for (size_t i = 1; i < p.size(); ++i) q.push_back(Var<double>::param(p[i].value()));
    backward(segment(q), R);
    for (size_t i = 0; i < q.size(); ++i) CHECK((q[i].grad().array() - truncated[i].array()).abs().maxCoeff() < 1e-12);
    std::vector<Tensor<double>> at;
    for (const auto& v : q) at.push_back(v.value());
    SMF_CHECK_GRAD(segment, at);
  }
}

TEST_CASE("a truncation horizon stops gradients to the initial state, not to the field") {
  auto W = Var<double>::param(Tensor<double>::full({1, 1}, -0.5));
  auto h0 = Var<double>::param(Tensor<double>::full({1, 1}, 1.0));
  auto f = [&](const Var<double>& h, double) { return matmul(h, W); };
  backward(sum(ode::integrate(ode::Method::euler, f, h0, 0.0, 0.1, 10, 5).back()));
  CHECK(!h0.has_grad());
  CHECK(W.has_grad());
  CHECK(W.grad()[0] != 0.0);
  backward(sum(ode::integrate(ode::Method::euler, f, h0, 0.0, 0.1, 10).back()));
  CHECK(h0.grad()[0] == doctest::Approx(std::pow(1 - 0.05, 10)));
}

TEST_CASE("unknown method names and shape-changing fields are errors") {
  CHECK_THROWS_AS(ode::method_from_string("leapfrog"), std::invalid_argument);
  auto h = Var<double>::constant(Tensor<double>({2}));
  CHECK_THROWS_AS(ode::step(ode::Method::euler, [](const Var<double>&, double) { return Var<double>::constant(Tensor<double>({3})); }, h, 0.0, 0.1), ShapeError);
}
