#include "smf/data/keypoints/joints_from_annotation.hpp"

#include <doctest/doctest.h>

#include "smf/data/dataset/sequence.hpp"
#include "smf/data/synth/character.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_joints_from_annotation_test {

using namespace smf;

TEST_CASE("joints_from_annotation: a generated character's joints read back from its keypoint faces") {
  CharacterOptions opt;
  opt.target_faces = 1500, opt.seed = 4;
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 4), opt);
  KeypointAnnotation a = character_annotation(ch);
  const double cm = 170 / mesh_height(ch.rest.V);
  const AnnotationJoints j = joints_from_annotation(ch.rest.V, ch.rest.F, a);
  const Eigen::ArrayXd from_joints = (j.joints - ch.rest_joints).rowwise().norm().array() * cm;
  const Eigen::ArrayXd keypoints_off = (keypoint_positions(ch.rest, a) - ch.rest_joints).rowwise().norm().array() * cm;
  INFO("read back: mean " << from_joints.mean() << " cm, worst " << from_joints.maxCoeff() << "; the keypoints " << keypoints_off.mean()
                          << " / " << keypoints_off.maxCoeff());
  for (int k = 0; k < kNumKeypoints; ++k) CHECK(j.read[size_t(k)]);
  CHECK(from_joints.mean() < 1.0);
  CHECK(from_joints.mean() < 0.5 * keypoints_off.mean());  // nearer the joints than the keypoints are
  // a keypoint whose faces are no ball of the rule (two faces far apart, as a hand annotation might
  // have) keeps its own position, and says so
  const int foot = find_keypoint("left_foot");
  a.faces[size_t(foot)] = {a.faces[size_t(foot)][0], a.faces[size_t(find_keypoint("head"))][0]};
  const AnnotationJoints patched = joints_from_annotation(ch.rest.V, ch.rest.F, a);
  CHECK_FALSE(patched.read[size_t(foot)]);
  CHECK(patched.jaccard[size_t(foot)] < kRuleJaccard);
  CHECK((patched.joints.row(foot) - keypoint_positions(ch.rest, a).row(foot)).norm() == 0);
  CHECK((patched.joints.row(0) - j.joints.row(0)).norm() == 0);  // the others as before
  CHECK_THROWS_WITH_AS(joints_from_annotation(Eigen::MatrixXd::Zero(4, 2), ch.rest.F, a), doctest::Contains("#V by 3"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(joints_from_annotation(Eigen::MatrixXd::Zero(4, 3), ch.rest.F, a), doctest::Contains("no height"), std::invalid_argument);
}

}  // namespace data_joints_from_annotation_test
