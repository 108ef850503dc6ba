#pragma once
// SkinningWeightNet: skinning weights for the keypoint-skinning prior, learned from the rest mesh's
// geometry relative to its keypoint bones (SmfConfig::skinning_weights = "learned").
//
// Keypoint skinning weights a vertex by inverse distance to every bone near it, whether or not
// the bone is reachable through the body: the inner thigh follows the other leg, the armpit the
// chest. Per vertex and joint j the net sees (skinning_weight_features, #V by 22*4)
//   [5 d_j / height, log(d_j / nearest d), keypoint-skinning weight w^S_j, n . u_j]
// with d_j the distance to j's bones, n the vertex normal and u_j the unit direction to the
// nearest bone point (n . u > 0: the bone lies in front of the skin, outside the body), and adds
// logits to log w^S: w = softmax(log max(w^S, 1e-6) + S^k MLP(features)), where S smooths the added
// logits over the mesh (sw_smoothing = k Jacobi steps x <- (x + mean of the neighbours' x) / 2):
// the net decides per vertex, and a rough weight field would distort the faces between. The last
// layer starts at zero, so untrained it is keypoint skinning (to within the floor). With mirror the
// net is left-right symmetric: MLP(f) is replaced by (MLP(f) + M MLP(M f)) / 2, M swapping each
// left joint's slots with its right twin's (keypoint_mirror; every feature is itself unchanged by a
// reflection), so a mirrored body gets mirrored weights and neither side learns what the other does
// not (a left foot's skin is not given to the right foot for a habit of one side). The weights do
// not depend on the pose: they are computed once per mesh, and skinned at the rest keypoints any
// weights return the rest mesh.
//
// Training (Trainer's first stage): skinned with weights w, vertex v at frame t goes to
// sum_j w_j a_j with a_j = R_j (x - r_j) + g_j; the weights sum to 1, so its error is
// sum_j w_j (a_j - y) = E_t w, E_t = [a_j - y]_j (3 by 22), and its squared error summed over all
// frames is w^T G w, G = sum_t E_t^T E_t. SkinningResidualGram builds G once per vertex from every
// training frame; skinning_weight_loss() is then the exact mean squared vertex error over all
// frames at the cost of one 22x22 quadratic form per vertex.
//
// A vertex loss alone leaves the weights free to differ between neighbours where the vertices
// still land well, and the faces between them turn (L2-J, L2-N). The edge (a, b)'s vector error is
// E_a w_a - E_b w_b, whose square summed over frames is q_a + q_b - 2 w_a^T C_ab w_b, with q the
// vertex forms above and C_ab = sum_t E_a^T E_b: SkinningResidualGram built with the faces also
// keeps C per edge, and skinning_edge_loss() is the exact mean squared edge-vector error.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/keypoints/keypoint_skinning.hpp"
#include "smf/geom/face_normals.hpp"
#include "smf/model/mesh_inputs.hpp"
#include "smf/nn/mlp.hpp"

namespace smf {

constexpr int kBoneFeatures = 4;  // per vertex and joint

// rest  the mesh the skinning ks was built on -> #V by 22*4 features (above)
inline Eigen::MatrixXd skinning_weight_features(const Mesh& rest, const KeypointSkinning& ks) {
  const int64_t V = rest.num_vertices();
  if (ks.weights().rows() != V)
    throw std::invalid_argument("skinning_weight_features: the skinning has " + std::to_string(ks.weights().rows()) +
                                " vertices, the mesh " + std::to_string(V));
  std::array<std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>, kNumKeypoints> bones;
  for (int j = 0; j < kNumKeypoints; ++j) bones[size_t(j)] = joint_bones(ks.skeleton(), j);
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(V, 3);  // area-weighted vertex normals
  const Eigen::MatrixXd A = face_area_vectors(rest.V, rest.F);
  for (Eigen::Index f = 0; f < rest.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) N.row(rest.F(f, c)) += A.row(f);
  const double height = std::max(mesh_height(rest.V), 1e-12);
  Eigen::MatrixXd out(V, kNumKeypoints * kBoneFeatures);
#pragma omp parallel for schedule(static)
  for (int64_t v = 0; v < V; ++v) {
    const Eigen::Vector3d x = rest.V.row(v).transpose();
    const double nn = N.row(v).norm();
    const Eigen::Vector3d n = nn > 0 ? Eigen::Vector3d(N.row(v).transpose() / nn) : Eigen::Vector3d::Zero();
    std::array<double, kNumKeypoints> d;
    std::array<Eigen::Vector3d, kNumKeypoints> q;
    double dmin = 1e30;
    for (int j = 0; j < kNumKeypoints; ++j) dmin = std::min(dmin, d[size_t(j)] = nearest_bone_point(bones[size_t(j)], x, q[size_t(j)]));
    for (int j = 0; j < kNumKeypoints; ++j) {
      const Eigen::Vector3d to_bone = q[size_t(j)] - x;
      const double len = to_bone.norm();
      const int c = kBoneFeatures * j;
      out(v, c) = 5 * d[size_t(j)] / height;
      out(v, c + 1) = std::log(std::max(d[size_t(j)], 1e-9) / std::max(dmin, 1e-9));
      out(v, c + 2) = ks.weights()(v, j);
      out(v, c + 3) = len > 0 ? n.dot(to_bone) / len : 0.0;
    }
  }
  return out;
}

// The vertex graph of a mesh for smoothing: out[v] = (x[v] + mean over v's neighbours) / 2, with
// each face edge counted once per face (as data/synth/skinning.hpp smooths); a vertex in no face keeps x.
template <class T>
struct VertexSmoothing {
  std::vector<int> from, to;  // directed edges
  Var<T> half_inverse_degree;  // [V, 1]: 1 / (2 deg), 0 for a vertex in no face
  Var<T> half_isolated;        // [V, 1]: 1/2 for a vertex in no face, else 0

  VertexSmoothing(const Eigen::MatrixXi& F, int64_t V) {
    std::vector<int> degree(size_t(V), 0);
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int c = 0; c < 3; ++c) {
        const int a = F(f, c), b = F(f, (c + 1) % 3);
        from.push_back(a), to.push_back(b), from.push_back(b), to.push_back(a);
        ++degree[size_t(a)], ++degree[size_t(b)];
      }
    Tensor<T> hd = Tensor<T>::empty({V, 1}), hi = Tensor<T>::empty({V, 1});
    for (int64_t v = 0; v < V; ++v) hd[v] = degree[size_t(v)] ? T(0.5) / T(degree[size_t(v)]) : T(0), hi[v] = degree[size_t(v)] ? T(0) : T(0.5);
    half_inverse_degree = Var<T>::constant(std::move(hd)), half_isolated = Var<T>::constant(std::move(hi));
  }
  // x [V, C] -> [V, C]
  Var<T> operator()(const Var<T>& x) const {
    const int64_t V = x.shape()[0];
    const Var<T> neighbours = scatter_add(index_select(x, from, 0), to, V, 0);
    return add(mul_scalar(x, T(0.5)), add(mul(neighbours, half_inverse_degree), mul(x, half_isolated)));
  }
};

// log max(W, 1e-6): the logits the net adds to (#V by 22).
inline Eigen::MatrixXd skinning_base_logits(const Eigen::MatrixXd& W) { return W.cwiseMax(1e-6).array().log().matrix(); }

template <class T>
class SkinningWeightNet : public nn::Module<T> {
 public:
  // hidden: the MLP's hidden widths; smoothing: Jacobi steps over the mesh after the softmax;
  // mirror: left-right symmetric (above)
  SkinningWeightNet(const std::vector<int>& hidden, int smoothing, nn::Rng& rng, bool mirror = false)
      : nn::Module<T>("SkinningWeightNet"), mlp_(nn::MLPOptions(widths(hidden)).with_zero_last(), rng), smoothing_(smoothing), mirror_(mirror) {
    this->register_module("mlp", mlp_);
    for (int j = 0; j < kNumKeypoints; ++j) {
      joint_mirror_.push_back(keypoint_mirror()[size_t(j)]);
      for (int c = 0; c < kBoneFeatures; ++c) feature_mirror_.push_back(kBoneFeatures * keypoint_mirror()[size_t(j)] + c);
    }
  }

  // features [V, 88], base_logits [V, 22], the mesh's graph -> weights [V, 22], rows summing to 1
  Var<T> forward(const Var<T>& features, const Var<T>& base_logits, const VertexSmoothing<T>& graph) const {
    const int64_t in = kNumKeypoints * kBoneFeatures;
    if (features.shape().rank() != 2 || features.shape()[1] != in || base_logits.shape() != Shape({features.shape()[0], kNumKeypoints}))
      shape_error("SkinningWeightNet", features.shape(), base_logits.shape(), "features [V, 88] and base logits [V, 22] expected, got");
    Var<T> delta = mlp_(features);  // [V, 22]
    if (mirror_) delta = mul_scalar(add(delta, index_select(mlp_(index_select(features, feature_mirror_, 1)), joint_mirror_, 1)), T(0.5));
    for (int i = 0; i < smoothing_; ++i) delta = graph(delta);
    return softmax(add(base_logits, delta), -1);
  }

  // The learned weights of ks's mesh (#V by 22), no gradients: the features of ks's own weights.
  Eigen::MatrixXd weights(const Mesh& rest, const KeypointSkinning& ks) const {
    NoGradGuard guard;
    const int64_t V = rest.num_vertices();
    const Eigen::MatrixXd f = skinning_weight_features(rest, ks), b = skinning_base_logits(ks.weights());
    const Tensor<T> w = forward(Var<T>::constant(to_tensor<T>(f, {V, f.cols()})), Var<T>::constant(to_tensor<T>(b, {V, kNumKeypoints})),
                                VertexSmoothing<T>(rest.F, V)).value();
    Eigen::MatrixXd W(V, kNumKeypoints);
    for (int64_t v = 0; v < V; ++v) {
      for (int j = 0; j < kNumKeypoints; ++j) W(v, j) = double(w[v * kNumKeypoints + j]);
      W.row(v) /= W.row(v).sum();  // exact in double
    }
    return W;
  }

 private:
  static std::vector<int64_t> widths(const std::vector<int>& hidden) {
    std::vector<int64_t> w{kNumKeypoints * kBoneFeatures};
    for (int h : hidden) w.push_back(h);
    w.push_back(kNumKeypoints);
    return w;
  }
  nn::MLP<T> mlp_;
  int smoothing_;
  bool mirror_;
  std::vector<int> joint_mirror_, feature_mirror_;  // column permutations of the offsets and features
};

// The edge part of the loss (tensors scaled like SkinningResidualGram::tensor, per edge and frame).
template <class T>
struct SkinningEdgeGram {
  std::vector<int> a, b;  // #E edge ends, a < b
  Var<T> ends;            // [V, 22, 22] sum over a vertex's edges of its Gram matrix
  Var<T> cross;           // [E, 22, 22] C_ab
};

// Per-vertex Gram matrices G of skinning residuals over frames (above), scaled so that
// skinning_weight_loss() is the mean over vertices and frames of the squared error times `scale`;
// with the mesh's faces F (#F by 3) also the edges' cross Gram matrices (edges()).
class SkinningResidualGram {
 public:
  using Matrix22 = Eigen::Matrix<double, kNumKeypoints, kNumKeypoints>;
  using Residual = Eigen::Matrix<double, 3, kNumKeypoints>;
  explicit SkinningResidualGram(const KeypointSkinning& ks, const Eigen::MatrixXi& F = Eigen::MatrixXi())
      : ks_(ks), G_(size_t(ks.rest_vertices().rows()), Matrix22::Zero()) {
    const Eigen::Index V = ks.rest_vertices().rows();
    std::vector<std::pair<int, int>> e;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int c = 0; c < 3; ++c) {
        const int a = F(f, c), b = F(f, (c + 1) % 3);
        if (a < 0 || b < 0 || a >= V || b >= V)
          throw std::invalid_argument("SkinningResidualGram: face " + std::to_string(f) + " names a vertex outside 0.." + std::to_string(V - 1));
        e.emplace_back(std::min(a, b), std::max(a, b));
      }
    std::sort(e.begin(), e.end());
    e.erase(std::unique(e.begin(), e.end()), e.end());
    for (const auto& [a, b] : e) edge_a_.push_back(a), edge_b_.push_back(b);
    C_.assign(e.size(), Matrix22::Zero());
  }

  // g  one frame of D-dimensional keypoints (22 * D values); frame  #V by 3, the true vertices
  template <class S>
  void add_frame(const S* g, int D, const Eigen::MatrixXd& frame) {
    const Eigen::MatrixXd& X = ks_.rest_vertices();
    if (frame.rows() != X.rows() || frame.cols() != 3)
      throw std::invalid_argument("SkinningResidualGram: frame is " + std::to_string(frame.rows()) + "x" + std::to_string(frame.cols()) +
                                  ", expected " + std::to_string(X.rows()) + "x3");
    const KeypointMatrix P = ks_.posed_keypoints(g, D), &r = ks_.rest_keypoints();
    if (!P.allFinite()) throw std::invalid_argument("SkinningResidualGram: frame " + std::to_string(frames_) + " has a non-finite keypoint");
    const auto R = keypoint_rotations(r, P);
    E_.resize(size_t(X.rows()));
#pragma omp parallel for schedule(static)
    for (Eigen::Index v = 0; v < X.rows(); ++v) {
      Residual& E = E_[size_t(v)];
      for (int j = 0; j < kNumKeypoints; ++j)
        E.col(j) = R[size_t(j)] * (X.row(v) - r.row(j)).transpose() + (P.row(j) - frame.row(v)).transpose();
      G_[size_t(v)].noalias() += E.transpose() * E;
    }
#pragma omp parallel for schedule(static)
    for (Eigen::Index e = 0; e < Eigen::Index(C_.size()); ++e) C_[size_t(e)].noalias() += E_[size_t(edge_a_[size_t(e)])].transpose() * E_[size_t(edge_b_[size_t(e)])];
    ++frames_;
  }
  int64_t frames() const { return frames_; }
  int64_t num_edges() const { return int64_t(C_.size()); }

  // [V, 22, 22], G / (V * frames) * scale
  template <class T>
  Tensor<T> tensor(double scale = 1) const {
    const double s = frames_ > 0 ? scale / (double(G_.size()) * double(frames_)) : 0.0;
    return stacked<T>(G_, s);
  }

  // The edge terms, / (E * frames) * scale: skinning_edge_loss() is the mean squared edge-vector
  // error times scale. Needs the faces at construction.
  template <class T>
  SkinningEdgeGram<T> edges(double scale = 1) const {
    if (C_.empty()) throw std::invalid_argument("SkinningResidualGram: edges() needs the mesh's faces at construction");
    const double s = frames_ > 0 ? scale / (double(C_.size()) * double(frames_)) : 0.0;
    std::vector<Matrix22> ends(G_.size(), Matrix22::Zero());
    for (size_t e = 0; e < C_.size(); ++e) ends[size_t(edge_a_[e])] += G_[size_t(edge_a_[e])], ends[size_t(edge_b_[e])] += G_[size_t(edge_b_[e])];
    return {edge_a_, edge_b_, Var<T>::constant(stacked<T>(ends, s)), Var<T>::constant(stacked<T>(C_, s))};
  }

 private:
  template <class T>
  static Tensor<T> stacked(const std::vector<Matrix22>& m, double s) {  // [n, 22, 22]
    const int64_t n = int64_t(m.size()), k = kNumKeypoints;
    Tensor<T> out = Tensor<T>::empty({n, k, k});
    for (int64_t v = 0; v < n; ++v)
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) out[(v * k + i) * k + j] = T(s * m[size_t(v)](i, j));
    return out;
  }
  const KeypointSkinning& ks_;
  std::vector<Matrix22> G_, C_;
  std::vector<int> edge_a_, edge_b_;
  std::vector<Residual> E_;  // the last frame's residuals, per vertex
  int64_t frames_ = 0;
};

// w [V, 22] weights, gram [V, 22, 22] (SkinningResidualGram::tensor) -> sum_v w_v^T G_v w_v
template <class T>
Var<T> skinning_weight_loss(const Var<T>& w, const Var<T>& gram) {
  const Shape& s = w.shape();
  if (s.rank() != 2 || gram.shape() != Shape({s[0], s[1], s[1]}))
    shape_error("skinning_weight_loss", s, gram.shape(), "weights [V, B] and Gram matrices [V, B, B] expected, got");
  const Var<T> w3 = reshape(w, {s[0], 1, s[1]});
  return sum(mul(matmul(w3, gram), w3));
}

// w [V, 22] weights, g (SkinningResidualGram::edges) -> sum_e (q_a + q_b - 2 w_a^T C_ab w_b)
template <class T>
Var<T> skinning_edge_loss(const Var<T>& w, const SkinningEdgeGram<T>& g) {
  const int64_t E = int64_t(g.a.size()), B = w.shape().rank() == 2 ? w.shape()[1] : 0;
  if (g.cross.shape() != Shape({E, B, B})) shape_error("skinning_edge_loss", w.shape(), g.cross.shape(), "weights [V, B] and cross Gram matrices [E, B, B] expected, got");
  const Var<T> wa = reshape(index_select(w, g.a, 0), {E, 1, B}), wb = reshape(index_select(w, g.b, 0), {E, 1, B});
  return sub(skinning_weight_loss(w, g.ends), mul_scalar(sum(mul(matmul(wa, g.cross), wb)), T(2)));
}

}  // namespace smf
