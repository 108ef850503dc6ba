#pragma once
// Evaluation metrics between a predicted and a ground-truth mesh sequence of the same topology
// (DESIGN.md, "Metrics"); per frame, then averaged over frames.
//   l2_v(A, B)                  mean vertex distance |a_i - b_i|
//   l2_dv(A0, A1, B0, B1)       mean vertex velocity difference |(a1 - a0) - (b1 - b0)|_i
//   l2_j(G, Bases, A, B)        mean over faces of |(J_A - J_B) B_f|_F, Jacobians of each pose
//                               from the rest mesh's G, restricted to the rest face bases
//   l2_n(F, A, B)               mean angle between corresponding face normals, degrees
//   sequence_metrics(rest, pred, gt, scale) -> per-frame vectors and their means; distances
//                               (L2-V, L2-dV) are multiplied by `scale`; L2-J, L2-N have no unit.
//   centimetre_scale(rest)      the scale that reports distances in cm for a character scaled
//                               to 1.7 m (its Y extent, mesh_height)
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/geom/face_bases.hpp"
#include "smf/geom/face_normals.hpp"
#include "smf/geom/gradient_operator.hpp"
#include "smf/geom/jacobians.hpp"
#include "smf/geom/mesh.hpp"

namespace smf {

inline double l2_v(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return (A - B).rowwise().norm().mean(); }

inline double l2_dv(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& A1, const Eigen::MatrixXd& B0, const Eigen::MatrixXd& B1) {
  return ((A1 - A0) - (B1 - B0)).rowwise().norm().mean();
}

inline double l2_j(const Eigen::SparseMatrix<double>& G, const Eigen::MatrixXd& Bases, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return (restrict_jacobians(jacobians(G, A), Bases) - restrict_jacobians(jacobians(G, B), Bases)).rowwise().norm().mean();
}

inline double l2_n(const Eigen::MatrixXi& F, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::MatrixXd NA = face_area_vectors(A, F), NB = face_area_vectors(B, F);
  double sum = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)  // atan2 keeps small angles accurate
  {
    const Eigen::Vector3d a = NA.row(f).transpose(), b = NB.row(f).transpose();
    sum += std::atan2(a.cross(b).norm(), a.dot(b));
  }
  return sum / double(F.rows()) * 180.0 / 3.14159265358979323846;
}

inline double centimetre_scale(const Mesh& rest) {
  const double h = mesh_height(rest.V);
  if (!(h > 0)) throw std::invalid_argument("centimetre_scale: the mesh has no height (Y extent 0); Y is up");
  return 170.0 / h;
}

struct SequenceMetrics {
  Eigen::VectorXd v, dv, j, n;  // per frame (dv: per pair of consecutive frames, T - 1 values)
  double mean_v = 0, mean_dv = 0, mean_j = 0, mean_n = 0;
};

// rest  the shared topology (and the rest pose for G and the bases); pred, gt  T frames of #V by 3
inline SequenceMetrics sequence_metrics(const Mesh& rest, const std::vector<Eigen::MatrixXd>& pred, const std::vector<Eigen::MatrixXd>& gt,
                                        double scale = 1.0) {
  if (pred.size() != gt.size() || pred.empty())
    throw std::invalid_argument("sequence_metrics: " + std::to_string(pred.size()) + " predicted and " + std::to_string(gt.size()) +
                                " ground-truth frames (need the same, non-zero count)");
  for (size_t t = 0; t < pred.size(); ++t)
    for (const auto* X : {&pred[t], &gt[t]})
      if (X->rows() != rest.V.rows() || X->cols() != 3)
        throw std::invalid_argument("sequence_metrics: frame " + std::to_string(t) + " is " + std::to_string(X->rows()) + " by " +
                                    std::to_string(X->cols()) + ", expected " + std::to_string(rest.V.rows()) + " by 3");
  const Eigen::SparseMatrix<double> G = gradient_operator(rest.V, rest.F);
  const Eigen::MatrixXd Bases = face_bases(rest.V, rest.F);
  const Eigen::Index T = Eigen::Index(pred.size());
  SequenceMetrics m;
  m.v.resize(T);
  m.j.resize(T);
  m.n.resize(T);
  m.dv.resize(T - 1);
  for (Eigen::Index t = 0; t < T; ++t) {
    const auto &P = pred[size_t(t)], &Q = gt[size_t(t)];
    m.v[t] = scale * l2_v(P, Q);
    m.j[t] = l2_j(G, Bases, P, Q);
    m.n[t] = l2_n(rest.F, P, Q);
    if (t > 0) m.dv[t - 1] = scale * l2_dv(pred[size_t(t - 1)], P, gt[size_t(t - 1)], Q);
  }
  m.mean_v = m.v.mean();
  m.mean_j = m.j.mean();
  m.mean_n = m.n.mean();
  m.mean_dv = T > 1 ? m.dv.mean() : 0.0;
  return m;
}

}  // namespace smf
