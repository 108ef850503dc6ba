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

}  // namespace smf
