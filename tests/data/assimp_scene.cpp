#ifdef SMF_HAVE_ASSIMP
#include "smf/data/formats/assimp_scene.hpp"
#include "smf/data/formats/read_mesh.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "support/test_models.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_assimp_scene_test {

// glTF's SimpleSkin: a 1 x 2 strip of 10 vertices, 2 joints (node 1 at y = 1, node 2 its child),
// both inverse bind matrices translate by (-0.5, -1, 0); the animation turns node 2 about Z
// (90 degrees at t = 1 s); weights on node 2 go 0, 0.25, 0.5, 0.75, 1 from bottom to top.
TEST_CASE("assimp: glTF SimpleSkin rest mesh and baked skinning against closed form") {
  const std::string path = assimp_model("glTF2/simple_skin/simple_skin.gltf");
  const smf::RiggedAsset a(path, 0.0);
  const smf::Mesh& rest = a.rest();
  CHECK(rest.V.rows() == 10);
  CHECK(rest.F.rows() == 8);
  CHECK(rest.V.col(1).maxCoeff() == doctest::Approx(2.0));
  REQUIRE(a.num_animations() == 1);
  CHECK(a.animation_duration(0) == doctest::Approx(5.5));
  // The rest pose is the skinned static pose: shifted by -0.5 in x. Find its top and bottom left.
  int top = -1, bottom = -1;
  for (int v = 0; v < 10; ++v) {
    if ((rest.V.row(v) - Eigen::RowVector3d(-0.5, 2, 0)).norm() < 1e-6) top = v;
    if ((rest.V.row(v) - Eigen::RowVector3d(-0.5, 0, 0)).norm() < 1e-6) bottom = v;
  }
  REQUIRE(top >= 0);
  REQUIRE(bottom >= 0);
  const Eigen::MatrixXd P = a.pose(0, 1.0);
  // Top: T(0,1,0) Rz90 T(-0.5,-1,0) (0,2,0) = (0,1,0) + Rz90 (-0.5, 1, 0) = (-1, 0.5, 0).
  CHECK(P(top, 0) == doctest::Approx(-1.0).epsilon(1e-5));
  CHECK(P(top, 1) == doctest::Approx(0.5).epsilon(1e-5));
  CHECK(P(bottom, 0) == doctest::Approx(-0.5).epsilon(1e-5));  // weight 1 on node 1: shifted only
  CHECK(P(bottom, 1) == doctest::Approx(0.0).epsilon(1e-5));
  const std::vector<Eigen::MatrixXd> frames = a.bake(0, 10.0);
  CHECK(frames.size() == 56);
  CHECK((frames[10] - P).norm() < 1e-9);
  CHECK_THROWS_AS(a.pose(1, 0.0), std::invalid_argument);
  const smf::RiggedAsset scaled(path, 1.7);
  CHECK(scaled.rest().V.col(1).maxCoeff() == doctest::Approx(1.7));
  CHECK((scaled.pose(0, 1.0) - P * (1.7 / 2.0)).norm() < 1e-9);
}

TEST_CASE("assimp: a real skinned character (DirectX BCN_Epileptic) bakes a moving sequence") {
  const std::string path = assimp_model("X/BCN_Epileptic.X");
  const smf::RiggedAsset a(path);
  CHECK(a.rest().V.rows() > 1000);
  CHECK(a.rest().F.rows() > 1000);
  REQUIRE(a.num_animations() >= 1);
  const double d = a.animation_duration(0);
  CHECK(d > 0);
  const Eigen::MatrixXd A = a.pose(0, 0.0), B = a.pose(0, 0.5 * d);
  CHECK(A.allFinite());
  CHECK((A - B).rowwise().norm().maxCoeff() > 0.01);  // it moves
  // Skinning keeps the figure's size: the extent stays within a factor of 1.5 of the rest.
  const double h = smf::mesh_height(A);
  CHECK(h > 1.7 / 1.5);
  CHECK(h < 1.7 * 1.5);
}

TEST_CASE("read_mesh: a format assimp reads is its rest mesh in the file's units; an unknown one is refused") {
  const std::string path = assimp_model("X/BCN_Epileptic.X");
  const smf::Mesh m = smf::read_mesh(path), rest = smf::RiggedAsset(path, 0.0).rest();
  CHECK(m.F == rest.F);
  CHECK((m.V - rest.V).norm() == 0);
  CHECK(m.F.rows() == 5126);
  // a bone's joint in the rest pose: where its inverse bind matrix puts it (the offset read earlier)
  const Eigen::Vector3d knee = smf::RiggedAsset(path, 0.0).rest_node_position("B_Knee_Left");
  CHECK((knee - Eigen::Vector3d(0.096927, -0.511586, -0.118508)).norm() < 1e-4);
  const smf::RiggedAsset scaled(path, 1.7);
  CHECK((scaled.rest_node_position("B_Knee_Left") - knee * scaled.scale()).norm() < 1e-9);
  CHECK_THROWS_WITH_AS(scaled.rest_node_position("B_Tail"), doctest::Contains("no node 'B_Tail'"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(smf::read_mesh("/tmp/character.nosuchformat"), doctest::Contains("unknown mesh format '.nosuchformat' (.obj, .md2, or one assimp reads"),
                       std::invalid_argument);
}

TEST_CASE("assimp: unreadable files give clear errors") {
  const smf::test::TempDir scratch("assimp", true);
  const std::string p = (scratch.path / "bad.gltf").string();
  std::ofstream(p) << "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [";
  CHECK_THROWS_WITH_AS(smf::RiggedAsset{p}, doctest::Contains("bad.gltf: assimp cannot read it"), std::runtime_error);
  CHECK_THROWS_WITH_AS(smf::RiggedAsset("/nonexistent.fbx"), doctest::Contains("/nonexistent.fbx"), std::runtime_error);
}
#endif

TEST_CASE("a glTF whose accessor runs past its bufferView is refused before assimp reads it") {
  // the assimp_gltf fuzzer's finding: Debian's libassimp copies past the buffer (a heap overflow)
  const std::string damaged = std::string(SMF_SOURCE_DIR) + "/tests/fuzz/reproducers/assimp_gltf_heap_overflow.gltf";
  CHECK_THROWS_WITH_AS(smf::RiggedAsset{damaged},
                       doctest::Contains("damaged glTF: accessor 2 (48 elements of 12 bytes, stride 12, offset 288) runs past bufferView 1 (576 bytes)"),
                       std::invalid_argument);
  CHECK_NOTHROW(smf::check_gltf_ranges(std::string(SMF_SOURCE_DIR) + "/tests/data/files/three_joints.bvh"));  // not glTF: left alone
}

TEST_CASE("a COLLADA file with a damaged index list is refused before assimp reads it") {
  // the assimp_dae fuzzer's finding: Debian's libassimp appends indices until memory runs out
  // (data/formats/collada_counts.hpp; tests/data/collada_counts.cpp checks the rest)
  const std::string damaged = std::string(SMF_SOURCE_DIR) + "/tests/fuzz/reproducers/assimp_dae_endless_indices.dae";
  CHECK_THROWS_WITH_AS(smf::RiggedAsset{damaged}, doctest::Contains("assimp_dae_endless_indices.dae: damaged COLLADA: <p> on line 38"),
                       std::invalid_argument);
}

}  // namespace data_assimp_scene_test
