// How far `annotate --auto`'s facing turns from a generated human's (which faces +Z), in degrees
// about Y, per seed, and the worst: T-pose, each seed's A-pose (rest_pose.hpp sample_a_pose) or its
// idle rest pose (sample_rest_pose), 2000 faces; refused bodies are left out.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/facing.cpp -o build/facing -lassimp -ltinyobjloader
//   ./build/facing t|a|idle FIRST LAST
// The header before a change: put it first on the include path, e.g.
//   mkdir -p /tmp/old/smf/data/keypoints && git show 650af10^:include/smf/data/keypoints/auto_annotation.hpp \
//       > /tmp/old/smf/data/keypoints/auto_annotation.hpp   and compile with -I/tmp/old before -Iinclude
#include <cmath>
#include <cstdio>
#include <string>
#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/synth/rest_pose.hpp"
using namespace smf;
int main(int argc, char** argv) {
  if (argc != 4) return std::fprintf(stderr, "usage: facing t|a|idle FIRST LAST\n"), 2;
  const std::string pose = argv[1];
  double worst = 0;
  for (int seed = atoi(argv[2]); seed <= atoi(argv[3]); ++seed) {
    Character ch = make_character(sample_body_shape(BodyKind::Human, seed), {2000, uint64_t(seed), false});
    if (pose == "a") ch = posed_at_rest(std::move(ch), sample_a_pose(uint64_t(seed)));
    if (pose == "idle") ch = posed_at_rest(std::move(ch), sample_rest_pose(BodyKind::Human, uint64_t(seed)));
    AutoAnnotation a;
    try {
      a = auto_annotate_humanoid(ch.rest.V, ch.rest.F);
    } catch (const AutoAnnotationRefused&) {
      continue;
    }
    const double degrees = std::atan2(a.facing.x(), a.facing.z()) * 180 / M_PI;
    worst = std::max(worst, std::abs(degrees));
    std::printf("%d:%.1f ", seed, degrees);
  }
  std::printf("\nworst %.1f degrees\n", worst);
}
