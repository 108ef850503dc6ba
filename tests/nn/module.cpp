#include <doctest/doctest.h>

#include "nn_test_util.hpp"

using namespace smf;
using namespace smf::nn;

namespace {
// A two-level module: a named parameter of its own plus two children.
struct Toy : Module<double> {
  Linear<double> a, b;
  Var<double> scale;
  explicit Toy(Rng& rng) : Module<double>("Toy"), a(LinearOptions(3, 4), rng), b(LinearOptions(4, 2).with_bias(false), rng) {
    scale = make_parameter(Tensor<double>::full({1}, 2.0));
    register_parameter("scale", scale);
    register_module("a", a);
    register_module("b", b);
  }
};
}  // namespace

TEST_CASE("Module enumerates parameters with hierarchical names") {
  Rng rng(1);
  Toy t(rng);
  auto np = t.named_parameters();
  REQUIRE(np.size() == 4);
  CHECK(np[0].first == "scale");
  CHECK(np[1].first == "a.weight");
  CHECK(np[2].first == "a.bias");
  CHECK(np[3].first == "b.weight");
  CHECK(t.named_parameters("model.")[3].first == "model.b.weight");
  CHECK(t.num_parameters() == 1 + 12 + 4 + 8);
  CHECK(t.parameters()[1].node() == t.a.weight.node());
}

TEST_CASE("Module zero_grad, train/eval and set_parameters") {
  Rng rng(2);
  Toy t(rng);
  auto x = Var<double>::constant(test::randn({5, 3}));
  backward(sum(t.b(t.a(x))));
  CHECK(t.a.weight.has_grad());
  t.zero_grad();
  CHECK_FALSE(t.a.weight.has_grad());
  t.eval();
  CHECK_FALSE(t.is_training());
  CHECK_FALSE(t.a.is_training());
  t.train();
  CHECK(t.b.is_training());

  auto params = t.parameters();
  params[1] = Var<double>::param(Tensor<double>::zeros({4, 3}));
  t.set_parameters(params);
  CHECK(t.a.weight.node() == params[1].node());
  params[1] = Var<double>::param(Tensor<double>::zeros({3, 4}));
  CHECK_THROWS_WITH_AS(t.set_parameters(params), "Toy: set_parameters: parameter 'a.weight' expects [4, 3] and [3, 4]",
                       ShapeError);
  params.pop_back();
  CHECK_THROWS_AS(t.set_parameters(params), ShapeError);
}
