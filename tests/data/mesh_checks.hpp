#pragma once
// Test helpers: topological checks of a closed triangle mesh.
#include <Eigen/Core>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "smf/geom/mesh.hpp"

namespace smf_test {

struct MeshReport {
  bool edges_ok = true;       // every directed edge once, each with its reverse: closed, consistently wound
  bool vertices_ok = true;    // each vertex's faces form one fan (vertex-manifold)
  int components = 0;
  int degenerate = 0;         // faces with area below 1e-12 m^2
  double volume = 0;          // signed; > 0 when wound outward
  int euler = 0;              // V - E + F
  std::string problem;
};

inline MeshReport check_mesh(const smf::Mesh& m) {
  MeshReport r;
  std::map<std::pair<int, int>, int> directed;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) ++directed[{m.F(f, c), m.F(f, (c + 1) % 3)}];
  for (const auto& [e, n] : directed)
    if (n != 1 || !directed.count({e.second, e.first})) {
      r.edges_ok = false;
      r.problem = "edge " + std::to_string(e.first) + "-" + std::to_string(e.second);
      break;
    }
  // Fans: walk around each vertex through its faces' edges.
  std::vector<std::map<int, int>> next(size_t(m.num_vertices()));  // at v: a -> b for face (v, a, b)
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) next[size_t(m.F(f, c))][m.F(f, (c + 1) % 3)] = m.F(f, (c + 2) % 3);
  for (int v = 0; v < m.num_vertices() && r.vertices_ok; ++v) {
    const auto& nx = next[size_t(v)];
    if (nx.empty()) { r.vertices_ok = false; r.problem = "unused vertex"; break; }
    int a = nx.begin()->first, steps = 0;
    do {
      auto it = nx.find(a);
      if (it == nx.end()) { r.vertices_ok = false; break; }
      a = it->second;
      ++steps;
    } while (a != nx.begin()->first && steps <= int(nx.size()));
    if (steps != int(nx.size())) { r.vertices_ok = false; r.problem = "vertex " + std::to_string(v) + " not a single fan"; }
  }
  std::vector<int> parent(size_t(m.num_vertices()));
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = int(i);
  std::function<int(int)> find = [&](int x) { return parent[size_t(x)] == x ? x : parent[size_t(x)] = find(parent[size_t(x)]); };
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 1; c < 3; ++c) parent[size_t(find(m.F(f, c)))] = find(m.F(f, 0));
  std::set<int> roots;
  for (int v = 0; v < m.num_vertices(); ++v) roots.insert(find(v));
  r.components = int(roots.size());
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    if (0.5 * (b - a).cross(c - a).norm() < 1e-12) ++r.degenerate;
    r.volume += a.dot(b.cross(c)) / 6.0;
  }
  r.euler = m.num_vertices() - int(directed.size() / 2) + m.num_faces();
  return r;
}

}  // namespace smf_test
