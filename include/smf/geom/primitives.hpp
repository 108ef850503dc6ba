#pragma once
// Procedural test meshes, all closed, manifold and wound outward (counter-clockwise seen from
// outside):
//   icosphere(subdiv)          unit sphere, 20*4^subdiv faces
//   torus(R, r, n, m)          major radius R, tube radius r, n segments around, m around the tube
//   genus2(resolution)         a two-holed slab (5 x 3 x 1 units of `resolution` cells each),
//                              lightly smoothed; 4 units wide in x
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/geom/mesh.hpp"

namespace smf {

namespace detail {
inline Mesh mesh_from_lists(const std::vector<Eigen::Vector3d>& V, const std::vector<Eigen::Vector3i>& F) {
  Mesh m;
  m.V.resize(Eigen::Index(V.size()), 3);
  m.F.resize(Eigen::Index(F.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) m.V.row(Eigen::Index(i)) = V[i].transpose();
  for (size_t i = 0; i < F.size(); ++i) m.F.row(Eigen::Index(i)) = F[i].transpose();
  return m;
}
}  // namespace detail

// Unit icosphere: the icosahedron with each face split in four `subdiv` times, projected.
inline Mesh icosphere(int subdiv) {
  if (subdiv < 0 || subdiv > 9) throw std::invalid_argument("icosphere: subdiv must be in 0..9, got " + std::to_string(subdiv));
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> V = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : V) v.normalize();
  for (int s = 0; s < subdiv; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      V.push_back((V[size_t(a)] + V[size_t(b)]).normalized());
      return mid[key] = int(V.size()) - 1;
    };
    std::vector<Eigen::Vector3i> G;
    G.reserve(F.size() * 4);
    for (const auto& f : F) {
      int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      G.push_back({f[0], a, c});
      G.push_back({f[1], b, a});
      G.push_back({f[2], c, b});
      G.push_back({a, b, c});
    }
    F.swap(G);
  }
  return detail::mesh_from_lists(V, F);
}

// Torus around the z axis: vertex (i, j) at angles u = 2 pi i / n (around z), v = 2 pi j / m.
inline Mesh torus(double R, double r, int n, int m) {
  if (!(R > r && r > 0) || n < 3 || m < 3)
    throw std::invalid_argument("torus: need R > r > 0, n >= 3, m >= 3 (got R=" + std::to_string(R) +
                                " r=" + std::to_string(r) + " n=" + std::to_string(n) + " m=" + std::to_string(m) + ")");
  const double pi = 3.14159265358979323846;
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector3i> F;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      double u = 2 * pi * i / n, v = 2 * pi * j / m;
      V.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  auto id = [&](int i, int j) { return ((i % n) * m) + (j % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      F.push_back({a, b, c});
      F.push_back({a, c, d});
    }
  return detail::mesh_from_lists(V, F);
}

// Genus-2 surface: the boundary of a 5 x 3 x 1 slab of unit cells with the cells (1,1) and (3,1)
// removed, each unit split in `resolution` cells per axis; quads split in two, then a few passes of
// uniform smoothing round the corners. Centred at the origin, 5 units wide in x before smoothing.
inline Mesh genus2(int resolution = 2) {
  if (resolution < 1 || resolution > 32) throw std::invalid_argument("genus2: resolution must be in 1..32, got " + std::to_string(resolution));
  const int s = resolution, N[3] = {5 * s, 3 * s, s};
  auto solid = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z < 0 || x >= N[0] || y >= N[1] || z >= N[2]) return false;
    int ux = x / s, uy = y / s;
    return !(uy == 1 && (ux == 1 || ux == 3));
  };
  std::map<std::array<int, 3>, int> ids;
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector3i> F;
  auto vid = [&](std::array<int, 3> p) {
    auto it = ids.find(p);
    if (it != ids.end()) return it->second;
    V.push_back(Eigen::Vector3d(p[0], p[1], p[2]) / s - Eigen::Vector3d(2.5, 1.5, 0.5));
    return ids[p] = int(V.size()) - 1;
  };
  for (int x = 0; x < N[0]; ++x)
    for (int y = 0; y < N[1]; ++y)
      for (int z = 0; z < N[2]; ++z) {
        if (!solid(x, y, z)) continue;
        for (int a = 0; a < 3; ++a)
          for (int dir : {-1, 1}) {
            std::array<int, 3> q = {x, y, z};
            q[size_t(a)] += dir;
            if (solid(q[0], q[1], q[2])) continue;
            // Quad on the cell's side facing `dir` along axis a; axes b, c complete a right-handed
            // frame (e_b x e_c = e_a), so corners (0,0),(1,0),(1,1),(0,1) in (b, c) face +a.
            int b = (a + 1) % 3, c = (a + 2) % 3;
            std::array<int, 3> base = {x, y, z};
            if (dir > 0) base[size_t(a)] += 1;
            int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            int qid[4];
            for (int k = 0; k < 4; ++k) {
              std::array<int, 3> p = base;
              p[size_t(b)] += corner[k][0];
              p[size_t(c)] += corner[k][1];
              qid[k] = vid(p);
            }
            if (dir > 0) {
              F.push_back({qid[0], qid[1], qid[2]});
              F.push_back({qid[0], qid[2], qid[3]});
            } else {
              F.push_back({qid[0], qid[2], qid[1]});
              F.push_back({qid[0], qid[3], qid[2]});
            }
          }
      }
  // Uniform smoothing over the edge graph rounds the voxel corners (few passes: little shrinkage).
  std::vector<std::vector<int>> nbr(V.size());
  for (const auto& f : F)
    for (int k = 0; k < 3; ++k) {
      nbr[size_t(f[k])].push_back(f[(k + 1) % 3]);
      nbr[size_t(f[(k + 1) % 3])].push_back(f[k]);
    }
  for (int it = 0; it < 3; ++it) {
    std::vector<Eigen::Vector3d> W = V;
    for (size_t i = 0; i < V.size(); ++i) {
      Eigen::Vector3d avg = Eigen::Vector3d::Zero();
      for (int j : nbr[i]) avg += V[size_t(j)];
      W[i] = 0.5 * V[i] + 0.5 * avg / double(nbr[i].size());
    }
    V.swap(W);
  }
  return detail::mesh_from_lists(V, F);
}

}  // namespace smf
