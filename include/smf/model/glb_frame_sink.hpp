#pragma once
// GlbFrameSink: streamed frames as one glTF 2.0 binary (.glb) animation, for Blender, three.js,
// Unity and any glTF viewer.
//   GlbFrameSink glb(path, F, T, V, fps);   then glb(t, V) per frame, glb.finish()
//
// Layout: the frames in groups of `group` (64) consecutive frames, one mesh and node per group.
// A group's mesh is its first frame (positions and normals) with one morph target per other frame
// (position and normal deltas); a STEP weight animation selects the frame's target, and a STEP
// scale animation shows the group's node (scale 1) during its frames only (0 otherwise). Why groups:
// one mesh with a target per frame needs T x T animated weights (400 MB at 10,000 frames); one
// mesh per frame needs T objects in Blender. Groups need T x 64 weights and T / 64 objects.
//
// Streaming: each frame's 2 x V x 3 floats go to a temporary sibling ("<path>.frames.tmp.<pid>") as they come (only the
// per-frame min/max stays in memory); finish() checks all T frames came, writes the header, the
// JSON and the binary chunk atomically (io/atomic_file.hpp). An unfinished sink removes its
// temporary. Times are t / fps seconds; Y up, the target's own units (as frames.npy).
//
// The root's extras.smf holds {fps, frames} and, when keypoints() gave them, {keypoints: {accessor,
// count, parents}}: the driving keypoints of every frame (T x count VEC3 floats, frame-major) in the
// mesh's units, for viewer/index.html. No node or mesh uses that accessor, so Blender, three.js and
// other glTF clients show the mesh alone (the validator notes it as an unused object, an info).
#include <unistd.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "smf/io/npy.hpp"
#include "smf/geom/vertex_normals.hpp"
#include "smf/io/atomic_file.hpp"

namespace smf {

class GlbFrameSink {
 public:
  // F  #F by 3 faces (of every frame); frames T >= 1; vertices V; fps > 0; group >= 1 frames per mesh
  GlbFrameSink(std::string path, Eigen::MatrixXi F, int64_t frames, int64_t vertices, double fps, int64_t group = 64)
      : path_(std::move(path)), data_tmp_(path_ + ".frames.tmp." + std::to_string(::getpid())), F_(std::move(F)), frames_(frames), vertices_(vertices), fps_(fps),
        group_(group) {
    if (frames < 1 || vertices < 1) throw std::invalid_argument(path_ + ": a .glb animation needs frames >= 1 and vertices >= 1");
    if (!(fps > 0) || !std::isfinite(fps)) throw std::invalid_argument(path_ + ": fps must be positive, got " + std::to_string(fps));
    if (group < 1) throw std::invalid_argument(path_ + ": group must be at least 1 frame");
    if (F_.cols() != 3 || F_.rows() < 1 || F_.minCoeff() < 0 || F_.maxCoeff() >= vertices)
      throw std::invalid_argument(path_ + ": faces must be #F by 3 indices into the " + std::to_string(vertices) + " vertices");
    if (!host_little_endian()) throw std::runtime_error(path_ + ": .glb is little-endian; big-endian hosts are not supported");
    const double bytes = double(frames) * double(block_bytes()) * 2 + double(F_.size()) * 4 + double(frames) * (4 + 4 * double(group)) + 1e6;
    if (bytes > double(std::numeric_limits<uint32_t>::max()))
      throw std::invalid_argument(path_ + ": " + std::to_string(frames) + " frames of " + std::to_string(vertices) +
                                  " vertices exceed the 4 GB a .glb holds (write fewer frames, or use frames.npy / .pc2)");
    data_.open(data_tmp_, std::ios::binary | std::ios::trunc);
    if (!data_) throw std::runtime_error(path_ + ": cannot open " + data_tmp_ + " for writing");
  }
  GlbFrameSink(const GlbFrameSink&) = delete;
  GlbFrameSink& operator=(const GlbFrameSink&) = delete;
  ~GlbFrameSink() {
    std::error_code ec;
    data_.close();
    std::filesystem::remove(data_tmp_, ec);
  }

  // V  #V by 3, frame t (in order)
  void operator()(int64_t t, const Eigen::MatrixXd& V) {
    if (t != written_) throw std::logic_error(path_ + ": frame " + std::to_string(t) + " out of order (expected " + std::to_string(written_) + ")");
    if (t >= frames_) throw std::logic_error(path_ + ": more than the " + std::to_string(frames_) + " frames announced");
    if (V.rows() != vertices_ || V.cols() != 3)
      throw std::invalid_argument(path_ + ": frame has " + std::to_string(V.rows()) + " by " + std::to_string(V.cols()) + " values, expected " +
                                  std::to_string(vertices_) + " by 3");
    if (!V.allFinite()) throw std::invalid_argument(path_ + ": frame " + std::to_string(t) + " holds NaN or Inf");
    const Eigen::MatrixXf P = V.cast<float>(), N = vertex_normals(V, F_).cast<float>();
    if (t % group_ == 0) base_P_ = P, base_N_ = N;
    // The group's first frame as it is, the others as deltas from it (their morph target).
    write_block(t % group_ == 0 ? P : Eigen::MatrixXf(P - base_P_), t % group_ == 0 ? N : Eigen::MatrixXf(N - base_N_));
    ++written_;
  }

  // K  T by 3k keypoints (row t: frame t's x y z per keypoint, the mesh's units); parents: each
  // keypoint's parent index (-1 for none), or empty. Any time before finish().
  void keypoints(const Eigen::MatrixXd& K, std::vector<int> parents = {}) {
    if (K.rows() != frames_ || K.cols() < 3 || K.cols() % 3 != 0 || !K.allFinite())
      throw std::invalid_argument(path_ + ": keypoints must be " + std::to_string(frames_) + " by 3k finite values");
    if (!parents.empty() && int64_t(parents.size()) * 3 != K.cols()) throw std::invalid_argument(path_ + ": one parent per keypoint");
    keypoints_ = K.cast<float>();
    parents_ = std::move(parents);
  }

  // Writes the .glb and renames it into place; throws when frames are missing.
  void finish() {
    if (finished_) return;
    if (written_ != frames_) throw std::logic_error(path_ + ": " + std::to_string(written_) + " of " + std::to_string(frames_) + " frames written");
    data_.close();
    if (!data_) throw std::runtime_error(path_ + ": writing " + data_tmp_ + " failed");
    std::string tail;  // the binary chunk after the frames: indices, times, weights, visibility
    nlohmann::json gltf = layout(tail);
    std::string json = gltf.dump();
    json.append((4 - json.size() % 4) % 4, ' ');
    const uint64_t frame_bytes = uint64_t(frames_) * 2 * block_bytes(), bin = frame_bytes + tail.size();
    const uint64_t total = 12 + 8 + json.size() + 8 + bin;
    if (total > std::numeric_limits<uint32_t>::max()) throw std::runtime_error(path_ + ": the .glb would exceed 4 GB");
    write_file_atomic(path_, [&](std::ostream& out) {
      put_u32(out, 0x46546C67), put_u32(out, 2), put_u32(out, uint32_t(total));  // "glTF", version 2
      put_u32(out, uint32_t(json.size())), put_u32(out, 0x4E4F534A), out.write(json.data(), std::streamsize(json.size()));  // JSON
      put_u32(out, uint32_t(bin)), put_u32(out, 0x004E4942);                                                              // BIN
      std::ifstream in(data_tmp_, std::ios::binary);
      out << in.rdbuf();
      out.write(tail.data(), std::streamsize(tail.size()));
    });
    finished_ = true;
  }

 private:
  uint64_t block_bytes() const { return uint64_t(vertices_) * 3 * sizeof(float); }

  void write_block(const Eigen::MatrixXf& P, const Eigen::MatrixXf& N) {
    for (const Eigen::MatrixXf* M : {&P, &N}) {
      const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> R = *M;  // x y z per vertex
      data_.write(reinterpret_cast<const char*>(R.data()), std::streamsize(block_bytes()));
      std::array<float, 6> mm;
      for (int c = 0; c < 3; ++c) mm[size_t(c)] = R.col(c).minCoeff(), mm[size_t(3 + c)] = R.col(c).maxCoeff();
      bounds_.push_back(mm);
    }
    if (!data_) throw std::runtime_error(path_ + ": write failed at frame " + std::to_string(written_));
  }

  static void put_u32(std::ostream& out, uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); }
  static void append(std::string& s, const void* p, size_t n) { s.append(static_cast<const char*>(p), n); }

  // The glTF JSON; appends the binary data after the frames to `tail`.
  nlohmann::json layout(std::string& tail) const {
    using nlohmann::json;
    const uint64_t frame_bytes = uint64_t(frames_) * 2 * block_bytes();
    json accessors = json::array(), meshes = json::array(), nodes = json::array(), samplers = json::array(), channels = json::array();
    json views = json::array();
    auto view = [&](uint64_t offset, uint64_t length, int target = 0, int stride = 0) {
      json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
      if (target) v["target"] = target;
      if (stride) v["byteStride"] = stride;
      views.push_back(v);
      return int(views.size()) - 1;
    };
    auto accessor = [&](int v, uint64_t offset, int64_t count, int component, const char* type, json extra = json::object()) {
      json a = {{"bufferView", v}, {"byteOffset", offset}, {"componentType", component}, {"count", count}, {"type", type}};
      a.update(extra);
      accessors.push_back(a);
      return int(accessors.size()) - 1;
    };
    auto vec3_bounds = [&](size_t block) {
      const auto& b = bounds_[block];
      return json{{"min", {b[0], b[1], b[2]}}, {"max", {b[3], b[4], b[5]}}};
    };
    constexpr int kFloat = 5126, kUint = 5125, kArray = 34962, kElements = 34963;
    const int frame_view = view(0, frame_bytes, kArray, 12);  // every frame's attributes, x y z floats
    // Indices.
    const int index_view = view(frame_bytes + tail.size(), uint64_t(F_.size()) * 4, kElements);
    for (Eigen::Index f = 0; f < F_.rows(); ++f)
      for (int c = 0; c < 3; ++c) {
        const uint32_t i = uint32_t(F_(f, c));
        append(tail, &i, 4);
      }
    const int indices = accessor(index_view, 0, F_.size(), kUint, "SCALAR");
    auto time = [&](int64_t t) { return float(double(t) / fps_); };
    int time_view = -1;  // every frame's time, for the weight animations (made when one needs it)
    auto times = [&] {
      if (time_view < 0) {
        const uint64_t at = frame_bytes + tail.size();
        for (int64_t t = 0; t < frames_; ++t) {
          const float s = time(t);
          append(tail, &s, 4);
        }
        time_view = view(at, uint64_t(frames_) * 4);
      }
      return time_view;
    };
    const int64_t groups = (frames_ + group_ - 1) / group_;
    json scene_nodes = json::array();
    for (int64_t g = 0; g < groups; ++g) {
      const int64_t s = g * group_, e = std::min(frames_, s + group_), n = e - s;  // frames [s, e)
      json prim = {{"attributes", {{"POSITION", accessor(frame_view, uint64_t(s) * 2 * block_bytes(), vertices_, kFloat, "VEC3", vec3_bounds(size_t(2 * s)))},
                                   {"NORMAL", accessor(frame_view, uint64_t(s) * 2 * block_bytes() + block_bytes(), vertices_, kFloat, "VEC3")}}},
                   {"indices", indices},
                   {"mode", 4}};
      json mesh = {{"name", "frames " + std::to_string(s) + "-" + std::to_string(e - 1)}, {"primitives", json::array()}};
      if (n > 1) {
        json targets = json::array(), names = json::array();
        for (int64_t t = s + 1; t < e; ++t) {
          targets.push_back({{"POSITION", accessor(frame_view, uint64_t(t) * 2 * block_bytes(), vertices_, kFloat, "VEC3", vec3_bounds(size_t(2 * t)))},
                             {"NORMAL", accessor(frame_view, uint64_t(t) * 2 * block_bytes() + block_bytes(), vertices_, kFloat, "VEC3")}});
          names.push_back("frame " + std::to_string(t));
        }
        prim["targets"] = targets;
        mesh["weights"] = std::vector<float>(size_t(n - 1), 0.0f);
        mesh["extras"] = {{"targetNames", names}};
      }
      mesh["primitives"].push_back(prim);
      meshes.push_back(mesh);
      json node = {{"name", "frames " + std::to_string(s) + "-" + std::to_string(e - 1)}, {"mesh", g}};
      if (g > 0) node["scale"] = {0.0, 0.0, 0.0};
      nodes.push_back(node);
      scene_nodes.push_back(g);
      const json time_bounds = {{"min", {time(s)}}, {"max", {time(e - 1)}}};
      // Weights: at frame s all zero (the base), at frame s + j target j - 1 alone.
      if (n > 1) {
        const uint64_t at = frame_bytes + tail.size();
        for (int64_t j = 0; j < n; ++j)
          for (int64_t k = 0; k < n - 1; ++k) {
            const float w = j > 0 && k == j - 1 ? 1.0f : 0.0f;
            append(tail, &w, 4);
          }
        const int wv = view(at, uint64_t(n) * uint64_t(n - 1) * 4);
        const int tv = times();
        samplers.push_back({{"input", accessor(tv, uint64_t(s) * 4, n, kFloat, "SCALAR", time_bounds)},
                            {"output", accessor(wv, 0, n * (n - 1), kFloat, "SCALAR")},
                            {"interpolation", "STEP"}});
        channels.push_back({{"sampler", int(samplers.size()) - 1}, {"target", {{"node", g}, {"path", "weights"}}}});
      }
      // Visibility: scale 1 from frame s, 0 from frame e (and before s).
      if (groups > 1) {
        std::vector<float> keys, scales;
        if (s > 0) keys.push_back(0.0f), scales.insert(scales.end(), {0, 0, 0});
        keys.push_back(time(s)), scales.insert(scales.end(), {1, 1, 1});
        if (e < frames_) keys.push_back(time(e)), scales.insert(scales.end(), {0, 0, 0});
        const uint64_t at = frame_bytes + tail.size();
        append(tail, keys.data(), keys.size() * 4);
        append(tail, scales.data(), scales.size() * 4);
        const int kv = view(at, keys.size() * 4), sv = view(at + keys.size() * 4, scales.size() * 4);
        samplers.push_back({{"input", accessor(kv, 0, int64_t(keys.size()), kFloat, "SCALAR", {{"min", {keys.front()}}, {"max", {keys.back()}}})},
                            {"output", accessor(sv, 0, int64_t(keys.size()), kFloat, "VEC3")},
                            {"interpolation", "STEP"}});
        channels.push_back({{"sampler", int(samplers.size()) - 1}, {"target", {{"node", g}, {"path", "scale"}}}});
      }
    }
    json smf = {{"fps", fps_}, {"frames", frames_}};
    if (keypoints_.size() > 0) {
      const uint64_t at = frame_bytes + tail.size();
      const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> K = keypoints_;
      append(tail, K.data(), size_t(K.size()) * 4);
      const int kv = view(at, uint64_t(K.size()) * 4);
      smf["keypoints"] = {{"accessor", accessor(kv, 0, K.size() / 3, kFloat, "VEC3")}, {"count", K.cols() / 3}, {"parents", parents_}};
    }
    json gltf = {{"asset", {{"version", "2.0"}, {"generator", "smf GlbFrameSink"}}},
                 {"scene", 0},
                 {"scenes", {{{"nodes", scene_nodes}}}},
                 {"nodes", nodes},
                 {"meshes", meshes},
                 {"accessors", accessors},
                 {"bufferViews", views},
                 {"buffers", {{{"byteLength", frame_bytes + tail.size()}}}},
                 {"extras", {{"smf", smf}}}};
    if (!channels.empty()) gltf["animations"] = {{{"name", "motion"}, {"samplers", samplers}, {"channels", channels}}};
    return gltf;
  }

  std::string path_, data_tmp_;
  Eigen::MatrixXi F_;
  int64_t frames_, vertices_;
  double fps_;
  int64_t group_, written_ = 0;
  std::ofstream data_;
  Eigen::MatrixXf base_P_, base_N_;
  Eigen::MatrixXf keypoints_;  // T by 3k, or empty
  std::vector<int> parents_;
  std::vector<std::array<float, 6>> bounds_;  // per block (frame t: 2t positions, 2t + 1 normals): min xyz, max xyz
  bool finished_ = false;
};

}  // namespace smf
