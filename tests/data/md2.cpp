#include "smf/data/formats/md2.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <cstdio>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <limits>

#include "support/test_models.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_md2_test {

namespace {

void put32(std::string& s, size_t at, int32_t v) {
  for (int i = 0; i < 4; ++i) s[at + size_t(i)] = char((uint32_t(v) >> (8 * i)) & 0xff);
}
void putf(std::string& s, size_t at, float f) {
  int32_t v;
  std::memcpy(&v, &f, 4);
  put32(s, at, v);
}

// A hand-made MD2: one triangle (0, 1, 2), three vertices, frames "wave1", "wave2", "idle".
std::string tiny_md2() {
  const int nxyz = 3, ntri = 1, nframes = 3, frame_size = 40 + 4 * nxyz;
  const int ofs_tris = 68, ofs_frames = ofs_tris + 12 * ntri, ofs_end = ofs_frames + nframes * frame_size;
  std::string s(size_t(ofs_end), '\0');
  s.replace(0, 4, "IDP2");
  const int32_t h[16] = {8, 0, 0, frame_size, 0, nxyz, 0, ntri, 0, nframes, 68, 68, ofs_tris, ofs_frames, ofs_end, ofs_end};
  for (int i = 0; i < 16; ++i) put32(s, size_t(4 + 4 * i), h[i]);
  for (int c = 0; c < 3; ++c) s[size_t(ofs_tris + 2 * c)] = char(c);
  const char* names[3] = {"wave1", "wave2", "idle"};
  for (int f = 0; f < nframes; ++f) {
    const size_t o = size_t(ofs_frames + f * frame_size);
    for (int c = 0; c < 3; ++c) putf(s, o + 4 * size_t(c), 0.5f * float(f + 1));  // scale
    for (int c = 0; c < 3; ++c) putf(s, o + 12 + 4 * size_t(c), float(c));      // translate (0, 1, 2)
    std::memcpy(&s[o + 24], names[f], std::strlen(names[f]));
    const unsigned char v[3][3] = {{0, 0, 0}, {10, 0, 0}, {0, 0, 20}};  // quake x forward, z up
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) s[o + 40 + 4 * size_t(k) + size_t(c)] = char(v[k][c]);
  }
  return s;
}

std::string temp_md2(const std::string& bytes) {
  static const smf::test::TempDir dir("md2", true);  // removed when the tests end
  const std::string p = (dir.path / "test.md2").string();
  std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  return p;
}

std::string error_of(const std::string& bytes) {
  try {
    smf::read_md2(temp_md2(bytes));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("MD2 frames are decompressed, turned Y up and grouped by name") {
  const smf::Md2Model m = smf::read_md2(temp_md2(tiny_md2()), 0.0);  // Quake units
  REQUIRE(m.num_frames() == 3);
  CHECK(m.scale == 1.0);
  CHECK(m.F.row(0) == Eigen::RowVector3i(0, 2, 1));  // rewound counter-clockwise
  // Frame 1: scale 1, translate (0, 1, 2); quake (x, y, z) -> ours (y, z, x).
  CHECK(m.frames[1].row(1) == Eigen::RowVector3d(1, 2, 10));
  CHECK(m.frames[1].row(2) == Eigen::RowVector3d(1, 22, 0));
  CHECK(m.frames[0].row(2) == Eigen::RowVector3d(1, 12, 0));
  CHECK(m.frame_names == std::vector<std::string>{"wave1", "wave2", "idle"});
  REQUIRE(m.animations.size() == 2);
  CHECK(m.animations[0].name == "wave");
  CHECK(m.animations[0].count == 2);
  CHECK(m.animations[1].name == "idle");
  CHECK(m.animations[1].first == 2);
  CHECK(m.find_animation("idle") == 1);
  const smf::Md2Model s = smf::read_md2(temp_md2(tiny_md2()), 1.7);
  CHECK(s.frames[0].col(1).maxCoeff() - s.frames[0].col(1).minCoeff() == doctest::Approx(1.7));
  CHECK(s.scale == doctest::Approx(1.7 / 10.0));
}

TEST_CASE("damaged MD2 files give clear errors") {
  const std::string good = tiny_md2();
  CHECK(error_of(good.substr(0, 40)).find("truncated: 40 bytes") != std::string::npos);
  CHECK(error_of(good.substr(0, good.size() - 1)).find("truncated: frames") != std::string::npos);
  std::string bad = good;
  bad[0] = 'X';
  CHECK(error_of(bad).find("magic") != std::string::npos);
  bad = good;
  put32(bad, 4, 7);
  CHECK(error_of(bad).find("unsupported MD2 version 7") != std::string::npos);
  bad = good;
  bad[68 + 2] = char(5);
  CHECK(error_of(bad).find("triangle 0 has vertex index 5 >= 3") != std::string::npos);
  bad = good;
  put32(bad, 40, 1 << 30);  // frame count
  CHECK(error_of(bad).find("bad frame count") != std::string::npos);
  bad = good;
  put32(bad, 16, 99);  // frame size
  CHECK(error_of(bad).find("frame size 99") != std::string::npos);
  bad = good;
  putf(bad, 68 + 12, std::numeric_limits<float>::quiet_NaN());
  CHECK(error_of(bad).find("frame 0 has a non-finite scale") != std::string::npos);
  CHECK_THROWS_WITH_AS(smf::read_md2("/nonexistent.md2"), doctest::Contains("cannot open"), std::runtime_error);
}

TEST_CASE("MD2 sydney loads all 198 frames in 16 animations, wound outward") {
  const std::string path = assimp_model("MD2/sydney.md2");
  const smf::Md2Model m = smf::read_md2(path);
  CHECK(m.num_frames() == 198);
  CHECK(m.F.rows() == 679);
  CHECK(m.frames[0].rows() == 342);
  CHECK(m.animations.size() == 16);
  CHECK(m.animations[0].name == "stand");
  CHECK(m.animations[0].count == 40);
  const int run = m.find_animation("run");
  REQUIRE(run >= 0);
  CHECK(m.animations[size_t(run)].first == 40);
  CHECK(m.animations[size_t(run)].count == 6);
  CHECK(m.frames[0].col(1).maxCoeff() - m.frames[0].col(1).minCoeff() == doctest::Approx(1.7));
  // Outward winding: positive signed volume.
  double vol = 0;
  const Eigen::MatrixXd& V = m.frames[0];
  for (int f = 0; f < m.F.rows(); ++f)
    vol += Eigen::Vector3d(V.row(m.F(f, 0))).dot(Eigen::Vector3d(V.row(m.F(f, 1))).cross(Eigen::Vector3d(V.row(m.F(f, 2)))));
  CHECK(vol > 0);
  // Frames differ (it animates) but stay the same size.
  CHECK((m.frames[45] - m.frames[0]).norm() > 0.1);
}

TEST_CASE("MD2 faerie loads too (198 frames, same animation set)") {
  const smf::Md2Model m = smf::read_md2(assimp_model("MD2/faerie.md2"));
  CHECK(m.num_frames() == 198);
  CHECK(m.frames[0].rows() == 366);
  CHECK(m.F.rows() == 654);
  CHECK(m.animations.size() == 16);
  CHECK(m.animations.back().name == "death");
}

}  // namespace data_md2_test
