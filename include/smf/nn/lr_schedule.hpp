#pragma once
// Learning-rate schedules: a function of the step (0-based) the optimizer is about to take.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace smf::nn {

// Linear warm-up over warmup_steps, then cosine decay from base_lr to min_lr at total_steps
// (min_lr afterwards).
struct CosineSchedule {
  double base_lr = 1e-3, min_lr = 0;
  int64_t warmup_steps = 0, total_steps = 1;
  double operator()(int64_t step) const {
    if (step < warmup_steps) return base_lr * double(step + 1) / double(warmup_steps);
    const int64_t span = std::max<int64_t>(total_steps - warmup_steps, 1);
    const double t = std::min(1.0, double(step - warmup_steps) / double(span));
    return min_lr + 0.5 * (base_lr - min_lr) * (1 + std::cos(M_PI * t));
  }
};

// base_lr * gamma^(step / step_size).
struct StepSchedule {
  double base_lr = 1e-3, gamma = 0.5;
  int64_t step_size = 1000;
  double operator()(int64_t step) const {
    return base_lr * std::pow(gamma, double(step / std::max<int64_t>(step_size, 1)));
  }
};

}  // namespace smf::nn
