#pragma once
// Seeded random inputs for tests.
#include <random>

#include "smf/tensor.hpp"

namespace smf::test {

inline std::mt19937_64& rng() {
  static std::mt19937_64 r(12345);
  return r;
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
