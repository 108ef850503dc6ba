#pragma once
// MeshInputs: everything SMF needs of one rest mesh, computed once and reused for every frame,
// window and training step: the Poisson solver (one factorization), the rest Jacobians J0, the
// local bases B of the Jacobian loss, and the per-face network input
//   [centroid 3, normal 3, WKS E]
// with centroids centred on the bounding box and divided by its height, so the features do not
// depend on where the character stands or on its units. Given the keypoint annotation (the
// skinning prior), also the keypoint skinning of the rest mesh, its per-face weights appended to
// the network input [.., 22 weights], and skinning_jacobians(): the prior J^S of a window.
#include <memory>

#include "smf/data/keypoints/keypoint_skinning.hpp"
#include "smf/geom/face_areas.hpp"
#include "smf/geom/face_bases.hpp"
#include "smf/geom/face_centroids.hpp"
#include "smf/geom/face_normals.hpp"
#include "smf/geom/jacobians.hpp"
#include "smf/geom/poisson_solver.hpp"
#include "smf/geom/wks.hpp"
#include "smf/model/config.hpp"
#include "smf/tensor.hpp"

namespace smf {

// An Eigen matrix (any layout) as a row-major Tensor of the given shape.
template <class T, class Derived>
Tensor<T> to_tensor(const Eigen::MatrixBase<Derived>& m, const Shape& shape) {
  Tensor<T> t = Tensor<T>::empty(shape);
  if (shape.numel() != m.size()) shape_error("to_tensor", "matrix of " + std::to_string(m.size()) + " entries as " + shape.str());
  t.matrix(m.rows(), m.cols()) = m.template cast<T>();
  return t;
}

template <class T>
struct MeshInputs {
  Mesh rest;
  std::shared_ptr<const PoissonSolver> solver;
  Var<T> J0;           // [F, 9] rest Jacobians, row-major 3x3 (I - n n^T)
  Tensor<T> bases;     // [F, 3, 2] local bases B_f
  Tensor<T> area_bases;  // [F, 3, 2] B_f sqrt(area_f / mean area): the area-weighted Jacobian loss
  Var<T> face_inputs;  // [F, 6 + E (+ 22)]
  std::shared_ptr<const KeypointSkinning> skinning;  // with an annotation (the skinning prior)
  const Tensor<T>& loss_bases(bool area_weighted) const { return area_weighted ? area_bases : bases; }
  int64_t num_faces() const { return rest.F.rows(); }
  int64_t num_vertices() const { return rest.V.rows(); }
};

// wks: #F by E per-face Wave Kernel Signature of `rest`; annotation: its keypoint faces, for the
// skinning prior (null: none), whose vertices follow only the bones they see when bones_seen.
template <class T>
MeshInputs<T> make_mesh_inputs(const Mesh& rest, const Eigen::MatrixXd& wks, std::shared_ptr<const PoissonSolver> solver = nullptr,
                               const KeypointAnnotation* annotation = nullptr, bool bones_seen = false) {
  const int64_t F = rest.F.rows();
  if (wks.rows() != F)
    throw std::invalid_argument("make_mesh_inputs: WKS has " + std::to_string(wks.rows()) + " rows for " +
                                std::to_string(F) + " faces");
  MeshInputs<T> m;
  m.rest = rest;
  m.solver = solver ? solver : std::make_shared<const PoissonSolver>(rest);
  m.J0 = Var<T>::constant(to_tensor<T>(jacobians(m.solver->gradient(), rest.V), {F, 9}));
  const Eigen::MatrixXd B = face_bases(rest.V, rest.F);  // F x 6: row f = [b1 b2] = B_f's columns
  m.bases = Tensor<T>::empty({F, 3, 2});
  for (int64_t f = 0; f < F; ++f)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 2; ++c) m.bases[(f * 3 + r) * 2 + c] = T(B(f, 3 * c + r));
  const Eigen::VectorXd area = face_areas(rest.V, rest.F);
  const Eigen::VectorXd root_weight = (area / std::max(area.mean(), 1e-300)).cwiseSqrt();
  m.area_bases = Tensor<T>::empty({F, 3, 2});
  for (int64_t f = 0; f < F; ++f)
    for (int i = 0; i < 6; ++i) m.area_bases[f * 6 + i] = m.bases[f * 6 + i] * T(root_weight[f]);
  const Eigen::RowVector3d lo = rest.V.colwise().minCoeff(), hi = rest.V.colwise().maxCoeff();
  const double height = std::max(hi.y() - lo.y(), 1e-12);
  const Eigen::MatrixXd centroids = (face_centroids(rest.V, rest.F).rowwise() - 0.5 * (lo + hi)) / height;
  Eigen::MatrixXd skin_weights(F, 0);
  if (annotation) {
    m.skinning = std::make_shared<const KeypointSkinning>(rest, *annotation, bones_seen);
    skin_weights = m.skinning->face_weights();
  }
  Eigen::MatrixXd in(F, 6 + wks.cols() + skin_weights.cols());
  in << centroids, face_normals(rest.V, rest.F), wks, skin_weights;
  m.face_inputs = Var<T>::constant(to_tensor<T>(in, {F, in.cols()}));
  return m;
}

// The same with the WKS computed for the config (k eigenpairs, E energies), cached on disk in
// wks_cache_dir when it is not empty (keyed by a hash of the mesh), and the annotation used when
// the config asks for the skinning prior (which then needs it).
template <class T>
MeshInputs<T> prepare_mesh_inputs(const Mesh& rest, const SmfConfig& config, const std::string& wks_cache_dir = "",
                                  const KeypointAnnotation* annotation = nullptr) {
  WksOptions opt;
  opt.k = config.wks_eigenpairs;
  opt.energies = config.wks_energies;
  opt.cache_dir = wks_cache_dir;
  if (config.skinning_prior() && !annotation)
    throw std::invalid_argument("prepare_mesh_inputs: the skinning prior needs the mesh's keypoint annotation");
  return make_mesh_inputs<T>(rest, face_wks(rest, opt), nullptr, config.skinning_prior() ? annotation : nullptr, config.bones_seen());
}

// The prior of n frames: keypoint skinning of m.rest driven by gamma (n frames of K*D values,
// network units; D = 2 lifted), then per frame and face [n, F, P] (config.prior_width()):
//   P = 9:  J^S, the skinning's Jacobian (row-major 3x3);
//   P = 90 (local corrective, D = 3): [J^S 9 | R 9 | S 9 | bones 63], the polar split J^S = R S of
//           each face (R a rotation, S = R^T J^S; SVD, sign fixed so det R = 1) and the 21 bones
//           (keypoint minus its parent) as seen from the face, R^T b.
// Undefined when m has no skinning (the rest prior).
template <class T, class S>
Var<T> skinning_jacobians(const MeshInputs<T>& m, const S* gamma, int64_t n, int D, bool local = false) {
  if (!m.skinning) return Var<T>();
  if (local && D != 3) throw std::invalid_argument("skinning_jacobians: the local corrective needs 3D keypoints, got D = " + std::to_string(D));
  const int64_t F = m.num_faces(), P = local ? 90 : 9;
  Tensor<T> out = Tensor<T>::empty({n, F, P});
  const auto& parent = keypoint_parents();
  for (int64_t t = 0; t < n; ++t) {
    const S* g = gamma + t * kNumKeypoints * D;
    const Eigen::MatrixXd J = jacobians(m.solver->gradient(), m.skinning->deform(g, D));  // F by 9
    if (!local) {
      out.matrix(n * F, P).middleRows(t * F, F) = J.template cast<T>();
      continue;
    }
    Eigen::Matrix<double, 3, kNumKeypoints - 1> bones;  // column k-1: keypoint k minus its parent
    for (int k = 1; k < kNumKeypoints; ++k)
      for (int d = 0; d < 3; ++d) bones(d, k - 1) = double(g[3 * k + d]) - double(g[3 * parent[size_t(k)] + d]);
    T* base = out.data() + t * F * P;
    parallel_for(F, 2000, [&, base](int64_t f) {
      Eigen::Matrix3d Jf;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) Jf(r, c) = J(f, 3 * r + c);
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(Jf, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d U = svd.matrixU();
      if ((U * svd.matrixV().transpose()).determinant() < 0) U.col(2) *= -1;
      const Eigen::Matrix3d R = U * svd.matrixV().transpose();
      const Eigen::Matrix3d Sf = R.transpose() * Jf;
      const Eigen::Matrix<double, 3, kNumKeypoints - 1> local_bones = R.transpose() * bones;
      T* row = base + f * P;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) row[3 * r + c] = T(Jf(r, c)), row[9 + 3 * r + c] = T(R(r, c)), row[18 + 3 * r + c] = T(Sf(r, c));
      for (int k = 0; k < kNumKeypoints - 1; ++k)
        for (int d = 0; d < 3; ++d) row[27 + 3 * k + d] = T(local_bones(d, k));
    });
  }
  return Var<T>::constant(std::move(out));
}

}  // namespace smf
