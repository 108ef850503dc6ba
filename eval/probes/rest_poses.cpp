// Generated characters in the idle rest poses of data/synth/rest_pose.hpp, to look at: per seed a
// sheet with the T-pose (bind) surface and the posed rest surface, keypoints from their annotation.
//   g++ -std=c++17 -O2 -fopenmp -Iinclude -I/usr/include/eigen3 eval/probes/rest_poses.cpp -o build/rest_poses
//   ./build/rest_poses eval/probes/rest_poses 1 2 3 4
#include <cstdio>
#include <cstdlib>
#include <string>
#include "smf/data/dataset/sequence.hpp"
#include "smf/data/formats/preview.hpp"
#include "smf/data/synth/rest_pose.hpp"
using namespace smf;
int main(int argc, char** argv) {
  if (argc < 3) { std::fprintf(stderr, "usage: rest_poses OUT_DIR SEED...\n"); return 2; }
  for (int i = 2; i < argc; ++i) {
    const uint64_t seed = std::strtoull(argv[i], nullptr, 10);
    const Character bind = make_character(sample_body_shape(BodyKind::Human, seed), {1500, seed, true}, "h");
    const Character posed = posed_at_rest(bind, sample_rest_pose(BodyKind::Human, seed));
    const Eigen::MatrixXd kb = keypoint_positions(bind.rest, character_annotation(bind)), kp = keypoint_positions(posed.rest, character_annotation(posed));
    PreviewOptions opt;
    opt.labels = {"T-pose", "rest pose " + std::to_string(seed)};
    write_preview_png(std::string(argv[1]) + "/human_" + argv[i] + ".png", bind.rest.F, {bind.rest.V, posed.rest.V}, {0, 1}, {kb, kp}, opt);
  }
}
