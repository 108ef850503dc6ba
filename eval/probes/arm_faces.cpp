// The generator's own annotations (character_annotation) on generated humans of seeds FIRST..LAST at
// 2000 faces (POSE t: T-pose, a: an A-pose, i: an idle rest pose): each trunk or leg keypoint that
// takes faces skinned to an arm (two or more vertices whose largest skinning weight is a joint FROM
// or later: 16 the upper arm on, 18 the forearm on), and how far leaving them out moves it (listed
// over 0.5 cm at 1.7 m).
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/arm_faces.cpp -o build/arm_faces -lassimp -ltinyobjloader
//   FROM=18 ./build/arm_faces 81 120 i
#include "smf/data/dataset/sequence.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/synth/rest_pose.hpp"
#include <cstdio>
#include <cstdlib>
using namespace smf;
int main(int argc, char** argv) {
  if (argc != 4) return std::fprintf(stderr, "usage: [FROM=16|18] arm_faces FIRST LAST t|a|i\n"), 2;
  const int a = atoi(argv[1]), b = atoi(argv[2]), from = getenv("FROM") ? atoi(getenv("FROM")) : 16;
  const char pose = argv[3][0];
  int bodies = 0, polluted = 0; double worst = 0;
  for (int s = a; s <= b; ++s) {
    CharacterOptions opt; opt.target_faces = 2000; opt.seed = uint64_t(s);
    Character ch = make_character(sample_body_shape(BodyKind::Human, uint64_t(s)), opt, "c");
    if (pose == 'i') ch = posed_at_rest(std::move(ch), sample_rest_pose(BodyKind::Human, uint64_t(s)));
    if (pose == 'a') ch = posed_at_rest(std::move(ch), sample_a_pose(uint64_t(s)));
    KeypointAnnotation ann = character_annotation(ch);
    double h = ch.rest.V.col(1).maxCoeff() - ch.rest.V.col(1).minCoeff();
    ++bodies; bool any = false;
    for (int k = 0; k < 22; ++k) {
      if (k >= 16) continue;  // the arms' own keypoints
      int arm = 0; std::vector<int> keep;
      for (int f : ann.faces[k]) {
        int on_arm = 0;
        for (int c = 0; c < 3; ++c) { Eigen::Index j; ch.weights.row(ch.rest.F(f, c)).maxCoeff(&j); on_arm += j >= from; }
        if (on_arm >= 2) ++arm; else keep.push_back(f);
      }
      if (arm && !keep.empty()) {
        KeypointAnnotation k2 = ann; k2.faces[k] = keep;
        double d = (keypoint_positions(ch.rest.V, ch.rest.F, ann).row(k) - keypoint_positions(ch.rest.V, ch.rest.F, k2).row(k)).norm() * 170 / h;
        if (d > 0.5) { printf("seed %d %-12s %3d of %3zu faces on an arm: keypoint %.1f cm off\n", s, keypoint_names()[k].c_str(), arm, ann.faces[k].size(), d); any = true; worst = std::max(worst, d); }
      }
    }
    polluted += any;
  }
  printf("%d of %d bodies have a trunk or leg keypoint moved > 0.5 cm by arm faces; worst %.1f cm\n", polluted, bodies, worst);
}
