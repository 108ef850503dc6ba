#pragma once
// Sinusoidal positional encoding (Vaswani et al.): for position t and channel pair i,
//   pe[t, 2i] = sin(t * w_i), pe[t, 2i + 1] = cos(t * w_i), w_i = max_period^(-2i / dim).
// Positions may be fractional (frame times). An odd dim ends with one sine channel.
#include "smf/nn/module.hpp"

namespace smf::nn {

// [positions.size(), dim].
template <class T>
Tensor<T> sinusoidal_encoding(const std::vector<double>& positions, int64_t dim, double max_period = 10000.0) {
  if (dim <= 0) throw std::invalid_argument("sinusoidal_encoding: dim must be positive, got " + std::to_string(dim));
  const int64_t n = int64_t(positions.size());
  Tensor<T> pe = Tensor<T>::empty(Shape{n, dim});
  for (int64_t t = 0; t < n; ++t)
    for (int64_t c = 0; c < dim; ++c) {
      const double w = std::pow(max_period, -double(c - c % 2) / double(dim));
      pe[t * dim + c] = T(c % 2 ? std::cos(positions[t] * w) : std::sin(positions[t] * w));
    }
  return pe;
}
// Positions first, first + 1, ..., first + n - 1.
template <class T>
Tensor<T> sinusoidal_encoding(int64_t n, int64_t dim, double first = 0, double max_period = 10000.0) {
  std::vector<double> pos(std::size_t(std::max<int64_t>(n, 0)));
  for (int64_t i = 0; i < n; ++i) pos[i] = first + double(i);
  return sinusoidal_encoding<T>(pos, dim, max_period);
}

struct PositionalEncodingOptions {
  int64_t dim = 0;
  double max_period = 10000.0;
  explicit PositionalEncodingOptions(int64_t d) : dim(d) {}
  PositionalEncodingOptions& with_max_period(double p) { max_period = p; return *this; }
};

// Adds the encoding of positions offset, offset + 1, ... along the token axis (-2) of x
// [..., T, dim]. No parameters.
template <class T>
class PositionalEncoding : public Module<T> {
 public:
  explicit PositionalEncoding(const PositionalEncodingOptions& o) : Module<T>("PositionalEncoding"), options_(o) {
    if (o.dim <= 0) throw std::invalid_argument("PositionalEncoding: dim must be positive, got " + std::to_string(o.dim));
  }
  Var<T> forward(const Var<T>& x, double offset = 0) const {
    const Shape& s = x.shape();
    if (s.rank() < 2 || s[-1] != options_.dim)
      shape_error("PositionalEncoding", "input must be [..., T, " + std::to_string(options_.dim) + "], got " + s.str());
    return add(x, Var<T>::constant(encoding(s[-2], offset)));
  }
  Var<T> operator()(const Var<T>& x, double offset = 0) const { return forward(x, offset); }
  Tensor<T> encoding(int64_t n, double offset = 0) const {
    return sinusoidal_encoding<T>(n, options_.dim, offset, options_.max_period);
  }
  const PositionalEncodingOptions& options() const { return options_; }

 private:
  PositionalEncodingOptions options_;
};

}  // namespace smf::nn
