#pragma once
// Keep only the largest connected component of a mesh (faces joined through shared vertices) and
// drop the vertices no face uses (in the order its faces first use them). Of two equally large
// components, the one with the lower-numbered first face.
#include <Eigen/Core>
#include <vector>

#include "smf/geom/connected_components.hpp"
#include "smf/geom/mesh.hpp"
#include "smf/geom/mesh_of_faces.hpp"

namespace smf {

inline Mesh largest_component(const Mesh& m) {
  const Components c = connected_components(m.F, m.V.rows());
  std::vector<int> count(size_t(c.count), 0);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) ++count[size_t(c.face[f])];
  int best = 0;
  for (int k = 1; k < c.count; ++k)
    if (count[size_t(k)] > count[size_t(best)]) best = k;
  std::vector<int> faces;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    if (c.face[f] == best) faces.push_back(int(f));
  return mesh_of_faces(m, faces, VertexOrder::first_use);
}

}  // namespace smf
