#pragma once
// Helpers shared by the geom tests.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "smf/geom/mesh.hpp"

namespace smf_test {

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

}  // namespace smf_test
