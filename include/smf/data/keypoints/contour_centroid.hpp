#pragma once
// contour_centroid(V, F, field, value, face_mask) -> the iso-line {field = value} of a per-vertex
// scalar field (linear on each face), as its length and its length-weighted centroid: the centre
// of a cross-section, independent of how finely it is tessellated. With field = a coordinate it
// is a plane slice (the centre of a leg at a height); with field = a distance from a point it is
// a ring around a limb at that distance from its tip.
// contour_loops(V, F, field, value, face_mask) -> the same iso-line split into its connected
// loops, one Contour each (a slice of the trunk apart from the slice of an arm hanging beside it).
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace smf {

struct Contour {
  double length = 0;                                            // total length of the iso-line
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();     // length-weighted mean point
  Eigen::RowVector3d lo = Eigen::RowVector3d::Zero(), hi = lo;  // its bounding box (when length > 0)
  int segments = 0;                                             // one per face crossed

  // Adds the segment p0-p1, or a finished piece of another iso-line (centroid holds the
  // length-weighted sum until finish()).
  void add(const Eigen::RowVector3d& p0, const Eigen::RowVector3d& p1) {
    const double l = (p1 - p0).norm();
    grow(p0.cwiseMin(p1), p0.cwiseMax(p1));
    ++segments, length += l;
    centroid += 0.5 * l * (p0 + p1);
  }
  void add(const Contour& piece) {
    if (!piece.segments) return;
    grow(piece.lo, piece.hi);
    segments += piece.segments, length += piece.length;
    centroid += piece.length * piece.centroid;
  }
  void finish() { centroid = length > 0 ? Eigen::RowVector3d(centroid / length) : Eigen::RowVector3d::Zero(); }

 private:
  void grow(const Eigen::RowVector3d& box_lo, const Eigen::RowVector3d& box_hi) {
    lo = segments ? Eigen::RowVector3d(lo.cwiseMin(box_lo)) : box_lo;
    hi = segments ? Eigen::RowVector3d(hi.cwiseMax(box_hi)) : box_hi;
  }
};

namespace contour_detail {

inline void check_arguments(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXd& field,
                            const std::vector<char>& face_mask) {
  if (field.size() != V.rows()) throw std::invalid_argument("contour_centroid: field needs one value per vertex");
  if (!face_mask.empty() && face_mask.size() != size_t(F.rows()))
    throw std::invalid_argument("contour_centroid: face_mask needs one flag per face");
}

// Calls segment(f, p0, p1, edge0, edge1) for each face f the iso-line crosses, the edges as keys
// a * #V + b (a < b) of the mesh edges the segment's ends lie on.
template <class Segment>
void for_each_segment(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXd& field, double value, Segment segment) {
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Eigen::RowVector3d p[2];
    int64_t edge[2];
    int n = 0;
    for (int e = 0; e < 3 && n < 2; ++e) {
      const int a = F(f, e), b = F(f, (e + 1) % 3);
      const double fa = field[a] - value, fb = field[b] - value;
      if ((fa >= 0) == (fb >= 0)) continue;
      const double t = fa / (fa - fb);
      p[n] = (1 - t) * V.row(a) + t * V.row(b);
      edge[n++] = int64_t(std::min(a, b)) * V.rows() + std::max(a, b);
    }
    if (n == 2) segment(f, p[0], p[1], edge[0], edge[1]);
  }
}

}  // namespace contour_detail

// V          #V by 3 vertices
// F          #F by 3 faces
// field      #V values
// face_mask  #F flags (only faces with a non-zero flag count), or empty: every face
inline Contour contour_centroid(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXd& field,
                                double value, const std::vector<char>& face_mask = {}) {
  contour_detail::check_arguments(V, F, field, face_mask);
  Contour c;
  contour_detail::for_each_segment(V, F, field, value, [&](Eigen::Index f, const Eigen::RowVector3d& p0, const Eigen::RowVector3d& p1, int64_t, int64_t) {
    if (face_mask.empty() || face_mask[size_t(f)]) c.add(p0, p1);
  });
  c.finish();
  return c;
}

// The arguments as contour_centroid's -> one Contour per connected piece of the whole iso-line
// (segments that share a mesh edge are joined, over every face: a mask that cuts a loop open does
// not split it), each measured over its masked faces; pieces with none are left out. In the order
// their first faces come in F.
inline std::vector<Contour> contour_loops(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXd& field,
                                          double value, const std::vector<char>& face_mask = {}) {
  contour_detail::check_arguments(V, F, field, face_mask);
  struct Segment {
    Eigen::RowVector3d p0, p1;
    bool counted;
  };
  std::vector<Segment> seg;
  std::vector<int> parent;
  std::unordered_map<int64_t, int> on_edge;  // mesh edge -> a segment ending on it
  auto root = [&](int i) {
    while (parent[size_t(i)] != i) i = parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
    return i;
  };
  contour_detail::for_each_segment(V, F, field, value,
                                   [&](Eigen::Index f, const Eigen::RowVector3d& p0, const Eigen::RowVector3d& p1, int64_t e0, int64_t e1) {
                                     const int s = int(seg.size());
                                     seg.push_back({p0, p1, face_mask.empty() || face_mask[size_t(f)]});
                                     parent.push_back(s);
                                     for (int64_t e : {e0, e1}) {
                                       const auto [it, fresh] = on_edge.emplace(e, s);
                                       if (!fresh) parent[size_t(root(s))] = root(it->second);
                                     }
                                   });
  std::vector<Contour> loops;
  std::unordered_map<int, size_t> loop_of;  // root segment -> its loop
  for (int s = 0; s < int(seg.size()); ++s) {
    if (!seg[size_t(s)].counted) continue;
    const auto [it, fresh] = loop_of.emplace(root(s), loops.size());
    if (fresh) loops.emplace_back();
    loops[it->second].add(seg[size_t(s)].p0, seg[size_t(s)].p1);
  }
  for (Contour& c : loops) c.finish();
  return loops;
}

}  // namespace smf
