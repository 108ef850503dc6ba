#pragma once
// joint_from_faces(V, F, faces, prior, ...) -> the joint whose ball under the depth-radius rule
// (depth_radii: radius = scale x the joint's distance to the nearest vertex) takes the given faces,
// the inverse of annotation_from_joints for one keypoint. The generated characters' annotations,
// --auto's and --from's are all made by that rule; reading a keypoint's joint back lets another
// mesh take the same joint by the same rule rather than the faces' shape (annotation_transfer).
//
// How: a grid search about `prior` (2 cm steps to +-16 cm, then 0.5 cm steps to +-2 cm about the
// best; lengths at 1.7 m tall) for the largest area-weighted Jaccard index between the ball's faces
// and `faces`, less 0.01 per cm from the prior: where many joints take the same faces (a cap on the
// back, a single face) the one nearest the prior is kept.
// Cost: about 6000 balls, each O(#V + #F) over the faces and vertices within 45 cm of the prior.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/keypoints/keypoint_annotation.hpp"  // kDepthRadiusScale
#include "smf/geom/face_areas.hpp"
#include "smf/geom/face_centroids.hpp"
#include "smf/geom/winding_number.hpp"

namespace smf {

// A keypoint's faces this close (Jaccard) to one ball of the rule were made by it.
constexpr double kRuleJaccard = 0.8;

struct JointFromFaces {
  Eigen::RowVector3d joint = Eigen::RowVector3d::Zero();
  double jaccard = 0;  // 0..1: 1 when the joint's ball takes exactly `faces` (area-weighted)
};

// V       #V by 3 vertices
// F       #F by 3 faces
// faces   the keypoint's faces (indices into F, not empty)
// prior   where the joint is thought to be (e.g. --auto's joint)
// height  the mesh's height (the search's steps and the prior's pull scale with it)
// used    #V flags: the vertices a depth is measured to (empty: all), as depth_radii
// scale   the rule's radius over depth (character_annotation's)
// solid   where given, only joints inside it (winding number over 1/2) are taken: a point just
//         outside a foot's tip takes the tip's few faces too (smf_v2: ankles and feet read back
//         outside, 3-14 cm from the joint)
inline JointFromFaces joint_from_faces(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<int>& faces,
                                       const Eigen::RowVector3d& prior, double height, const std::vector<char>& used = {},
                                       double scale = kDepthRadiusScale, const WindingNumber* solid = nullptr) {
  if (V.cols() != 3 || F.cols() != 3) throw std::invalid_argument("joint_from_faces: V and F must have 3 columns");
  if (faces.empty()) throw std::invalid_argument("joint_from_faces: no faces");
  if (!(height > 0) || !prior.allFinite()) throw std::invalid_argument("joint_from_faces: height must be > 0 and the prior finite");
  if (!used.empty() && used.size() != size_t(V.rows()))
    throw std::invalid_argument("joint_from_faces: " + std::to_string(used.size()) + " vertex flags for " + std::to_string(V.rows()) + " vertices");
  const double unit = height / 1.7;  // metres at 1.7 m
  const Eigen::MatrixXd C = face_centroids(V, F);
  const Eigen::VectorXd A = face_areas(V, F);
  std::vector<char> in(size_t(F.rows()), 0);
  double in_area = 0;
  for (int f : faces) {
    if (f < 0 || f >= F.rows()) throw std::invalid_argument("joint_from_faces: face " + std::to_string(f) + " outside [0, " + std::to_string(F.rows()) + ")");
    if (!in[size_t(f)]) in[size_t(f)] = 1, in_area += A[f];
  }
  // what a ball about a joint within 18 cm of the prior can reach (radius below 27 cm)
  const double reach2 = std::pow(0.45 * unit, 2);
  std::vector<int> near_faces, near_vertices;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if ((C.row(f) - prior).squaredNorm() < reach2) near_faces.push_back(int(f));
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if ((used.empty() || used[size_t(v)]) && (V.row(v) - prior).squaredNorm() < reach2) near_vertices.push_back(int(v));
  if (near_vertices.empty()) return {prior, 0.0};
  auto jaccard = [&](const Eigen::RowVector3d& j) {
    double d2 = std::numeric_limits<double>::infinity();
    for (int v : near_vertices) d2 = std::min(d2, (V.row(v) - j).squaredNorm());
    const double r2 = std::pow(scale * std::sqrt(d2) + 1e-6 * height, 2);
    double both = 0, ball = 0;
    for (int f : near_faces)
      if ((C.row(f) - j).squaredNorm() <= r2) ball += A[f], both += in[size_t(f)] ? A[f] : 0.0;
    const double either = in_area + ball - both;
    return either > 0 ? both / either : 0.0;
  };
  auto score = [&](const Eigen::RowVector3d& j) { return jaccard(j) - 0.01 * (j - prior).norm() / (0.01 * unit); };
  Eigen::RowVector3d best = prior;
  double best_score = score(prior);
  for (const auto& [step, n] : {std::pair<double, int>{0.02, 8}, {0.005, 4}}) {
    const Eigen::RowVector3d centre = best;
    for (int a = -n; a <= n; ++a)
      for (int b = -n; b <= n; ++b)
        for (int c = -n; c <= n; ++c) {
          const Eigen::RowVector3d j = centre + step * unit * Eigen::RowVector3d(a, b, c);
          const double s = score(j);
          if (s > best_score && (!solid || (*solid)(j.transpose()) > 0.5)) best_score = s, best = j;
        }
  }
  return {best, jaccard(best)};
}

}  // namespace smf
