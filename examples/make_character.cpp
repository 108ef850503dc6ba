// Writes one procedural character: its rest mesh (OBJ) and its keypoint annotation (JSON), ready
// for `transfer`. The build can be pushed away from what the bundled model was trained on.
//   make_character OUT_DIR [--kind human|holed|quadruped] [--seed N] [--faces N]
//                  [--height M] [--girth X] [--belly X] [--legs X] [--arms X] [--rest-pose SEED | --a-pose SEED]
#include <cstdio>
#include <filesystem>
#include <string>

#include "command_line.hpp"

#include "smf/data/synth/character.hpp"
#include "smf/data/synth/rest_pose.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/dataset/sequence.hpp"
#include "smf/geom/write_obj.hpp"

int main(int argc, char** argv) {
  using namespace smf;
  std::string out, kind_name = "human";
  uint64_t seed = 1;
  int faces = 1500;
  double height = -1, girth = -1, belly = -1, legs = -1, arms = -1;
  int64_t rest_pose = -1, a_pose = -1;
  CLI::App app{"Writes a procedural character's rest mesh (OUT_DIR/rest.obj) and keypoint annotation (OUT_DIR/annotation.json).",
               "make_character"};
  app.add_option("OUT_DIR", out, "output folder")->required();
  app.add_option("--kind", kind_name, "body kind")->check(CLI::IsMember({"human", "holed", "quadruped"}));
  app.add_option("--seed", seed, "shape and tessellation seed");
  app.add_option("--faces", faces, "face budget");
  app.add_option("--height", height, "height in metres (default: sampled)");
  app.add_option("--girth", girth, "limb and torso girth factor");
  app.add_option("--belly", belly, "belly size");
  app.add_option("--legs", legs, "leg length factor");
  app.add_option("--arms", arms, "arm length factor");
  app.add_option("--rest-pose", rest_pose, "stand in an idle pose drawn from this seed (arms down, elbows and knees bent) rather than the T-pose")
      ->check(CLI::Range(int64_t(0), int64_t(1000000000)));
  app.add_option("--a-pose", a_pose, "stand in an A-pose drawn from this seed (arms 35-55 degrees down, elbows almost straight; humans)")
      ->check(CLI::Range(int64_t(0), int64_t(1000000000)))
      ->excludes("--rest-pose");
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  const BodyKind kind = kind_name == "human" ? BodyKind::Human : kind_name == "holed" ? BodyKind::HumanWithHole : BodyKind::Quadruped;
  try {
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
    if (rest_pose >= 0) ch = posed_at_rest(std::move(ch), sample_rest_pose(kind, uint64_t(rest_pose)));
    if (a_pose >= 0) {
      if (kind == BodyKind::Quadruped) throw std::invalid_argument("--a-pose: a quadruped has no A-pose (use --rest-pose)");
      ch = posed_at_rest(std::move(ch), sample_a_pose(uint64_t(a_pose)));
    }
    std::filesystem::create_directories(out);
    write_obj((std::filesystem::path(out) / "rest.obj").string(), ch.rest);
    write_keypoint_annotation((std::filesystem::path(out) / "annotation.json").string(), character_annotation(ch));
    std::printf("%s: %d vertices, %d faces, height %.2f m\n", out.c_str(), ch.rest.num_vertices(), ch.rest.num_faces(),
                shape.height);
  } catch (const std::exception& e) {
    smf_examples::print_error("make_character", e);
    return 1;
  }
  return 0;
}
