#pragma once
// contour_centroid(V, F, field, value, face_mask) -> the iso-line {field = value} of a per-vertex
// scalar field (linear on each face), as its length and its length-weighted centroid: the centre
// of a cross-section, independent of how finely it is tessellated. With field = a coordinate it
// is a plane slice (the centre of a leg at a height); with field = a distance from a point it is
// a ring around a limb at that distance from its tip.
#include <Eigen/Core>
#include <stdexcept>
#include <vector>

namespace smf {

struct Contour {
  double length = 0;                                            // total length of the iso-line
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();     // length-weighted mean point
  Eigen::RowVector3d lo = Eigen::RowVector3d::Zero(), hi = lo;  // its bounding box (when length > 0)
};

// V          #V by 3 vertices
// F          #F by 3 faces
// field      #V values
// face_mask  #F flags (only faces with a non-zero flag count), or empty: every face
inline Contour contour_centroid(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXd& field,
                                double value, const std::vector<char>& face_mask = {}) {
  if (field.size() != V.rows()) throw std::invalid_argument("contour_centroid: field needs one value per vertex");
  if (!face_mask.empty() && face_mask.size() != size_t(F.rows()))
    throw std::invalid_argument("contour_centroid: face_mask needs one flag per face");
  Contour c;
  Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
  bool first = true;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (!face_mask.empty() && !face_mask[size_t(f)]) continue;
    Eigen::RowVector3d p[2];
    int n = 0;
    for (int e = 0; e < 3 && n < 2; ++e) {
      const int a = F(f, e), b = F(f, (e + 1) % 3);
      const double fa = field[a] - value, fb = field[b] - value;
      if ((fa >= 0) == (fb >= 0)) continue;
      const double t = fa / (fa - fb);
      p[n++] = (1 - t) * V.row(a) + t * V.row(b);
    }
    if (n < 2) continue;
    const double l = (p[1] - p[0]).norm();
    c.length += l;
    sum += 0.5 * l * (p[0] + p[1]);
    for (int i = 0; i < 2; ++i) {
      c.lo = first ? p[i] : c.lo.cwiseMin(p[i]);
      c.hi = first ? p[i] : c.hi.cwiseMax(p[i]);
      first = false;
    }
  }
  if (c.length > 0) c.centroid = sum / c.length;
  return c;
}

}  // namespace smf
