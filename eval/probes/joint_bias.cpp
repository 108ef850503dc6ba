// How far `annotate --auto`'s joints lie from a generated human's own (auto - exact), per joint:
// the mean offset (x left, y up, z front) and its spread over the seeds, and the mean and worst
// distance, cm at 1.7 m; T-pose (or, as human-a, each seed's A-pose: rest_pose.hpp sample_a_pose;
// as human-idle, its idle rest pose: sample_rest_pose), 2000 faces. The constants of auto_annotation.hpp (hip above the
// crotch, ankle and foot heights, foot along the toes, shoulder above the arm's axis) were set
// from its means on the tuning seeds 1-8 and 41-80 (the hips behind the thigh's centre too, until
// the hip followed the thigh's axis). A header before a change: see facing.cpp.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/joint_bias.cpp -o build/joint_bias -lassimp -ltinyobjloader
//   ./build/joint_bias human|human-a|human-idle|holed FIRST LAST [FIRST LAST ...]       (e.g. human 1 8 41 80)
//   OVER=3 ./build/joint_bias ...   also lists each seed's joints more than 3 cm off
#include <cstdio>
#include <cstdlib>
#include <string>
#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/synth/rest_pose.hpp"
using namespace smf;
int main(int argc, char** argv) {
  if (argc < 4 || argc % 2) return std::fprintf(stderr, "usage: joint_bias human|human-a|human-idle|holed FIRST LAST [FIRST LAST ...]\n"), 2;
  const BodyKind kind = std::string(argv[1]) == "holed" ? BodyKind::HumanWithHole : BodyKind::Human;
  const bool a_pose = std::string(argv[1]) == "human-a", idle = std::string(argv[1]) == "human-idle";
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(kNumKeypoints, 3), sq = sum;
  Eigen::VectorXd dist = Eigen::VectorXd::Zero(kNumKeypoints), worst = dist;
  int n = 0;
  const double over = std::getenv("OVER") ? std::atof(std::getenv("OVER")) : 0;  // list each joint further off than this (cm)
  for (int a = 2; a + 1 < argc; a += 2)
    for (int seed = atoi(argv[a]); seed <= atoi(argv[a + 1]); ++seed) {
      Character ch = make_character(sample_body_shape(kind, seed), {2000, uint64_t(seed), false});
      if (a_pose) ch = posed_at_rest(std::move(ch), sample_a_pose(uint64_t(seed)));
      if (idle) ch = posed_at_rest(std::move(ch), sample_rest_pose(BodyKind::Human, uint64_t(seed)));
      AutoAnnotation auto_;
      try {
        auto_ = auto_annotate_humanoid(ch.rest.V, ch.rest.F);
      } catch (const std::exception& e) {
        std::printf("seed %d refused: %s\n", seed, e.what());
        continue;
      }
      const Eigen::MatrixXd d = (auto_.joints - ch.rest_joints) * (170 / mesh_height(ch.rest.V));  // cm at 1.7 m
      sum += d, sq += d.cwiseProduct(d), dist += d.rowwise().norm(), worst = worst.cwiseMax(d.rowwise().norm()), ++n;
      if (over > 0)
        for (int k = 0; k < kNumKeypoints; ++k)
          if (d.row(k).norm() > over)
            std::printf("seed %d %-15s off (%5.1f %5.1f %5.1f)\n", seed, keypoint_names()[size_t(k)].c_str(), d(k, 0), d(k, 1), d(k, 2));
    }
  std::printf("%d bodies; offset auto - exact (x, y, z), cm\n", n);
  for (int k = 0; k < kNumKeypoints; ++k) {
    const Eigen::RowVector3d mean = sum.row(k) / n, sd = (sq.row(k) / n - mean.cwiseProduct(mean)).cwiseMax(0).cwiseSqrt();
    std::printf("%-15s mean (%5.1f %5.1f %5.1f)  sd (%4.1f %4.1f %4.1f)  distance mean %.1f worst %.1f\n", keypoint_names()[size_t(k)].c_str(), mean.x(),
                mean.y(), mean.z(), sd.x(), sd.y(), sd.z(), dist(k) / n, worst(k));
  }
}
