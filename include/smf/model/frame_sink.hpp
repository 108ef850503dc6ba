#pragma once
// Where streamed frames go: a FrameSink is called once per frame, in order, with the placed
// vertices (#V by 3, the target's own units) and keeps nothing per frame itself.
//   FrameSink                      std::function<void(int64_t frame, const Eigen::MatrixXd& V)>
//   ObjFrameSink(dir, F)           dir/frame_0000.obj, ... (each written atomically)
//   NpyFrameSink(path, T, V)       one float32 [T, V, 3] .npy written frame by frame into a
//                                  temporary sibling; finish() checks all T frames came and renames
//                                  it into place (a destroyed, unfinished sink removes it)
//   Pc2FrameSink(path, T, V)       the same frames as a .pc2 point cache (Blender's Mesh Cache,
//                                  3ds Max, Maya), beside an OBJ of the rest mesh in the same order
//   tee_sinks({a, b, ...})         calls each in turn
#include <Eigen/Core>
#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/io/npy.hpp"
#include "smf/geom/write_obj.hpp"
#include "smf/io/atomic_file.hpp"

namespace smf {

using FrameSink = std::function<void(int64_t frame, const Eigen::MatrixXd& V)>;

inline FrameSink tee_sinks(std::vector<FrameSink> sinks) {
  return [sinks = std::move(sinks)](int64_t t, const Eigen::MatrixXd& V) {
    for (const FrameSink& s : sinks) s(t, V);
  };
}

// frame_0000.obj for frame 0 (at least 4 digits).
inline std::string frame_file_name(int64_t frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%04lld.obj", static_cast<long long>(frame));
  return buf;
}

class ObjFrameSink {
 public:
  ObjFrameSink(std::string dir, Eigen::MatrixXi F) : dir_(std::move(dir)), mesh_{Eigen::MatrixXd(), std::move(F)} {
    std::filesystem::create_directories(dir_);
  }
  void operator()(int64_t t, const Eigen::MatrixXd& V) {
    mesh_.V = V;
    write_obj((std::filesystem::path(dir_) / frame_file_name(t)).string(), mesh_);
  }

 private:
  std::string dir_;
  Mesh mesh_;
};

// float32 frames [T, V, 3] after a format's header, written frame by frame into a temporary
// sibling; finish() checks all T frames came and renames it into place (a destroyed, unfinished
// file removes its temporary). NpyFrameSink and Pc2FrameSink are this with their headers.
class StreamedFrameFile {
 public:
  StreamedFrameFile(std::string path, int64_t frames, int64_t vertices, const std::string& header)
      : path_(std::move(path)), frames_(frames), vertices_(vertices), row_(size_t(std::max<int64_t>(vertices, 0) * 3)) {
    if (frames < 0 || vertices <= 0) throw std::invalid_argument(path_ + ": a frame file needs frames >= 0 and vertices > 0");
    if (!host_little_endian()) throw std::runtime_error(path_ + ": frame files are little-endian; big-endian hosts are not supported");
    file_ = std::make_unique<AtomicFile>(path_);
    file_->stream().write(header.data(), std::streamsize(header.size()));
  }

  void operator()(int64_t t, const Eigen::MatrixXd& V) {
    if (t != written_) throw std::logic_error(path_ + ": frame " + std::to_string(t) + " out of order (expected " + std::to_string(written_) + ")");
    if (t >= frames_) throw std::logic_error(path_ + ": more than the " + std::to_string(frames_) + " frames announced");
    if (V.rows() != vertices_ || V.cols() != 3)
      throw std::invalid_argument(path_ + ": frame has " + std::to_string(V.rows()) + " by " + std::to_string(V.cols()) +
                                  " values, expected " + std::to_string(vertices_) + " by 3");
    for (int64_t v = 0; v < vertices_; ++v)
      for (int c = 0; c < 3; ++c) row_[size_t(v * 3 + c)] = float(V(v, c));
    std::ostream& out = file_->stream();
    out.write(reinterpret_cast<const char*>(row_.data()), std::streamsize(row_.size() * sizeof(float)));
    if (!out) throw std::runtime_error(path_ + ": write failed at frame " + std::to_string(t));
    ++written_;
  }

  // Closes the file and renames it into place; throws when frames are missing.
  void finish() {
    if (file_->committed()) return;
    if (written_ != frames_)
      throw std::logic_error(path_ + ": " + std::to_string(written_) + " of " + std::to_string(frames_) + " frames written");
    file_->commit();
  }
  int64_t frames_written() const { return written_; }

 private:
  std::string path_;
  int64_t frames_, vertices_, written_ = 0;
  std::vector<float> row_;
  std::unique_ptr<AtomicFile> file_;  // uncommitted at destruction: its temporary is removed
};

namespace frame_sink_detail {
template <class U>
void append_le(std::string& s, U v) {  // little-endian bytes of a 4-byte int or float
  static_assert(sizeof(U) == 4, "4-byte fields");
  uint32_t u;
  std::memcpy(&u, &v, 4);
  for (int i = 0; i < 4; ++i) s += char((u >> (8 * i)) & 0xff);
}
// PC2 (Blender's Mesh Cache modifier, 3ds Max, Maya): "POINTCACHE2\0", version 1, points,
// start frame, sample rate (frames per sample), samples; then float32 x y z per point and sample.
inline std::string pc2_header(int64_t frames, int64_t vertices, float start_frame, float sample_rate) {
  if (frames > INT32_MAX || vertices > INT32_MAX) throw std::invalid_argument("PC2 holds at most 2^31 - 1 points and samples");
  std::string h("POINTCACHE2\0", 12);
  append_le(h, int32_t(1)), append_le(h, int32_t(vertices)), append_le(h, start_frame), append_le(h, sample_rate);
  append_le(h, int32_t(frames));
  return h;
}
}  // namespace frame_sink_detail

// One float32 [T, V, 3] .npy.
class NpyFrameSink : public StreamedFrameFile {
 public:
  NpyFrameSink(std::string path, int64_t frames, int64_t vertices)
      : StreamedFrameFile(path, frames, vertices, npy_detail::file_header<float>({frames, vertices, 3}, path)) {}
};

// A .pc2 point cache of T frames of V points: one sample per frame from start_frame.
class Pc2FrameSink : public StreamedFrameFile {
 public:
  Pc2FrameSink(std::string path, int64_t frames, int64_t vertices, float start_frame = 0)
      : StreamedFrameFile(std::move(path), frames, vertices, frame_sink_detail::pc2_header(frames, vertices, start_frame, 1.0f)) {}
};

}  // namespace smf
