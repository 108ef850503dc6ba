#pragma once
// Median wall time of repeated runs: the benchmarks' one timer. Medians, because these machines
// are shared and noisy; peers are timed in the same run, interleaved, so ratios stay meaningful.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace smf::bench {

template <class F>
double median_seconds(F&& f, int reps = 9, int warmup = 2) {
  for (int i = 0; i < warmup; ++i) f();
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

// Exits with a message when a gradient check fails: nothing is timed that is not checked first.
inline void require(bool ok, const char* what, const std::string& report) {
  if (!ok) {
    std::fprintf(stderr, "gradient check failed for %s:\n%s\n", what, report.c_str());
    std::exit(1);
  }
  std::printf("gradcheck %-12s ok (%s)\n", what, report.substr(report.rfind("gradcheck:")).c_str());
}

}  // namespace smf::bench
