// peer_smf: the C++ side of the PyTorch peer (benchmarks/peers/README.md, smf_torch.py).
//   peer_smf export --out DIR (--preset P [--noise 0.02] | --checkpoint PATH)
//                   (--faces N [--train-mesh 1] | --mesh OBJ --annotation JSON) [--frames 64]
//                   [--outputs 1] [--train 1] [--face-chunk 1024]
//     the model's named parameters (DIR/param/<name>.npy), the target's network inputs (scaled
//     rest mesh, per-face inputs, J0, bases, annotation, rest keypoints), a walking motion, and,
//     with --outputs, what smf computes on them: the Kinetic Codes, PointNet's C, forward_window
//     of frames [0, W) (J before and X after the Poisson solve), streamed frames (cross-faded and
//     one chain); with --train (rest prior), one training step's loss and gradients.
//     --faces N: bench_inference's torus of about N faces and its annotation (target_of,
//     spread_annotation); --train-mesh 1: bench_train_step's torus (torus(1, 0.4, N / 50, 25), WKS
//     random). A random preset model gets N(0, noise^2) added to every parameter so that the
//     zero-initialized output layers (f_D's last, W_p) take part in the comparison.
//   peer_smf infer --preset P --faces N [--frames 32] [--face-chunk 0]
//     bench_inference's speed() (streaming inference, median of 3 after a warm-up; no GEMM peer,
//     whose matrices would be the peak), then the process's peak resident set (VmHWM).
//   peer_smf train --preset P [--faces 2000] [--reps 5]
//     bench_train_step's step (window_loss, backward, Adam) on its 2k-face torus, median of reps
//     after a warm-up, then VmHWM.
// Each ends with one line "RESULT key=value ..." that run_peers.py reads. bench_inference.cpp and
// bench_train_step.cpp are compiled in (their main renamed) so the meshes, motions and timed code
// are theirs, not copies.
#define main bench_inference_main
#include "../bench_inference.cpp"
#undef main
#define main bench_train_step_main
#include "../bench_train_step.cpp"
#undef main

#include <filesystem>

#include "smf/io/npy.hpp"
#include "smf/geom/read_obj.hpp"
#include "smf/geom/validate_mesh.hpp"

namespace {

using Args = std::map<std::string, std::string>;

template <class T>
void save(const std::string& dir, const std::string& name, const Tensor<T>& t) {
  write_npy<T>(dir + "/" + name + ".npy", t.data(), t.shape().dims());
}

Tensor<float> frames_tensor(const std::vector<Eigen::MatrixXd>& frames) {
  const int64_t n = int64_t(frames.size()), V = frames.empty() ? 0 : frames[0].rows();
  Tensor<float> out = Tensor<float>::empty({n, V, 3});
  for (int64_t t = 0; t < n; ++t)
    for (int64_t v = 0; v < V; ++v)
      for (int c = 0; c < 3; ++c) out[(t * V + v) * 3 + c] = float(frames[size_t(t)](v, c));
  return out;
}

std::vector<Eigen::MatrixXd> stream(const SmfModel<float>& model, InferenceTarget<float> target, const Tensor<float>& gamma) {
  StreamingInference<float> inf(model, std::move(target));
  std::vector<Eigen::MatrixXd> frames;
  inf.run(gamma, [&](int64_t, const Eigen::MatrixXd& V) { frames.push_back(V); });
  return frames;
}

int export_run(Args& a) {
  const std::string dir = a["out"];
  std::filesystem::create_directories(dir + "/param");
  std::unique_ptr<SmfModel<float>> model;
  if (a.count("checkpoint")) {
    model = load_model_checkpoint(a["checkpoint"]);
  } else {
    SmfConfig c = SmfConfig::preset(a["preset"]);
    c.window_state = "reset";  // as the bundled models (and bench_inference's speed())
    model = std::make_unique<SmfModel<float>>(c);
    const float noise = std::stof(a.count("noise") ? a["noise"] : "0.02");
    std::mt19937_64 rng(7);
    if (noise > 0)
      for (auto& np : model->named_parameters()) np.second.mutable_value().array() += Tensor<float>::randn(np.second.shape(), rng, noise).array();
  }
  const SmfConfig& c = model->config;
  for (auto& np : model->named_parameters()) save(dir + "/param", np.first, np.second.value());

  // The target: bench_inference's torus, bench_train_step's torus, or a mesh and its annotation.
  Mesh mesh;
  KeypointAnnotation ann;
  Eigen::MatrixXd wks;
  const bool train_mesh = a.count("train-mesh") && a["train-mesh"] == "1";
  if (a.count("mesh")) {
    mesh = read_obj_triangles(a["mesh"]);
    ann = read_keypoint_annotation(a["annotation"], int(mesh.F.rows()));
  } else if (train_mesh) {
    mesh = torus(1.0, 0.4, std::stoi(a["faces"]) / 50, 25);
    ann = spread_annotation(mesh.F.rows());
    wks = Eigen::MatrixXd::Random(mesh.F.rows(), c.wks_energies);
  } else {
    mesh = target_of(std::stoll(a["faces"]));
    ann = spread_annotation(mesh.F.rows());
  }
  MeshReport report;
  validate_mesh(mesh, "peer target", &report);
  if (!report.dropped_faces.empty() || report.dropped_vertices || report.num_components != 1)
    throw std::runtime_error("peer_smf export: the target must be one connected component with no degenerate faces or unused vertices "
                             "(the PyTorch peer's Poisson solve has no component joins)");
  InferenceOptions opt;
  if (a.count("face-chunk") && std::stoll(a["face-chunk"]) > 0) opt.face_chunk = std::stoll(a["face-chunk"]);
  opt.wks_cache_dir = wks_cache();
  InferenceTarget<float> target = prepare_inference_target(*model, mesh, ann, opt, wks.size() ? &wks : nullptr);
  const MeshInputs<float>& in = target.inputs;
  write_npy(dir + "/V.npy", Eigen::MatrixXd(in.rest.V));
  write_npy(dir + "/F.npy", Eigen::MatrixXi(in.rest.F));
  save(dir, "face_inputs", in.face_inputs.value());
  save(dir, "J0", in.J0.value());
  save(dir, "bases", in.bases);
  std::vector<int> faces, offsets{0};
  for (const auto& fs : ann.faces) faces.insert(faces.end(), fs.begin(), fs.end()), offsets.push_back(int(faces.size()));
  write_npy<int>(dir + "/ann_faces.npy", faces.data(), {int64_t(faces.size())});
  write_npy<int>(dir + "/ann_offsets.npy", offsets.data(), {int64_t(offsets.size())});
  write_npy(dir + "/rest_keypoints.npy", Eigen::MatrixXd(target.rest_keypoints));
  const int64_t n = std::stoll(a.count("frames") ? a["frames"] : "64");
  const Tensor<float> gamma = walking_motion<float>(n, c.keypoint_dim);
  save(dir, "gamma", gamma);
  nlohmann::json meta = {{"smf", config_to_json(c)}, {"scale", target.scale}, {"frames", n}, {"face_chunk", opt.face_chunk},
                         {"faces", in.num_faces()}, {"vertices", in.num_vertices()}};
  const Var<float> prior = skinning_jacobians(in, gamma.data(), n, c.keypoint_dim, c.local_corrective());
  if (prior.defined()) save(dir, "prior", prior.value());

  if (a.count("outputs") && a["outputs"] == "1") {
    NoGradGuard guard;
    const Tensor<float> z = model->motion_codes(gamma, &target.rest_keypoints);
    save(dir, "out_codes", z);
    MeshFeatures<float> mf = model->mesh_features(in);
    save(dir, "out_C", mf.C.value());
    const int64_t W = std::min<int64_t>(c.window, n);
    TemporalState<float> state = model->initial_state(in);
    const Var<float> pw = prior.defined() ? slice(prior, 0, 0, W) : Var<float>();
    WindowOutput<float> w = model->forward_window(in, mf, slice(Var<float>::constant(z), 0, 0, W), state, pw);
    save(dir, "out_window_J", w.J.value());
    save(dir, "out_window_X", w.X.value());
    save(dir, "out_stream_xfade", frames_tensor(stream(*model, target, gamma)));
    InferenceTarget<float> one_chain = target;
    one_chain.cross_fade_windows = false;
    save(dir, "out_stream_chain", frames_tensor(stream(*model, std::move(one_chain), gamma)));
  }
  if (a.count("train") && a["train"] == "1") {  // bench_train_step's window_loss on this target
    std::mt19937_64 rng(3);
    const auto z = Tensor<float>::randn({c.window, c.motion_dim()}, rng, 0.1f);
    const auto X = Tensor<float>::randn({c.window, in.num_vertices(), 3}, rng);
    const auto J = Tensor<float>::randn({c.window, in.num_faces(), 9}, rng);
    save(dir, "train_z", z), save(dir, "train_X", X), save(dir, "train_J", J);
    model->zero_grad();
    Var<float> loss = window_loss(*model, in, z, X, J);
    backward(loss);
    save(dir, "train_loss", loss.value().reshaped({1}));
    std::filesystem::create_directories(dir + "/grad");
    for (auto& np : model->named_parameters())
      if (np.second.has_grad()) save(dir + "/grad", np.first, np.second.grad());
  }
  write_file_atomic(dir + "/meta.json", [&](std::ostream& out) { out << meta.dump(1) << "\n"; });
  std::printf("RESULT mode=export dir=%s faces=%lld vertices=%lld frames=%lld\n", dir.c_str(), (long long)in.num_faces(),
              (long long)in.num_vertices(), (long long)n);
  return 0;
}

int infer_run(Args& a) {
  const std::string preset = a["preset"];
  const int64_t faces = std::stoll(a["faces"]), frames = std::stoll(a.count("frames") ? a["frames"] : "32");
  // speed() prints bench_inference's line; run_peers.py reads its "frames/s wall" figure. No GEMM
  // peer before it: its two [65536, 256] matrices (128 MB) would be this process's peak memory.
  speed(preset, faces, frames, 0, a.count("face-chunk") ? std::stoll(a["face-chunk"]) : 0);
  std::printf("RESULT mode=infer impl=smf preset=%s faces=%lld frames=%lld peak_mb=%.1f\n", preset.c_str(), (long long)faces,
              (long long)frames, peak_mb());
  return 0;
}

int train_run(Args& a) {
  const std::string preset = a["preset"];
  const int faces_target = std::stoi(a.count("faces") ? a["faces"] : "2000");
  const int reps = std::stoi(a.count("reps") ? a["reps"] : "5");
  SmfConfig c = SmfConfig::preset(preset);
  c.window_state = "reset";  // as the bundled models, and as export writes it for the PyTorch side
  SmfModel<float> model(c);
  const TrainStepCase k = train_step_case(c, faces_target);  // bench_train_step's
  const MeshInputs<float>& m = k.m;
  nn::Adam<float> adam(model.named_parameters());
  double loss_value = 0;
  const double t = bench::median_seconds([&] {
    model.zero_grad();
    Var<float> loss = window_loss(model, m, k.z, k.X, k.J);
    loss_value = double(loss.value()[0]);
    backward(loss);
    adam.step();
  }, reps, 1);
  std::printf("RESULT mode=train impl=smf preset=%s faces=%lld window=%d step_ms=%.1f loss=%.6g peak_mb=%.1f\n", preset.c_str(),
              (long long)m.num_faces(), c.window, 1e3 * t, loss_value, peak_mb());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode;
  CLI::App app{"The C++ side of the PyTorch peer (see the head of peer_smf.cpp).", "peer_smf"};
  app.add_option("MODE", mode, "export | infer | train")->required()->check(CLI::IsMember({"export", "infer", "train"}));
  smf_examples::TextOptions text;
  for (const char* key : {"out", "checkpoint", "preset", "noise", "train-mesh", "mesh", "annotation", "faces", "frames", "outputs",
                          "train", "face-chunk", "reps"})
    text.add(app, key, "see the head of peer_smf.cpp");
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  Args a = text.given(app);
  try {
    if (mode == "export") return export_run(a);
    if (mode == "infer") return infer_run(a);
    return train_run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "peer_smf %s: %s\n", mode.c_str(), e.what());
    return 1;
  }
}
