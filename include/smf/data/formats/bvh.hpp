#pragma once
// BVH motion capture: the joint hierarchy (End Sites included, as joints named "<parent>_end"),
// per-joint channel orders, frame time and every frame; forward kinematics and resampling.
//
// Conventions (those of the BVH format): a joint's local rotation is the product of its rotation
// channels in the order listed (e.g. "Zrotation Xrotation Yrotation" gives Rz Rx Ry, angles in
// degrees), and a point p in the joint's frame lies at R p + t in its parent's, where t is the
// OFFSET, except that position channels, when a joint has them, replace the offset's components
// (the root's position channels give its translation). Values are in the file's units: scale
// positions by 1.7 / bvh_rest_height(clip) for a 1.7 m figure (CMU files are Y up, facing +Z).
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/geom/mesh.hpp"
#include "smf/io/warning.hpp"

namespace smf {

struct BvhJoint {
  std::string name;
  int parent = -1;  // index into BvhClip::joints, -1 for the root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<std::string> channels;  // e.g. Xposition Yposition Zposition Zrotation Yrotation Xrotation; empty for End Site
  bool end_site = false;
};

struct BvhClip {
  std::vector<BvhJoint> joints;  // parents before children
  double frame_time = 1.0 / 30.0;  // seconds
  std::vector<Eigen::Vector3d> root_translation;              // [frame]
  std::vector<std::vector<Eigen::Matrix3d>> local_rotation;   // [frame][joint] (identity for End Sites)
  // [frame][joint] translation of joints other than the root that have position channels;
  // empty when none has (the usual case).
  std::vector<std::vector<Eigen::Vector3d>> local_translation;

  int num_frames() const { return int(root_translation.size()); }
  int num_joints() const { return int(joints.size()); }
  double fps() const { return 1.0 / frame_time; }
};

// Index of the joint called `name`, or -1.
inline int find_bvh_joint(const BvhClip& clip, const std::string& name) {
  for (size_t j = 0; j < clip.joints.size(); ++j)
    if (clip.joints[j].name == name) return int(j);
  return -1;
}

namespace bvh_detail {

constexpr int kMaxJoints = 10000;  // caps on what a (damaged) header can make us build
constexpr int kMaxDepth = 512;

struct Token {
  std::string text;
  int line;
};

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string path) : t_(std::move(tokens)), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& what, int line) const {
    throw std::runtime_error(path_ + ":" + std::to_string(line) + ": " + what);
  }
  int line() const { return pos_ < t_.size() ? t_[pos_].line : (t_.empty() ? 1 : t_.back().line); }
  bool done() const { return pos_ >= t_.size(); }
  const std::string& next(const std::string& what) {
    if (done()) fail("unexpected end of hierarchy, expected " + what, line());
    return t_[pos_++].text;
  }
  void expect(const std::string& word) {
    const int l = line();
    const std::string& s = next("'" + word + "'");
    if (s != word) fail("expected '" + word + "', found '" + s + "'", l);
  }
  double number(const std::string& what) {
    const int l = line();
    const std::string& s = next(what);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
      fail("expected a number for " + what + ", found '" + s + "'", l);
    return v;
  }
  Eigen::Vector3d offset() {
    Eigen::Vector3d o;
    for (int c = 0; c < 3; ++c) o[c] = number("OFFSET");
    return o;
  }

  // After "ROOT name" / "JOINT name": the braces and everything inside.
  void joint(std::vector<BvhJoint>& joints, int parent, int depth) {
    if (depth > kMaxDepth) fail("hierarchy nested deeper than " + std::to_string(kMaxDepth), line());
    if (int(joints.size()) >= kMaxJoints) fail("more than " + std::to_string(kMaxJoints) + " joints", line());
    BvhJoint j;
    j.parent = parent;
    j.name = next("a joint name");
    const int self = int(joints.size());
    joints.push_back(j);
    expect("{");
    bool have_offset = false;
    while (true) {
      const int l = line();
      const std::string word = next("'}'");
      if (word == "}") break;
      if (word == "OFFSET") {
        joints[size_t(self)].offset = offset();
        have_offset = true;
      } else if (word == "CHANNELS") {
        const double n = number("the channel count");
        if (n < 0 || n > 6 || n != std::floor(n)) fail("channel count must be 0..6, found " + std::to_string(n), l);
        std::vector<std::string> ch;
        for (int c = 0; c < int(n); ++c) {
          const int lc = line();
          const std::string& name = next("a channel name");
          if (channel_axis(name) < 0) fail("unknown channel '" + name + "' for joint '" + joints[size_t(self)].name + "'", lc);
          for (const auto& prev : ch)
            if (prev == name) fail("channel '" + name + "' repeated for joint '" + joints[size_t(self)].name + "'", lc);
          ch.push_back(name);
        }
        joints[size_t(self)].channels = ch;
      } else if (word == "JOINT") {
        joint(joints, self, depth + 1);
      } else if (word == "End") {
        expect("Site");
        expect("{");
        BvhJoint e;
        e.parent = self;
        e.name = joints[size_t(self)].name + "_end";
        e.end_site = true;
        expect("OFFSET");
        e.offset = offset();
        expect("}");
        if (int(joints.size()) >= kMaxJoints) fail("more than " + std::to_string(kMaxJoints) + " joints", l);
        joints.push_back(e);
      } else {
        fail("unexpected '" + word + "' in joint '" + joints[size_t(self)].name + "'", l);
      }
    }
    if (!have_offset) fail("joint '" + joints[size_t(self)].name + "' has no OFFSET", line());
  }

  static int channel_axis(const std::string& c) {  // 0..2 position x..z, 3..5 rotation x..z, -1 unknown
    static const char* names[6] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
    for (int i = 0; i < 6; ++i)
      if (c == names[i]) return i;
    return -1;
  }

 private:
  std::vector<Token> t_;
  size_t pos_ = 0;
  std::string path_;
};

inline void split_tokens(const std::string& line, int number, std::vector<Token>& out) {
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size()) break;
    if (line[i] == '{' || line[i] == '}') {
      out.push_back({std::string(1, line[i]), number});
      ++i;
      continue;
    }
    const size_t b = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i])) && line[i] != '{' && line[i] != '}') ++i;
    out.push_back({line.substr(b, i - b), number});
  }
}

// "Frames: 12" or "Frame Time: 0.01": the value after the colon on that line.
inline std::string header_value(const std::string& line, const std::string& key, int number, const std::string& path) {
  const size_t k = line.find(key);
  const size_t colon = line.find(':', k == std::string::npos ? 0 : k);
  if (k == std::string::npos || colon == std::string::npos)
    throw std::runtime_error(path + ":" + std::to_string(number) + ": expected '" + key + ": <value>', found '" + line + "'");
  std::string v = line.substr(colon + 1);
  const size_t b = v.find_first_not_of(" \t\r");
  const size_t e = v.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : v.substr(b, e + 1 - b);
}

inline Eigen::Matrix3d axis_rotation(int axis, double degrees) {
  return Eigen::AngleAxisd(degrees * (3.14159265358979323846 / 180.0), Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

}  // namespace bvh_detail

// Read a BVH file. A "Frames:" count that disagrees with the rows present is a warning (the
// rows are used), as is a last row cut short (dropped); anything else malformed throws
// std::runtime_error with the file and line.
inline BvhClip read_bvh(const std::string& path) {
  using namespace bvh_detail;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open BVH file");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);

  size_t motion = 0;
  while (motion < lines.size() && lines[motion].find("MOTION") == std::string::npos) ++motion;
  std::vector<Token> tokens;
  for (size_t i = 0; i < motion; ++i) split_tokens(lines[i], int(i + 1), tokens);
  Parser p(tokens, path);
  if (p.done()) throw std::runtime_error(path + ": empty BVH file (no HIERARCHY)");
  p.expect("HIERARCHY");
  BvhClip clip;
  p.expect("ROOT");
  p.joint(clip.joints, -1, 0);
  if (!p.done()) p.fail("unexpected '" + p.next("") + "' after the root joint (one ROOT per file is supported)", p.line());
  if (motion >= lines.size()) throw std::runtime_error(path + ": no MOTION section");

  // Channel layout of a frame row.
  int total = 0;
  bool other_positions = false;
  for (size_t j = 0; j < clip.joints.size(); ++j) {
    total += int(clip.joints[j].channels.size());
    if (j > 0)
      for (const auto& c : clip.joints[j].channels) other_positions |= Parser::channel_axis(c) < 3;
  }

  size_t li = motion + 1;
  auto skip_blank = [&]() {
    while (li < lines.size() && lines[li].find_first_not_of(" \t\r") == std::string::npos) ++li;
  };
  skip_blank();
  if (li >= lines.size()) throw std::runtime_error(path + ":" + std::to_string(li) + ": MOTION has no 'Frames:' line");
  const std::string frames_text = header_value(lines[li], "Frames", int(li + 1), path);
  char* end = nullptr;
  const long declared = std::strtol(frames_text.c_str(), &end, 10);
  if (end == frames_text.c_str() || *end != '\0' || declared < 0)
    throw std::runtime_error(path + ":" + std::to_string(li + 1) + ": bad frame count '" + frames_text + "'");
  ++li;
  skip_blank();
  if (li >= lines.size()) throw std::runtime_error(path + ":" + std::to_string(li) + ": MOTION has no 'Frame Time:' line");
  const std::string time_text = header_value(lines[li], "Frame Time", int(li + 1), path);
  clip.frame_time = std::strtod(time_text.c_str(), &end);
  if (end == time_text.c_str() || *end != '\0' || !(clip.frame_time > 0) || !std::isfinite(clip.frame_time))
    throw std::runtime_error(path + ":" + std::to_string(li + 1) + ": bad frame time '" + time_text + "' (must be > 0)");
  ++li;

  const int J = clip.num_joints();
  size_t rows = 0;  // reserve for the rows present (not the header's count, which may lie)
  for (size_t r = li; r < lines.size(); ++r) rows += lines[r].find_first_not_of(" \t\r") != std::string::npos;
  clip.root_translation.reserve(rows);
  clip.local_rotation.reserve(rows);
  std::vector<double> row;
  for (; li < lines.size(); ++li) {
    const std::string& l = lines[li];
    if (l.find_first_not_of(" \t\r") == std::string::npos) continue;
    row.clear();
    const char* s = l.c_str();
    while (true) {
      while (*s == ' ' || *s == '\t' || *s == '\r') ++s;
      if (*s == '\0') break;
      const char* e = s;
      while (*e != '\0' && *e != ' ' && *e != '\t' && *e != '\r') ++e;
      double v = 0;
      const char* b = (*s == '+' && e - s > 1) ? s + 1 : s;  // from_chars takes no leading '+'
      const auto r = std::from_chars(b, e, v);
      if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
        throw std::runtime_error(path + ":" + std::to_string(li + 1) + ": bad number in frame " +
                                 std::to_string(clip.num_frames()) + " at column " + std::to_string(row.size() + 1));
      row.push_back(v);
      s = e;
    }
    if (int(row.size()) != total) {
      bool last = true;
      for (size_t r = li + 1; r < lines.size(); ++r) last &= lines[r].find_first_not_of(" \t\r") == std::string::npos;
      const std::string what = path + ":" + std::to_string(li + 1) + ": frame " + std::to_string(clip.num_frames()) +
                               " has " + std::to_string(row.size()) + " values, the hierarchy has " +
                               std::to_string(total) + " channels";
      if (last && int(row.size()) < total) {
        warn(what + " (file cut short?): dropped");
        break;
      }
      throw std::runtime_error(what);
    }
    // Decode the row.
    std::vector<Eigen::Matrix3d> R(size_t(J), Eigen::Matrix3d::Identity());
    std::vector<Eigen::Vector3d> T;
    if (other_positions) T.assign(size_t(J), Eigen::Vector3d::Zero());
    Eigen::Vector3d root = clip.joints[0].offset;
    int c = 0;
    for (int j = 0; j < J; ++j) {
      Eigen::Vector3d t = clip.joints[size_t(j)].offset;
      for (const auto& name : clip.joints[size_t(j)].channels) {
        const int axis = Parser::channel_axis(name);
        if (axis < 3) t[axis] = row[size_t(c)];
        else R[size_t(j)] = R[size_t(j)] * axis_rotation(axis - 3, row[size_t(c)]);
        ++c;
      }
      if (j == 0) root = t;
      else if (other_positions) T[size_t(j)] = t;
    }
    clip.root_translation.push_back(root);
    clip.local_rotation.push_back(std::move(R));
    if (other_positions) clip.local_translation.push_back(std::move(T));
  }
  if (declared != clip.num_frames())
    warn(path + ": header says " + std::to_string(declared) + " frames, the file has " +
         std::to_string(clip.num_frames()) + " rows: using the rows");
  return clip;
}

// Global joint rotations and positions of one frame.
struct BvhPose {
  std::vector<Eigen::Matrix3d> rotation;  // [joint] joint frame to world
  Eigen::MatrixXd position;               // #joints by 3
};

inline Eigen::Vector3d bvh_local_translation(const BvhClip& clip, int frame, int j) {
  if (j == 0) return clip.root_translation[size_t(frame)];
  if (!clip.local_translation.empty()) {
    for (const auto& c : clip.joints[size_t(j)].channels)
      if (c.find("position") != std::string::npos) return clip.local_translation[size_t(frame)][size_t(j)];
  }
  return clip.joints[size_t(j)].offset;
}

// Forward kinematics of one frame.
inline BvhPose bvh_forward_kinematics(const BvhClip& clip, int frame) {
  if (frame < 0 || frame >= clip.num_frames())
    throw std::out_of_range("bvh_forward_kinematics: frame " + std::to_string(frame) + " outside [0, " +
                            std::to_string(clip.num_frames()) + ")");
  const int J = clip.num_joints();
  BvhPose pose;
  pose.rotation.resize(size_t(J));
  pose.position.resize(J, 3);
  for (int j = 0; j < J; ++j) {
    const int p = clip.joints[size_t(j)].parent;
    const Eigen::Vector3d t = bvh_local_translation(clip, frame, j);
    const Eigen::Matrix3d& R = clip.local_rotation[size_t(frame)][size_t(j)];
    if (p < 0) {
      pose.rotation[size_t(j)] = R;
      pose.position.row(j) = t.transpose();
    } else {
      pose.rotation[size_t(j)] = pose.rotation[size_t(p)] * R;
      pose.position.row(j) = pose.position.row(p) + (pose.rotation[size_t(p)] * t).transpose();
    }
  }
  return pose;
}

// #joints by 3 world positions of every joint (End Sites included) at `frame`.
inline Eigen::MatrixXd bvh_global_positions(const BvhClip& clip, int frame) {
  return bvh_forward_kinematics(clip, frame).position;
}

// #joints by 3 positions of the rest pose (offsets only, no rotation), root at its offset.
inline Eigen::MatrixXd bvh_rest_positions(const BvhClip& clip) {
  Eigen::MatrixXd P(clip.num_joints(), 3);
  for (int j = 0; j < clip.num_joints(); ++j) {
    const int p = clip.joints[size_t(j)].parent;
    P.row(j) = clip.joints[size_t(j)].offset.transpose() + (p < 0 ? Eigen::RowVector3d::Zero() : Eigen::RowVector3d(P.row(p)));
  }
  return P;
}

// Vertical (Y) extent of the rest pose, End Sites included: multiply by 1.7 / bvh_rest_height
// to make the figure 1.7 m tall.
inline double bvh_rest_height(const BvhClip& clip) {
  if (clip.joints.empty()) return 0.0;
  return mesh_height(bvh_rest_positions(clip));
}

// Resample to `fps` frames per second over the same duration: rotations by quaternion slerp,
// translations linearly. The first frame is kept; the last is the last whole step.
inline BvhClip resample(const BvhClip& clip, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) throw std::invalid_argument("resample: fps must be > 0");
  BvhClip out;
  out.joints = clip.joints;
  out.frame_time = 1.0 / fps;
  const int N = clip.num_frames();
  if (N == 0) return out;
  const double duration = (N - 1) * clip.frame_time;
  const long M = long(std::floor(duration * fps + 1e-6)) + 1;
  if (M > 100000000L) throw std::invalid_argument("resample: more than 1e8 frames requested");
  const int J = clip.num_joints();
  for (long i = 0; i < M; ++i) {
    const double s = std::min(double(N - 1), double(i) / fps / clip.frame_time);
    const int a = std::min(N - 1, int(std::floor(s)));
    const int b = std::min(N - 1, a + 1);
    const double w = s - a;
    out.root_translation.push_back((1 - w) * clip.root_translation[size_t(a)] + w * clip.root_translation[size_t(b)]);
    std::vector<Eigen::Matrix3d> R(static_cast<size_t>(J));
    for (int j = 0; j < J; ++j) {
      const Eigen::Quaterniond qa(clip.local_rotation[size_t(a)][size_t(j)]);
      const Eigen::Quaterniond qb(clip.local_rotation[size_t(b)][size_t(j)]);
      R[size_t(j)] = qa.slerp(w, qb).toRotationMatrix();
    }
    out.local_rotation.push_back(std::move(R));
    if (!clip.local_translation.empty()) {
      std::vector<Eigen::Vector3d> T(static_cast<size_t>(J));
      for (int j = 0; j < J; ++j)
        T[size_t(j)] = (1 - w) * clip.local_translation[size_t(a)][size_t(j)] + w * clip.local_translation[size_t(b)][size_t(j)];
      out.local_translation.push_back(std::move(T));
    }
  }
  return out;
}

}  // namespace smf
