#pragma once
// Test meshes and poses (joined components, smooth and rigid deformations) and checks of a mesh
// (Euler characteristic, closed-mesh topology).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "smf/geom/connected_components.hpp"
#include "smf/geom/mesh.hpp"

namespace smf::test {

// b's vertices and faces after a's: one mesh of two components.
inline smf::Mesh join_meshes(const smf::Mesh& a, const smf::Mesh& b) {
  smf::Mesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + int(a.V.rows())).matrix();
  return m;
}

// V - E + F
inline int euler_characteristic(const smf::Mesh& m) {
  std::set<std::pair<int, int>> edges;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  return int(m.V.rows()) - int(edges.size()) + int(m.F.rows());
}

// A smooth non-rigid deformation: a twist about z plus a bend, no symmetry.
inline Eigen::MatrixXd smooth_pose(const Eigen::MatrixXd& V) {
  Eigen::MatrixXd X(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    double x = V(i, 0), y = V(i, 1), z = V(i, 2), a = 0.4 * z + 0.1 * x;
    X(i, 0) = std::cos(a) * x - std::sin(a) * y + 0.1 * z * z;
    X(i, 1) = std::sin(a) * x + std::cos(a) * y;
    X(i, 2) = 1.2 * z + 0.05 * x * y;
  }
  return X;
}

// A rigid motion: rotation about a skew axis and a translation.
inline Eigen::MatrixXd rigid_pose(const Eigen::MatrixXd& V) {
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return (V * R.transpose()).rowwise() + Eigen::RowVector3d(0.3, -1.2, 2.0);
}

inline Eigen::MatrixXd centred(const Eigen::MatrixXd& X) { return X.rowwise() - X.colwise().mean(); }

// Sums of V's coordinates, plain and weighted by the vertex index: equal for the same mesh in the
// same vertex order, to rounding, whatever compiler built it (a golden value for a generator).
inline std::pair<double, double> vertex_sums(const Eigen::MatrixXd& V) {
  double plain = 0, indexed = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i) plain += V.row(i).sum(), indexed += double(i) * V.row(i).sum();
  return {plain, indexed};
}

// Topological checks of a closed triangle mesh.
struct TopologyReport {
  bool edges_ok = true;       // every directed edge once, each with its reverse: closed, consistently wound
  bool vertices_ok = true;    // each vertex's faces form one fan (vertex-manifold)
  int components = 0;
  int degenerate = 0;         // faces with area below 1e-12 m^2
  double volume = 0;          // signed; > 0 when wound outward
  int euler = 0;              // V - E + F
  std::string problem;
};

inline TopologyReport check_mesh(const smf::Mesh& m) {
  TopologyReport r;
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
  r.components = smf::connected_components(m.F, m.V.rows()).count;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    if (0.5 * (b - a).cross(c - a).norm() < 1e-12) ++r.degenerate;
    r.volume += a.dot(b.cross(c)) / 6.0;
  }
  r.euler = euler_characteristic(m);
  return r;
}

}  // namespace smf::test
