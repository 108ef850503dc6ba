#pragma once
// Elementwise ops of one input: neg, scalar add/mul, exp, log, sqrt, pow, abs and the activations.
// Each is f(x) with its derivative df(x, y) (y = f(x)), through one recorded kernel.
#include <cmath>

#include "smf/tensor/parallel.hpp"
#include "smf/tensor/var.hpp"

namespace smf {

namespace detail {
template <class T, class F, class DF>
Var<T> unary_op(const char* name, const Var<T>& x, F f, DF df) {
  const int64_t n = x.numel();
  Tensor<T> out = Tensor<T>::empty(x.shape());
  const T* px = x.value().data();
  T* py = out.data();
  parallel_for(n, 1, [=](int64_t i) { py[i] = f(px[i]); });
  return record_op(name, std::move(out), {x}, [x, df, n](const Tensor<T>& g, const Tensor<T>& y) {
    const T *px = x.value().data(), *py = y.data(), *pg = g.data();
    bool acc;
    T* gx = x.grad_buffer(acc).data();
    if (acc) parallel_for(n, 1, [=](int64_t i) { gx[i] += pg[i] * df(px[i], py[i]); });
    else parallel_for(n, 1, [=](int64_t i) { gx[i] = pg[i] * df(px[i], py[i]); });
  });
}
}  // namespace detail

template <class T>
Var<T> neg(const Var<T>& x) {
  return detail::unary_op("neg", x, [](T v) { return -v; }, [](T, T) { return T(-1); });
}
template <class T>
Var<T> add_scalar(const Var<T>& x, T s) {
  return detail::unary_op("add_scalar", x, [s](T v) { return v + s; }, [](T, T) { return T(1); });
}
template <class T>
Var<T> mul_scalar(const Var<T>& x, T s) {
  return detail::unary_op("mul_scalar", x, [s](T v) { return v * s; }, [s](T, T) { return s; });
}
template <class T>
Var<T> exp(const Var<T>& x) {
  return detail::unary_op("exp", x, [](T v) { return std::exp(v); }, [](T, T y) { return y; });
}
template <class T>
Var<T> log(const Var<T>& x) {
  return detail::unary_op("log", x, [](T v) { return std::log(v); }, [](T v, T) { return T(1) / v; });
}
template <class T>
Var<T> sqrt(const Var<T>& x) {
  return detail::unary_op("sqrt", x, [](T v) { return std::sqrt(v); }, [](T, T y) { return T(0.5) / y; });
}
// x^p for a constant exponent p.
template <class T>
Var<T> pow(const Var<T>& x, T p) {
  return detail::unary_op(
      "pow", x, [p](T v) { return std::pow(v, p); }, [p](T v, T) { return p * std::pow(v, p - T(1)); });
}
template <class T>
Var<T> abs(const Var<T>& x) {
  return detail::unary_op(
      "abs", x, [](T v) { return std::abs(v); }, [](T v, T) { return v > 0 ? T(1) : v < 0 ? T(-1) : T(0); });
}

template <class T>
Var<T> relu(const Var<T>& x) {
  return detail::unary_op(
      "relu", x, [](T v) { return v > 0 ? v : T(0); }, [](T v, T) { return v > 0 ? T(1) : T(0); });
}
template <class T>
Var<T> leaky_relu(const Var<T>& x, T slope = T(0.01)) {
  return detail::unary_op(
      "leaky_relu", x, [slope](T v) { return v > 0 ? v : slope * v; },
      [slope](T v, T) { return v > 0 ? T(1) : slope; });
}
// The exact GELU, x * Phi(x).
template <class T>
Var<T> gelu(const Var<T>& x) {
  return detail::unary_op(
      "gelu", x, [](T v) { return T(0.5) * v * (T(1) + std::erf(v * T(M_SQRT1_2))); },
      [](T v, T) {
        T cdf = T(0.5) * (T(1) + std::erf(v * T(M_SQRT1_2)));
        T pdf = std::exp(T(-0.5) * v * v) * T(0.3989422804014327);
        return cdf + v * pdf;
      });
}
template <class T>
Var<T> tanh(const Var<T>& x) {
  return detail::unary_op("tanh", x, [](T v) { return std::tanh(v); }, [](T, T y) { return T(1) - y * y; });
}
template <class T>
Var<T> sigmoid(const Var<T>& x) {
  return detail::unary_op(
      "sigmoid", x, [](T v) { return T(1) / (T(1) + std::exp(-v)); }, [](T, T y) { return y * (T(1) - y); });
}
// log(1 + e^x), computed without overflow.
template <class T>
Var<T> softplus(const Var<T>& x) {
  return detail::unary_op(
      "softplus", x, [](T v) { return std::max(v, T(0)) + std::log1p(std::exp(-std::abs(v))); },
      [](T v, T) { return T(1) / (T(1) + std::exp(-v)); });
}

template <class T>
Var<T> operator-(const Var<T>& x) { return neg(x); }
template <class T>
Var<T> operator+(const Var<T>& x, T s) { return add_scalar(x, s); }
template <class T>
Var<T> operator+(T s, const Var<T>& x) { return add_scalar(x, s); }
template <class T>
Var<T> operator-(const Var<T>& x, T s) { return add_scalar(x, -s); }
template <class T>
Var<T> operator*(const Var<T>& x, T s) { return mul_scalar(x, s); }
template <class T>
Var<T> operator*(T s, const Var<T>& x) { return mul_scalar(x, s); }
template <class T>
Var<T> operator/(const Var<T>& x, T s) { return mul_scalar(x, T(1) / s); }

}  // namespace smf
