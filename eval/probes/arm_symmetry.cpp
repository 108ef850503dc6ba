// The upper arms --auto finds on generated humans in idle rest poses (2000 faces, `make_character
// --rest-pose SEED`): shoulder-to-elbow and elbow-to-wrist lengths of both arms in the working
// frame (m at 1.7 m), the shorter over the longer, the worst arm keypoint error (cm) annotated
// with no confidence threshold, and whether the default threshold refuses it. Seeds 41-80 set
// kArmSymmetry (auto_annotation.hpp); 81-120 are the measured set of eval/annotation/run.sh.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/arm_symmetry.cpp -o build/arm_symmetry
//   ./build/arm_symmetry 41 80 | sort -k6 -n
#include <cstdio>
#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/synth/rest_pose.hpp"
#include "smf/data/dataset/sequence.hpp"
using namespace smf;
Eigen::ArrayXd keypoint_errors_cm(const Mesh& m, const KeypointAnnotation& exact, const KeypointAnnotation& found) {
  const double height = mesh_height(m.V);
  return (keypoint_positions(m, found) - keypoint_positions(m, exact)).rowwise().norm().array() * 100 * 1.7 / height;
}
int main(int argc, char** argv) {
  for (int seed = atoi(argv[1]); seed <= atoi(argv[2]); ++seed) {
    const Character ch = posed_at_rest(make_character(sample_body_shape(BodyKind::Human, seed), {2000, uint64_t(seed), true}), sample_rest_pose(BodyKind::Human, seed));
    AutoAnnotationOptions o; o.min_confidence = 0; AutoAnnotationTrace tr; o.trace = &tr;
    try {
      const AutoAnnotation a = auto_annotate_humanoid(ch.rest.V, ch.rest.F, o);
      const Eigen::ArrayXd e = keypoint_errors_cm(ch.rest, character_annotation(ch), a.annotation);
      double ul = (tr.joints.row(16) - tr.joints.row(18)).norm(), ur = (tr.joints.row(17) - tr.joints.row(19)).norm();
      double fl = (tr.joints.row(20) - tr.joints.row(18)).norm(), fr = (tr.joints.row(21) - tr.joints.row(19)).norm();
      double armw = 0; for (int k = 16; k < 22; ++k) armw = std::max(armw, e[k]);
      double minc = 1; for (int k = 16; k < 22; ++k) minc = std::min(minc, a.confidence[size_t(k)]);
      std::printf("seed %d upper %.3f %.3f ratio %.2f fore %.3f %.3f ratio %.2f arm worst %.1f minconf %.2f %s\n", seed, ul, ur, std::min(ul,ur)/std::max(ul,ur), fl, fr, std::min(fl,fr)/std::max(fl,fr), armw, minc, minc < 0.5 ? "REFUSED" : "");
    } catch (const std::exception& ex) { }
  }
}
