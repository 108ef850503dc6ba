#pragma once
// A generated dataset: procedural characters (humans of varied build, holed humans, quadrupeds)
// performing procedural motions (and, for humans, retargeted mocap clips), written as sequence
// folders plus split.json:
//   {"seed", "characters": {name: kind}, "test_motions": [...], "test_characters": [...],
//    "by_motion": {"train": [...], "test": [...]}, "by_character": {"train": [...], "test": [...]}}
// by_motion holds out whole motion categories, by_character whole characters. Everything derives
// from the seed through a portable generator and deterministic loops, so the same options give
// byte-identical files. Artist-animated MD2 characters (md2_sequences.hpp) may join the training
// side of both splits; they take no part in the held-out draws, which stay those of the seed.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/io/atomic_file.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/synth/motion.hpp"
#include "smf/data/synth/rest_pose.hpp"
#include "smf/data/keypoints/retarget.hpp"
#include "smf/io/rng.hpp"
#include "smf/data/dataset/md2_sequences.hpp"
#include "smf/data/dataset/sequence.hpp"

namespace smf {

struct DatasetOptions {
  uint64_t seed = 0;
  int characters = 8;           // in all, holed and quadrupeds included
  int holed = 1;                // humans with a hole through the torso
  int quadrupeds = 1;
  int min_faces = 1000;         // face targets drawn uniformly in [min_faces, max_faces]
  int max_faces = 2000;
  int frames = 96;              // per sequence
  double fps = 30;
  std::vector<std::string> motions;   // procedural categories for humans; empty: all of them
  std::vector<std::string> bvh;       // mocap files retargeted onto every human (one category each)
  double test_motion_fraction = 0.2;  // of the categories (at least one when there are two)
  double test_character_fraction = 0.25;
  SecondaryMotionOptions secondary_motion;  // soft tissue lagging the skinned path (off by default)
  double rest_poses = 0;        // fraction of the characters whose rest mesh stands in an idle pose (rest_pose.hpp)
  std::vector<std::pair<std::string, std::string>> md2;  // (MD2 file, its keypoint annotation): training only
};

// progress(done, total, what), called after each sequence
using DatasetProgress = std::function<void(int, int, const std::string&)>;

inline void check_dataset_options(const DatasetOptions& o) {
  auto bad = [](const std::string& m) { throw std::invalid_argument("make_dataset: " + m); };
  if (o.characters < 1 || o.characters > 10000) bad("characters must be in [1, 10000], got " + std::to_string(o.characters));
  if (o.holed < 0 || o.quadrupeds < 0 || o.holed + o.quadrupeds > o.characters)
    bad("holed (" + std::to_string(o.holed) + ") + quadrupeds (" + std::to_string(o.quadrupeds) + ") must be within characters (" +
        std::to_string(o.characters) + ")");
  if (o.min_faces < 200 || o.max_faces < o.min_faces || o.max_faces > 1000000)
    bad("face range [" + std::to_string(o.min_faces) + ", " + std::to_string(o.max_faces) + "] must satisfy 200 <= min <= max <= 1000000");
  if (o.frames < 1) bad("frames must be >= 1, got " + std::to_string(o.frames));
  if (!(o.fps > 0 && o.fps <= 1000)) bad("fps must be in (0, 1000]");
  if (!(o.test_motion_fraction >= 0 && o.test_motion_fraction < 1) || !(o.test_character_fraction >= 0 && o.test_character_fraction < 1))
    bad("test fractions must be in [0, 1)");
  check_secondary_motion(o.secondary_motion, o.fps);
  if (!(o.rest_poses >= 0 && o.rest_poses <= 1)) bad("rest_poses must be in [0, 1]");
  const auto human = motion_categories(BodyKind::Human);
  for (const auto& m : o.motions)
    if (std::find(human.begin(), human.end(), m) == human.end()) bad("unknown motion category '" + m + "'");
  for (const auto& b : o.bvh)
    if (!std::filesystem::is_regular_file(b)) bad("BVH file '" + b + "' not found");
  for (const auto& [mesh, annotation] : o.md2)
    for (const std::string& f : {mesh, annotation})
      if (!std::filesystem::is_regular_file(f)) bad("MD2 character file '" + f + "' not found");
}

namespace dataset_detail {
// The first round(fraction * n) items (at least one when n >= 2 and fraction > 0) of a seeded shuffle.
inline std::vector<std::string> pick(std::vector<std::string> items, double fraction, Rng& rng) {
  for (size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[size_t(rng.below(int(i)))]);
  size_t n = size_t(std::lround(fraction * double(items.size())));
  if (n == 0 && fraction > 0 && items.size() >= 2) n = 1;
  items.resize(std::min(n, items.size()));
  std::sort(items.begin(), items.end());
  return items;
}
inline std::string two_digits(int i, int n) {
  std::string s = std::to_string(i);
  const size_t w = std::to_string(std::max(n - 1, 0)).size();
  return std::string(w > s.size() ? w - s.size() : 0, '0') + s;
}
}  // namespace dataset_detail

// Write a dataset into `dir` (created if missing). Returns split.json's content.
inline nlohmann::json make_dataset(const std::string& dir, const DatasetOptions& opt, const DatasetProgress& progress = {}) {
  check_dataset_options(opt);
  namespace fs = std::filesystem;
  // Artist-animated characters, read (and checked) before anything is written.
  std::vector<std::vector<Sequence>> md2;
  for (size_t i = 0; i < opt.md2.size(); ++i)
    md2.push_back(md2_sequences(opt.md2[i].first, opt.md2[i].second,
                                "a" + dataset_detail::two_digits(int(i), int(opt.md2.size())) + "_" + fs::path(opt.md2[i].first).stem().string()));
  fs::create_directories(dir);
  Rng rng(opt.seed);
  // Mocap clips, read once; retargeted per character.
  std::vector<std::pair<std::string, BvhClip>> clips;
  for (const auto& b : opt.bvh) clips.emplace_back("mocap_" + fs::path(b).stem().string(), resample(read_bvh(b), opt.fps));
  std::vector<std::string> human_motions = opt.motions.empty() ? motion_categories(BodyKind::Human) : opt.motions;
  const std::vector<std::string> quad_motions = motion_categories(BodyKind::Quadruped);
  std::vector<std::string> all_motions = human_motions;
  for (const auto& c : clips) all_motions.push_back(c.first);
  if (opt.quadrupeds > 0)
    for (const auto& q : quad_motions)
      if (std::find(all_motions.begin(), all_motions.end(), q) == all_motions.end()) all_motions.push_back(q);
  std::sort(all_motions.begin(), all_motions.end());
  const int n_human = opt.characters - opt.holed - opt.quadrupeds;
  int total = 0;
  for (const auto& c : md2) total += int(c.size());
  for (int i = 0; i < opt.characters; ++i)
    total += i < n_human + opt.holed ? int(human_motions.size() + clips.size()) : int(quad_motions.size());

  nlohmann::json split;
  split["seed"] = opt.seed;
  if (opt.secondary_motion.amplitude > 0)  // evaluate generates its extra sequences the same way
    split["secondary_motion"] = {{"amplitude", opt.secondary_motion.amplitude}, {"frequency", opt.secondary_motion.frequency},
                                 {"damping", opt.secondary_motion.damping}};
  split["characters"] = nlohmann::json::object();
  std::vector<std::string> names;
  std::vector<std::pair<std::string, std::string>> seqs;  // (sequence, character) ...
  std::vector<std::string> seq_motion;
  int done = 0;
  for (int i = 0; i < opt.characters; ++i) {
    const BodyKind kind = i < n_human ? BodyKind::Human : i < n_human + opt.holed ? BodyKind::HumanWithHole : BodyKind::Quadruped;
    const uint64_t cseed = Rng::derive(opt.seed, uint64_t(i));
    Rng crng(cseed);
    const std::string name = "c" + dataset_detail::two_digits(i, opt.characters) + "_" + body_kind_name(kind);
    const int faces = opt.min_faces + crng.below(opt.max_faces - opt.min_faces + 1);
    // One draw per statement (a call's argument order is unspecified; gcc's kept, as in character.hpp).
    const uint64_t tessellation_seed = crng.next(), shape_seed = crng.next();
    Character ch = make_character(sample_body_shape(kind, shape_seed), {faces, tessellation_seed, true}, name);
    // Its own stream, so that without rest poses every other draw stays what it was.
    Rng pose_rng(Rng::derive(cseed, 0x7e57));
    const bool posed = opt.rest_poses > 0 && pose_rng.uniform() < opt.rest_poses;
    if (posed) ch = posed_at_rest(std::move(ch), sample_rest_pose(kind, pose_rng.next()));
    const KeypointAnnotation ann = character_annotation(ch);
    names.push_back(name);
    split["characters"][name] = body_kind_name(kind);
    std::vector<Motion> motions;
    for (const auto& c : kind == BodyKind::Quadruped ? quad_motions : human_motions)
      motions.push_back(procedural_motion(c, ch.skeleton, opt.frames, opt.fps, crng.next()));
    if (kind != BodyKind::Quadruped)
      for (const auto& [cat, clip] : clips) {
        // a window of the clip at a seeded start (the whole clip when shorter)
        const int start = clip.num_frames() > opt.frames ? crng.below(clip.num_frames() - opt.frames + 1) : 0;
        Motion m = retarget_bvh(clip, cmu_joint_map(), ch.skeleton, start, opt.frames);
        m.category = cat;
        motions.push_back(std::move(m));
      }
    for (const Motion& m : motions) {
      Sequence s = animate(ch, m, ann, opt.secondary_motion);
      s.extra["character_seed"] = cseed;
      if (posed) s.extra["rest_pose"] = "idle";
      const std::string seq = name + "-" + m.category;
      write_sequence(dir + "/" + seq, s);
      seqs.emplace_back(seq, name);
      seq_motion.push_back(m.category);
      if (progress) progress(++done, total, seq);
    }
  }
  for (const std::vector<Sequence>& character : md2) {  // after the draws' inputs: in no held-out set
    split["characters"][character.front().character] = "md2";
    for (const Sequence& s : character) {
      const std::string seq = s.character + "-" + s.category;
      write_sequence(dir + "/" + seq, s);
      seqs.emplace_back(seq, s.character);
      seq_motion.push_back(s.category);
      if (progress) progress(++done, total, seq);
    }
  }
  const std::vector<std::string> test_motions = dataset_detail::pick(all_motions, opt.test_motion_fraction, rng);
  const std::vector<std::string> test_chars = dataset_detail::pick(names, opt.test_character_fraction, rng);
  split["test_motions"] = test_motions;
  split["test_characters"] = test_chars;
  for (const char* by : {"by_motion", "by_character"}) {
    split[by]["train"] = nlohmann::json::array();
    split[by]["test"] = nlohmann::json::array();
  }
  for (size_t i = 0; i < seqs.size(); ++i) {
    const bool tm = std::count(test_motions.begin(), test_motions.end(), seq_motion[i]) > 0;
    const bool tc = std::count(test_chars.begin(), test_chars.end(), seqs[i].second) > 0;
    split["by_motion"][tm ? "test" : "train"].push_back(seqs[i].first);
    split["by_character"][tc ? "test" : "train"].push_back(seqs[i].first);
  }
  const std::string text = split.dump(1) + "\n";
  write_file_atomic(dir + "/split.json", [&](std::ostream& out) { out << text; });
  return split;
}

}  // namespace smf
