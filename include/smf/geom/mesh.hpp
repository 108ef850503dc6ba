#pragma once
// A triangle mesh: the one geometry type every layer shares.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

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

// How tall points P (#P by 3) are along Y for their width across X and Z; below kLyingDown a mesh
// lies down (Z up, as some tools export) rather than stands; 1 for no points or no width.
template <class Derived>
double upright_ratio(const Eigen::MatrixBase<Derived>& P) {
  if (P.rows() == 0) return 1.0;
  const Eigen::RowVector3d extent = P.colwise().maxCoeff() - P.colwise().minCoeff();
  const double across = std::max(extent.x(), extent.z());
  return across > 0 ? extent.y() / across : 1.0;
}
constexpr double kLyingDown = 0.5;

// For an error message about points P: "" where they stand, else e.g. "the mesh is 33% as tall
// along Y as it is wide: is it lying down? Rotate it so that Y is up" (`what` names them).
template <class Derived>
std::string lying_down_note(const Eigen::MatrixBase<Derived>& P, const std::string& what = "the mesh") {
  const double upright = upright_ratio(P);
  if (upright >= kLyingDown) return "";
  return what + " is " + std::to_string(int(std::lround(100 * upright))) +
         "% as tall along Y as it is wide: is it lying down? Rotate it so that Y is up";
}

}  // namespace smf
