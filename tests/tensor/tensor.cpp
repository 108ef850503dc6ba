#include <doctest/doctest.h>

#include "smf/tensor/tensor.hpp"

using smf::Shape;
using smf::Tensor;

TEST_CASE("Tensor is zero-filled, deep-copied, and viewed as Eigen maps") {
  Tensor<float> a(Shape{2, 3});
  CHECK(a.numel() == 6);
  CHECK(a.array().abs().sum() == 0.0f);
  a[4] = 5.0f;
  Tensor<float> b = a;
  b[4] = 1.0f;
  CHECK(a[4] == 5.0f);
  CHECK(a.matrix()(1, 1) == 5.0f);  // row-major
  CHECK(a.matrix(3, 2)(2, 0) == 5.0f);
  CHECK_THROWS_AS(a.matrix(4, 2), smf::ShapeError);
  Tensor<float> c = std::move(b);
  CHECK(!b.defined());
  CHECK(c[4] == 1.0f);
}

TEST_CASE("Tensor::from checks the value count; reshaped keeps data") {
  auto t = Tensor<double>::from({2, 2}, {1, 2, 3, 4});
  CHECK(t.reshaped({4})[3] == 4.0);
  CHECK_THROWS_AS(Tensor<double>::from({3}, {1, 2}), smf::ShapeError);
  CHECK_THROWS_AS(t.reshaped({3}), smf::ShapeError);
  CHECK(Tensor<double>::scalar(2.5).item() == 2.5);
}

TEST_CASE("BufferPool reuses freed storage") {
  auto& pool = smf::BufferPool::local();
  const float* first;
  { Tensor<float> t(Shape{1000}); first = t.data(); }
  Tensor<float> u(Shape{1000});
  CHECK(u.data() == first);
  const std::size_t before = pool.cached_bytes();
  { Tensor<float> v(Shape{5000}); }  // freed: its block goes to the cache, not to the system
  CHECK(pool.cached_bytes() >= before + 5000 * sizeof(float));
  { Tensor<float> w(Shape{5000}); CHECK(pool.cached_bytes() == before); }  // and is taken back from it
}
