#pragma once
// Helpers for the nn tests: gradcheck of a module w.r.t. its inputs and all its parameters at once.
#include <doctest/doctest.h>

#include "smf/nn.hpp"
#include "support/random_tensor.hpp"

namespace smf::test {

using Vd = std::vector<Var<double>>;

// Runs gradcheck on phi(inputs..., params...) = forward(module with params rebound, inputs).
// The module's own parameter handles are restored afterwards.
template <class M, class F>
GradcheckResult module_gradcheck(M& m, std::vector<Tensor<double>> inputs, F forward, GradcheckOptions opt = {}) {
  const std::vector<Var<double>> original = m.parameters();
  const std::size_t n_in = inputs.size();
  for (const auto& p : original) inputs.push_back(p.value());
  auto f = [&](const Vd& v) {
    m.set_parameters(Vd(v.begin() + n_in, v.end()));
    return forward(Vd(v.begin(), v.begin() + n_in));
  };
  GradcheckResult r = gradcheck(f, inputs, opt);
  m.set_parameters(original);
  return r;
}

// Gives every parameter (biases and norms too, which start at 0 and 1) random values, so a check
// exercises every term.
template <class M>
void randomize_parameters(M& m, double stddev = 0.5) {
  for (auto& p : m.parameters()) p.mutable_value() = randn(p.shape(), stddev);
}

}  // namespace smf::test

#define SMF_CHECK_MODULE_GRAD(...)                                         \
  do {                                                                     \
    auto smf_mgc_result_ = smf::test::module_gradcheck(__VA_ARGS__);       \
    CHECK_MESSAGE(smf_mgc_result_.ok, smf_mgc_result_.report);             \
  } while (0)
