#include <doctest/doctest.h>

#include "nn_test_util.hpp"

using namespace smf;
using namespace smf::nn;
using smf::test::randn;
using smf::test::Vd;

TEST_CASE("TransformerEncoderLayer is pre-norm attention and feed-forward with residuals") {
  Rng rng(14);
  TransformerEncoderLayer<double> layer(TransformerEncoderLayerOptions(8, 2, 16), rng);
  test::randomize_parameters(layer);
  auto x = Var<double>::constant(randn({3, 5, 8}));
  auto h = add(x, layer.attn(layer.norm1(x)));
  auto ref = add(h, layer.linear2(relu(layer.linear1(layer.norm2(h)))));
  CHECK((layer(x).value().array() - ref.value().array()).abs().maxCoeff() < 1e-13);
  auto names = layer.named_parameters();
  CHECK(names.size() == 2 + 8 + 2 + 4);
  CHECK(names[2].first == "attn.q_proj.weight");
}

TEST_CASE("TransformerEncoderLayer passes gradcheck w.r.t. input and parameters, with and without mask") {
  Rng rng(15);
  TransformerEncoderLayer<double> layer(TransformerEncoderLayerOptions(4, 2, 6).with_activation(Activation::gelu), rng);
  test::randomize_parameters(layer);
  SMF_CHECK_MODULE_GRAD(layer, {randn({2, 3, 4})}, [&](const Vd& v) { return layer(v[0]); });
  Tensor<double> mask = Tensor<double>::from({2, 3}, {1, 1, 1, 1, 1, 0});
  SMF_CHECK_MODULE_GRAD(layer, {randn({2, 3, 4})}, [&](const Vd& v) { return layer(v[0], mask); });
}

TEST_CASE("TransformerEncoder stacks named layers and a final norm, and passes gradcheck") {
  Rng rng(16);
  TransformerEncoder<double> enc(TransformerEncoderOptions(TransformerEncoderLayerOptions(4, 2, 8), 2), rng);
  CHECK(enc.num_layers() == 2);
  auto np = enc.named_parameters("encoder.");
  CHECK(np[2].first == "encoder.layers.0.attn.q_proj.weight");
  CHECK(np.back().first == "encoder.norm.bias");
  test::randomize_parameters(enc);
  SMF_CHECK_MODULE_GRAD(enc, {randn({1, 4, 4})}, [&](const Vd& v) { return enc(v[0]); });
  TransformerEncoder<double> bare(TransformerEncoderOptions(TransformerEncoderLayerOptions(4, 1, 8), 1).with_final_norm(false), rng);
  CHECK(bare.named_parameters().back().first == "layers.0.linear2.bias");
}

TEST_CASE("forward_first is the first token of forward, for a layer and a stack, and passes gradcheck") {
  Rng rng(17);
  TransformerEncoderLayer<double> layer(TransformerEncoderLayerOptions(8, 2, 16), rng);
  test::randomize_parameters(layer);
  auto x = Var<double>::constant(randn({3, 5, 8}));
  Tensor<double> mask = Tensor<double>::from({3, 5}, {1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 1, 0, 1, 0, 1});
  for (const Tensor<double>& m : {Tensor<double>(), mask}) {
    const auto first = layer.forward_first(x, m);
    REQUIRE(first.shape() == Shape{3, 1, 8});
    CHECK((first.value().array() - slice(layer(x, m), 1, 0, 1).value().array()).abs().maxCoeff() < 1e-13);
  }
  TransformerEncoder<double> enc(TransformerEncoderOptions(TransformerEncoderLayerOptions(4, 2, 8), 2), rng);
  test::randomize_parameters(enc);
  auto y = Var<double>::constant(randn({2, 4, 4}));
  CHECK((enc.forward_first(y).value().array() - slice(enc(y), 1, 0, 1).value().array()).abs().maxCoeff() < 1e-13);
  SMF_CHECK_MODULE_GRAD(layer, {randn({2, 3, 8})}, [&](const Vd& v) { return layer.forward_first(v[0]); });
  SMF_CHECK_MODULE_GRAD(enc, {randn({2, 3, 4})}, [&](const Vd& v) { return enc.forward_first(v[0]); });
  // one sequence (rank 2): the token axis is the first
  auto z = Var<double>::constant(randn({5, 8}));
  CHECK((layer.forward_first(z).value().array() - slice(layer(z), 0, 0, 1).value().array()).abs().maxCoeff() < 1e-13);
}

namespace {
// Toy sequence task: every token must output sum_j x_j / sqrt(T) of its sequence of scalars,
// which needs attention across tokens (a per-token model cannot beat MSE (T-1)/T = 0.875).
struct Toy : Module<float> {
  Linear<float> embed;
  PositionalEncoding<float> pe;
  TransformerEncoder<float> encoder;
  Linear<float> head;
  explicit Toy(Rng& rng)
      : Module<float>("Toy"),
        embed(LinearOptions(1, 16), rng),
        pe(PositionalEncodingOptions(16)),
        encoder(TransformerEncoderOptions(TransformerEncoderLayerOptions(16, 2, 32), 2), rng),
        head(LinearOptions(16, 1), rng) {
    register_module("embed", embed);
    register_module("encoder", encoder);
    register_module("head", head);
  }
  Var<float> forward(const Var<float>& x) const { return head(encoder(pe(embed(x)))); }
};
std::pair<Tensor<float>, Tensor<float>> batch(int B, int T, Rng& rng) {
  Tensor<float> x = Tensor<float>::randn({B, T, 1}, rng), y({B, T, 1});
  for (int b = 0; b < B; ++b) {
    float s = 0;
    for (int t = 0; t < T; ++t) s += x[b * T + t];
    for (int t = 0; t < T; ++t) y[b * T + t] = s / std::sqrt(float(T));
  }
  return {x, y};
}
}  // namespace

TEST_CASE("a small transformer learns a toy sequence task (held-out loss)") {
  Rng rng(17), data(18), held(19);
  Toy model(rng);
  Adam<float> opt(model, AdamOptions().with_lr(3e-3));
  const auto held_batch = batch(64, 8, held);  // no structured binding: the lambda takes it (C++20 in clang)
  const Tensor<float>& xh = held_batch.first;
  const Tensor<float>& yh = held_batch.second;
  auto held_out = [&] {
    NoGradGuard g;
    return mse(model.forward(Var<float>::constant(xh)), Var<float>::constant(yh)).item();
  };
  const float untrained = held_out();
  for (int step = 0; step < 400; ++step) {
    auto [x, y] = batch(32, 8, data);
    auto loss = mse(model.forward(Var<float>::constant(x)), Var<float>::constant(y));
    opt.zero_grad();
    backward(loss);
    clip_grad_norm(model.parameters(), 1.0);
    opt.step();
  }
  const float trained = held_out();
  MESSAGE("toy transformer: held-out MSE untrained " << untrained << ", trained " << trained);
  CHECK(untrained > 0.5f);
  CHECK(trained < 0.1f);
}
