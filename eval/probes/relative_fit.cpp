// Where `fit_keypoints_relative` loses, keypoint by keypoint: on a data set's evaluation sets whose
// characters carry another annotation (ANNOTATIONS/CHARACTER.json, e.g. `annotate --auto`'s), the
// motion's keypoints (the data set's annotation) turned onto that annotation's rest keypoints,
// against that annotation's own keypoints on the truth meshes (what the motion would be in it).
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/relative_fit.cpp -o build/relative_fit -lassimp -ltinyobjloader
//   ./build/relative_fit DATASET ANNOTATIONS [MAX_SEQUENCES [joints|joints-onto-keypoints|joints-fitted|joints-fitted-onto-keypoints]]
// ANNOTATIONS "-": the data set's own annotation. joints: the motion given as its skeleton's joints
// (joints.npy, as mocap measures it), turned from the rest joints onto the joints read back from the
// annotation, each keypoint turned with its joint's outgoing bone (fit_keypoints_by_joints, as evaluate
// --joints --fit-relative); joints-onto-keypoints: turned onto the rest keypoints (fit_keypoints_relative).
// joints-fitted: the target's read-back joints along the motion's bones with their own lengths
// (fit_keypoints_to_target_by_joints, as evaluate --joints --fit-motion and transfer with a BVH);
// joints-fitted-onto-keypoints: the keypoints along the joints' bones (fit_keypoints_to_target).
// Prints per motion category the mean distance in cm (characters at 1.7 m) of each keypoint.
#include <cstdio>
#include <map>
#include <string>

#include "smf/data/keypoints/fit_motion.hpp"
#include "smf/data/keypoints/joints_from_annotation.hpp"
#include "smf/eval/evaluation_plan.hpp"

int main(int argc, char** argv) {
  if (argc < 3) return std::fprintf(stderr, "usage: relative_fit DATASET ANNOTATIONS|- [MAX_SEQUENCES [joints|joints-onto-keypoints|joints-fitted|joints-fitted-onto-keypoints]]\n"), 2;
  const smf::DatasetLoader loader(argv[1]);
  smf::EvaluationPlanOptions o;
  o.sets = {"unseen_motion", "unseen_character", "unseen_both"};
  o.max_sequences = argc > 3 ? std::stoi(argv[3]) : 8;
  if (std::string(argv[2]) != "-") o.annotations = argv[2];
  const std::string driven = argc > 4 ? argv[4] : "";
  o.joints = driven.rfind("joints", 0) == 0;
  const bool by_joints = driven == "joints" || driven == "joints-fitted", fitted = driven.rfind("joints-fitted", 0) == 0;
  const smf::EvaluationPlan plan = smf::plan_evaluation(loader, o);
  std::map<std::string, Eigen::ArrayXd> sum;  // category -> per keypoint cm summed over frames
  std::map<std::string, double> frames;
  for (const smf::EvaluationJob& job : plan.jobs) {
    const smf::EvaluationTarget& target = plan.targets[size_t(job.target)];
    const smf::EvaluationFrames f = smf::evaluation_frames(plan, loader, job);
    const Eigen::MatrixXd own = smf::keypoint_sequence(f.truth, target.rest.F, target.annotation);
    const smf::KeypointMatrix rest = smf::keypoint_positions(target.rest.V, target.rest.F, target.annotation);
    const smf::KeypointMatrix& motion_rest = plan.motion_rest[size_t(job.target)];
    const smf::KeypointMatrix joints = by_joints ? smf::joints_from_annotation(target.rest.V, target.rest.F, target.annotation).joints : rest;
    const Eigen::MatrixXd moved = fitted ? smf::fit_keypoints_to_target_by_joints(f.keypoints, joints, rest, false)
                                         : smf::fit_keypoints_by_joints(f.keypoints, motion_rest, joints, rest);
    Eigen::ArrayXd& s = sum.try_emplace(job.category, Eigen::ArrayXd::Zero(smf::kNumKeypoints)).first->second;
    for (Eigen::Index t = 0; t < own.rows(); ++t)
      for (int k = 0; k < smf::kNumKeypoints; ++k) s(k) += target.cm * (moved.block<1, 3>(t, 3 * k) - own.block<1, 3>(t, 3 * k)).norm();
    frames[job.category] += double(own.rows());
  }
  std::printf("%-15s", "keypoint");
  for (const auto& [c, s] : sum) std::printf(" %14s", c.c_str());
  std::printf("\n");
  for (int k = 0; k < smf::kNumKeypoints; ++k) {
    std::printf("%-15s", smf::keypoint_names()[size_t(k)].c_str());
    for (const auto& [c, s] : sum) std::printf(" %14.2f", s(k) / frames[c]);
    std::printf("\n");
  }
  std::printf("%-15s", "mean");
  for (const auto& [c, s] : sum) std::printf(" %14.2f", s.mean() / frames[c]);
  std::printf("\n");
}
