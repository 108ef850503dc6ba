#include "smf/data/synth/motion.hpp"

#include <doctest/doctest.h>

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_motion_test {

using namespace smf;

TEST_CASE("procedural motions: every category, any length, proper rotations, deterministic per seed") {
  for (BodyKind kind : {BodyKind::Human, BodyKind::Quadruped}) {
    const Skeleton sk = make_skeleton(sample_body_shape(kind, 4));
    const auto cats = motion_categories(kind);
    CHECK(cats.size() >= (kind == BodyKind::Human ? 9u : 4u));
    for (const auto& c : cats) {
      INFO(c);
      for (int T : {1, 7, 90}) {
        const Motion m = procedural_motion(c, sk, T, 30, 11);
        REQUIRE(m.num_frames() == T);
        CHECK(m.category == c);
        CHECK(m.poses[0].root_translation.norm() < 0.3 * sk.leg_length());
        for (const Pose& p : m.poses)
          for (const auto& R : p.rotation) {
            CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9);
            CHECK(R.determinant() == doctest::Approx(1.0));
          }
      }
      const Motion a = procedural_motion(c, sk, 30, 30, 5), b = procedural_motion(c, sk, 30, 30, 5), d = procedural_motion(c, sk, 30, 30, 6);
      double same = 0, diff = 0;
      for (int t = 0; t < 30; ++t)
        for (int j = 0; j < kSkeletonJoints; ++j) {
          same += (a.poses[size_t(t)].rotation[size_t(j)] - b.poses[size_t(t)].rotation[size_t(j)]).norm();
          diff += (a.poses[size_t(t)].rotation[size_t(j)] - d.poses[size_t(t)].rotation[size_t(j)]).norm();
        }
      CHECK(same == 0.0);
      CHECK(diff > 0.1);  // another seed: other amplitude, frequency, phase, heading
      // The body moves: some joint travels at least 5 cm over the clip.
      const PosedSkeleton first = forward_kinematics(sk, a.poses[0]);
      double travel = 0;
      for (int t = 1; t < 30; ++t)
        travel = std::max(travel, (forward_kinematics(sk, a.poses[size_t(t)]).joints - first.joints).rowwise().norm().maxCoeff());
      CHECK(travel > 0.05);
    }
  }
}

TEST_CASE("procedural motions do what their names say") {
  const Skeleton sk = make_skeleton(sample_body_shape(BodyKind::Human, 2));
  // walk: the pelvis travels forward (heading within 40 degrees of +Z), about a stride a step
  const Motion walk = procedural_motion("walk", sk, 120, 30, 1);
  const Eigen::Vector3d d = walk.poses.back().root_translation - walk.poses.front().root_translation;
  CHECK(d.z() > 0.5);
  CHECK(d.z() > std::abs(d.x()));
  // squat: the pelvis goes down by at least 15% of the leg and the knees bend
  const Motion squat = procedural_motion("squat", sk, 90, 30, 3);
  double lowest = 0;
  for (const Pose& p : squat.poses) lowest = std::min(lowest, p.root_translation.y());
  CHECK(lowest < -0.15 * sk.leg_length());
  // arm raises: a wrist gets above the head at some frame
  const Motion raise = procedural_motion("arm_raises", sk, 90, 30, 4);
  bool above = false;
  for (const Pose& p : raise.poses) {
    const PosedSkeleton ps = forward_kinematics(sk, p);
    above = above || std::max(ps.joints(20, 1), ps.joints(21, 1)) > ps.joints(15, 1);
  }
  CHECK(above);
}

TEST_CASE("procedural_motion rejects bad arguments") {
  const Skeleton sk = make_skeleton(sample_body_shape(BodyKind::Human, 2));
  CHECK_THROWS_WITH_AS(procedural_motion("moonwalk", sk, 10, 30, 0), doctest::Contains("unknown category 'moonwalk'"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(procedural_motion("trot", sk, 10, 30, 0), doctest::Contains("valid: "), std::invalid_argument);
  CHECK_THROWS_WITH_AS(procedural_motion("walk", sk, 0, 30, 0), doctest::Contains("frames"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(procedural_motion("walk", sk, 10, -1, 0), doctest::Contains("fps"), std::invalid_argument);
}

}  // namespace data_motion_test
