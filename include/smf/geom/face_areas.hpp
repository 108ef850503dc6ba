#pragma once
// face_areas(V, F) -> #F vector of triangle areas.
#include "smf/geom/face_normals.hpp"

namespace smf {

inline Eigen::VectorXd face_areas(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  return 0.5 * face_area_vectors(V, F).rowwise().norm();
}

}  // namespace smf
