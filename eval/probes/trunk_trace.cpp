// What `annotate --auto` measures for the lower spine and the shoulders' height (its trace), next to
// the generator's joints, one CSV row per seed and joint (cm at 1.7 m, the working frame: y up, z
// front): for spine1 and spine2 the joint's depth in front of its section's back, the section's depth
// and width and the waist's width (spine1's section); for the shoulders the joint's height above the
// arm's axis at the armpit ring, the sine of the upper arm's slope (hang) and the joint's depth below
// the surface over it (below_top). trunk_trace_fit.py fits kLowerSpine*, kSpine2*, kShoulderHang and
// kShoulderTop* of auto_annotation.hpp from it.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/trunk_trace.cpp -o build/trunk_trace -lassimp -ltinyobjloader
//   ./build/trunk_trace t|a|idle FIRST LAST [FIRST LAST ...] > trace.csv   (T-pose, A-pose, idle rest pose)
#include <cstdio>
#include <string>
#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/synth/rest_pose.hpp"
using namespace smf;
static double value(const AutoAnnotationTrace& t, const std::string& name) {
  for (const auto& [n, v] : t.values)
    if (n == name) return v;
  throw std::runtime_error("no trace value " + name);
}
int main(int argc, char** argv) {
  if (argc < 4 || argc % 2) return std::fprintf(stderr, "usage: trunk_trace t|a|idle FIRST LAST [FIRST LAST ...]\n"), 2;
  const std::string pose = argv[1];
  std::printf("seed,pose,k,joint_minus_back,depth,width,waist,above_axis,hang,below_top\n");
  for (int a = 2; a + 1 < argc; a += 2)
    for (int seed = atoi(argv[a]); seed <= atoi(argv[a + 1]); ++seed) {
      Character ch = make_character(sample_body_shape(BodyKind::Human, seed), {2000, uint64_t(seed), false});
      if (pose == "a") ch = posed_at_rest(std::move(ch), sample_a_pose(uint64_t(seed)));
      if (pose == "idle") ch = posed_at_rest(std::move(ch), sample_rest_pose(BodyKind::Human, uint64_t(seed)));
      AutoAnnotationTrace tr;
      AutoAnnotationOptions opt;
      opt.trace = &tr;
      try {
        auto_annotate_humanoid(ch.rest.V, ch.rest.F, opt);
      } catch (const AutoAnnotationRefused&) {
        continue;  // refused: no trunk measured
      }
      const Eigen::MatrixXd J = ((ch.rest_joints.rowwise() - tr.origin) * tr.scale) * tr.rotation;  // working frame
      for (int k : {3, 6}) {
        const std::string n = keypoint_names()[size_t(k)];
        std::printf("%d,%s,%d,%.3f,%.3f,%.3f,%.3f,,,\n", seed, pose.c_str(), k, 100 * (J(k, 2) - value(tr, n + "_back")),
                    100 * value(tr, n + "_depth"), 100 * value(tr, n + "_width"), 100 * value(tr, "spine1_width"));
      }
      for (int side = 0; side < 2; ++side) {
        const std::string s = side == 0 ? "left" : "right";
        std::printf("%d,%s,%d,,,,,%.3f,%.4f,%.3f\n", seed, pose.c_str(), 16 + side, 100 * (J(16 + side, 1) - value(tr, s + "_axis_y")),
                    value(tr, s + "_hang"), 100 * (value(tr, s + "_shoulder_top") - J(16 + side, 1)));
      }
    }
}
