#pragma once
// Seeded random inputs for tests: reseeded from each test case's name as it starts (main.cpp).
#include <cstdint>
#include <random>

#include "smf/tensor.hpp"

namespace smf::test {

inline std::mt19937_64& rng() {
  static std::mt19937_64 r(12345);
  return r;
}
// FNV-1a of the name: the same seed with every standard library (std::hash is not).
inline void reseed(const char* name) {
  uint64_t h = 14695981039346656037ull;
  for (const char* c = name; *c; ++c) h = (h ^ uint64_t(uint8_t(*c))) * 1099511628211ull;
  rng().seed(h);
}
inline Tensor<double> randn(const Shape& s, double stddev = 1.0) { return Tensor<double>::randn(s, rng(), stddev); }
inline Tensor<double> uniform(const Shape& s, double lo, double hi) { return Tensor<double>::uniform(s, rng(), lo, hi); }

}  // namespace smf::test

// Runs smf::gradcheck and fails the test case with its report.
#define SMF_CHECK_GRAD(f, ...)                            \
  do {                                                    \
    auto smf_gc_result_ = smf::gradcheck(f, __VA_ARGS__); \
    CHECK_MESSAGE(smf_gc_result_.ok, smf_gc_result_.report); \
  } while (0)
