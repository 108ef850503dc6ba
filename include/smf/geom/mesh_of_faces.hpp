#pragma once
// The mesh of some of a mesh's faces, with only the vertices they use (validation, the largest
// component, decimation all drop faces and then the vertices no face is left on).
//   Mesh sub = mesh_of_faces(mesh, faces, VertexOrder::input, &vertex_map);
// faces       indices of the faces kept, in their output order
// order       input: the kept vertices in their input order (a mesh the user gave keeps its
//             vertex order); first_use: in the order the kept faces first use them
// vertex_map  (optional) #V: input vertex -> output vertex, -1 where no kept face uses it
#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/geom/mesh.hpp"

namespace smf {

enum class VertexOrder { input, first_use };

inline Mesh mesh_of_faces(const Mesh& mesh, const std::vector<int>& faces, VertexOrder order, std::vector<int>* vertex_map = nullptr) {
  const int nv = mesh.num_vertices();
  std::vector<int> map(size_t(nv), -1);
  int next = 0;
  for (int f : faces) {
    if (f < 0 || f >= mesh.num_faces())
      throw std::out_of_range("mesh_of_faces: face " + std::to_string(f) + " of a mesh of " + std::to_string(mesh.num_faces()));
    for (int k = 0; k < 3; ++k) {
      int& m = map[size_t(mesh.F(f, k))];
      if (m < 0) m = order == VertexOrder::first_use ? next++ : 0;
    }
  }
  if (order == VertexOrder::input)
    for (int& m : map)
      if (m == 0) m = next++;
  Mesh out;
  out.V.resize(next, 3);
  for (int v = 0; v < nv; ++v)
    if (map[size_t(v)] >= 0) out.V.row(map[size_t(v)]) = mesh.V.row(v);
  out.F.resize(Eigen::Index(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k) out.F(Eigen::Index(i), k) = map[size_t(mesh.F(faces[i], k))];
  if (vertex_map) *vertex_map = std::move(map);
  return out;
}

}  // namespace smf
