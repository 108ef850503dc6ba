#pragma once
// parallel_for: an OpenMP loop over [0, n) that stays serial for small n, where starting the
// threads would cost more than the work. Without OpenMP it is a plain loop.
#include <cstdint>

namespace smf {

// Below this many units of work (elements, or rows times their length) loops stay serial.
constexpr int64_t kParallelGrain = int64_t(1) << 15;

template <class F>
void parallel_for(int64_t n, int64_t work_per_item, F f) {
#ifdef _OPENMP
  if (n > 1 && n * work_per_item >= kParallelGrain) {
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; ++i) f(i);
    return;
  }
#endif
  for (int64_t i = 0; i < n; ++i) f(i);
}

}  // namespace smf
