#pragma once
// Keep only the largest connected component of a mesh (faces joined through shared vertices) and
// drop the vertices no face uses.
#include <Eigen/Core>
#include <numeric>
#include <vector>

#include "smf/geom/mesh.hpp"

namespace smf {

inline Mesh largest_component(const Mesh& m) {
  const int nv = m.num_vertices(), nf = m.num_faces();
  std::vector<int> parent(static_cast<size_t>(nv));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[size_t(v)] != v) v = parent[size_t(v)] = parent[size_t(parent[size_t(v)])];
    return v;
  };
  for (int f = 0; f < nf; ++f)
    for (int c = 1; c < 3; ++c) parent[size_t(find(m.F(f, c)))] = find(m.F(f, 0));
  std::vector<int> count(size_t(nv), 0);
  for (int f = 0; f < nf; ++f) ++count[size_t(find(m.F(f, 0)))];
  int best = 0;
  for (int v = 0; v < nv; ++v)
    if (count[size_t(v)] > count[size_t(best)]) best = v;
  std::vector<int> remap(size_t(nv), -1);
  int n_out = 0, f_out = 0;
  for (int f = 0; f < nf; ++f)
    if (find(m.F(f, 0)) == best) {
      ++f_out;
      for (int c = 0; c < 3; ++c)
        if (remap[size_t(m.F(f, c))] < 0) remap[size_t(m.F(f, c))] = n_out++;
    }
  Mesh out;
  out.V.resize(n_out, 3);
  for (int v = 0; v < nv; ++v)
    if (remap[size_t(v)] >= 0) out.V.row(remap[size_t(v)]) = m.V.row(v);
  out.F.resize(f_out, 3);
  for (int f = 0, r = 0; f < nf; ++f)
    if (find(m.F(f, 0)) == best) {
      for (int c = 0; c < 3; ++c) out.F(r, c) = remap[size_t(m.F(f, c))];
      ++r;
    }
  return out;
}

}  // namespace smf
