// Where on sydney.md2 the skinning weights lose (eval/probes/README.md, "Where sydney's error is"):
// per body region (a vertex's region: the joint of its largest bones-seen weight), the mean vertex
// error over all 16 animations of keypoint skinning (all bones, bones seen), of a model's learned
// weights, and of the best weights for these frames (per vertex, on the simplex, fitted to the
// very frames they are scored on: what linear blend skinning on the keypoint bones can reach).
//   g++ -std=c++17 -O3 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 eval/probes/sydney_weights.cpp -o build/sydney_weights
//   ./build/sydney_weights /usr/share/assimp/models/MD2/sydney.md2 data/annotations/sydney.json [model.smfc ...]
#include <algorithm>
#include <cstdio>
#include <numeric>
#include "smf/data/formats/md2.hpp"
#include "smf/eval/evaluation_target.hpp"
#include "smf/model/model_checkpoint.hpp"
#include "smf/model/skinning_weight_net.hpp"
using namespace smf;

// Euclidean projection of y onto the probability simplex.
static Eigen::VectorXd project_simplex(const Eigen::VectorXd& y) {
  std::vector<double> u(y.data(), y.data() + y.size());
  std::sort(u.rbegin(), u.rend());
  double c = 0, theta = 0;
  for (size_t i = 0; i < u.size(); ++i) {
    c += u[i];
    const double t = (c - 1) / double(i + 1);
    if (u[i] - t > 0) theta = t;
  }
  return (y.array() - theta).cwiseMax(0).matrix();
}

int main(int argc, char** argv) {
  if (argc < 3) { std::fprintf(stderr, "usage: sydney_weights MD2 ANNOTATION [MODEL ...]\n"); return 2; }
  const Md2Model md2 = read_md2(argv[1]);
  const EvaluationTarget t = make_evaluation_target(argv[1], md2.rest(), read_keypoint_annotation(argv[2], int(md2.F.rows())));
  const Mesh& rest = t.rest;
  const int64_t V = rest.num_vertices();
  const KeypointSkinning all(rest, t.annotation, false), seen(rest, t.annotation, true);
  std::vector<std::string> names{"KS all bones", "KS bones seen"};
  std::vector<Eigen::MatrixXd> W{all.weights(), seen.weights()};
  for (int i = 3; i < argc; ++i) {
    auto model = load_model_checkpoint(argv[i]);
    if (!model->skin_weights) { std::fprintf(stderr, "%s: no learned weights\n", argv[i]); return 1; }
    const KeypointSkinning& prior = model->config.bones_seen() ? seen : all;
    W.push_back(model->skin_weights->weights(rest, prior.with_own_weights()));
    names.push_back(std::string(argv[i]).substr(std::string(argv[i]).find_last_of('/') + 1));
  }
  // Every animation's frames, keypoints from the annotation as evaluate takes them.
  std::vector<Eigen::MatrixXd> gt;
  std::vector<Eigen::VectorXd> g;
  for (const Md2Animation& an : md2.animations) {
    std::vector<Eigen::MatrixXd> raw(md2.frames.begin() + an.first, md2.frames.begin() + an.first + an.count);
    const Eigen::MatrixXd S = keypoint_sequence(raw, md2.F, t.annotation);
    for (size_t f = 0; f < raw.size(); ++f) gt.push_back(target_frame(t, raw[f], argv[1])), g.push_back(S.row(Eigen::Index(f)).transpose());
  }
  // The best weights: min w^T G w on the simplex (projected gradient), G over all frames.
  SkinningResidualGram gram(seen);
  for (size_t f = 0; f < gt.size(); ++f) gram.add_frame(g[f].data(), 3, gt[f]);
  const Tensor<double> G = gram.tensor<double>(double(V) * double(gt.size()));
  Eigen::MatrixXd best(V, kNumKeypoints);
#pragma omp parallel for schedule(dynamic, 16)
  for (int64_t v = 0; v < V; ++v) {
    Eigen::Matrix<double, kNumKeypoints, kNumKeypoints> Gv;
    for (int i = 0; i < kNumKeypoints; ++i)
      for (int j = 0; j < kNumKeypoints; ++j) Gv(i, j) = G[(v * kNumKeypoints + i) * kNumKeypoints + j];
    const double step = 1 / std::max(Gv.eigenvalues().real().maxCoeff(), 1e-12);
    Eigen::VectorXd w = seen.weights().row(v).transpose();
    for (int it = 0; it < 3000; ++it) w = project_simplex(w - step * 2 * Gv * w);
    best.row(v) = w.transpose();
  }
  names.push_back("best for these frames"), W.push_back(best);

  // Per-vertex mean error (cm) of each weight set.
  std::vector<Eigen::VectorXd> err(W.size(), Eigen::VectorXd::Zero(V));
  for (size_t k = 0; k < W.size(); ++k) {
    KeypointSkinning ks = seen;
    ks.set_weights(W[k]);
    for (size_t f = 0; f < gt.size(); ++f) err[k] += ((ks.deform(g[f].data(), 3) - gt[f]).rowwise().norm() * t.cm);
    err[k] /= double(gt.size());
  }
  std::vector<Eigen::Index> region(static_cast<size_t>(V));
  for (int64_t v = 0; v < V; ++v) seen.weights().row(v).maxCoeff(&region[size_t(v)]);
  std::printf("%zu frames, %lld vertices; mean vertex error (cm) by region (largest bones-seen weight)\n\n| region | vertices |", gt.size(), (long long)V);
  for (const auto& n : names) std::printf(" %s |", n.c_str());
  std::printf("\n|---|---|");
  for (size_t k = 0; k < names.size(); ++k) std::printf("---|");
  std::printf("\n");
  for (int j = 0; j < kNumKeypoints; ++j) {
    int n = 0;
    for (int64_t v = 0; v < V; ++v) n += region[size_t(v)] == j;
    if (!n) continue;
    std::printf("| %s | %d |", keypoint_names()[size_t(j)].c_str(), n);
    for (size_t k = 0; k < W.size(); ++k) {
      double s = 0;
      for (int64_t v = 0; v < V; ++v) s += region[size_t(v)] == j ? err[k][v] : 0;
      std::printf(" %.3f |", s / n);
    }
    std::printf("\n");
  }
  std::printf("| all | %lld |", (long long)V);
  for (size_t k = 0; k < W.size(); ++k) std::printf(" %.3f |", err[k].mean());
  std::printf("\n");
}
