// `annotate --auto` on an artist mesh against its hand annotation, split in two: how far its joints
// lie from the hand-placed ones (the JOINTS.json the hand annotation was made from), and how far
// its keypoints would lie with the hand annotation's own radii (annotation_from_joints around each
// joint, as `annotate MESH JOINTS.json` does before its coherence filter) rather than the generated
// characters' radius rule, which --auto writes; cm at 1.7 m.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/sydney_joints.cpp -o build/sydney_joints -lassimp -ltinyobjloader
//   ./build/sydney_joints /usr/share/assimp/models/MD2/sydney.md2 data/annotations/sydney_joints.json
#include <cstdio>
#include "smf/data/formats/md2.hpp"
#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/keypoints/keypoints.hpp"
using namespace smf;
int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: sydney_joints MESH.md2 JOINTS.json\n"), 2;
  const Mesh m = read_md2(argv[1]).rest();
  const KeypointJoints hand = read_keypoint_joints(argv[2], 0.06);
  const AutoAnnotation a = auto_annotate_humanoid(m.V, m.F);
  const double cm = 170 / mesh_height(m.V);
  const Eigen::MatrixXd P_hand = keypoint_positions(m, annotation_from_joints(m.V, m.F, hand.positions, hand.radii));
  const Eigen::MatrixXd P_auto = keypoint_positions(m, annotation_from_joints(m.V, m.F, a.joints, hand.radii));
  const Eigen::MatrixXd P_rule = keypoint_positions(m, a.annotation);
  std::printf("%-15s %8s %20s %28s %26s\n", "keypoint", "joint", "auto - hand (x y z)", "keypoint, the hand's radii", "keypoint, --auto's faces");
  double sj = 0, sk = 0, sr = 0, wj = 0, wk = 0, wr = 0;
  for (int k = 0; k < kNumKeypoints; ++k) {
    const double j = cm * (a.joints.row(k) - hand.positions.row(k)).norm(), p = cm * (P_auto.row(k) - P_hand.row(k)).norm(),
                 r = cm * (P_rule.row(k) - P_hand.row(k)).norm();
    sj += j, sk += p, sr += r, wj = std::max(wj, j), wk = std::max(wk, p), wr = std::max(wr, r);
    const Eigen::RowVector3d d = cm * (a.joints.row(k) - hand.positions.row(k));
    std::printf("%-15s %8.1f %6.1f %6.1f %6.1f %28.1f %26.1f\n", keypoint_names()[size_t(k)].c_str(), j, d.x(), d.y(), d.z(), p, r);
  }
  std::printf("mean / worst    %4.1f / %4.1f %40.1f / %4.1f %19.1f / %4.1f\n", sj / kNumKeypoints, wj, sk / kNumKeypoints, wk,
              sr / kNumKeypoints, wr);
}
