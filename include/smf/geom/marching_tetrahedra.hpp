#pragma once
// Marching tetrahedra on a regular grid split into Kuhn tetrahedra (6 per cube, sharing the
// main diagonal, so neighbouring cubes agree on their shared face diagonals). The zero level set
// of the piecewise-linear interpolant over a simplicial complex, with no sample exactly zero, is
// a closed 2-manifold: the output is watertight and manifold wherever the field is positive on
// the grid boundary, whatever the field. Faces are wound counter-clockwise seen from outside
// (the positive side).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "smf/geom/mesh.hpp"

namespace smf {

// The sampling grid: point (i, j, k) lies at origin + rotation * (h * (i, j, k)).
struct SampleGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double h = 0.01;
  std::array<int, 3> n = {2, 2, 2};  // points per axis

  Eigen::Vector3d point(int i, int j, int k) const { return origin + rotation * (h * Eigen::Vector3d(i, j, k)); }
  int64_t index(int i, int j, int k) const { return (int64_t(k) * n[1] + j) * n[0] + i; }
  int64_t size() const { return int64_t(n[0]) * n[1] * n[2]; }
};

// A grid of spacing h, rotated by `rotation`, covering `box` (world coordinates).
inline SampleGrid grid_covering(const Eigen::AlignedBox3d& box, double h, const Eigen::Matrix3d& rotation) {
  if (!(h > 0)) throw std::invalid_argument("grid_covering: spacing must be positive");
  // The box's corners in grid coordinates give the extent of the rotated grid.
  Eigen::AlignedBox3d local;
  for (int c = 0; c < 8; ++c) local.extend(rotation.transpose() * box.corner(Eigen::AlignedBox3d::CornerType(c)));
  SampleGrid g;
  g.rotation = rotation;
  g.h = h;
  g.origin = rotation * local.min();
  for (int a = 0; a < 3; ++a) {
    const double cells = std::ceil((local.max()[a] - local.min()[a]) / h);
    if (cells > 2000) throw std::invalid_argument("grid_covering: spacing " + std::to_string(h) + " gives over 2000 cells per axis");
    g.n[a] = int(cells) + 1;
  }
  return g;
}

// field  callable double(const Eigen::Vector3d&), < 0 inside; must be > 0 on the grid boundary
// grid   where to sample
// t_clamp  edge crossings are kept within [t_clamp, 1 - t_clamp] of each edge, so no output
//          triangle is degenerate (its area is bounded below in terms of h and t_clamp)
template <class Field>
Mesh marching_tetrahedra(const Field& field, const SampleGrid& grid, double t_clamp = 0.02) {
  const int nx = grid.n[0], ny = grid.n[1], nz = grid.n[2];
  if (nx < 2 || ny < 2 || nz < 2) throw std::invalid_argument("marching_tetrahedra: grid needs at least 2 points per axis");
  std::vector<double> val(size_t(grid.size()));
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double v = field(grid.point(i, j, k));
        if (!std::isfinite(v)) v = 1.0;  // treat undefined samples as outside
        if (v == 0.0) v = 1e-12;         // no sample exactly on the level set
        val[size_t(grid.index(i, j, k))] = v;
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if ((i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1) && val[size_t(grid.index(i, j, k))] < 0)
          throw std::invalid_argument("marching_tetrahedra: the solid touches the grid boundary; enlarge the grid");

  // Kuhn tetrahedra: corner bits x=1, y=2, z=4; each tet walks 0 -> 7 adding one axis at a time.
  static const int perms[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  std::unordered_map<uint64_t, int> edge_vertex;
  std::vector<Eigen::Vector3d> verts;
  std::vector<Eigen::Vector3i> faces;
  const uint64_t N = uint64_t(grid.size());
  auto crossing = [&](int64_t a, int64_t b, const Eigen::Vector3d& pa, const Eigen::Vector3d& pb) {
    const uint64_t key = uint64_t(std::min(a, b)) * N + uint64_t(std::max(a, b));
    auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    const double va = val[size_t(a)], vb = val[size_t(b)];
    const double t = std::clamp(va / (va - vb), t_clamp, 1.0 - t_clamp);
    verts.push_back(pa + t * (pb - pa));
    edge_vertex.emplace(key, int(verts.size()) - 1);
    return int(verts.size()) - 1;
  };
  auto emit = [&](int a, int b, int c, const Eigen::Vector3d& out_dir) {
    const Eigen::Vector3d n = (verts[size_t(b)] - verts[size_t(a)]).cross(verts[size_t(c)] - verts[size_t(a)]);
    faces.push_back(n.dot(out_dir) >= 0 ? Eigen::Vector3i(a, b, c) : Eigen::Vector3i(a, c, b));
  };
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        int64_t id[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          id[c] = grid.index(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1));
          inside += val[size_t(id[c])] < 0;
        }
        if (inside == 0 || inside == 8) continue;
        Eigen::Vector3d p[8];
        for (int c = 0; c < 8; ++c) p[c] = grid.point(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1));
        for (const auto& perm : perms) {
          const int t[4] = {0, perm[0], perm[0] | perm[1], 7};
          int in[4], out[4], ni = 0, no = 0;
          for (int q = 0; q < 4; ++q) (val[size_t(id[t[q]])] < 0 ? in[ni++] : out[no++]) = t[q];
          if (ni == 0 || no == 0) continue;
          Eigen::Vector3d ci = Eigen::Vector3d::Zero(), co = Eigen::Vector3d::Zero();
          for (int q = 0; q < ni; ++q) ci += p[in[q]] / ni;
          for (int q = 0; q < no; ++q) co += p[out[q]] / no;
          const Eigen::Vector3d dir = co - ci;
          auto x = [&](int a, int b) { return crossing(id[a], id[b], p[a], p[b]); };
          if (ni == 1 || no == 1) {
            const int lone = ni == 1 ? in[0] : out[0];
            int others[3], m = 0;
            for (int q = 0; q < 4; ++q)
              if (t[q] != lone) others[m++] = t[q];
            emit(x(lone, others[0]), x(lone, others[1]), x(lone, others[2]), dir);
          } else {  // quad a-c, a-d, b-d, b-c with a, b inside
            const int ac = x(in[0], out[0]), ad = x(in[0], out[1]), bd = x(in[1], out[1]), bc = x(in[1], out[0]);
            emit(ac, ad, bd, dir);
            emit(ac, bd, bc, dir);
          }
        }
      }
  Mesh m;
  m.V.resize(Eigen::Index(verts.size()), 3);
  for (size_t v = 0; v < verts.size(); ++v) m.V.row(Eigen::Index(v)) = verts[v].transpose();
  m.F.resize(Eigen::Index(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) m.F.row(Eigen::Index(f)) = faces[f].transpose();
  return m;
}

}  // namespace smf
