#pragma once
// Quake II MD2 vertex-animated characters: every frame, decompressed (scale * byte + translate),
// with frames grouped into animations by name prefix ("stand01".."stand40" -> "stand").
// Format: https://icculus.org/homepages/phaethon/q3a/formats/md2-schoenblum.html
//
// Conventions of the result: Quake's Z-up, +X-facing axes become the project's Y up, +Z facing
// ((x, y, z) -> (y, z, x), a rotation, so the character's left stays +X); faces are wound
// counter-clockwise seen from outside (MD2 stores them clockwise); every frame is scaled by the
// same factor, chosen so that frame 0 (the first "stand" frame) is `height` metres tall.
#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/geom/mesh.hpp"

namespace smf {

struct Md2Animation {
  std::string name;  // frame-name prefix, e.g. "run"
  int first = 0;     // first frame index
  int count = 0;     // number of consecutive frames
};

struct Md2Model {
  Eigen::MatrixXi F;                     // #F by 3 faces (the same for every frame)
  std::vector<Eigen::MatrixXd> frames;   // [frame] #V by 3 vertex positions, metres
  std::vector<std::string> frame_names;  // [frame] e.g. "stand01"
  std::vector<Md2Animation> animations;  // in file order; frames of one animation are consecutive
  double scale = 1.0;                    // metres per Quake unit applied to every frame

  int num_frames() const { return int(frames.size()); }
  // Frame 0 with the faces: the rest mesh.
  Mesh rest() const { return Mesh{frames.at(0), F}; }
  // Index into animations of the one called `name`, or -1.
  int find_animation(const std::string& name) const {
    for (size_t a = 0; a < animations.size(); ++a)
      if (animations[a].name == name) return int(a);
    return -1;
  }
};

namespace md2_detail {
inline int32_t le32(const unsigned char* p) {
  return int32_t(uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24);
}
inline float lef(const unsigned char* p) {
  const uint32_t u = uint32_t(le32(p));
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
inline std::string prefix(const std::string& name) {
  size_t n = name.size();
  while (n > 0 && name[n - 1] >= '0' && name[n - 1] <= '9') --n;
  return n == 0 ? name : name.substr(0, n);
}
}  // namespace md2_detail

// height <= 0 keeps Quake units (scale = 1).
inline Md2Model read_md2(const std::string& path, double height = 1.7) {
  using namespace md2_detail;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open MD2 file");
  in.seekg(0, std::ios::end);
  const int64_t size = int64_t(in.tellg());
  in.seekg(0, std::ios::beg);
  if (size < 68) throw std::runtime_error(path + ": MD2 file truncated: " + std::to_string(size) + " bytes, header needs 68");
  if (size > (int64_t(1) << 30)) throw std::runtime_error(path + ": MD2 file larger than 1 GiB");
  std::vector<unsigned char> d(static_cast<size_t>(size));
  if (!in.read(reinterpret_cast<char*>(d.data()), size)) throw std::runtime_error(path + ": cannot read MD2 file");
  if (std::memcmp(d.data(), "IDP2", 4) != 0) throw std::runtime_error(path + ": not an MD2 file (magic is not IDP2)");
  auto field = [&](int i) { return le32(d.data() + 4 * i); };
  const int version = field(1), frame_size = field(4), num_xyz = field(6), num_tris = field(8), num_frames = field(10);
  const int ofs_tris = field(13), ofs_frames = field(14);
  if (version != 8) throw std::runtime_error(path + ": unsupported MD2 version " + std::to_string(version) + " (expected 8)");
  // Quake II's own limits are 2048 vertices, 4096 triangles, 512 frames; allow more, but bounded.
  if (num_xyz <= 0 || num_xyz > 65536) throw std::runtime_error(path + ": MD2 header: bad vertex count " + std::to_string(num_xyz));
  if (num_tris <= 0 || num_tris > (1 << 20)) throw std::runtime_error(path + ": MD2 header: bad triangle count " + std::to_string(num_tris));
  if (num_frames <= 0 || num_frames > 65536) throw std::runtime_error(path + ": MD2 header: bad frame count " + std::to_string(num_frames));
  if (frame_size != 40 + 4 * num_xyz)
    throw std::runtime_error(path + ": MD2 header: frame size " + std::to_string(frame_size) + " does not match " +
                             std::to_string(num_xyz) + " vertices (expected " + std::to_string(40 + 4 * num_xyz) + ")");
  auto check_range = [&](int64_t ofs, int64_t bytes, const char* what) {
    if (ofs < 68 || ofs + bytes > size)
      throw std::runtime_error(path + ": MD2 file truncated: " + what + " at byte " + std::to_string(ofs) + " need " +
                               std::to_string(bytes) + " bytes, file has " + std::to_string(size));
  };
  check_range(ofs_tris, int64_t(num_tris) * 12, "triangles");
  check_range(ofs_frames, int64_t(num_frames) * frame_size, "frames");

  Md2Model m;
  m.F.resize(num_tris, 3);
  for (int t = 0; t < num_tris; ++t) {
    const unsigned char* p = d.data() + ofs_tris + 12 * t;
    for (int c = 0; c < 3; ++c) {
      const int v = int(uint16_t(p[2 * c] | p[2 * c + 1] << 8));
      if (v >= num_xyz)
        throw std::runtime_error(path + ": MD2 triangle " + std::to_string(t) + " has vertex index " + std::to_string(v) +
                                 " >= " + std::to_string(num_xyz));
      m.F(t, c == 0 ? 0 : 3 - c) = v;  // reversed: clockwise -> counter-clockwise
    }
  }
  m.frames.resize(size_t(num_frames));
  m.frame_names.resize(size_t(num_frames));
  for (int f = 0; f < num_frames; ++f) {
    const unsigned char* p = d.data() + ofs_frames + int64_t(f) * frame_size;
    Eigen::Vector3d s, tr;
    for (int c = 0; c < 3; ++c) s[c] = lef(p + 4 * c), tr[c] = lef(p + 12 + 4 * c);
    if (!s.allFinite() || !tr.allFinite())
      throw std::runtime_error(path + ": MD2 frame " + std::to_string(f) + " has a non-finite scale or translation");
    const char* name = reinterpret_cast<const char*>(p + 24);
    size_t len = 0;
    while (len < 16 && name[len] != '\0') ++len;  // names need not be NUL-terminated
    m.frame_names[size_t(f)] = std::string(name, len);
    Eigen::MatrixXd& V = m.frames[size_t(f)];
    V.resize(num_xyz, 3);
    for (int v = 0; v < num_xyz; ++v) {
      const unsigned char* q = p + 40 + 4 * v;
      const Eigen::Vector3d x(s[0] * q[0] + tr[0], s[1] * q[1] + tr[1], s[2] * q[2] + tr[2]);
      V.row(v) << x[1], x[2], x[0];
    }
  }
  if (height > 0) {
    const double h = mesh_height(m.frames[0]);
    if (!(h > 0)) throw std::runtime_error(path + ": MD2 frame 0 is flat; cannot scale it to a height");
    m.scale = height / h;
    for (auto& V : m.frames) V *= m.scale;
  }
  for (int f = 0; f < num_frames; ++f) {
    const std::string p = prefix(m.frame_names[size_t(f)]);
    if (m.animations.empty() || m.animations.back().name != p) m.animations.push_back({p, f, 0});
    ++m.animations.back().count;
  }
  return m;
}

}  // namespace smf
