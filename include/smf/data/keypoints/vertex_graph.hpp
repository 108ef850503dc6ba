#pragma once
// A weighted graph over a mesh's vertices and shortest-path (Dijkstra) distances on it, an
// approximation of geodesic distance that works on any triangle soup:
//   vertex_graph(V, F)              the edges of F, plus, across each pair of faces sharing an edge,
//                                   the straight segment between their two opposite vertices (it
//                                   cuts the zig-zag of edge paths: distances within a few % of
//                                   the geodesic on irregular tessellations), plus one edge per
//                                   join_components pair, so separate components (a detached head,
//                                   a sleeve) are reached through their nearest vertices
//   graph_distances(G, sources)     #V distances from the nearest source (infinity: unreachable,
//                                   e.g. vertices in no face)
#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <map>
#include <queue>
#include <stdexcept>
#include <utility>
#include <vector>

#include "smf/geom/connected_components.hpp"
#include "smf/geom/join_components.hpp"

namespace smf {

struct VertexGraph {
  std::vector<int> start;      // #V + 1 offsets into `to` and `length` (CSR)
  std::vector<int> to;         // neighbour of each directed edge
  std::vector<double> length;  // its length
  int num_vertices() const { return int(start.size()) - 1; }
};

// V  #V by 3 vertices
// F  #F by 3 faces (indices in [0, #V))
inline VertexGraph vertex_graph(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, bool join = true) {
  const int nv = int(V.rows());
  if (F.size() && (F.minCoeff() < 0 || F.maxCoeff() >= nv))
    throw std::invalid_argument("vertex_graph: a face index is outside [0, " + std::to_string(nv) + ")");
  std::vector<std::pair<int, int>> edges;
  edges.reserve(size_t(F.rows()) * 6);
  // undirected edge (a < b) -> the opposite vertices of the faces on it
  std::map<std::pair<int, int>, std::vector<int>> opposite;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3), o = F(f, (c + 2) % 3);
      if (a == b) continue;
      edges.emplace_back(std::min(a, b), std::max(a, b));
      opposite[{std::min(a, b), std::max(a, b)}].push_back(o);
    }
  for (const auto& [e, os] : opposite)
    for (size_t i = 0; i < os.size(); ++i)
      for (size_t j = i + 1; j < os.size(); ++j)
        if (os[i] != os[j]) edges.emplace_back(std::min(os[i], os[j]), std::max(os[i], os[j]));
  if (join && F.rows() > 0) {
    const Components comps = connected_components(F, nv);
    if (comps.count > 1)
      for (const JoinPair& p : join_components(V, F, comps)) edges.emplace_back(std::min(p.i, p.j), std::max(p.i, p.j));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  VertexGraph G;
  G.start.assign(size_t(nv) + 1, 0);
  for (const auto& [a, b] : edges) ++G.start[size_t(a) + 1], ++G.start[size_t(b) + 1];
  for (int v = 0; v < nv; ++v) G.start[size_t(v) + 1] += G.start[size_t(v)];
  G.to.resize(2 * edges.size());
  G.length.resize(2 * edges.size());
  std::vector<int> fill(G.start.begin(), G.start.end() - 1);
  for (const auto& [a, b] : edges) {
    const double l = (V.row(a) - V.row(b)).norm();
    G.to[size_t(fill[size_t(a)])] = b, G.length[size_t(fill[size_t(a)]++)] = l;
    G.to[size_t(fill[size_t(b)])] = a, G.length[size_t(fill[size_t(b)]++)] = l;
  }
  return G;
}

// returns #V distances to the nearest of `sources`
inline Eigen::VectorXd graph_distances(const VertexGraph& G, const std::vector<int>& sources) {
  const int nv = G.num_vertices();
  Eigen::VectorXd d = Eigen::VectorXd::Constant(nv, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  for (int s : sources) {
    if (s < 0 || s >= nv) throw std::invalid_argument("graph_distances: source " + std::to_string(s) + " is not a vertex");
    d[s] = 0, q.push({0.0, s});
  }
  while (!q.empty()) {
    const auto [dv, v] = q.top();
    q.pop();
    if (dv > d[v]) continue;
    for (int e = G.start[size_t(v)]; e < G.start[size_t(v) + 1]; ++e) {
      const int w = G.to[size_t(e)];
      const double nd = dv + G.length[size_t(e)];
      if (nd < d[w]) d[w] = nd, q.push({nd, w});
    }
  }
  return d;
}

}  // namespace smf
