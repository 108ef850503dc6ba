// `annotate --auto` on an artist-rigged character against its rig: the joints --auto finds beside
// the bone heads of the file's skeleton (each bone node's global transform in the rest pose, the
// space of RiggedAsset's rest mesh), and the keypoints the depth-radius rule makes from each (the
// generated characters' convention, so the two sets differ only by where the joints are). MAP names
// the bone of each keypoint ("keypoint bone" lines; a keypoint not listed is left out of the means).
// Distances in cm with the mesh scaled to 1.7 m.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -DSMF_HAVE_ASSIMP -Iinclude -I/usr/include/eigen3 \
//       eval/probes/rig_joints.cpp -o build/rig_joints -lassimp -ltinyobjloader
//   ./build/rig_joints /usr/share/assimp/models/X/BCN_Epileptic.X eval/probes/rig_joints_bcn.txt
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <cstdio>
#include <fstream>
#include <map>
#include "smf/data/formats/assimp_scene.hpp"
#include "smf/data/keypoints/auto_annotation.hpp"
using namespace smf;

static void node_positions(const aiNode* n, aiMatrix4x4 T, std::map<std::string, Eigen::RowVector3d>& out) {
  T = T * n->mTransformation;
  out[n->mName.C_Str()] = Eigen::RowVector3d(T.a4, T.b4, T.c4);
  for (unsigned c = 0; c < n->mNumChildren; ++c) node_positions(n->mChildren[c], T, out);
}

int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: rig_joints MESH MAP\n"), 2;
  const RiggedAsset asset(argv[1], 0.0);
  const Mesh& m = asset.rest();
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(argv[1], 0);
  if (!scene) return std::fprintf(stderr, "%s\n", importer.GetErrorString()), 1;
  std::map<std::string, Eigen::RowVector3d> bones;
  node_positions(scene->mRootNode, aiMatrix4x4(), bones);
  Eigen::MatrixXd rig = Eigen::MatrixXd::Zero(kNumKeypoints, 3);
  std::array<bool, kNumKeypoints> mapped{};
  std::ifstream map(argv[2]);
  for (std::string k, b; map >> k >> b;) {
    if (!bones.count(b)) return std::fprintf(stderr, "%s: no bone '%s'\n", argv[2], b.c_str()), 1;
    rig.row(keypoint_index(k)) = bones[b];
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
  double js = 0, jw = 0, ks = 0, kw = 0;
  int n = 0;
  for (int k = 0; k < kNumKeypoints; ++k) {
    if (!mapped[size_t(k)]) continue;
    const Eigen::RowVector3d d = (a.joints.row(k) - rig.row(k)) * cm;
    const double kd = (ka.row(k) - kr.row(k)).norm() * cm;
    std::printf("%-16s %6.1f   %6.1f %6.1f %6.1f   %10.1f\n", keypoint_names()[size_t(k)].c_str(), d.norm(), d.x(), d.y(), d.z(), kd);
    js += d.norm(), jw = std::max(jw, d.norm()), ks += kd, kw = std::max(kw, kd), ++n;
  }
  std::printf("mean / worst     %.1f / %.1f %27.1f / %.1f  (%d keypoints)\n", js / n, jw, ks / n, kw, n);
}
