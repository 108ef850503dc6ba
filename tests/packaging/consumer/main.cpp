// A user's program: one include, one gradient.
#ifdef SMF_CONSUMER_ONE_LAYER
#include <smf/tensor.hpp>  // one layer, as a user may include it (the find_package test compiles all of smf)
#else
#include <smf/smf.hpp>
#endif
#include <cstdio>

int main() {
  auto x = smf::Var<double>::param(smf::Tensor<double>::full({3}, 2.0));
  auto loss = smf::sum(smf::mul(x, x));
  smf::backward(loss);
  double g = x.grad()[0];
  std::printf("d(sum x^2)/dx = %g\n", g);
  return g == 4.0 ? 0 : 1;
}
