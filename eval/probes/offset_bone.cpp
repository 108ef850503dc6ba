// Which bone a keypoint's offset from its joint turns with, when a skeleton's joints drive a
// character through its own joints (fit_keypoints_by_joints takes the outgoing one): on a data
// set's evaluation sets, each sequence driven by its skeleton's joints (joints.npy) onto the
// character's joints, the offset turned with the bone ending at the joint (incoming), the one
// leaving it (outgoing) or halfway between (slerp), against the annotation's own keypoints on the
// truth meshes. The joints: the character's true rest joints (the motion's own skeleton, so the
// fit is exact at the joints), or with `read` those read back from the annotation
// (joints_from_annotation; also printed: how far they lie from the true ones per character).
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/offset_bone.cpp -o build/offset_bone -lassimp -ltinyobjloader
//   ./build/offset_bone DATASET [ANNOTATIONS|- [read]]
// Prints per motion category the mean distance in cm (characters at 1.7 m) over all keypoints.
#include <Eigen/Geometry>
#include <cstdio>
#include <map>
#include <string>

#include "smf/data/keypoints/fit_motion.hpp"
#include "smf/data/keypoints/joints_from_annotation.hpp"
#include "smf/eval/evaluation_plan.hpp"

int main(int argc, char** argv) {
  using namespace smf;
  if (argc < 2) return std::fprintf(stderr, "usage: offset_bone DATASET [ANNOTATIONS|- [read]]\n"), 2;
  const DatasetLoader loader(argv[1]);
  EvaluationPlanOptions o;
  o.sets = {"unseen_motion", "unseen_character", "unseen_both"};
  o.max_sequences = 8;
  o.joints = true;
  if (argc > 2 && std::string(argv[2]) != "-") o.annotations = argv[2];
  const bool read = argc > 3 && std::string(argv[3]) == "read";
  const EvaluationPlan plan = plan_evaluation(loader, o);
  const auto& parent = keypoint_parents();
  const auto& out_bone = fit_detail::outgoing_bone();
  std::map<std::string, double> sum[3], frames;
  std::map<int, KeypointMatrix> joints_of;  // per target
  for (const EvaluationJob& job : plan.jobs) {
    const EvaluationTarget& target = plan.targets[size_t(job.target)];
    const KeypointMatrix& source_rest = plan.motion_rest[size_t(job.target)];  // the character's own rest joints
    const KeypointMatrix K = keypoint_positions(target.rest.V, target.rest.F, target.annotation);
    if (!joints_of.count(job.target)) {
      KeypointMatrix J = source_rest;
      if (read) {
        J = joints_from_annotation(target.rest.V, target.rest.F, target.annotation).joints;
        const Eigen::ArrayXd d = (J - source_rest).rowwise().norm().array() * target.cm;
        std::printf("%s: read back %.2f / %.2f cm (mean / worst) from the true joints\n", target.name.c_str(), d.mean(), d.maxCoeff());
      }
      joints_of[job.target] = J;
    }
    const KeypointMatrix& J = joints_of[job.target];
    const EvaluationFrames f = evaluation_frames(plan, loader, job);
    const Eigen::MatrixXd own = keypoint_sequence(f.truth, target.rest.F, target.annotation);
    const Eigen::MatrixXd moved = fit_keypoints_relative(f.keypoints, source_rest, J);  // the joints driven
    const Eigen::Matrix3d rest_frame = fit_detail::pelvis_frame(source_rest);
    for (Eigen::Index t = 0; t < own.rows(); ++t) {
      const KeypointMatrix P = keypoint_frame(f.keypoints, t);
      std::array<Eigen::Matrix3d, kNumKeypoints> turn;  // each bone's rotation, as the fit turns it
      turn[0] = fit_detail::pelvis_frame(P) * rest_frame.transpose();
      for (int k = 1; k < kNumKeypoints; ++k) {
        const int p = parent[size_t(k)];
        const Eigen::Vector3d s0 = (source_rest.row(k) - source_rest.row(p)).transpose(), s = (P.row(k) - P.row(p)).transpose();
        turn[size_t(k)] = s0.norm() > 1e-9 && s.norm() > 1e-9 ? Eigen::Matrix3d(rotation_between(turn[size_t(p)] * s0, s) * turn[size_t(p)]) : turn[size_t(p)];
      }
      for (int k = 0; k < kNumKeypoints; ++k) {
        const Eigen::Matrix3d in = turn[size_t(k)], out = turn[size_t(out_bone[size_t(k)])];
        const Eigen::Matrix3d half = Eigen::Quaterniond(in).slerp(0.5, Eigen::Quaterniond(out)).toRotationMatrix();
        const Eigen::Matrix3d R[3] = {in, out, half};
        for (int m = 0; m < 3; ++m) {
          const Eigen::RowVector3d q = moved.block<1, 3>(t, 3 * k) + (K.row(k) - J.row(k)) * R[m].transpose();
          sum[m][job.category] += target.cm * (q - own.block<1, 3>(t, 3 * k)).norm() / kNumKeypoints;
        }
      }
    }
    frames[job.category] += double(own.rows());
  }
  const char* names[3] = {"incoming", "outgoing", "halfway"};
  std::printf("%-10s", "bone");
  for (const auto& [c, n] : frames) std::printf(" %14s", c.c_str());
  std::printf("\n");
  for (int m = 0; m < 3; ++m) {
    std::printf("%-10s", names[m]);
    for (const auto& [c, n] : frames) std::printf(" %14.2f", sum[m][c] / n);
    std::printf("\n");
  }
}
