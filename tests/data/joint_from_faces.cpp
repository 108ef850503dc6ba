#include "smf/data/keypoints/joint_from_faces.hpp"

#include <doctest/doctest.h>

#include "smf/data/dataset/sequence.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/geom/winding_number.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_joint_from_faces_test {

using namespace smf;

TEST_CASE("joint_from_faces reads a generated character's joints back from its keypoint faces") {
  // character_annotation makes each keypoint's faces by the depth-radius rule from the joints;
  // searched from 4 cm away, the joint found takes the same faces again
  CharacterOptions opt;
  opt.target_faces = 2000, opt.seed = 9;
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 9), opt);
  const KeypointAnnotation a = character_annotation(ch);
  const double height = mesh_height(ch.rest.V), cm = 170 / height;
  Eigen::MatrixXd found(kNumKeypoints, 3);
  for (int k = 0; k < kNumKeypoints; ++k) {
    const Eigen::RowVector3d prior = ch.rest_joints.row(k) + Eigen::RowVector3d(0.03, -0.02, 0.02) * (height / 1.7);
    const JointFromFaces j = joint_from_faces(ch.rest.V, ch.rest.F, a.faces[size_t(k)], prior, height);
    INFO(keypoint_names()[size_t(k)] << ": Jaccard " << j.jaccard << ", " << (j.joint - ch.rest_joints.row(k)).norm() * cm << " cm from the joint");
    CHECK(j.jaccard >= 0.9);
    found.row(k) = j.joint;
  }
  // the faces the found joints take by the rule put each keypoint where the exact annotation does
  const KeypointAnnotation again = annotation_from_joints(ch.rest.V, ch.rest.F, found, depth_radii(ch.rest.V, found, 1.35, 1e-6));
  const Eigen::ArrayXd e = (keypoint_positions(ch.rest, again) - keypoint_positions(ch.rest, a)).rowwise().norm().array() * cm;
  INFO("keypoints from the found joints: mean " << e.mean() << " cm, worst " << e.maxCoeff());
  CHECK(e.mean() <= 0.5);
  CHECK(e.maxCoeff() <= 2.0);
  // faces no ball takes (a foot's and the head's) are not a rule's: a low Jaccard says so
  const std::vector<int> apart = {a.faces[size_t(find_keypoint("left_foot"))][0], a.faces[size_t(find_keypoint("head"))][0]};
  CHECK(joint_from_faces(ch.rest.V, ch.rest.F, apart, ch.rest_joints.row(0), height).jaccard < 0.6);
}

TEST_CASE("joint_from_faces inside a solid: a foot's joint read back inside the foot, not beyond its tip") {
  // make_dataset --seed 1's character 9 (smf_v2's c09_human): searched freely, its left foot's
  // faces are taken as well by a ball about a point outside the toes
  Rng crng(Rng::derive(1, 9));
  const int faces = 1000 + int(crng.below(601));
  const uint64_t tessellation_seed = crng.next(), shape_seed = crng.next();
  const Character ch = make_character(sample_body_shape(BodyKind::Human, shape_seed), {faces, tessellation_seed, true}, "c09_human");
  const KeypointAnnotation a = character_annotation(ch);
  const double height = mesh_height(ch.rest.V), cm = 170 / height;
  const WindingNumber solid(ch.rest.V, ch.rest.F);
  const int k = find_keypoint("left_foot");
  const Eigen::RowVector3d prior = keypoint_positions(ch.rest, a).row(k);
  const JointFromFaces free = joint_from_faces(ch.rest.V, ch.rest.F, a.faces[size_t(k)], prior, height);
  const JointFromFaces inside = joint_from_faces(ch.rest.V, ch.rest.F, a.faces[size_t(k)], prior, height, {}, kDepthRadiusScale, &solid);
  const double free_cm = (free.joint - ch.rest_joints.row(k)).norm() * cm, inside_cm = (inside.joint - ch.rest_joints.row(k)).norm() * cm;
  INFO("free: " << free_cm << " cm from the joint, winding number " << solid(free.joint.transpose()) << "; inside: " << inside_cm << " cm, "
                << solid(inside.joint.transpose()));
  CHECK(solid(free.joint.transpose()) < 0.5);
  CHECK(free_cm > 5);
  CHECK(solid(inside.joint.transpose()) > 0.5);
  CHECK(inside.jaccard >= 0.8);
  CHECK(inside_cm < 2.5);
}

TEST_CASE("joint_from_faces: bad input is an error") {
  CharacterOptions opt;
  opt.target_faces = 500, opt.seed = 1;
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 1), opt);
  const Eigen::RowVector3d p = ch.rest_joints.row(0);
  const Mesh& m = ch.rest;
  CHECK_THROWS_WITH_AS(joint_from_faces(m.V, m.F, {}, p, 1.7), doctest::Contains("no faces"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(joint_from_faces(m.V, m.F, {int(m.F.rows())}, p, 1.7), doctest::Contains("outside [0, "), std::invalid_argument);
  CHECK_THROWS_WITH_AS(joint_from_faces(m.V, m.F, {0}, p, 0.0), doctest::Contains("height must be > 0"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(joint_from_faces(m.V, m.F, {0}, p, 1.7, std::vector<char>(2, 1)), doctest::Contains("2 vertex flags for"),
                       std::invalid_argument);
}

}  // namespace data_joint_from_faces_test
