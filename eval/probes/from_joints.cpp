// `annotate --from` with and without step 4 (the keypoints made by the depth-radius rule placed by
// their joints, annotation_transfer.hpp), on generated humans: sources of seeds FIRST .. FIRST+N-1
// (SOURCE_FACES, the T-pose), targets OFFSET seeds on (TARGET_FACES; POSE t: the T-pose, a: an A-pose,
// i: an idle rest pose, drawn from the target's seed as make_character does). With CONVENTION set,
// both annotations are made from joints moved as a hand might place them (hips 7 cm lower, the
// pelvis 6, the lower spine 2-4 cm forward, the neck 2 cm up: the source's convention, which the
// target's reference shares), and --auto on the target alone. NOISE (m at 1.7 m) sets AnnotationTransferOptions::joint_noise
// (default 0.02). Prints per pair and per keypoint mean / worst error in cm at 1.7 m; with WHY set,
// for each keypoint 5 cm or more off by joints: how far the source's joint read back from its
// faces, --auto's joint on the source and --auto's joint on the target lie from the generator's.
// HOLED set: genus-1 targets.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/from_joints.cpp -o build/from_joints -lassimp -ltinyobjloader
//   ./build/from_joints FIRST N OFFSET SOURCE_FACES TARGET_FACES POSE     (tuning: 1 8 40 2000 3000 t)
#include <cstdio>
#include <cstdlib>
#include "smf/data/dataset/sequence.hpp"
#include "smf/data/keypoints/annotation_transfer.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/synth/rest_pose.hpp"
using namespace smf;
int main(int argc, char** argv) {
  if (argc != 7) return std::fprintf(stderr, "usage: from_joints FIRST N OFFSET SOURCE_FACES TARGET_FACES t|a|i\n"), 2;
  const int first = atoi(argv[1]), n = atoi(argv[2]), off = atoi(argv[3]), sf = atoi(argv[4]), tf = atoi(argv[5]);
  const char pose = argv[6][0];
  const bool convention = getenv("CONVENTION") && *getenv("CONVENTION");
  // keypoint, up, forward (m at 1.7 m)
  const double shift[7][3] = {{0, -0.06, 0}, {1, -0.07, 0}, {2, -0.07, 0}, {3, 0, 0.04}, {6, 0, 0.03}, {9, 0, 0.02}, {12, 0.02, 0}};
  Eigen::ArrayXd sum[3], worst[3];  // faces carried, by joints, --auto on the target alone
  for (int v = 0; v < 3; ++v) sum[v] = worst[v] = Eigen::ArrayXd::Zero(kNumKeypoints);
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const int ss = first + i, ts = first + off + i;
    Character S = make_character(sample_body_shape(BodyKind::Human, ss), {sf, uint64_t(ss), false});
    Character T = make_character(sample_body_shape(getenv("HOLED") ? BodyKind::HumanWithHole : BodyKind::Human, ts), {tf, uint64_t(ts), false});
    if (pose == 'a') T = posed_at_rest(std::move(T), sample_a_pose(uint64_t(ts)));
    if (pose == 'i') T = posed_at_rest(std::move(T), sample_rest_pose(BodyKind::Human, uint64_t(ts)));
    if (convention)
      for (Character* c : {&S, &T})
        for (const auto& m : shift) {  // the generated characters face +Z
          c->rest_joints(int(m[0]), 1) += m[1] * mesh_height(c->rest.V) / 1.7;
          c->rest_joints(int(m[0]), 2) += m[2] * mesh_height(c->rest.V) / 1.7;
        }
    const KeypointAnnotation as = character_annotation(S), at = character_annotation(T);
    const Eigen::MatrixXd K = keypoint_positions(T.rest, at);
    const double cm = 170 / mesh_height(T.rest.V);
    std::printf("%d -> %d", ss, ts);
    for (int v = 0; v < 2; ++v) {
      AnnotationTransferOptions o;
      o.min_confidence = 0, o.carry_joints = v == 1;
      if (getenv("NOISE")) o.joint_noise = atof(getenv("NOISE"));
      try {
        const AnnotationTransfer tr = transfer_annotation(S.rest.V, S.rest.F, as, T.rest.V, T.rest.F, o);
        const Eigen::ArrayXd e = (keypoint_positions(T.rest, tr.annotation) - K).rowwise().norm().array() * cm;
        int placed = 0;
        for (bool b : tr.by_joint) placed += b;
        std::printf("   %s %.2f / %.2f (%d by joint%s)", v ? "joints" : "faces", e.mean(), e.maxCoeff(), placed,
                    tr.joints_not_read.empty() ? "" : ", source not read");
        sum[v] += e, worst[v] = worst[v].max(e);
        if (v == 1 && getenv("WHY")) {
          AutoAnnotationOptions ao;
          ao.min_confidence = 0;
          const AutoAnnotation As = auto_annotate_humanoid(S.rest.V, S.rest.F, ao), At = auto_annotate_humanoid(T.rest.V, T.rest.F, ao);
          const double cs = 170 / mesh_height(S.rest.V);
          for (int k = 0; k < kNumKeypoints; ++k)
            if (e[k] >= 5) {
              const JointFromFaces j = joint_from_faces(S.rest.V, S.rest.F, as.faces[size_t(k)], As.joints.row(k), mesh_height(S.rest.V));
              std::printf("\n  %s %.1f cm%s: source read back %.1f, --auto %.1f (offset %.1f); target --auto %.1f", keypoint_names()[size_t(k)].c_str(),
                          e[k], tr.by_joint[size_t(k)] ? "" : " (faces carried)", (j.joint - S.rest_joints.row(k)).norm() * cs,
                          (As.joints.row(k) - S.rest_joints.row(k)).norm() * cs, (j.joint - As.joints.row(k)).norm() * cs,
                          (At.joints.row(k) - T.rest_joints.row(k)).norm() * cm);
            }
        }
      } catch (const std::exception& e) {
        std::printf("   %s", e.what());
      }
    }
    AutoAnnotationOptions ao;
    ao.min_confidence = 0;
    const Eigen::ArrayXd ea = (keypoint_positions(T.rest, auto_annotate_humanoid(T.rest.V, T.rest.F, ao).annotation) - K).rowwise().norm().array() * cm;
    sum[2] += ea, worst[2] = worst[2].max(ea);
    std::printf("   --auto %.2f / %.2f\n", ea.mean(), ea.maxCoeff());
    ++count;
  }
  std::printf("%-15s %-11s %-11s %s\n", "keypoint", "faces", "joints", "--auto");
  for (int k = 0; k < kNumKeypoints; ++k) {
    std::printf("%-15s", keypoint_names()[size_t(k)].c_str());
    for (int v = 0; v < 3; ++v) std::printf(" %4.1f / %4.1f", sum[v][k] / count, worst[v][k]);
    std::printf("\n");
  }
  std::printf("%-15s", "mean / worst");
  for (int v = 0; v < 3; ++v) std::printf(" %4.2f / %4.1f", sum[v].sum() / count / kNumKeypoints, worst[v].maxCoeff());
  std::printf("\n");
}
