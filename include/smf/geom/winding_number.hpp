#pragma once
// Generalized winding number of a triangle mesh (Jacobson et al. 2013): w(p) = sum over faces of
// the solid angle the face subtends at p, / 4 pi. About 1 inside a closed outward-wound surface,
// 0 outside, and it degrades gracefully where the surface is open (seams, an open neck) or made
// of several overlapping parts (>= 1 inside any of them): "is p inside the body" for an artist's
// mesh that is no solid.
//   WindingNumber wn(V, F);   wn(p) -> w(p)
// Fast for many queries (Barnes-Hut, as Barill et al. 2018 to first order): a tree over the faces,
// and a cluster far from p (distance > accuracy x its radius) counts as a dipole, its summed
// area vector at its area centroid; near ones exactly. At the default accuracy 4 the error is
// below 0.02 anywhere (tests/geom/winding_number.cpp), far within what an inside test (w > 1/2) needs.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace smf {

// The solid angle of triangle (a, b, c) at the origin (Van Oosterom & Strackee), signed: positive
// seen from behind (the side its normal (b - a) x (c - a) points away from).
inline double triangle_solid_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
  return 2 * std::atan2(num, den);
}

class WindingNumber {
 public:
  // V  #V by 3 vertices, F  #F by 3 faces; accuracy  the far-field ratio (larger: more exact)
  WindingNumber(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double accuracy = 4) : V_(V), F_(F), beta_(accuracy) {
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int c = 0; c < 3; ++c)
        if (F(f, c) < 0 || F(f, c) >= V.rows())
          throw std::invalid_argument("WindingNumber: face " + std::to_string(f) + " names vertex " + std::to_string(F(f, c)) + " of " +
                                      std::to_string(V.rows()));
    order_.resize(size_t(F.rows()));
    std::iota(order_.begin(), order_.end(), 0);
    if (F.rows() > 0) build(0, int(F.rows()));
  }

  double operator()(const Eigen::Vector3d& p) const {
    if (nodes_.empty()) return 0;
    double omega = 0;
    std::vector<int> stack{0};
    while (!stack.empty()) {
      const Node& n = nodes_[size_t(stack.back())];
      stack.pop_back();
      const Eigen::Vector3d d = n.centre - p;
      const double r = d.norm();
      if (r > beta_ * n.radius) {  // far: a dipole, the solid angle of a small patch
        omega += n.area_vector.dot(d) / (r * r * r);
      } else if (n.left < 0) {  // a near leaf: exactly
        for (int i = n.begin; i < n.end; ++i) {
          const int f = order_[size_t(i)];
          omega += triangle_solid_angle(V_.row(F_(f, 0)).transpose() - p, V_.row(F_(f, 1)).transpose() - p, V_.row(F_(f, 2)).transpose() - p);
        }
      } else {
        stack.push_back(n.left), stack.push_back(n.right);
      }
    }
    return omega / (4 * M_PI);
  }

 private:
  struct Node {
    Eigen::Vector3d centre, area_vector;  // area-weighted centroid; sum of (b - a) x (c - a) / 2
    double radius = 0;                    // of the ball about centre holding every vertex of the cluster
    int begin = 0, end = 0, left = -1, right = -1;
  };
  static constexpr int kLeafFaces = 8;

  int build(int begin, int end) {
    const int id = int(nodes_.size());
    nodes_.push_back(Node{});
    Eigen::Vector3d centre = Eigen::Vector3d::Zero(), area_vector = Eigen::Vector3d::Zero(), lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    double area = 0;
    for (int i = begin; i < end; ++i) {
      const int f = order_[size_t(i)];
      const Eigen::Vector3d a = V_.row(F_(f, 0)).transpose(), b = V_.row(F_(f, 1)).transpose(), c = V_.row(F_(f, 2)).transpose();
      const Eigen::Vector3d n = 0.5 * (b - a).cross(c - a), m = (a + b + c) / 3;
      area_vector += n, area += n.norm(), centre += n.norm() * m;
      lo = lo.cwiseMin(m), hi = hi.cwiseMax(m);
    }
    centre = area > 0 ? Eigen::Vector3d(centre / area) : Eigen::Vector3d(0.5 * (lo + hi));
    double radius = 0;
    for (int i = begin; i < end; ++i)
      for (int c = 0; c < 3; ++c) radius = std::max(radius, (V_.row(F_(order_[size_t(i)], c)).transpose() - centre).norm());
    Node& n = nodes_[size_t(id)];
    n.centre = centre, n.area_vector = area_vector, n.radius = radius, n.begin = begin, n.end = end;
    if (end - begin > kLeafFaces) {  // split at the median face centroid along the widest axis
      int axis = 0;
      (hi - lo).maxCoeff(&axis);
      const int mid = (begin + end) / 2;
      auto key = [&](int f) { return V_(F_(f, 0), axis) + V_(F_(f, 1), axis) + V_(F_(f, 2), axis); };
      std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](int x, int y) { return key(x) < key(y); });
      const int left = build(begin, mid), right = build(mid, end);
      nodes_[size_t(id)].left = left, nodes_[size_t(id)].right = right;
    }
    return id;
  }

  Eigen::MatrixXd V_;
  Eigen::MatrixXi F_;
  double beta_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace smf
