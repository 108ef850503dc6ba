#pragma once
// Linear blend skinning: weights from the skeleton's bones and a solid's interior, and the
// deformation of rest vertices by a posed skeleton.
//
// Weights: a vertex sees a bone when the segment to its nearest bone point stays inside the solid
// (so an inner thigh does not follow the other leg); it weights the bones it sees by inverse
// distance^4, the weights are smoothed over the mesh, cut to the 4 largest and renormalized, so
// each row sums to 1.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "smf/data/synth/pose.hpp"
#include "smf/data/synth/skeleton.hpp"
#include "smf/geom/mesh.hpp"

namespace smf {

// The bones driven by joint j: segments to its children, or for a leaf a stub continuing its
// parent bone by 0.6 of its length.
inline std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> joint_bones(const Skeleton& s, int j) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> bones;
  const Eigen::Vector3d pj = s.joints.row(j).transpose();
  for (int c = 0; c < kSkeletonJoints; ++c)
    if (kSkeletonParents[size_t(c)] == j) bones.emplace_back(pj, s.joints.row(c).transpose());
  if (bones.empty()) {
    const Eigen::Vector3d pp = s.joints.row(kSkeletonParents[size_t(j)]).transpose();
    bones.emplace_back(pj, pj + 0.6 * (pj - pp));
  }
  return bones;
}

// The point of `bones` nearest to x (into q) and its distance.
inline double nearest_bone_point(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& bones, const Eigen::Vector3d& x,
                                 Eigen::Vector3d& q) {
  double best = 1e30;
  for (const auto& b : bones) {
    const Eigen::Vector3d ab = b.second - b.first;
    const double t = std::clamp((x - b.first).dot(ab) / std::max(ab.squaredNorm(), 1e-20), 0.0, 1.0);
    const Eigen::Vector3d p = b.first + t * ab;
    const double dist = (x - p).norm();
    if (dist < best) best = dist, q = p;
  }
  return best;
}

// rest        mesh in the rest pose of `skel`
// inside      solid's field (< 0 inside) for the visibility test; empty: every bone is seen
// returns     #V by 22 weights, rows summing to 1, at most 4 non-zeros per row
inline Eigen::MatrixXd skinning_weights(const Mesh& rest, const Skeleton& skel,
                                        const std::function<double(const Eigen::Vector3d&)>& inside = {},
                                        int smoothing_iterations = 6) {
  const int nv = rest.num_vertices();
  std::array<std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>, kSkeletonJoints> bones;
  for (int j = 0; j < kSkeletonJoints; ++j) bones[size_t(j)] = joint_bones(skel, j);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(nv, kSkeletonJoints);
#pragma omp parallel for schedule(dynamic, 64)
  for (int v = 0; v < nv; ++v) {
    const Eigen::Vector3d x = rest.V.row(v).transpose();
    std::array<double, kSkeletonJoints> d;
    std::array<Eigen::Vector3d, kSkeletonJoints> nearest;
    double dmin = 1e30;
    for (int j = 0; j < kSkeletonJoints; ++j) {
      d[size_t(j)] = nearest_bone_point(bones[size_t(j)], x, nearest[size_t(j)]);
      dmin = std::min(dmin, d[size_t(j)]);
    }
    auto sees = [&](int j) {
      if (!inside) return true;
      // samples strictly between the vertex (skipping the skin itself) and the bone
      for (int s = 1; s <= 8; ++s) {
        const double t = 0.1 + 0.8 * s / 9.0;
        if (inside(x + t * (nearest[size_t(j)] - x)) > 0) return false;
      }
      return true;
    };
    double sum = 0;
    for (int j = 0; j < kSkeletonJoints; ++j) {
      if (d[size_t(j)] > 2.5 * dmin + 1e-9 || !sees(j)) continue;
      const double w = 1.0 / std::pow(std::max(d[size_t(j)], 1e-4), 4);
      W(v, j) = w;
      sum += w;
    }
    if (sum == 0) {  // sees no bone (e.g. the rim of a hole): nearest bone only
      int jmin = 0;
      for (int j = 1; j < kSkeletonJoints; ++j)
        if (d[size_t(j)] < d[size_t(jmin)]) jmin = j;
      W(v, jmin) = sum = 1;
    }
    W.row(v) /= sum;
  }
  // Smooth over the vertex graph (Jacobi: deterministic under OpenMP).
  std::vector<std::vector<int>> nbr(static_cast<size_t>(nv));
  for (int f = 0; f < rest.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      nbr[size_t(rest.F(f, c))].push_back(rest.F(f, (c + 1) % 3));
      nbr[size_t(rest.F(f, (c + 1) % 3))].push_back(rest.F(f, c));
    }
  for (int it = 0; it < smoothing_iterations; ++it) {
    Eigen::MatrixXd S(nv, kSkeletonJoints);
#pragma omp parallel for schedule(static)
    for (int v = 0; v < nv; ++v) {
      Eigen::RowVectorXd m = Eigen::RowVectorXd::Zero(kSkeletonJoints);
      for (int u : nbr[size_t(v)]) m += W.row(u);
      S.row(v) = nbr[size_t(v)].empty() ? Eigen::RowVectorXd(W.row(v)) : Eigen::RowVectorXd(0.5 * W.row(v) + 0.5 * m / double(nbr[size_t(v)].size()));
    }
    W.swap(S);
  }
  // Four largest, renormalized.
  for (int v = 0; v < nv; ++v) {
    std::array<int, kSkeletonJoints> order;
    for (int j = 0; j < kSkeletonJoints; ++j) order[size_t(j)] = j;
    std::partial_sort(order.begin(), order.begin() + 4, order.end(), [&](int a, int b) { return W(v, a) > W(v, b) || (W(v, a) == W(v, b) && a < b); });
    for (int q = 4; q < kSkeletonJoints; ++q) W(v, order[size_t(q)]) = 0;
    W.row(v) /= W.row(v).sum();
  }
  return W;
}

// Rest vertices (#V by 3) deformed by a posed skeleton: sum_j w_vj (R_j (v - r_j) + x_j).
inline Eigen::MatrixXd linear_blend_skinning(const Eigen::MatrixXd& rest_V, const Eigen::MatrixXd& W, const Skeleton& skel,
                                             const PosedSkeleton& posed) {
  if (W.rows() != rest_V.rows() || W.cols() != kSkeletonJoints)
    throw std::invalid_argument("linear_blend_skinning: weights are " + std::to_string(W.rows()) + "x" + std::to_string(W.cols()) +
                                ", expected " + std::to_string(rest_V.rows()) + "x22");
  // Per joint affine map x -> A x + t.
  std::array<Eigen::Vector3d, kSkeletonJoints> t;
  for (int j = 0; j < kSkeletonJoints; ++j)
    t[size_t(j)] = posed.joints.row(j).transpose() - posed.rotation[size_t(j)] * skel.joints.row(j).transpose();
  Eigen::MatrixXd out(rest_V.rows(), 3);
#pragma omp parallel for schedule(static)
  for (Eigen::Index v = 0; v < rest_V.rows(); ++v) {
    const Eigen::Vector3d x = rest_V.row(v).transpose();
    Eigen::Vector3d y = Eigen::Vector3d::Zero();
    for (int j = 0; j < kSkeletonJoints; ++j) {
      const double w = W(v, j);
      if (w != 0) y += w * (posed.rotation[size_t(j)] * x + t[size_t(j)]);
    }
    out.row(v) = y.transpose();
  }
  return out;
}

}  // namespace smf
