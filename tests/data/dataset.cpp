#include "smf/data/dataset/dataset.hpp"

#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "smf/data/dataset/dataset_loader.hpp"

#include "smf/geom/read_obj.hpp"
#include "support/meshes.hpp"
#include "support/temp_dir.hpp"
#include "support/test_models.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_dataset_test {

using namespace smf;
namespace fs = std::filesystem;

namespace {
using smf::test::TempDir;
DatasetOptions small_options(uint64_t seed) {
  DatasetOptions o;
  o.seed = seed;
  o.characters = 3;
  o.holed = 1;
  o.quadrupeds = 1;
  o.min_faces = 600;
  o.max_faces = 800;
  o.frames = 10;
  o.motions = {"walk", "squat", "kicks"};
  o.bvh = {"/usr/share/assimp/models/BVH/01_01.bvh"};
  o.test_motion_fraction = 0.3;
  o.test_character_fraction = 0.3;
  return o;
}
std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
}  // namespace

TEST_CASE("make_dataset: splits, byte-identical per seed, streamed back by the loader") {
  TempDir a("dataset_a"), b("dataset_b"), c("dataset_c");
  DatasetOptions o = small_options(42);
  assimp_model("BVH/01_01.bvh");  // o.bvh: a failure, not a smaller data set, when it is missing
  int calls = 0, last_total = 0;
  const nlohmann::json split = make_dataset(a.path.string(), o, [&](int done, int total, const std::string&) {
    ++calls;
    CHECK(done == calls);
    last_total = total;
  });
  CHECK(calls == last_total);
  // 2 humans x (3 procedural + mocap) + quadruped x its 4 categories
  CHECK(calls == 2 * (3 + 1) + int(motion_categories(BodyKind::Quadruped).size()));
  CHECK(split["characters"].size() == 3);

  // The same seed, the same characters with every compiler (recorded from this data set built by
  // gcc): each character's shape and tessellation seeds are drawn in a fixed order.
  const Mesh first = read_obj((a.path / "c0_human-kicks" / "rest.obj").string());
  REQUIRE(first.num_vertices() == 395);
  const std::pair<double, double> sums = smf::test::vertex_sums(first.V);
  CHECK(sums.first == doctest::Approx(368.277801675).epsilon(1e-10));
  CHECK(sums.second == doctest::Approx(74568.796337999).epsilon(1e-10));

  DatasetLoader loader(a.path.string());
  for (const std::string by : {"motion", "character"}) {
    const auto train = loader.sequences("train", by), test = loader.sequences("test", by);
    CHECK(int(train.size() + test.size()) == calls);
    CHECK(!train.empty());
    CHECK(!test.empty());
    std::set<std::string> both(train.begin(), train.end());
    for (const auto& t : test) CHECK(both.insert(t).second);  // disjoint
    for (const auto& t : test) {
      const nlohmann::json m = loader.meta(t);
      const auto& held = split[by == "motion" ? "test_motions" : "test_characters"];
      CHECK(std::count(held.begin(), held.end(), m[by == "motion" ? "motion" : "character"]) == 1);
    }
    for (const auto& t : train) {
      const nlohmann::json m = loader.meta(t);
      const auto& held = split[by == "motion" ? "test_motions" : "test_characters"];
      CHECK(std::count(held.begin(), held.end(), m[by == "motion" ? "motion" : "character"]) == 0);
    }
  }
  // Every mesh on disk is watertight enough to read, and windows equal the full sequence's slice.
  const std::string seq = loader.sequences("train")[0];
  const Sequence full = read_sequence(a.path.string() + "/" + seq);
  CHECK(loader.num_frames(seq) == 10);
  CHECK(full.rest.num_faces() >= 0.9 * 600);
  CHECK(full.rest.num_faces() <= 800);
  const SequenceWindow w = loader.window(seq, 3, 4);
  REQUIRE(w.frames.size() == 4);
  for (int t = 0; t < 4; ++t) CHECK(w.frames[size_t(t)] == full.frames[size_t(3 + t)]);
  CHECK(w.keypoints == full.keypoints.middleRows(3, 4));
  CHECK(loader.rest(seq).F == full.rest.F);
  CHECK_THROWS_WITH_AS(loader.window(seq, 8, 4), doctest::Contains("outside the sequence's 10 frames"), std::out_of_range);
  CHECK_THROWS_AS(loader.sequences("val"), std::invalid_argument);

  // Same seed: the same bytes in every file. Another seed: other files.
  make_dataset(b.path.string(), o);
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a.path)) {
    if (!e.is_regular_file()) continue;
    ++files;
    const fs::path other = b.path / fs::relative(e.path(), a.path);
    REQUIRE(fs::exists(other));
    CHECK_MESSAGE(bytes(e.path()) == bytes(other), e.path().string());
  }
  CHECK(files == 5 * calls + 1);  // per sequence rest.obj, frames, keypoints, joints, meta.json; split.json
  o.seed = 43;
  o.characters = 1;
  o.holed = o.quadrupeds = 0;
  o.bvh.clear();
  make_dataset(c.path.string(), o);
  CHECK(bytes(a.path / "c0_human-walk" / "rest.obj") != bytes(c.path / "c0_human-walk" / "rest.obj"));
  CHECK(bytes(a.path / "c0_human-walk" / "frames.npy") != bytes(c.path / "c0_human-walk" / "frames.npy"));
}

TEST_CASE("dataset loader: damaged files give clear errors") {
  TempDir a("dataset_damaged");
  DatasetOptions o = small_options(7);
  o.characters = 1;
  o.holed = 0;
  o.quadrupeds = 0;
  o.bvh.clear();
  make_dataset(a.path.string(), o);
  DatasetLoader loader(a.path.string());
  const std::string seq = loader.sequences("train", "character").empty() ? loader.sequences("test", "character")[0]
                                                                         : loader.sequences("train", "character")[0];
  const fs::path frames = a.path / seq / "frames.npy";
  fs::resize_file(frames, fs::file_size(frames) - 8);
  CHECK_THROWS_WITH(loader.window(seq, 0, 2), doctest::Contains("frames.npy: npy data truncated"));
  std::ofstream(frames, std::ios::binary) << "garbage";
  CHECK_THROWS_WITH(loader.window(seq, 0, 2), doctest::Contains("not an npy file"));
  CHECK_THROWS_WITH(loader.window("../etc", 0, 2), doctest::Contains("bad sequence name"));
  std::ofstream(a.path / "split.json") << "{\"by_motion\": {\"train\": []}}";
  CHECK_THROWS_WITH(DatasetLoader(a.path.string()), doctest::Contains("missing list 'by_motion.test'"));
  CHECK_THROWS_WITH(DatasetLoader((a.path / "nowhere").string()), doctest::Contains("cannot open"));
}

TEST_CASE("make_dataset --md2: an artist-animated character joins training, the held-out draws unchanged") {
  TempDir a("dataset_md2_a"), b("dataset_md2_b");
  DatasetOptions o = small_options(42);
  o.bvh.clear();
  const nlohmann::json plain = make_dataset(a.path.string(), o);
  const std::string faerie = assimp_model("MD2/faerie.md2");
  o.md2 = {{faerie, std::string(SMF_SOURCE_DIR) + "/data/annotations/faerie.json"}};
  const nlohmann::json with = make_dataset(b.path.string(), o);
  CHECK(with["test_motions"] == plain["test_motions"]);
  CHECK(with["test_characters"] == plain["test_characters"]);
  CHECK(with["characters"]["a0_faerie"] == "md2");
  for (const char* by : {"by_motion", "by_character"}) {
    CHECK(with[by]["test"] == plain[by]["test"]);
    CHECK(with[by]["train"].size() == plain[by]["train"].size() + 16);  // faerie's 16 animations
  }
  CHECK(bytes(a.path / "c0_human-walk" / "frames.npy") == bytes(b.path / "c0_human-walk" / "frames.npy"));
  // A sequence is the animation's own frames, read back with its annotation.
  const Md2Model md2 = read_md2(faerie);
  const Md2Animation& run = md2.animations[size_t(md2.find_animation("run"))];
  const Sequence s = read_sequence((b.path / "a0_faerie-md2_run").string());
  REQUIRE(s.num_frames() == run.count);
  CHECK((s.frames[2] - md2.frames[size_t(run.first + 2)]).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(s.rest.F == md2.F);
  CHECK(s.extra["kind"] == "md2");
  CHECK((s.keypoints.row(2) - keypoint_sequence({s.frames[2]}, s.rest.F, s.annotation)).cwiseAbs().maxCoeff() < 1e-6);
  o.md2 = {{faerie, "/nonexistent.json"}};
  CHECK_THROWS_WITH_AS(make_dataset("/tmp/never", o), doctest::Contains("MD2 character file '/nonexistent.json' not found"), std::invalid_argument);
  nlohmann::json wrong;  // an annotation of another mesh: faces past faerie's 654
  for (const std::string& name : keypoint_names()) wrong[name] = {670};
  const std::string wrong_path = (a.path / "wrong.json").string();
  std::ofstream(wrong_path) << wrong.dump();
  o.md2 = {{faerie, wrong_path}};
  CHECK_THROWS_WITH_AS(make_dataset("/tmp/never", o), doctest::Contains("wrong.json"), std::exception);
  CHECK(!fs::exists("/tmp/never"));
}

TEST_CASE("make_dataset --rest-poses: the rest meshes stand in idle poses, every other draw unchanged") {
  TempDir a("dataset_rest_a"), b("dataset_rest_b");
  DatasetOptions o = small_options(42);
  o.bvh.clear();
  const nlohmann::json plain = make_dataset(a.path.string(), o);
  o.rest_poses = 1;
  const nlohmann::json posed = make_dataset(b.path.string(), o);
  CHECK(posed == plain);
  for (const char* seq : {"c0_human-walk", "c1_human_hole-squat", "c2_quadruped-trot"}) {
    INFO(seq);
    REQUIRE(fs::exists(b.path / seq));
    CHECK(bytes(a.path / seq / "frames.npy") == bytes(b.path / seq / "frames.npy"));  // motions skin the same bind surface
    CHECK(bytes(a.path / seq / "rest.obj") != bytes(b.path / seq / "rest.obj"));
    const Sequence s = read_sequence((b.path / seq).string());
    CHECK(s.extra["rest_pose"] == "idle");
    CHECK((s.keypoints.row(0) - keypoint_sequence({s.frames[0]}, s.rest.F, s.annotation)).cwiseAbs().maxCoeff() < 1e-6);
  }
  CHECK(!read_sequence((a.path / "c0_human-walk").string()).extra.contains("rest_pose"));
}

TEST_CASE("make_dataset rejects bad options") {
  DatasetOptions o;
  o.characters = 2;
  o.holed = 2;
  o.quadrupeds = 1;
  CHECK_THROWS_WITH_AS(make_dataset("/tmp/never", o), doctest::Contains("holed (2) + quadrupeds (1)"), std::invalid_argument);
  o = DatasetOptions{};
  o.motions = {"moonwalk"};
  CHECK_THROWS_WITH_AS(make_dataset("/tmp/never", o), doctest::Contains("unknown motion category 'moonwalk'"), std::invalid_argument);
  o = DatasetOptions{};
  o.min_faces = 3000;
  o.max_faces = 2000;
  CHECK_THROWS_WITH_AS(make_dataset("/tmp/never", o), doctest::Contains("face range"), std::invalid_argument);
  o = DatasetOptions{};
  o.bvh = {"/nonexistent.bvh"};
  CHECK_THROWS_WITH_AS(make_dataset("/tmp/never", o), doctest::Contains("not found"), std::invalid_argument);
  o = DatasetOptions{};
  o.rest_poses = 1.5;
  CHECK_THROWS_WITH_AS(make_dataset("/tmp/never", o), doctest::Contains("rest_poses must be in [0, 1]"), std::invalid_argument);
  CHECK(!fs::exists("/tmp/never"));
}

}  // namespace data_dataset_test
