// Trains a 2-16-16-1 tanh MLP on y = sin(2 x0) cos(x1) with the bare engine (no nn layer): the
// smallest end-to-end use of the tape. Prints the training loss and the loss on held-out points.
#include <cmath>
#include <cstdio>
#include <random>

#include "smf/tensor.hpp"

using namespace smf;

int main() {
  std::mt19937_64 rng(0);
  auto make_data = [&](int n, Tensor<float>& x, Tensor<float>& y) {
    x = Tensor<float>::uniform({n, 2}, rng, -2.f, 2.f);
    y = Tensor<float>({n, 1});
    for (int i = 0; i < n; ++i) y[i] = std::sin(2 * x[2 * i]) * std::cos(x[2 * i + 1]);
  };
  Tensor<float> xtr, ytr, xte, yte;
  make_data(512, xtr, ytr);
  make_data(256, xte, yte);

  const std::vector<int> widths{2, 16, 16, 1};
  std::vector<Var<float>> W, b;
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    W.push_back(Var<float>::param(Tensor<float>::randn({widths[l + 1], widths[l]}, rng, 1.f / std::sqrt(float(widths[l])))));
    b.push_back(Var<float>::param(Tensor<float>({widths[l + 1]})));
  }
  auto forward = [&](const Tensor<float>& x) {
    Var<float> h = Var<float>::constant(x);
    for (std::size_t l = 0; l < W.size(); ++l) {
      h = linear(h, W[l], b[l]);
      if (l + 1 < W.size()) h = tanh(h);
    }
    return h;
  };
  auto test_loss = [&] {
    NoGradGuard guard;
    return mse(forward(xte), Var<float>::constant(yte)).item();
  };

  // Plain SGD with momentum: the nn layer has Adam; this example stays on the engine alone.
  std::vector<Var<float>> params = W;
  params.insert(params.end(), b.begin(), b.end());
  std::vector<Tensor<float>> velocity;
  for (auto& p : params) velocity.emplace_back(p.shape());
  const float lr = 0.05f, momentum = 0.9f;
  const float initial = test_loss();
  std::printf("step     0  held-out loss %.5f\n", initial);
  for (int step = 1; step <= 2000; ++step) {
    for (auto& p : params) p.zero_grad();
    Var<float> loss = mse(forward(xtr), Var<float>::constant(ytr));
    backward(loss);
    for (std::size_t i = 0; i < params.size(); ++i) {
      velocity[i].array() = momentum * velocity[i].array() - lr * params[i].grad().array();
      params[i].mutable_value().array() += velocity[i].array();
    }
    if (step % 400 == 0) std::printf("step %5d  train loss %.5f  held-out loss %.5f\n", step, loss.item(), test_loss());
  }
  const float final_loss = test_loss();
  std::printf("held-out loss fell from %.5f to %.5f (%.1fx)\n", initial, final_loss, initial / final_loss);
  return final_loss < 0.25f * initial ? 0 : 1;
}
