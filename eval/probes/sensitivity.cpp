// Where `annotate --auto`'s keypoint errors lie, by how far each keypoint's faces' centroid moves per
// cm its joint moves (AutoAnnotation::sensitivity, keypoint_sensitivity.hpp): generated humans at
// 2000 faces in the T-pose, an A-pose or an idle rest pose, errors against the generator's own
// annotation, cm at 1.7 m, in bins of the sensitivity. With KEYPOINT, also each body's joint and
// keypoint error of that keypoint where the keypoint lies 4 cm off or more, with both joints' depths
// and face counts (--auto's / the generator's).
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/sensitivity.cpp -o build/sensitivity -lassimp -ltinyobjloader
//   ./build/sensitivity t|a|idle FIRST LAST [KEYPOINT]          (e.g. a 41 80; a 81 120 spine1)
#include <cstdio>
#include <string>
#include "smf/data/dataset/sequence.hpp"
#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/synth/rest_pose.hpp"
using namespace smf;
int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) return std::fprintf(stderr, "usage: sensitivity t|a|idle FIRST LAST [KEYPOINT]\n"), 2;
  const std::string pose = argv[1];
  const int listed = argc == 5 ? keypoint_index(argv[4]) : -1;
  const double edges[] = {0, 1.5, 3, 5, 1e300};
  double sum[4] = {}, worst[4] = {};
  int count[4] = {}, over[4] = {};
  for (int seed = std::stoi(argv[2]); seed <= std::stoi(argv[3]); ++seed) {
    Character ch = make_character(sample_body_shape(BodyKind::Human, uint64_t(seed)), {2000, uint64_t(seed), false});
    if (pose == "a") ch = posed_at_rest(std::move(ch), sample_a_pose(uint64_t(seed)));
    if (pose == "idle") ch = posed_at_rest(std::move(ch), sample_rest_pose(BodyKind::Human, uint64_t(seed)));
    AutoAnnotation a;
    try {
      a = auto_annotate_humanoid(ch.rest.V, ch.rest.F);
    } catch (const std::exception&) {
      continue;  // refused: nothing to measure
    }
    const double cm = 170 / mesh_height(ch.rest.V);
    const KeypointAnnotation reference = character_annotation(ch);
    const Eigen::MatrixXd found = keypoint_positions(ch.rest, a.annotation), exact = keypoint_positions(ch.rest, reference);
    if (listed >= 0 && cm * (found.row(listed) - exact.row(listed)).norm() >= 4) {
      const Eigen::RowVector3d dj = cm * (a.joints.row(listed) - ch.rest_joints.row(listed)), dk = cm * (found.row(listed) - exact.row(listed));
      auto depth = [&](const Eigen::RowVector3d& j) { return cm * (ch.rest.V.rowwise() - j).rowwise().norm().minCoeff(); };
      std::printf("seed %d %s: joint %.1f (%.1f %.1f %.1f), keypoint %.1f (%.1f %.1f %.1f), depth %.1f / %.1f, faces %zu / %zu, moves %.1f\n", seed,
                  argv[4], dj.norm(), dj.x(), dj.y(), dj.z(), dk.norm(), dk.x(), dk.y(), dk.z(), depth(a.joints.row(listed)),
                  depth(ch.rest_joints.row(listed)), a.annotation.faces[size_t(listed)].size(), reference.faces[size_t(listed)].size(),
                  a.sensitivity[size_t(listed)]);
    }
    for (int k = 0; k < kNumKeypoints; ++k) {
      const double e = cm * (found.row(k) - exact.row(k)).norm();
      int b = 0;
      while (a.sensitivity[size_t(k)] >= edges[b + 1]) ++b;
      sum[b] += e, worst[b] = std::max(worst[b], e), ++count[b], over[b] += e > 4;
    }
  }
  for (int b = 0; b < 4; ++b)
    std::printf("moves %3.1f to %3.1f cm per cm: %4d keypoints, error mean %.2f worst %.1f, over 4 cm %d\n", edges[b], std::min(edges[b + 1], 99.0),
                count[b], count[b] ? sum[b] / count[b] : 0.0, worst[b], over[b]);
}
