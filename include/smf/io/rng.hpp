#pragma once
// A small deterministic random generator (splitmix64): the same seed gives the same numbers on
// every platform and standard library, which byte-identical datasets need (std:: distributions
// are implementation-defined).
#include <cmath>
#include <cstdint>

namespace smf {

class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed ^ 0x9e3779b97f4a7c15ull) {}
  // A standard UniformRandomBitGenerator too (std::shuffle, std:: distributions).
  using result_type = uint64_t;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type(0); }
  result_type operator()() { return next(); }
  uint64_t next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n).
  int below(int n) { return n <= 0 ? 0 : int(next() % uint64_t(n)); }
  // Standard normal (Box-Muller).
  double normal() {
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
  // A child seed, so sub-generators do not depend on how many numbers others drew.
  static uint64_t derive(uint64_t seed, uint64_t stream) { return Rng(seed * 0x2545f4914f6cdd1dull + stream).next(); }

 private:
  uint64_t state_;
};

}  // namespace smf
