#pragma once
// The first layer of an MLP over a concatenation [a, b, c, ...], applied part by part:
//   W [a b c]^T + bias = W_a a + W_b b + W_c c + bias,
// so that a part shared across rows (a frame's code, a window's encoding, a mesh's features) is
// multiplied once instead of once per row, and the parts broadcast against each other when added
// (e.g. a mesh part [1, F, h] plus a frame part [T, 1, h] gives [T, F, h]).
#include <string>
#include <vector>

#include "smf/nn/linear.hpp"

namespace smf {

// parts[i] has last dimension widths[i]; sum(widths) must equal layer.weight's input size.
// Each part may be undefined (skipped: that slice of the input is zero). The bias goes with the
// part flagged `with_bias` (by default the first; kNoBias: with none, for parts added to another
// call's result that carries it).
constexpr std::size_t kNoBias = std::size_t(-1);

template <class T>
std::vector<Var<T>> split_linear_parts(const nn::Linear<T>& layer, const std::vector<Var<T>>& parts,
                                       const std::vector<int64_t>& widths, std::size_t with_bias = 0) {
  int64_t total = 0;
  for (int64_t w : widths) total += w;
  if (total != layer.weight.shape()[1] || parts.size() != widths.size())
    shape_error("split_linear", "part widths sum to " + std::to_string(total) + " but the layer takes " +
                                    std::to_string(layer.weight.shape()[1]));
  std::vector<Var<T>> out;
  int64_t col = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].defined()) {
      if (parts[i].shape()[-1] != widths[i])
        shape_error("split_linear", parts[i].shape(), Shape{widths[i]}, "part " + std::to_string(i) + " has the wrong width:");
      Var<T> w = slice(layer.weight, 1, col, col + widths[i]);
      out.push_back(i == with_bias ? linear(parts[i], w, layer.bias) : linear(parts[i], w));
    } else {
      out.push_back(Var<T>());
    }
    col += widths[i];
  }
  return out;
}

}  // namespace smf
