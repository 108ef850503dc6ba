#pragma once
// Per-face normals.
//   face_area_vectors(V, F) -> #F by 3, (v1 - v0) x (v2 - v0): twice the area times the unit normal
//   face_normals(V, F)      -> #F by 3 unit normals (counter-clockwise winding); throws on a
//                              zero-area face, naming it
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <stdexcept>
#include <string>

namespace smf {

// V  #V by 3 positions, F  #F by 3 indices
inline Eigen::MatrixXd face_area_vectors(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::MatrixXd N(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    N.row(f) = (b - a).cross(c - a).transpose();
  }
  return N;
}

inline Eigen::MatrixXd face_normals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::MatrixXd N = face_area_vectors(V, F);
  for (Eigen::Index f = 0; f < N.rows(); ++f) {
    double len = N.row(f).norm();
    if (!(len > 0)) throw std::invalid_argument("face_normals: face " + std::to_string(f) + " has zero area");
    N.row(f) /= len;
  }
  return N;
}

}  // namespace smf
