#pragma once
// weld_vertices(V, F, tolerance) -> #F by 3 faces in which every group of vertices lying within
// `tolerance` of one another (chained: a within reach of b, b of c) is one vertex, the group's
// lowest index. A surface modelled as pieces whose seams repeat the same positions (legs, torso,
// arms and head as meshes of their own; a mesh split at its texture seams) becomes one connected
// surface. V is not changed (the other vertices of a group are left in no face), and the faces
// keep their order, so an annotation that indexes them still does; a face whose corners weld
// together keeps its place with a repeated corner (zero area).
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace smf {

// V  #V by 3 vertices, F  #F by 3 faces, tolerance >= 0 (0: equal positions only)
inline Eigen::MatrixXi weld_vertices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double tolerance) {
  if (!(tolerance >= 0) || !std::isfinite(tolerance))
    throw std::invalid_argument("weld_vertices: tolerance " + std::to_string(tolerance) + " must be finite and >= 0");
  if (V.cols() != 3 || F.cols() != 3) throw std::invalid_argument("weld_vertices: V and F must have 3 columns");
  if (F.size() && (F.minCoeff() < 0 || F.maxCoeff() >= V.rows()))
    throw std::invalid_argument("weld_vertices: a face index is outside [0, " + std::to_string(V.rows()) + ")");
  if (!V.allFinite()) throw std::invalid_argument("weld_vertices: a vertex is not finite");
  std::vector<int> parent(size_t(V.rows()));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
    return x;
  };
  // cells of the tolerance: a vertex looks for its group in the 27 cells around its own
  const double cell = tolerance > 0 ? tolerance : 1.0;
  auto key = [&](Eigen::Index v, int dx, int dy, int dz) {
    auto at = [&](int axis) { return (long long)std::floor(V(v, axis) / cell); };
    return std::array<long long, 3>{at(0) + dx, at(1) + dy, at(2) + dz};
  };
  std::map<std::array<long long, 3>, std::vector<int>> grid;
  const int reach = tolerance > 0 ? 1 : 0;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dz = -reach; dz <= reach; ++dz) {
          const auto it = grid.find(key(v, dx, dy, dz));
          if (it == grid.end()) continue;
          for (int u : it->second)
            if ((V.row(u) - V.row(v)).norm() <= tolerance) {
              const int a = find(u), b = find(int(v));
              if (a != b) parent[size_t(std::max(a, b))] = std::min(a, b);
            }
        }
    grid[key(v, 0, 0, 0)].push_back(int(v));
  }
  Eigen::MatrixXi W(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) W(f, c) = find(F(f, c));
  return W;
}

}  // namespace smf
