// The cost of keypoint skinning weights on a generated human of N faces: every bone near a vertex
// against the bones it sees through the body (eval/probes/README.md, "More characters ..."):
//   g++ -std=c++17 -O3 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 eval/probes/skinning_cost.cpp -o build/skinning_cost
//   OMP_NUM_THREADS=1 ./build/skinning_cost 1500; OMP_NUM_THREADS=1 ./build/skinning_cost 30000
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include "smf/data/keypoints/keypoint_skinning.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/dataset/sequence.hpp"
using namespace smf;
int main(int argc, char** argv) {
  if (argc != 2) { std::fprintf(stderr, "usage: skinning_cost FACES\n"); return 2; }
  const int faces = std::atoi(argv[1]);
  Character ch = make_character(sample_body_shape(BodyKind::Human, 3), {faces, 3, true}, "h");
  const KeypointAnnotation a = character_annotation(ch);
  for (bool seen : {false, true}) {
    std::vector<double> t;
    for (int r = 0; r < 3; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      KeypointSkinning ks(ch.rest, a, seen);
      t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    std::printf("%d faces, %ld vertices, bones %s: %.3f s (median of 3)\n", int(ch.rest.num_faces()), long(ch.rest.num_vertices()), seen ? "seen" : "all", t[1]);
  }
}
