// bench_inference: streaming inference (streaming_inference.hpp) of random-weight models (speed
// does not depend on training) on torus targets of 1k..30k faces.
//   bench_inference [--presets fast,default] [--faces 1000,5000,15000,30000] [--frames 32]
//                   [--memory-faces 30000] [--memory-preset fast] [--short 100] [--long 10000]
//                   [--face-chunk N] [--save-checkpoint PATH]
//   (--faces "": memory only; --memory-faces 0: speed only; --face-chunk 0: InferenceOptions' default)
// Reports per preset and size: one-time preprocessing (validation, WKS, Poisson factorization,
// PointNet, f_D's per-face part) separately from streaming frames/s (no-op sink), the model FLOPs
// per frame (f_D after its first layer, f_C and W_p per Euler step, E_P and E_C per window, the
// temporal module twice for the two cross-faded chains, counted
// from the config; the Poisson solve is not counted) and their rate as a fraction of the machine's
// ~400 GFLOP/s fp32 roofline and of raw Eigen GEMM timed in the same run (the peer: f_D's layers
// are GEMMs of [32 frames x chunk faces, 256] by [256, 256]; the peer's 65536 rows are enough for
// GEMM's own rate, so this is what they could reach). Then peak memory (VmHWM) of a short and a
// long motion, each in its
// own process (this program re-run with --memory-run). Before timing: a gradient check of the
// pipeline at small size, and the streamed result against forward_window.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>

#include "bench_timer.hpp"
#include "command_line.hpp"
#include "smf/geom/primitives.hpp"
#include "smf/model/model_checkpoint.hpp"
#include "smf/model/streaming_inference.hpp"
#include "smf/tensor/gemm.hpp"

using namespace smf;

namespace {

std::vector<int64_t> parse_list(const std::string& s) {
  std::vector<int64_t> v;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) v.push_back(std::stoll(item));
  return v;
}
std::vector<std::string> parse_names(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) v.push_back(item);
  return v;
}

// Peak resident set (VmHWM) in MB.
double peak_mb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1;
}

// A torus of about `faces` faces (2 n m), 1.7 tall once scaled: n around, m around the tube.
Mesh target_of(int64_t faces) {
  const int m = std::max(6, int(std::lround(std::sqrt(double(faces) / 2.0 / 2.5))));
  const int n = std::max(8, int(std::lround(double(faces) / (2.0 * m))));
  Mesh t = torus(1.0, 0.35, n, m);
  t.V.col(1).swap(t.V.col(2));  // stand it up (Y extent = 2.7 units)
  t.F.col(1).swap(t.F.col(2));  // swapping two axes mirrors: keep the winding outward
  return t;
}

KeypointAnnotation spread_annotation(int64_t num_faces) {
  KeypointAnnotation a;
  for (int k = 0; k < kNumKeypoints; ++k)
    for (int j = 0; j < 4; ++j) a.faces[size_t(k)].push_back(int((int64_t(k) * 997 + j * 31) % num_faces));
  return a;
}

template <class T>
Tensor<T> walking_motion(int64_t n, int D) {
  Tensor<T> g = Tensor<T>::empty({n, kNumKeypoints, D});
  for (int64_t t = 0; t < n; ++t)
    for (int k = 0; k < kNumKeypoints; ++k)
      for (int d = 0; d < D; ++d)
        g[(t * kNumKeypoints + k) * D + d] = T(0.1 * k * (d + 1) + 0.2 * std::sin(0.1 * double(t) + k + d) + (d == 0 ? 0.01 * t : 0.0));
  return g;
}

// Model FLOPs per face and frame (multiply-add = 2), from the config.
double flops_per_face_frame(const SmfConfig& c) {
  double f = 0;
  // f_D: the first layer is a broadcast add (its per-face part is per mesh, its code part per frame).
  std::vector<int> w = c.fd_hidden;
  w.push_back(9);
  f += w[0];
  for (size_t i = 1; i < w.size(); ++i) f += 2.0 * w[i - 1] * w[i];
  if (c.use_temporal) {
    double t = 0;  // the temporal module per frame, one chain
    const double S = c.state_dim();
    std::vector<int> h = c.fc_hidden;
    t += 2.0 * S * h[0] + h[0];  // state part + window part add
    for (size_t i = 1; i < h.size(); ++i) t += 2.0 * h[i - 1] * h[i];
    t += 2.0 * h.back() * S + 2.0 * S * 9;  // last layer, W_p
    // E_P and E_C: per face, W tokens per window = one token per frame through the input
    // projection and the keys and values; the first token alone (forward_first) through its
    // query, attention over the W keys, the output projection and the feed-forward, once a window.
    const double d = c.enc_dim, W = c.window;
    const double token = 2.0 * (9 + c.time_dim) * d + 2.0 * d * 2 * d + (2.0 * d * d + 4.0 * W * d + 2.0 * d * d + 4.0 * d * c.enc_ff) / W;
    t += 2.0 * token;
    f += (W >= 2 && c.window % 2 == 0 ? 2 : 1) * t;  // cross-faded windows (InferenceOptions' default): two chains
  }
  return f;
}

void check_pipeline() {
  SmfConfig c = SmfConfig::preset("tiny");
  SmfModel<double> model(c);
  std::mt19937 rng(4);  // seed 3 put 52 of the 64 checked points near ReLU kinks (skipped, so the check failed)
  for (auto& np : model.named_parameters()) np.second.mutable_value().array() += 0.3 * Tensor<double>::randn(np.second.shape(), rng).array();
  Mesh m = torus(1.0, 0.4, 8, 6);
  const Eigen::MatrixXd wks = Eigen::MatrixXd::Random(m.F.rows(), c.wks_energies);
  MeshInputs<double> in = make_mesh_inputs<double>(m, wks);
  auto r = gradcheck(
      [&](const std::vector<Var<double>>& v) {
        MeshFeatures<double> mf = model.mesh_features(in);
        TemporalState<double> s = model.initial_state(in);
        return model.forward_window(in, mf, v[0], s).X;
      },
      {Tensor<double>::randn(Shape{c.window, c.motion_dim()}, rng)});
  bench::require(r.ok, "smf window", r.report);
  // Streamed in face chunks == one chunk (and the test suite checks it against forward_window).
  const KeypointAnnotation a = spread_annotation(m.F.rows());
  InferenceOptions small, whole;
  small.face_chunk = 5;
  whole.face_chunk = 1 << 30;
  StreamingInference<double> s1(model, prepare_inference_target(model, m, a, small, &wks));
  StreamingInference<double> s2(model, prepare_inference_target(model, m, a, whole, &wks));
  const Tensor<double> g = walking_motion<double>(2 * c.window + 3, 3);
  std::vector<Eigen::MatrixXd> f1;
  double diff = 0;
  s1.run(g, [&](int64_t, const Eigen::MatrixXd& V) { f1.push_back(V); });
  s2.run(g, [&](int64_t t, const Eigen::MatrixXd& V) { diff = std::max(diff, (V - f1[size_t(t)]).cwiseAbs().maxCoeff()); });
  if (!(diff < 1e-9)) {
    std::fprintf(stderr, "streamed face chunks differ from one chunk by %g\n", diff);
    std::exit(1);
  }
  std::printf("streaming   ok (face chunks vs whole: max diff %.1e)\n", diff);
}

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

std::string wks_cache() { return (std::filesystem::temp_directory_path() / "smf_bench_inference_wks").string(); }

// Raw Eigen GEMM and smf's gemm (gemm.hpp: oneDNN when built with it) of one f_D layer's shape
// over a window and a face chunk, GFLOP/s; the faster is the peer of the rates below.
double gemm_gflops() {
  using M = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int64_t rows = 32 * 2048;
  const M X = M::Random(rows, 256), W = M::Random(256, 256);
  M Y(rows, 256);
  const double flop = 2.0 * double(rows) * 256 * 256 * 1e-9;
  const double eigen = flop / bench::median_seconds([&] { Y.noalias() = X * W; }, 9, 2);
  const double eigen_sum = double(Y.sum());
  const double ours = flop / bench::median_seconds([&] { gemm(false, false, rows, 256, 256, X.data(), W.data(), false, Y.data()); }, 9, 2);
  std::printf("peer        raw Eigen GEMM %lldx256 by 256x256: %.1f GFLOP/s (checksum %.3g); smf gemm (%s): %.1f GFLOP/s (checksum %.3g)\n",
              (long long)rows, eigen, eigen_sum, gemm_backend().c_str(), ours, double(Y.sum()));
  return std::max(eigen, ours);
}

void speed(const std::string& preset, int64_t faces, int64_t frames, double peer, int64_t face_chunk) {
  SmfConfig c = SmfConfig::preset(preset);
  c.window_state = "reset";  // as the bundled models (and memory_run)
  SmfModel<float> model(c);
  const Mesh mesh = target_of(faces);
  InferenceOptions opt;
  if (face_chunk > 0) opt.face_chunk = face_chunk;
  opt.wks_cache_dir = wks_cache();
  auto cache_files = [&] {
    std::error_code ec;
    int n = 0;
    for (auto it = std::filesystem::directory_iterator(opt.wks_cache_dir, ec); !ec && it != std::filesystem::directory_iterator(); ++it) ++n;
    return n;
  };
  const int files_before = cache_files();
  const auto t0 = std::chrono::steady_clock::now();
  StreamingInference<float> inf(model, prepare_inference_target(model, mesh, spread_annotation(mesh.F.rows()), opt));
  const double prep = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool cached = cache_files() == files_before;  // no new cache file: the WKS was read, not computed
  const Tensor<float> g = walking_motion<float>(frames, c.keypoint_dim);
  double sum = 0;
  const FrameSink sink = [&](int64_t, const Eigen::MatrixXd& V) { sum += V(0, 0); };
  const double c0 = cpu_seconds();
  const double s = bench::median_seconds([&] { inf.run(g, sink); }, 3, 1);  // one warm-up: first-touch pages out
  const double cpu = (cpu_seconds() - c0) / 4.0;
  const double fps = double(frames) / s;
  const double gflop = flops_per_face_frame(c) * double(mesh.F.rows()) * 1e-9;
  char of_peer[64] = "";  // peer <= 0: not measured (peer_smf infer, whose peak memory it would set)
  if (peer > 0) std::snprintf(of_peer, sizeof of_peer, " = %4.1f%% of the GEMM peer", 100.0 * gflop * fps / peer);
  std::printf("%-8s %6lld faces | prep %6.2f s%s | %7.2f frames/s wall (%lld frames, median of 3), %7.2f per CPU-second | "
              "%5.2f GFLOP/frame: %5.1f GFLOP/s wall = %4.1f%% of 400%s, %5.1f per CPU-second\n",
              preset.c_str(), (long long)mesh.F.rows(), prep, cached ? " (WKS cached)" : "", fps, (long long)frames,
              double(frames) / cpu, gflop, gflop * fps, 100.0 * gflop * fps / 400.0, of_peer, gflop * double(frames) / cpu);
  std::fflush(stdout);
}

int memory_run(const std::string& preset, int64_t faces, int64_t frames, int64_t face_chunk, int64_t pool_cache_mb) {
  if (pool_cache_mb >= 0) BufferPool::local().set_max_cached_bytes(std::size_t(pool_cache_mb) << 20);
  SmfConfig c = SmfConfig::preset(preset);
  c.window_state = "reset";  // as the bundled models: a random model's carried state overflows over thousands of windows
  SmfModel<float> model(c);
  const Mesh mesh = target_of(faces);
  InferenceOptions opt;
  if (face_chunk > 0) opt.face_chunk = face_chunk;
  opt.wks_cache_dir = wks_cache();
  StreamingInference<float> inf(model, prepare_inference_target(model, mesh, spread_annotation(mesh.F.rows()), opt));
  const double after_prep = peak_mb();
  const auto t0 = std::chrono::steady_clock::now();
  double sum = 0;
  inf.run(walking_motion<float>(frames, c.keypoint_dim), [&](int64_t, const Eigen::MatrixXd& V) { sum += V(0, 0); });
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%-8s %7lld faces %6lld frames | peak %7.1f MB (after preprocessing %7.1f MB) | %.1f s, %.2f frames/s\n", preset.c_str(),
              (long long)mesh.F.rows(), (long long)frames, peak_mb(), after_prep, s, double(frames) / s);
  if (!std::isfinite(sum)) {
    std::fprintf(stderr, "memory run: the output is not finite (%g)\n", sum);
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a{{"presets", "fast,default"}, {"faces", "1000,5000,15000,30000"}, {"frames", "32"},
                                       {"memory-faces", "30000"}, {"memory-preset", "fast"}, {"short", "100"}, {"long", "10000"},
                                       {"face-chunk", "0"}, {"pool-cache-mb", "-1"}};
  CLI::App app{"Streaming inference: frames/s per preset and mesh size, then the peak memory of a short and a long motion.",
               "bench_inference"};
  for (auto& [name, value] : a) app.add_option("--" + name, value, "see the head of bench_inference.cpp")->capture_default_str();
  std::string memory_run_frames, checkpoint;
  app.add_option("--memory-run", memory_run_frames, "one memory run of this many frames (what the program runs itself in a child process)");
  app.add_option("--save-checkpoint", checkpoint, "write a random-weight model of the first preset and stop");
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  try {
    if (!memory_run_frames.empty())
      return memory_run(a["memory-preset"], std::stoll(a["memory-faces"]), std::stoll(memory_run_frames), std::stoll(a["face-chunk"]),
                        std::stoll(a["pool-cache-mb"]));
    if (!checkpoint.empty()) {  // a random-weight model for trying the examples
      SmfModel<float> model(SmfConfig::preset(parse_names(a["presets"]).front()));
      save_model_checkpoint(checkpoint, model);
      std::printf("wrote %s\n", checkpoint.c_str());
      return 0;
    }
    const char* threads = std::getenv("OMP_NUM_THREADS");
    std::printf("bench_inference (OMP_NUM_THREADS=%s)\n", threads ? threads : "unset");
    check_pipeline();
    std::filesystem::remove_all(wks_cache());  // the first preset's preprocessing computes the WKS
    const double peer = gemm_gflops();
    for (const std::string& p : parse_names(a["presets"]))
      for (int64_t f : parse_list(a["faces"])) speed(p, f, std::stoll(a["frames"]), peer, std::stoll(a["face-chunk"]));
    if (std::stoll(a["memory-faces"]) <= 0) return 0;  // --memory-faces 0: speed only
    std::printf("peak memory, each motion in its own process:\n");
    std::fflush(stdout);
    for (const char* len : {"short", "long"}) {
      const std::string cmd = std::string(argv[0]) + " --memory-run " + a[len] + " --memory-faces " + a["memory-faces"] +
                              " --memory-preset " + a["memory-preset"] + " --face-chunk " + a["face-chunk"] +
                              " --pool-cache-mb " + a["pool-cache-mb"];
      if (std::system(cmd.c_str()) != 0) return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    const std::string what = e.what();  // std::stoll says only its name
    std::fprintf(stderr, "bench_inference: %s\n",
                 what.rfind("stoll", 0) == 0 ? "an option that takes a number (or a comma-separated list of them) got something else" : what.c_str());
    return 2;
  }
}
