// Can a damped-spring secondary-motion layer on a model's output ("jiggle": each vertex's offset
// o'' = -w0^2 o - 2 z w0 o' - s'' driven by the model's own path s, added as alpha w^p o, w the
// vertex's distance to the nearest rest keypoint bone over the largest) learn the flesh lag of a
// data set made with --secondary-motion? w0, z, p by grid search and alpha in closed form (the
// output is linear in it) on training sequences; measured on the held-out sets.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/jiggle.cpp -o build/jiggle_probe -lassimp -ltinyobjloader
//   OMP_NUM_THREADS=2 ./build/jiggle_probe DATA_DIR MODEL.smfc [FIT_SEQUENCES [HZ DAMPING POWER AMPLITUDE]]
#include <cstdio>

#include "smf/eval/evaluation_plan.hpp"
#include "smf/eval/predictor.hpp"

using namespace smf;

struct Clip {
  std::string set;
  Eigen::VectorXd w;                   // #V distance to the nearest keypoint bone / the largest
  std::vector<Eigen::MatrixXd> s, gt;  // model output and truth, target units
  Mesh rest;
  double cm = 1, fps = 30;
};

Eigen::VectorXd bone_distance(const Mesh& rest, const KeypointAnnotation& a) {
  const Eigen::MatrixXd K = keypoint_positions(rest, a);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> bones;
  for (int k = 0; k < kNumKeypoints; ++k)
    if (keypoint_parents()[k] >= 0) bones.push_back({K.row(keypoint_parents()[k]).transpose(), K.row(k).transpose()});
  Eigen::VectorXd d(rest.V.rows());
  Eigen::Vector3d q;
  for (Eigen::Index v = 0; v < d.size(); ++v) d(v) = nearest_bone_point(bones, rest.V.row(v).transpose(), q);
  return d / d.maxCoeff();
}

// The spring offsets (before the weights) driven by path s.
std::vector<Eigen::MatrixXd> offsets(const std::vector<Eigen::MatrixXd>& s, double fps, double hz, double z) {
  const double dt = 1 / fps, w0 = 2 * M_PI * hz;
  std::vector<Eigen::MatrixXd> o(s.size(), Eigen::MatrixXd::Zero(s[0].rows(), 3));
  Eigen::MatrixXd off = o[0], vel = o[0];
  for (size_t t = 1; t < s.size(); ++t) {
    if (t >= 2) vel -= dt * (s[t] - 2 * s[t - 1] + s[t - 2]) / (dt * dt);
    vel += dt * (-w0 * w0 * off - 2 * z * w0 * vel);
    off += dt * vel;
    o[t] = off;
  }
  return o;
}

Clip clip_of(const PreparedPredictor& r, const EvaluationTarget& t, const EvaluationFrames& f, const std::string& set, double fps) {
  Clip c;
  c.set = set, c.rest = t.rest, c.cm = t.cm, c.fps = fps, c.gt = f.truth, c.w = bone_distance(t.rest, t.annotation);
  run_predictor(r, f.keypoints, [&](int64_t, const Eigen::MatrixXd& X) { c.s.push_back(X); });
  return c;
}

struct Jiggle { double hz = 3, z = 0.3, p = 2, alpha = 0; };

std::pair<double, double> metrics(const Clip& c, const Jiggle& j) {
  StreamingMetrics m(c.rest, c.cm);
  const auto o = offsets(c.s, c.fps, j.hz, j.z);
  const Eigen::VectorXd wp = c.w.array().pow(j.p);
  for (size_t t = 0; t < c.s.size(); ++t) m.add(c.s[t] + j.alpha * (wp.asDiagonal() * o[t]), c.gt[t]);
  const SequenceMetrics r = m.result();
  return {r.v.sum(), r.dv.sum()};
}

int main(int argc, char** argv) {
  if (argc < 3) return std::fprintf(stderr, "usage: jiggle_probe DATA_DIR MODEL.smfc [FIT_SEQUENCES]\n"), 2;
  const DatasetLoader loader(argv[1]);
  const Predictor p = Predictor::from_checkpoint("model", argv[2]);
  const int n_fit = argc > 3 ? std::atoi(argv[3]) : 16;
  InferenceOptions io;

  // Fitting clips: training sequences of trained humans, evenly spread.
  const auto info = dataset_sequence_info(loader);
  std::vector<std::string> trained;
  for (const auto& [s, i] : info)
    if (i.trained && i.kind == "human") trained.push_back(s);
  std::vector<Clip> fit, test;
  for (const std::string& s : spread_evenly(trained, n_fit)) {
    const EvaluationTarget t = make_evaluation_target(s, loader.rest(s), loader.annotation(s));
    SequenceWindow w = loader.window(s, 0, loader.num_frames(s));
    EvaluationFrames f;
    for (const auto& X : w.frames) f.truth.push_back(target_frame(t, X, s));
    f.keypoints = w.keypoints;
    fit.push_back(clip_of(prepare_predictor(p, t, io), t, f, "fit", loader.meta(s).value("fps", 30.0)));
  }
  EvaluationPlanOptions po;
  po.max_sequences = 8;
  po.sets.erase("md2");
  const EvaluationPlan plan = plan_evaluation(loader, po);
  const double fps = loader.meta(plan.info.begin()->first).value("fps", 30.0);  // the data set's (evaluate generates S4 at it)
  for (const EvaluationJob& job : plan.jobs) {
    const EvaluationTarget& t = plan.targets[size_t(job.target)];
    test.push_back(clip_of(prepare_predictor(p, t, io), t, evaluation_frames(plan, loader, job), job.set, fps));
  }
  std::fprintf(stderr, "%zu fitting clips, %zu test clips\n", fit.size(), test.size());

  // alpha* = -sum <w^p o, s - gt> / sum |w^p o|^2 (cm^2 weights: every character alike)
  Jiggle best;
  double best_err = INFINITY;
  for (double hz : {1.5, 2.0, 2.5, 3.0, 3.5, 4.0})
    for (double z : {0.1, 0.2, 0.3, 0.5, 0.8})
      for (double pw : {1.0, 2.0, 3.0}) {
        double num = 0, den = 0, base = 0;
        for (const Clip& c : fit) {
          const auto o = offsets(c.s, c.fps, hz, z);
          const Eigen::VectorXd wp = c.w.array().pow(pw);
          for (size_t t = 0; t < c.s.size(); ++t) {
            const Eigen::MatrixXd a = wp.asDiagonal() * o[t], e = c.s[t] - c.gt[t];
            const double k = c.cm * c.cm;
            num += k * (a.array() * e.array()).sum(), den += k * a.squaredNorm(), base += k * e.squaredNorm();
          }
        }
        const double alpha = den > 0 ? -num / den : 0, err = base + alpha * num;  // base - num^2/den
        if (err < best_err) best_err = err, best = {hz, z, pw, alpha};
      }
  if (argc > 7) best = {std::atof(argv[4]), std::atof(argv[5]), std::atof(argv[6]), std::atof(argv[7])};  // given, not fitted
  std::printf("fitted: %.2f Hz, damping %.2f, weight^%.0f, amplitude %.3f\n", best.hz, best.z, best.p, best.alpha);
  std::map<std::string, std::array<double, 6>> sums;  // v, dv without; v, dv with; frames, pairs
  for (const Clip& c : test) {
    auto [v0, d0] = metrics(c, Jiggle{});
    auto [v1, d1] = metrics(c, best);
    auto& s = sums[c.set];
    s[0] += v0, s[1] += d0, s[2] += v1, s[3] += d1, s[4] += double(c.s.size()), s[5] += double(c.s.size() - 1);
  }
  std::printf("set              L2-V model  +jiggle  L2-dV model  +jiggle (cm)\n");
  for (const auto& [set, s] : sums)
    std::printf("%-16s %9.4f %8.4f %11.5f %8.5f\n", set.c_str(), s[0] / s[4], s[2] / s[4], s[1] / s[5], s[3] / s[5]);
}
