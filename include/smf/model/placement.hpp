#pragma once
// KeypointPlacement: where a centred Poisson solution goes in the world (DESIGN.md, "Placement").
// The anchor of a pose is the mean, over the K keypoints, of the mean centroid of each keypoint's
// annotated faces. Two ways to place frame t (X_t + tau_t):
//   absolute (default): anchor(X_t + tau_t) = mean_k gamma_t,k
//     the anchor sits on the keypoints' mean. Exact for keypoints measured on the target itself
//     (the data sets' keypoints are those face centroids), and a mocap skeleton's joints lie inside
//     the faces annotated around them, so the character goes where the skeleton goes.
//   relative: anchor(X_t + tau_t) = anchor(rest) + mean_k (gamma_t,k - gamma_0,k)
//     frame 0 stays where the rest mesh is; for keypoints in a frame unrelated to the mesh (pixels).
//     Off by the keypoints' mean shift between the rest pose and frame 0: measured 0.4-33 cm on
//     the generated data set, whose first frames are not the rest pose.
// With 2D input (x, y) the motion says nothing about depth: the anchor keeps its rest depth (z).
//   KeypointPlacement p(rest, annotation, D, Placement::absolute);
//   p.anchor(X)                         -> 1 by 3, X #V by 3 (any Eigen expression)
//   p.translation(X, gamma_t, gamma_0)  -> 1 by 3 tau_t; gamma_* point at K * D values
//   p.place(X, gamma_t, gamma_0)        -> X + tau_t
// The anchor is a fixed weighted sum of vertices (precomputed), so it costs a few hundred flops.
#include <Eigen/Core>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/geom/mesh.hpp"

namespace smf {

enum class Placement { absolute, relative };

inline Placement parse_placement(const std::string& name) {
  if (name == "absolute") return Placement::absolute;
  if (name == "relative") return Placement::relative;
  throw std::invalid_argument("placement must be 'absolute' or 'relative', got '" + name + "'");
}
inline const char* placement_name(Placement p) { return p == Placement::absolute ? "absolute" : "relative"; }

class KeypointPlacement {
 public:
  KeypointPlacement() = default;
  KeypointPlacement(const Mesh& rest, const KeypointAnnotation& a, int keypoint_dim, Placement mode = Placement::absolute)
      : dim_(keypoint_dim), mode_(mode) {
    if (keypoint_dim != 2 && keypoint_dim != 3)
      throw std::invalid_argument("KeypointPlacement: keypoint dimension must be 2 or 3, got " + std::to_string(keypoint_dim));
    validate_keypoint_annotation(a, int(rest.F.rows()), "KeypointPlacement");
    // anchor = 1/K sum_k 1/|faces_k| sum_{f in faces_k} 1/3 sum_{c} X[F(f, c)]
    std::map<int, double> w;
    for (int k = 0; k < kNumKeypoints; ++k) {
      const auto& fs = a.faces[size_t(k)];
      const double wf = 1.0 / (3.0 * double(fs.size()) * kNumKeypoints);
      for (int f : fs)
        for (int c = 0; c < 3; ++c) w[rest.F(f, c)] += wf;
    }
    for (const auto& [v, wv] : w) vertices_.push_back(v), weights_.push_back(wv);
    num_vertices_ = rest.V.rows();
    rest_anchor_ = anchor(rest.V);
  }

  template <class Derived>
  Eigen::RowVector3d anchor(const Eigen::MatrixBase<Derived>& X) const {
    if (X.rows() != num_vertices_ || X.cols() != 3)
      throw std::invalid_argument("KeypointPlacement: pose is " + std::to_string(X.rows()) + " by " + std::to_string(X.cols()) +
                                  ", the target has " + std::to_string(num_vertices_) + " vertices");
    Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
    for (size_t i = 0; i < vertices_.size(); ++i) s += weights_[i] * X.row(vertices_[i]).template cast<double>();
    return s;
  }

  // Mean over the keypoints of gamma (K * D values), as a 3-vector (z = 0 for 2D).
  template <class S>
  Eigen::RowVector3d keypoint_mean(const S* gamma) const {
    Eigen::RowVector3d m = Eigen::RowVector3d::Zero();
    for (int k = 0; k < kNumKeypoints; ++k)
      for (int c = 0; c < dim_; ++c) m[c] += double(gamma[k * dim_ + c]);
    return m / double(kNumKeypoints);
  }

  // Where the anchor of frame t goes.
  template <class S>
  Eigen::RowVector3d target_anchor(const S* gamma_t, const S* gamma_0) const {
    Eigen::RowVector3d a = mode_ == Placement::absolute ? keypoint_mean(gamma_t)
                                                        : Eigen::RowVector3d(rest_anchor_ + keypoint_mean(gamma_t) - keypoint_mean(gamma_0));
    if (dim_ == 2) a.z() = rest_anchor_.z();
    return a;
  }

  template <class Derived, class S>
  Eigen::RowVector3d translation(const Eigen::MatrixBase<Derived>& X, const S* gamma_t, const S* gamma_0) const {
    return target_anchor(gamma_t, gamma_0) - anchor(X);
  }

  template <class Derived, class S>
  Eigen::MatrixXd place(const Eigen::MatrixBase<Derived>& X, const S* gamma_t, const S* gamma_0) const {
    const Eigen::RowVector3d tau = translation(X, gamma_t, gamma_0);
    return X.template cast<double>().rowwise() + tau;
  }

  const Eigen::RowVector3d& rest_anchor() const { return rest_anchor_; }
  int keypoint_dim() const { return dim_; }
  Placement mode() const { return mode_; }

 private:
  int dim_ = 3;
  Placement mode_ = Placement::absolute;
  Eigen::Index num_vertices_ = 0;
  std::vector<int> vertices_;
  std::vector<double> weights_;
  Eigen::RowVector3d rest_anchor_ = Eigen::RowVector3d::Zero();
};

}  // namespace smf
