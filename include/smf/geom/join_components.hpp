#pragma once
// join_components(V, F) -> the pairs that tie a mesh's connected components together in the
// Poisson system (DESIGN.md, "Poisson"): a spanning tree over the components (Prim, from the
// largest), each edge the nearest pair of rest vertices (i in the tree, j joining it).
// For each pair the rest offset d0 = x0_i - x0_j is written as d0 = sum_k P_k u_k over the faces k
// around i and j (P_k = I - n_k n_k^T, u the least-norm solution), so the posed offset is predicted
// by sum_k J_k u_k: linear in the Jacobians, and exact for every affine pose J_k = A P_k (rigid
// included), because the Jacobians of a pose carry no information along a face's normal but the
// faces around i and j together span all directions (unless they are all parallel).
// Cost: O(#V * #V) distance tests in the worst case (two equal halves), once per rest mesh.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <vector>

#include "smf/geom/connected_components.hpp"
#include "smf/geom/face_normals.hpp"
#include "smf/tensor/parallel.hpp"

namespace smf {

struct JoinPair {
  int i = -1, j = -1;             // vertex in the tree, vertex of the component it joins
  std::vector<int> faces;         // faces around i and j
  std::vector<Eigen::Vector3d> u; // x_i - x_j is predicted by sum_k J_faces[k] u[k]
};

inline std::vector<JoinPair> join_components(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Components& comps) {
  std::vector<JoinPair> pairs;
  if (comps.count <= 1) return pairs;
  const Eigen::Index nv = V.rows();
  std::vector<std::vector<int>> members(static_cast<size_t>(comps.count));
  for (Eigen::Index v = 0; v < nv; ++v)
    if (comps.vertex[v] >= 0) members[size_t(comps.vertex[v])].push_back(int(v));
  std::vector<std::vector<int>> vertex_faces(static_cast<size_t>(nv));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) vertex_faces[size_t(F(f, k))].push_back(int(f));
  const Eigen::MatrixXd N = face_normals(V, F);

  // Prim over components: best[v] = squared distance from v to the tree, partner[v] its tree vertex.
  std::vector<char> in_tree(size_t(comps.count), 0);
  std::vector<double> best(size_t(nv), std::numeric_limits<double>::infinity());
  std::vector<int> partner(size_t(nv), -1);
  auto add = [&](int c) {
    in_tree[size_t(c)] = 1;
    const std::vector<int>& A = members[size_t(c)];
    parallel_for(nv, int64_t(A.size()), [&](int64_t v) {
      const int cv = comps.vertex[v];
      if (cv < 0 || in_tree[size_t(cv)]) return;
      for (int a : A) {
        const double d = (V.row(a) - V.row(v)).squaredNorm();
        if (d < best[size_t(v)]) best[size_t(v)] = d, partner[size_t(v)] = int(a);
      }
    });
  };
  int largest = 0;
  for (int c = 1; c < comps.count; ++c)
    if (members[size_t(c)].size() > members[size_t(largest)].size()) largest = c;
  add(largest);
  for (int step = 1; step < comps.count; ++step) {
    int j = -1;
    for (Eigen::Index v = 0; v < nv; ++v) {
      const int cv = comps.vertex[v];
      if (cv >= 0 && !in_tree[size_t(cv)] && (j < 0 || best[size_t(v)] < best[size_t(j)])) j = int(v);
    }
    JoinPair p;
    p.i = partner[size_t(j)];
    p.j = j;
    for (int v : {p.i, p.j}) p.faces.insert(p.faces.end(), vertex_faces[size_t(v)].begin(), vertex_faces[size_t(v)].end());
    // Least-norm u with sum_k P_k u_k = d0: u_k = P_k S^+ d0, S = sum_k P_k = m I - sum_k n_k n_k^T.
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (int f : p.faces) {
      Eigen::Vector3d n = N.row(f).transpose();
      S += Eigen::Matrix3d::Identity() - n * n.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
    Eigen::Vector3d inv = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
      if (es.eigenvalues()[k] > 1e-9 * es.eigenvalues().maxCoeff()) inv[k] = 1.0 / es.eigenvalues()[k];
    const Eigen::Vector3d d0 = (V.row(p.i) - V.row(p.j)).transpose();
    const Eigen::Vector3d s = es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose() * d0;
    for (int f : p.faces) {
      Eigen::Vector3d n = N.row(f).transpose();
      p.u.push_back(s - n * n.dot(s));
    }
    pairs.push_back(std::move(p));
    add(comps.vertex[j]);
  }
  return pairs;
}

}  // namespace smf
