// `annotate --auto` on an artist-rigged character against its rig: the joints --auto finds beside
// the bone heads of the file's skeleton (each bone node's global transform in the rest pose, the
// space of RiggedAsset's rest mesh), and the keypoints the depth-radius rule makes from each (the
// generated characters' convention, so the two sets differ only by where the joints are). MAP names
// the bone of each keypoint ("keypoint bone" lines; one not listed takes --auto's joint and is left
// out of the means); the means are over the limbs (hips, knees, ankles, feet, shoulders, elbows,
// wrists: articulations a rig must put where the limb turns) and over all mapped. OUT.json, when
// given, gets the rig's annotation (a reference for end_to_end.sh). Distances in cm at 1.7 m.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -DSMF_HAVE_ASSIMP -Iinclude -I/usr/include/eigen3 \
//       eval/probes/rig_joints.cpp -o build/rig_joints -lassimp -ltinyobjloader
//   ./build/rig_joints /usr/share/assimp/models/X/BCN_Epileptic.X eval/probes/rig_joints_bcn.txt [OUT.json]
#include <cstdio>
#include <fstream>
#include "smf/data/formats/assimp_scene.hpp"
#include "smf/data/keypoints/auto_annotation.hpp"
using namespace smf;

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) return std::fprintf(stderr, "usage: rig_joints MESH MAP [OUT.json]\n"), 2;
  const RiggedAsset asset(argv[1], 0.0);
  const Mesh& m = asset.rest();
  Eigen::MatrixXd rig = Eigen::MatrixXd::Zero(kNumKeypoints, 3);
  std::array<bool, kNumKeypoints> mapped{};
  std::ifstream map(argv[2]);
  for (std::string k, b; map >> k >> b;) {
    rig.row(keypoint_index(k)) = asset.rest_node_position(b).transpose();  // throws naming a bone the file lacks
    mapped[size_t(keypoint_index(k))] = true;
  }
  const double height = m.V.col(1).maxCoeff() - m.V.col(1).minCoeff(), cm = 170.0 / height;
  const AutoAnnotation a = auto_annotate_humanoid(m.V, m.F);
  for (int k = 0; k < kNumKeypoints; ++k)  // unmapped: --auto's own joint, so the rule has 22
    if (!mapped[size_t(k)]) rig.row(k) = a.joints.row(k);
  std::vector<char> used(size_t(m.V.rows()), 0);  // the body's vertices, as --auto measures depths
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    if (!std::binary_search(a.left_out.begin(), a.left_out.end(), int(f)))
      for (int c = 0; c < 3; ++c) used[size_t(m.F(f, c))] = 1;
  const KeypointAnnotation ref = annotation_from_joints(m.V, m.F, rig, depth_radii(m.V, rig, kDepthRadiusScale, 1e-6 * height, used));
  const Eigen::MatrixXd kr = keypoint_positions(m.V, m.F, ref), ka = keypoint_positions(m.V, m.F, a.annotation);
  std::printf("%ld faces, %zu left out; cm at 1.7 m\nkeypoint          joint   auto - rig (x y z)        keypoint\n", long(m.F.rows()), a.left_out.size());
  double sum[2][2] = {}, worst[2][2] = {};  // [limbs, all][joint, keypoint]
  int n[2] = {};
  for (int k = 0; k < kNumKeypoints; ++k) {
    if (!mapped[size_t(k)]) continue;
    const Eigen::RowVector3d d = (a.joints.row(k) - rig.row(k)) * cm;
    const double e[2] = {d.norm(), (ka.row(k) - kr.row(k)).norm() * cm};
    std::printf("%-16s %6.1f   %6.1f %6.1f %6.1f   %10.1f\n", keypoint_names()[size_t(k)].c_str(), e[0], d.x(), d.y(), d.z(), e[1]);
    const std::string& name = keypoint_names()[size_t(k)];
    const bool limb = name.find("hip") != std::string::npos || name.find("knee") != std::string::npos || name.find("ankle") != std::string::npos ||
                      name.find("foot") != std::string::npos || name.find("shoulder") != std::string::npos ||
                      name.find("elbow") != std::string::npos || name.find("wrist") != std::string::npos;
    for (int g = 0; g < 2; ++g)
      if (g == 1 || limb) {
        ++n[g];
        for (int c = 0; c < 2; ++c) sum[g][c] += e[c], worst[g][c] = std::max(worst[g][c], e[c]);
      }
  }
  const char* label[2] = {"limbs", "all"};
  for (int g = 0; g < 2; ++g)
    if (n[g])
      std::printf("%-5s (%2d)       %.1f / %.1f %26.1f / %.1f\n", label[g], n[g], sum[g][0] / n[g], worst[g][0], sum[g][1] / n[g], worst[g][1]);
  if (argc == 4) write_keypoint_annotation(argv[3], ref), std::printf("wrote %s\n", argv[3]);
}
