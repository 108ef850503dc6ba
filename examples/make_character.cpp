// Writes one procedural character: its rest mesh (OBJ) and its keypoint annotation (JSON), ready
// for `transfer`. The build can be pushed away from what the bundled model was trained on.
//   make_character OUT_DIR [--kind human|holed|quadruped] [--seed N] [--faces N]
//                  [--height M] [--girth X] [--belly X] [--legs X] [--arms X]
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "smf/data/character.hpp"
#include "smf/data/keypoint_annotation.hpp"
#include "smf/data/sequence.hpp"
#include "smf/geom/write_obj.hpp"

int main(int argc, char** argv) {
  using namespace smf;
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
    std::fprintf(stderr, "usage: make_character OUT_DIR [--kind human|holed|quadruped] [--seed N] [--faces N]\n"
                         "                      [--height M] [--girth X] [--belly X] [--legs X] [--arms X]\n");
    return argc < 2 ? 2 : 0;
  }
  const std::string out = argv[1];
  BodyKind kind = BodyKind::Human;
  uint64_t seed = 1;
  int faces = 1500;
  double height = -1, girth = -1, belly = -1, legs = -1, arms = -1;
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      if (i + 1 >= argc) throw std::invalid_argument("missing value after " + a);
      const std::string v = argv[++i];
      if (a == "--kind") kind = v == "human" ? BodyKind::Human : v == "holed" ? BodyKind::HumanWithHole
                               : v == "quadruped" ? BodyKind::Quadruped
                               : throw std::invalid_argument("unknown --kind '" + v + "'");
      else if (a == "--seed") seed = std::stoull(v);
      else if (a == "--faces") faces = std::stoi(v);
      else if (a == "--height") height = std::stod(v);
      else if (a == "--girth") girth = std::stod(v);
      else if (a == "--belly") belly = std::stod(v);
      else if (a == "--legs") legs = std::stod(v);
      else if (a == "--arms") arms = std::stod(v);
      else throw std::invalid_argument("unknown option " + a);
    }
    BodyShape shape = sample_body_shape(kind, seed);
    if (height > 0) shape.height = height;
    if (girth > 0) shape.limb_girth = shape.torso_girth = girth;
    if (belly >= 0) shape.belly = belly;
    if (legs > 0) shape.leg_length = legs;
    if (arms > 0) shape.arm_length = arms;
    CharacterOptions opt;
    opt.target_faces = faces;
    opt.seed = seed;
    Character ch = make_character(shape, opt, "character");
    std::filesystem::create_directories(out);
    write_obj((std::filesystem::path(out) / "rest.obj").string(), ch.rest);
    write_keypoint_annotation((std::filesystem::path(out) / "annotation.json").string(), character_annotation(ch));
    std::printf("%s: %d vertices, %d faces, height %.2f m\n", out.c_str(), ch.rest.num_vertices(), ch.rest.num_faces(),
                shape.height);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_character: %s\n", e.what());
    return 1;
  }
  return 0;
}
