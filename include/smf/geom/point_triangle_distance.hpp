#pragma once
// Squared distance from a point to a triangle (the closest point by Voronoi regions of the
// triangle's vertices, edges and face: Ericson, Real-Time Collision Detection, 5.1.5).
#include <Eigen/Core>
#include <algorithm>

namespace smf {

// p          query point
// a, b, c    the triangle's corners (any winding; a degenerate triangle gives the distance to
//            its longest side's segment or its point)
inline double point_triangle_squared_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                              const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();  // vertex a
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();  // vertex b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) return (p - (a + d1 / (d1 - d3) * ab)).squaredNorm();  // edge ab
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();  // vertex c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) return (p - (a + d2 / (d2 - d6) * ac)).squaredNorm();  // edge ac
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0 && (d4 - d3) + (d5 - d6) > 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).squaredNorm();  // edge bc
  const double sum = va + vb + vc;
  if (!(sum > 0)) {  // degenerate: the nearest of the three sides
    auto segment = [&](const Eigen::Vector3d& s, const Eigen::Vector3d& e) {
      const Eigen::Vector3d d = e - s;
      const double l2 = d.squaredNorm();
      const double t = l2 > 0 ? std::min(1.0, std::max(0.0, d.dot(p - s) / l2)) : 0.0;
      return (p - (s + t * d)).squaredNorm();
    };
    return std::min(segment(a, b), std::min(segment(b, c), segment(c, a)));
  }
  return (p - (a + (vb / sum) * ab + (vc / sum) * ac)).squaredNorm();  // inside the face
}

}  // namespace smf
