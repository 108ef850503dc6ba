#pragma once
// Winding of each connected component.
//   orientation(V, F, comps) -> per component: whether it is closed (every edge in exactly two
//       faces), how many edges are wound inconsistently (used twice in the same direction, or in
//       more than two faces), and its signed volume (positive when wound outward).
//   orient_outward(V, F, comps) flips, in place, every closed and consistently wound component of
//       negative volume (e.g. Quake II MD2 files are wound inward) and returns the flipped ids.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "smf/geom/connected_components.hpp"

namespace smf {

struct ComponentOrientation {
  bool closed = true;
  int inconsistent_edges = 0;
  double signed_volume = 0;
};

inline std::vector<ComponentOrientation> orientation(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Components& comps) {
  std::vector<ComponentOrientation> out(static_cast<size_t>(comps.count));
  // undirected edge -> (uses a->b with a < b, uses b->a)
  std::map<std::pair<int, int>, std::pair<int, int>> uses;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    out[size_t(comps.face[f])].signed_volume += a.dot(b.cross(c)) / 6.0;
    for (int k = 0; k < 3; ++k) {
      int i = F(f, k), j = F(f, (k + 1) % 3);
      auto& u = uses[{std::min(i, j), std::max(i, j)}];
      (i < j ? u.first : u.second) += 1;
    }
  }
  for (const auto& [edge, u] : uses) {
    auto& o = out[size_t(comps.vertex[edge.first])];
    if (u.first + u.second != 2) o.closed = false;
    if (u.first > 1 || u.second > 1) ++o.inconsistent_edges;
  }
  return out;
}

inline std::vector<int> orient_outward(const Eigen::MatrixXd& V, Eigen::MatrixXi& F, const Components& comps) {
  std::vector<ComponentOrientation> o = orientation(V, F, comps);
  std::vector<int> flipped;
  for (int c = 0; c < comps.count; ++c)
    if (o[size_t(c)].closed && o[size_t(c)].inconsistent_edges == 0 && o[size_t(c)].signed_volume < 0) flipped.push_back(c);
  if (flipped.empty()) return flipped;
  std::vector<char> flip(size_t(comps.count), 0);
  for (int c : flipped) flip[size_t(c)] = 1;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (flip[size_t(comps.face[f])]) std::swap(F(f, 1), F(f, 2));
  return flipped;
}

}  // namespace smf
