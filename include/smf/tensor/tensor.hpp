#pragma once
// Tensor<T>: a dense, contiguous, row-major array of rank 0-4 with value semantics (copies are
// deep, moves are free). Storage comes from the thread-local BufferPool. Kernels use Eigen through
// the Map views below.
#include <Eigen/Core>
#include <algorithm>
#include <cstring>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

#include "smf/io/rng.hpp"
#include "smf/tensor/buffer_pool.hpp"
#include "smf/tensor/shape.hpp"

namespace smf {

template <class T>
using MatrixRM = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class T>
using MatrixMap = Eigen::Map<MatrixRM<T>>;
template <class T>
using ConstMatrixMap = Eigen::Map<const MatrixRM<T>>;
template <class T>
using ArrayMap = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;
template <class T>
using ConstArrayMap = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;

template <class T>
class Tensor {
 public:
  using Scalar = T;

  Tensor() = default;  // undefined: no storage (defined() is false)
  explicit Tensor(const Shape& shape) : Tensor(empty(shape)) { fill(T(0)); }

  static Tensor empty(const Shape& shape) {  // uninitialized, for outputs written in full
    Tensor t;
    t.shape_ = shape;
    t.allocate();
    return t;
  }
  static Tensor zeros(const Shape& shape) { return Tensor(shape); }
  static Tensor full(const Shape& shape, T value) {
    Tensor t = empty(shape);
    t.fill(value);
    return t;
  }
  static Tensor scalar(T value) { return full(Shape{}, value); }
  static Tensor from(const Shape& shape, const std::vector<T>& values) {
    if (int64_t(values.size()) != shape.numel())
      shape_error("Tensor::from", "shape " + shape.str() + " needs " + std::to_string(shape.numel()) +
                                      " values, got " + std::to_string(values.size()));
    Tensor t = empty(shape);
    std::copy(values.begin(), values.end(), t.data_);
    return t;
  }
  // Normal(0, stddev) and uniform [lo, hi) entries from a caller-owned generator (deterministic
  // for a seed). smf::Rng draws its own numbers, the same with every standard library; any other
  // generator goes through std:: distributions, whose output the standard leaves to the library.
  template <class Generator>
  static Tensor randn(const Shape& shape, Generator& rng, T stddev = T(1)) {
    Tensor t = empty(shape);
    if constexpr (std::is_same_v<Generator, Rng>) {
      for (int64_t i = 0; i < t.numel(); ++i) t.data_[i] = T(double(stddev) * rng.normal());
    } else {
      std::normal_distribution<double> dist{0.0, double(stddev)};
      for (int64_t i = 0; i < t.numel(); ++i) t.data_[i] = T(dist(rng));
    }
    return t;
  }
  template <class Generator>
  static Tensor uniform(const Shape& shape, Generator& rng, T lo, T hi) {
    Tensor t = empty(shape);
    if constexpr (std::is_same_v<Generator, Rng>) {
      for (int64_t i = 0; i < t.numel(); ++i) t.data_[i] = T(rng.uniform(double(lo), double(hi)));
    } else {
      std::uniform_real_distribution<double> dist{double(lo), double(hi)};
      for (int64_t i = 0; i < t.numel(); ++i) t.data_[i] = T(dist(rng));
    }
    return t;
  }

  Tensor(const Tensor& o) : shape_(o.shape_) {
    if (!o.defined()) return;
    allocate();
    std::memcpy(data_, o.data_, sizeof(T) * numel());
  }
  Tensor(Tensor&& o) noexcept { swap(o); }
  Tensor& operator=(const Tensor& o) {
    if (this != &o) {
      Tensor t(o);
      swap(t);
    }
    return *this;
  }
  Tensor& operator=(Tensor&& o) noexcept {
    if (this != &o) {
      Tensor t(std::move(o));
      swap(t);
    }
    return *this;
  }
  ~Tensor() {
    if (data_) BufferPool::local().release(data_, size_class_);
  }
  void swap(Tensor& o) noexcept {
    std::swap(shape_, o.shape_);
    std::swap(data_, o.data_);
    std::swap(size_class_, o.size_class_);
  }

  bool defined() const { return data_ != nullptr; }
  const Shape& shape() const { return shape_; }
  int rank() const { return shape_.rank(); }
  int64_t size(int i) const { return shape_[i]; }
  int64_t numel() const { return defined() ? shape_.numel() : 0; }
  std::size_t bytes() const { return sizeof(T) * std::size_t(numel()); }

  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](int64_t i) { return data_[i]; }
  const T& operator[](int64_t i) const { return data_[i]; }
  T item() const {
    if (numel() != 1) shape_error("Tensor::item", "needs one element, shape is " + shape_.str());
    return data_[0];
  }

  void fill(T v) { std::fill(data_, data_ + numel(), v); }
  // Same data, new shape of equal element count (throws otherwise).
  Tensor reshaped(const Shape& s) const& {
    Tensor t(*this);
    t.set_shape(s);
    return t;
  }
  Tensor reshaped(const Shape& s) && {
    set_shape(s);
    return std::move(*this);
  }
  void set_shape(const Shape& s) {
    if (s.numel() != shape_.numel()) shape_error("reshape", shape_, s, "element count differs between");
    shape_ = s;
  }
  template <class U>
  Tensor<U> cast() const {
    Tensor<U> t = Tensor<U>::empty(shape_);
    for (int64_t i = 0; i < numel(); ++i) t[i] = U(data_[i]);
    return t;
  }

  // Views: the whole tensor as one column, or as rows x cols (rows * cols == numel).
  ArrayMap<T> array() { return ArrayMap<T>(data_, numel()); }
  ConstArrayMap<T> array() const { return ConstArrayMap<T>(data_, numel()); }
  MatrixMap<T> matrix(int64_t rows, int64_t cols) {
    check_view(rows, cols);
    return MatrixMap<T>(data_, rows, cols);
  }
  ConstMatrixMap<T> matrix(int64_t rows, int64_t cols) const {
    check_view(rows, cols);
    return ConstMatrixMap<T>(data_, rows, cols);
  }
  // As [numel / last, last]: the rows that linear, layer_norm and softmax work on.
  MatrixMap<T> matrix() { return matrix(rows_of_last(), last()); }
  ConstMatrixMap<T> matrix() const { return matrix(rows_of_last(), last()); }

 private:
  void allocate() {
    std::size_t b = std::max<std::size_t>(sizeof(T) * std::size_t(shape_.numel()), 1);
    data_ = static_cast<T*>(BufferPool::local().allocate(b, size_class_));
  }
  int64_t last() const { return shape_.rank() ? shape_[-1] : 1; }
  int64_t rows_of_last() const { return last() ? shape_.numel() / last() : 0; }
  void check_view(int64_t rows, int64_t cols) const {
    if (rows * cols != numel())
      shape_error("Tensor::matrix", "cannot view " + shape_.str() + " as " + std::to_string(rows) +
                                        " x " + std::to_string(cols));
  }

  Shape shape_;
  T* data_ = nullptr;
  int size_class_ = 0;
};

}  // namespace smf
