#pragma once
// A triangle mesh: the one geometry type every layer shares.
#include <Eigen/Core>

namespace smf {

struct Mesh {
  Eigen::MatrixXd V;  // #V by 3 vertex positions
  Eigen::MatrixXi F;  // #F by 3 vertex indices per face (counter-clockwise seen from outside)

  int num_vertices() const { return int(V.rows()); }
  int num_faces() const { return int(F.rows()); }
};

// The extent of points P (#P by 3, Y up) along Y: a character's height; 0 for no points.
template <class Derived>
double mesh_height(const Eigen::MatrixBase<Derived>& P) {
  return P.rows() == 0 ? 0.0 : P.col(1).maxCoeff() - P.col(1).minCoeff();
}

}  // namespace smf
