#pragma once
// The one strided loop behind every broadcasting op: output index and the matching index in each
// input, inputs padded to rank 4 with stride 0 along broadcast dimensions (NumPy rules).
#include "smf/tensor/parallel.hpp"
#include "smf/tensor/tensor.hpp"

namespace smf {

struct BroadcastPlan {
  Shape out;
  int64_t dims[4] = {1, 1, 1, 1};
  int64_t stride[2][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}};
  bool same = false;  // both inputs already have the output's shape: one flat loop
};

inline BroadcastPlan make_broadcast_plan(const char* op, const Shape& a, const Shape& b) {
  BroadcastPlan p;
  p.out = broadcast_shapes(op, a, b);
  p.same = a == p.out && b == p.out;
  int r = p.out.rank();
  for (int i = 0; i < r; ++i) p.dims[4 - r + i] = p.out[i];
  const Shape* in[2] = {&a, &b};
  for (int k = 0; k < 2; ++k) {
    const Shape& s = *in[k];
    int64_t st = 1;
    for (int i = s.rank() - 1; i >= 0; --i) {
      int j = 4 - s.rank() + i;
      p.stride[k][j] = s[i] == 1 ? 0 : st;
      st *= s[i];
    }
  }
  return p;
}

// Calls f(out_index, a_index, b_index) for every output element. With `parallel`, rows of the
// output are split across threads (only safe when f writes to distinct places per out_index).
template <class F>
void for_each_broadcast(const BroadcastPlan& p, bool parallel, F f) {
  const int64_t n = p.out.numel();
  if (n == 0) return;
  if (p.same) {
    if (parallel) parallel_for(n, 1, [&](int64_t i) { f(i, i, i); });
    else for (int64_t i = 0; i < n; ++i) f(i, i, i);
    return;
  }
  const int64_t d1 = p.dims[1], d2 = p.dims[2], d3 = p.dims[3];
  const int64_t *sa = p.stride[0], *sb = p.stride[1];
  auto row = [&](int64_t r) {  // r indexes (i0, i1, i2); the row runs over i3
    int64_t i2 = r % d2, i1 = (r / d2) % d1, i0 = r / (d2 * d1);
    int64_t a = i0 * sa[0] + i1 * sa[1] + i2 * sa[2];
    int64_t b = i0 * sb[0] + i1 * sb[1] + i2 * sb[2];
    int64_t o = r * d3;
    for (int64_t i3 = 0; i3 < d3; ++i3) f(o + i3, a + i3 * sa[3], b + i3 * sb[3]);
  };
  const int64_t rows = p.dims[0] * d1 * d2;
  if (parallel) parallel_for(rows, d3, row);
  else for (int64_t r = 0; r < rows; ++r) row(r);
}

}  // namespace smf
