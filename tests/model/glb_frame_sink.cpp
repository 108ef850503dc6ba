#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "smf/geom/primitives.hpp"
#include "smf/model/glb_frame_sink.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace model_glb_frame_sink_test {

using namespace smf;
namespace fs = std::filesystem;

namespace {

// A .glb read back by hand: its JSON and binary chunk.
struct Glb {
  nlohmann::json json;
  std::string bin;
  uint32_t length = 0;
};

Glb read_glb(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto u32 = [&](size_t at) {
    uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
  };
  REQUIRE(b.size() >= 28);
  REQUIRE(u32(0) == 0x46546C67);  // "glTF"
  REQUIRE(u32(4) == 2);
  Glb g;
  g.length = u32(8);
  const uint32_t json_len = u32(12);
  REQUIRE(u32(16) == 0x4E4F534A);
  g.json = nlohmann::json::parse(b.substr(20, json_len));
  const size_t bin_at = 20 + json_len;
  REQUIRE(u32(bin_at + 4) == 0x004E4942);
  g.bin = b.substr(bin_at + 8, u32(bin_at));
  CHECK(g.length == b.size());
  CHECK(json_len % 4 == 0);
  return g;
}

// Accessor i's floats.
std::vector<float> floats(const Glb& g, int i) {
  const auto& a = g.json["accessors"][size_t(i)];
  const auto& v = g.json["bufferViews"][a["bufferView"].get<size_t>()];
  const size_t n = a["count"].get<size_t>() * (a["type"] == "VEC3" ? 3 : 1);
  std::vector<float> out(n);
  std::memcpy(out.data(), g.bin.data() + v["byteOffset"].get<size_t>() + a["byteOffset"].get<size_t>(), n * 4);
  return out;
}

// Frame t as a glTF player shows it: the visible node's base plus its selected morph target.
Eigen::MatrixXd frame_from_glb(const Glb& g, int64_t t, int64_t group) {
  const int64_t node = t / group, j = t % group;
  const auto& prim = g.json["meshes"][size_t(node)]["primitives"][0];
  std::vector<float> P = floats(g, prim["attributes"]["POSITION"].get<int>());
  if (j > 0) {
    const std::vector<float> D = floats(g, prim["targets"][size_t(j - 1)]["POSITION"].get<int>());
    for (size_t i = 0; i < P.size(); ++i) P[i] += D[i];
  }
  Eigen::MatrixXd X(P.size() / 3, 3);
  for (Eigen::Index v = 0; v < X.rows(); ++v)
    for (int c = 0; c < 3; ++c) X(v, c) = P[size_t(v * 3 + c)];
  return X;
}

Eigen::MatrixXd moving(const Mesh& m, int t) {
  Eigen::MatrixXd V = m.V;
  V.col(1) *= 1.0 + 0.3 * std::sin(0.4 * t);
  V.col(0).array() += 0.1 * t;
  return V;
}

}  // namespace

TEST_CASE("glb frame sink: every frame comes back from its group's base and morph target; STEP weights and visibility") {
  smf::test::TempDir dir("glb", true);
  const Mesh m = icosphere(1);
  const int64_t T = 11, G = 4;  // groups of frames 0-3, 4-7, 8-10
  const std::string path = (dir.path / "motion.glb").string();
  {
    GlbFrameSink glb(path, m.F, T, m.V.rows(), 25.0, G);
    for (int t = 0; t < T; ++t) glb(t, moving(m, t));
    CHECK_FALSE(fs::exists(path));  // only under its final name once complete
    glb.finish();
  }
  REQUIRE(fs::exists(path));
  CHECK_FALSE(smf::test::has_temporary(path));
  const Glb g = read_glb(path);
  REQUIRE(g.json["meshes"].size() == 3);
  CHECK(g.json["meshes"][2]["primitives"][0]["targets"].size() == 2);
  for (int t = 0; t < T; ++t) {
    CAPTURE(t);
    CHECK((frame_from_glb(g, t, G) - moving(m, t)).cwiseAbs().maxCoeff() < 1e-5);
  }
  // POSITION min/max (required by glTF) are the data's.
  const auto& base = g.json["accessors"][g.json["meshes"][1]["primitives"][0]["attributes"]["POSITION"].get<size_t>()];
  const Eigen::MatrixXd X4 = moving(m, 4);
  CHECK(base["min"][0].get<double>() == doctest::Approx(X4.col(0).minCoeff()).epsilon(1e-6));
  CHECK(base["max"][1].get<double>() == doctest::Approx(X4.col(1).maxCoeff()).epsilon(1e-6));
  // The animation: for node 1, the weights select target t - 4 - 1 at frame t (none at its base),
  // at t / fps; its scale is 0 before frame 4, 1 from frame 4, 0 from frame 8.
  const auto& anim = g.json["animations"][0];
  for (const auto& ch : anim["channels"]) {
    if (ch["target"]["node"] != 1) continue;
    const auto& s = anim["samplers"][ch["sampler"].get<size_t>()];
    CHECK(s["interpolation"] == "STEP");
    const std::vector<float> in = floats(g, s["input"].get<int>()), out = floats(g, s["output"].get<int>());
    if (ch["target"]["path"] == "weights") {
      REQUIRE(in.size() == 4);
      CHECK(in[0] == doctest::Approx(4 / 25.0));
      for (size_t j = 0; j < 4; ++j)
        for (size_t k = 0; k < 3; ++k) CHECK(out[j * 3 + k] == (j > 0 && k == j - 1 ? 1.0f : 0.0f));
    } else {
      CHECK(ch["target"]["path"] == "scale");
      REQUIRE(in.size() == 3);
      CHECK(in[1] == doctest::Approx(4 / 25.0));
      CHECK(in[2] == doctest::Approx(8 / 25.0));
      CHECK(out == std::vector<float>{0, 0, 0, 1, 1, 1, 0, 0, 0});
    }
  }
}

TEST_CASE("glb frame sink: bad input is refused naming the file; an unfinished sink leaves nothing") {
  smf::test::TempDir dir("glb_bad", true);
  const Mesh m = icosphere(1);
  const std::string path = (dir.path / "motion.glb").string();
  CHECK_THROWS_WITH_AS(GlbFrameSink(path, m.F, 0, m.V.rows(), 30), doctest::Contains("frames >= 1"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(GlbFrameSink(path, m.F, 3, m.V.rows(), 0), doctest::Contains("fps"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(GlbFrameSink(path, m.F, 3, 5, 30), doctest::Contains("indices into the 5 vertices"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(GlbFrameSink(path, m.F, 100000, 100000, 30), doctest::Contains("4 GB"), std::invalid_argument);
  {
    GlbFrameSink glb(path, m.F, 3, m.V.rows(), 30);
    CHECK_THROWS_WITH_AS(glb(1, m.V), doctest::Contains("out of order"), std::logic_error);
    CHECK_THROWS_WITH_AS(glb(0, Eigen::MatrixXd::Zero(4, 3)), doctest::Contains(path.c_str()), std::invalid_argument);
    Eigen::MatrixXd bad = m.V;
    bad(2, 1) = std::nan("");
    CHECK_THROWS_WITH_AS(glb(0, bad), doctest::Contains("NaN"), std::invalid_argument);
    glb(0, m.V);
    CHECK_THROWS_WITH_AS(glb.finish(), doctest::Contains("1 of 3 frames"), std::logic_error);
  }
  CHECK(fs::is_empty(dir.path));
}

TEST_CASE("glb frame sink: keypoints and fps in the root's extras, in an accessor no node uses") {
  smf::test::TempDir dir("glb_keypoints", true);
  const Mesh m = icosphere(1);
  const int64_t T = 5;
  const std::string path = (dir.path / "motion.glb").string();
  Eigen::MatrixXd K(T, 6);  // two keypoints
  for (int t = 0; t < T; ++t) K.row(t) << t, 1, 2, 3, -t, 0.5 * t;
  {
    GlbFrameSink glb(path, m.F, T, m.V.rows(), 24.0, 2);
    CHECK_THROWS_WITH_AS(glb.keypoints(K.topRows(3)), doctest::Contains("5 by 3k"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(glb.keypoints(K, {-1}), doctest::Contains("one parent per keypoint"), std::invalid_argument);
    glb.keypoints(K, {-1, 0});
    for (int t = 0; t < T; ++t) glb(t, moving(m, t));
    glb.finish();
  }
  const Glb g = read_glb(path);
  const auto& smf = g.json["extras"]["smf"];
  CHECK(smf["fps"].get<double>() == 24.0);
  CHECK(smf["frames"].get<int>() == T);
  CHECK(smf["keypoints"]["count"].get<int>() == 2);
  CHECK(smf["keypoints"]["parents"] == nlohmann::json::array({-1, 0}));
  const int a = smf["keypoints"]["accessor"].get<int>();
  CHECK(g.json["accessors"][size_t(a)]["count"].get<int>() == T * 2);
  const std::vector<float> k = floats(g, a);
  for (int t = 0; t < T; ++t)
    for (int c = 0; c < 6; ++c) CHECK(k[size_t(t * 6 + c)] == float(K(t, c)));
  for (int t = 0; t < T; ++t) CHECK((frame_from_glb(g, t, 2) - moving(m, t)).cwiseAbs().maxCoeff() < 1e-5);  // frames unchanged
}

}  // namespace model_glb_frame_sink_test
