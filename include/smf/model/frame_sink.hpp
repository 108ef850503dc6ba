#pragma once
// Where streamed frames go: a FrameSink is called once per frame, in order, with the placed
// vertices (#V by 3, the target's own units) and keeps nothing per frame itself.
//   FrameSink                      std::function<void(int64_t frame, const Eigen::MatrixXd& V)>
//   ObjFrameSink(dir, F)           dir/frame_0000.obj, ... (each written atomically)
//   NpyFrameSink(path, T, V)       one float32 [T, V, 3] .npy written frame by frame into a
//                                  temporary sibling; finish() checks all T frames came and renames
//                                  it into place (a destroyed, unfinished sink removes it)
//   tee_sinks({a, b, ...})         calls each in turn
#include <Eigen/Core>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/geom/write_obj.hpp"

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

class NpyFrameSink {
 public:
  NpyFrameSink(std::string path, int64_t frames, int64_t vertices)
      : path_(std::move(path)), tmp_(path_ + ".tmp"), frames_(frames), vertices_(vertices), row_(size_t(vertices * 3)) {
    if (frames < 0 || vertices <= 0) throw std::invalid_argument(path_ + ": NpyFrameSink needs frames >= 0 and vertices > 0");
    out_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw std::runtime_error(path_ + ": cannot open " + tmp_ + " for writing");
    // NPY 1.0 header, padded so that the data starts on a 64-byte boundary.
    std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(frames) + ", " +
                         std::to_string(vertices) + ", 3), }";
    const size_t total = (10 + header.size() + 1 + 63) / 64 * 64;
    header.append(total - 10 - header.size() - 1, ' ');
    header += '\n';
    const unsigned char magic[8] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
    const unsigned char len[2] = {static_cast<unsigned char>(header.size() & 0xff), static_cast<unsigned char>(header.size() >> 8)};
    out_.write(reinterpret_cast<const char*>(magic), 8);
    out_.write(reinterpret_cast<const char*>(len), 2);
    out_.write(header.data(), std::streamsize(header.size()));
  }
  NpyFrameSink(const NpyFrameSink&) = delete;
  NpyFrameSink& operator=(const NpyFrameSink&) = delete;
  ~NpyFrameSink() {
    if (!finished_) {
      out_.close();
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);
    }
  }

  void operator()(int64_t t, const Eigen::MatrixXd& V) {
    if (t != written_) throw std::logic_error(path_ + ": frame " + std::to_string(t) + " out of order (expected " + std::to_string(written_) + ")");
    if (t >= frames_) throw std::logic_error(path_ + ": more than the " + std::to_string(frames_) + " frames announced");
    if (V.rows() != vertices_ || V.cols() != 3)
      throw std::invalid_argument(path_ + ": frame has " + std::to_string(V.rows()) + " by " + std::to_string(V.cols()) +
                                  " values, expected " + std::to_string(vertices_) + " by 3");
    for (int64_t v = 0; v < vertices_; ++v)
      for (int c = 0; c < 3; ++c) row_[size_t(v * 3 + c)] = float(V(v, c));
    out_.write(reinterpret_cast<const char*>(row_.data()), std::streamsize(row_.size() * sizeof(float)));
    if (!out_) throw std::runtime_error(path_ + ": write failed at frame " + std::to_string(t));
    ++written_;
  }

  // Closes the file and renames it into place; throws when frames are missing.
  void finish() {
    if (finished_) return;
    if (written_ != frames_)
      throw std::logic_error(path_ + ": " + std::to_string(written_) + " of " + std::to_string(frames_) + " frames written");
    out_.close();
    if (!out_) throw std::runtime_error(path_ + ": closing " + tmp_ + " failed");
    std::filesystem::rename(tmp_, path_);
    finished_ = true;
  }
  int64_t frames_written() const { return written_; }

 private:
  std::string path_, tmp_;
  int64_t frames_, vertices_, written_ = 0;
  std::vector<float> row_;
  std::ofstream out_;
  bool finished_ = false;
};

}  // namespace smf
