#pragma once
// Winding of each connected component.
//   orientation(V, F, comps) -> per component: whether it is closed (every edge in exactly two
//       faces), its edge and boundary-edge counts, how many edges are wound inconsistently (used
//       twice in the same direction, or in more than two faces), and its signed volume about its
//       vertex centroid (positive when wound outward).
//   orient_outward(V, F, comps) flips, in place, every consistently wound component of negative
//       volume that is closed or nearly so, and returns the flipped ids. Nearly closed: boundary
//       edges at most 5% of its edges, or holes small next to the surface (the faces' vector areas,
//       which sum to zero on a closed surface, sum to at most 10% of the area: a body with open neck,
//       wrists and ankles, as artist meshes and Quake II MD2 files often are; a hemisphere's is 50%).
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
  int edges = 0, boundary_edges = 0;
  int inconsistent_edges = 0;
  double signed_volume = 0;
  double area = 0;               // sum of the faces' areas
  Eigen::Vector3d vector_area = Eigen::Vector3d::Zero();  // sum of their area vectors (0 when closed)
  bool nearly_closed() const { return closed || boundary_edges * 20 <= edges || vector_area.norm() <= 0.1 * area; }
};

inline std::vector<ComponentOrientation> orientation(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Components& comps) {
  std::vector<ComponentOrientation> out(static_cast<size_t>(comps.count));
  // undirected edge -> (uses a->b with a < b, uses b->a)
  std::map<std::pair<int, int>, std::pair<int, int>> uses;
  std::vector<Eigen::Vector3d> centre(out.size(), Eigen::Vector3d::Zero());
  std::vector<int> count(out.size(), 0);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (comps.vertex[v] >= 0) centre[size_t(comps.vertex[v])] += V.row(v).transpose(), ++count[size_t(comps.vertex[v])];
  for (size_t c = 0; c < out.size(); ++c) centre[c] /= double(std::max(1, count[c]));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d& o = centre[size_t(comps.face[f])];
    Eigen::Vector3d a = V.row(F(f, 0)).transpose() - o, b = V.row(F(f, 1)).transpose() - o, c = V.row(F(f, 2)).transpose() - o;
    ComponentOrientation& oc = out[size_t(comps.face[f])];
    oc.signed_volume += a.dot(b.cross(c)) / 6.0;
    const Eigen::Vector3d n = (b - a).cross(c - a) / 2.0;
    oc.vector_area += n, oc.area += n.norm();
    for (int k = 0; k < 3; ++k) {
      int i = F(f, k), j = F(f, (k + 1) % 3);
      auto& u = uses[{std::min(i, j), std::max(i, j)}];
      (i < j ? u.first : u.second) += 1;
    }
  }
  for (const auto& [edge, u] : uses) {
    auto& o = out[size_t(comps.vertex[edge.first])];
    ++o.edges;
    if (u.first + u.second == 1) ++o.boundary_edges;
    if (u.first + u.second != 2) o.closed = false;
    if (u.first > 1 || u.second > 1) ++o.inconsistent_edges;
  }
  return out;
}

inline std::vector<int> orient_outward(const Eigen::MatrixXd& V, Eigen::MatrixXi& F, const Components& comps) {
  std::vector<ComponentOrientation> o = orientation(V, F, comps);
  std::vector<int> flipped;
  for (int c = 0; c < comps.count; ++c)
    if (o[size_t(c)].nearly_closed() && o[size_t(c)].inconsistent_edges == 0 && o[size_t(c)].signed_volume < 0) flipped.push_back(c);
  if (flipped.empty()) return flipped;
  std::vector<char> flip(size_t(comps.count), 0);
  for (int c : flipped) flip[size_t(c)] = 1;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (flip[size_t(comps.face[f])]) std::swap(F(f, 1), F(f, 2));
  return flipped;
}

}  // namespace smf
