#pragma once
// connected_components(F, num_vertices) -> Components: vertices sharing a face are connected.
// Components are numbered 0.. in order of their first face; unreferenced vertices get -1.
#include <Eigen/Core>
#include <numeric>
#include <vector>

namespace smf {

struct Components {
  int count = 0;
  Eigen::VectorXi vertex;  // #V component of each vertex (-1: in no face)
  Eigen::VectorXi face;    // #F component of each face
};

inline Components connected_components(const Eigen::MatrixXi& F, Eigen::Index num_vertices) {
  std::vector<int> parent(static_cast<size_t>(num_vertices));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
    return x;
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 1; k < 3; ++k) {
      int a = find(F(f, 0)), b = find(F(f, k));
      if (a != b) parent[size_t(std::max(a, b))] = std::min(a, b);
    }
  Components c;
  c.vertex = Eigen::VectorXi::Constant(num_vertices, -1);
  c.face.resize(F.rows());
  std::vector<int> label(size_t(num_vertices), -1);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    int root = find(F(f, 0));
    if (label[size_t(root)] < 0) label[size_t(root)] = c.count++;
    c.face[f] = label[size_t(root)];
    for (int k = 0; k < 3; ++k) c.vertex[F(f, k)] = c.face[f];
  }
  return c;
}

}  // namespace smf
