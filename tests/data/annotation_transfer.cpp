#include "smf/data/keypoints/annotation_transfer.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "smf/data/synth/character.hpp"
#include "smf/data/synth/rest_pose.hpp"
#include "smf/data/dataset/sequence.hpp"
#include "smf/geom/mesh.hpp"
#include "smf/geom/primitives.hpp"
#include "support/meshes.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_annotation_transfer_test {

using namespace smf;

namespace {

// A generated character's rest mesh and its exact annotation (the generator's own).
struct Annotated {
  Mesh mesh;
  KeypointAnnotation exact;
};
Annotated generated(BodyKind kind, uint64_t seed, int faces) {
  CharacterOptions opt;
  opt.target_faces = faces, opt.seed = seed;
  const Character ch = make_character(sample_body_shape(kind, seed), opt);
  return {ch.rest, character_annotation(ch)};
}

// Per keypoint, how far `found` puts it from the exact annotation (cm, the mesh scaled to 1.7 m).
Eigen::ArrayXd errors_cm(const Annotated& a, const Mesh& m, const KeypointAnnotation& found) {
  const Eigen::MatrixXd d = keypoint_positions(m, found) - keypoint_positions(m, a.exact);
  return d.rowwise().norm().array() * (170 / mesh_height(m.V));
}

// A generated human standing in the rest pose p, with its exact annotation.
Annotated posed(const Pose& p, uint64_t seed) {
  CharacterOptions opt;
  opt.target_faces = 2000, opt.seed = seed;
  const Character ch = posed_at_rest(make_character(sample_body_shape(BodyKind::Human, seed), opt), p);
  return {ch.rest, character_annotation(ch)};
}

AnnotationTransfer propagate(const Annotated& src, const Mesh& target, double min_confidence = 0.5, bool pose_limbs = true,
                             bool carry_joints = true) {
  AnnotationTransferOptions opt;
  opt.min_confidence = min_confidence, opt.pose_limbs = pose_limbs, opt.carry_joints = carry_joints;
  return transfer_annotation(src.mesh.V, src.mesh.F, src.exact, target.V, target.F, opt);
}

std::string refusal(const Annotated& src, const Mesh& target) {
  try {
    propagate(src, target);
  } catch (const AnnotationTransferRefused& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("annotation transfer: between two humans of different build and tessellation, left stays left") {
  // seeds 9 and 10 were not used to tune it (1-8 were); 1500 and 3000 faces
  const Annotated src = generated(BodyKind::Human, 9, 1500), dst = generated(BodyKind::Human, 10, 3000);
  SUBCASE("as generated") {
    const AnnotationTransfer t = propagate(src, dst.mesh);
    validate_keypoint_annotation(t.annotation, dst.mesh.num_faces(), "propagated");
    const Eigen::ArrayXd e = errors_cm(dst, dst.mesh, t.annotation);
    Eigen::Index worst = 0;
    e.maxCoeff(&worst);
    INFO("mean " << e.mean() << " cm, worst " << e.maxCoeff() << " cm at " << keypoint_names()[size_t(worst)]);
    CHECK(e.mean() <= 1.7);      // measured 1.40 (its faces carried: 3.7)
    CHECK(e.maxCoeff() <= 7.5);  // measured 6.6 (spine1; its faces carried: 9.2, the right wrist)
    for (int k = 0; k < kNumKeypoints; ++k) CHECK(t.confidence[size_t(k)] >= 0.5);
    // left is +X on the generated characters: every left keypoint lies left of its right twin
    const Eigen::MatrixXd P = keypoint_positions(dst.mesh, t.annotation);
    for (int k = 0; k < kNumKeypoints; ++k)
      if (keypoint_names()[size_t(k)].rfind("left_", 0) == 0) {
        const int r = find_keypoint("right_" + keypoint_names()[size_t(k)].substr(5));
        INFO(keypoint_names()[size_t(k)]);
        CHECK(P(k, 0) > P(r, 0) + 0.02);
      }
    CHECK(std::abs(t.heading_degrees) < 10);
  }
  SUBCASE("the target turned 180 degrees about Y: its left is now -X, and the annotation follows") {
    Mesh m = dst.mesh;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
    m.V = (m.V * R.transpose()).rowwise() + Eigen::RowVector3d(3, 1, -2);
    const AnnotationTransfer t = propagate(src, m);
    const Eigen::ArrayXd e = errors_cm(dst, m, t.annotation);
    INFO("mean " << e.mean() << " cm, worst " << e.maxCoeff());
    CHECK(e.mean() <= 1.7);      // measured 1.40
    CHECK(e.maxCoeff() <= 7.5);  // measured 6.6
    const Eigen::MatrixXd P = keypoint_positions(m, t.annotation);
    CHECK(P(16, 0) < P(17, 0));  // left shoulder at -X now
    CHECK(P(1, 0) < P(2, 0));    // left hip
  }
}

TEST_CASE("annotation transfer: a hat floating above the target's head is no keypoint's and does not pull the head") {
  // A flat hat (a flattened sphere, 30 by 6 by 30 cm, 6% of the body's area or more) 3 cm above
  // the head: counted as body before body_faces (a component of 5% of the area or more), it set
  // the height, drew the head's fit up to it and took keypoint faces.
  const Annotated src = generated(BodyKind::Human, 9, 1500), dst = generated(BodyKind::Human, 10, 3000);
  Mesh hat = icosphere(2);
  const double top = dst.mesh.V.col(1).maxCoeff();
  hat.V = (hat.V * Eigen::Vector3d(0.15, 0.03, 0.15).asDiagonal()).rowwise() + Eigen::RowVector3d(0, top + 0.06, 0);
  REQUIRE(face_areas(hat.V, hat.F).sum() > 0.06 * face_areas(dst.mesh.V, dst.mesh.F).sum());
  const Mesh m = test::join_meshes(dst.mesh, hat);
  const AnnotationTransfer t = propagate(src, m);
  for (int k = 0; k < kNumKeypoints; ++k)
    for (int f : t.annotation.faces[size_t(k)]) {
      INFO(keypoint_names()[size_t(k)] << " has the hat's face " << f);
      REQUIRE(f < dst.mesh.num_faces());
    }
  // both measured on the body alone (its faces are the body's, above; the same height)
  const Eigen::ArrayXd alone = errors_cm(dst, dst.mesh, propagate(src, dst.mesh).annotation);
  const Eigen::ArrayXd e = errors_cm(dst, dst.mesh, t.annotation);
  const int head = find_keypoint("head");
  INFO("with the hat: mean " << e.mean() << " cm, head " << e[head] << "; without: mean " << alone.mean() << ", head " << alone[head]);
  CHECK(e.mean() <= alone.mean() + 0.2);
  CHECK(e[head] <= alone[head] + 1.0);
}

TEST_CASE("annotation transfer: a T-pose source onto targets whose arms hang, its limbs turned first") {
  // The target read by auto_annotate_humanoid; the source's limb bones turned onto its before the
  // surface fit (step 1b). Without it (pose_limbs false: the transfer before it) the stiff stages
  // cannot swing an arm held out down to one that hangs. Both without step 4 (the joints), which
  // would place the arms' keypoints by --auto's reading of the target either way.
  const Annotated src = generated(BodyKind::Human, 9, 1500);
  struct Case {
    std::string name;
    Annotated target;
    double mean_cm, worst_cm;  // bounds a little above the measured
    bool better_overall;       // its mean below the one with the source's pose kept
  };
  // A-pose: elbows and wrists 6.1 cm on average against 8.0 with the source's pose kept, but its
  // trunk keypoints move (mean 4.39 / worst 9.63 against 3.66 / 9.68; over propagate.sh's 8 A-pose
  // pairs 3.8 / 23.2 -> 3.1 / 17.7). Idle pose: arms 0.9 against 10.4, mean 2.44 / 6.25 against 3.94 / 17.9.
  for (const Case& c : {Case{"A-pose", posed(sample_a_pose(90), 90), 4.6, 10.0, false},
                        Case{"idle pose", posed(sample_rest_pose(BodyKind::Human, 91), 91), 2.7, 6.6, true}}) {
    const AnnotationTransfer t = propagate(src, c.target.mesh, 0, true, false), kept = propagate(src, c.target.mesh, 0, false, false);
    const Eigen::ArrayXd e = errors_cm(c.target, c.target.mesh, t.annotation), e_kept = errors_cm(c.target, c.target.mesh, kept.annotation);
    double arms = 0, arms_kept = 0;  // elbows and wrists
    for (const char* k : {"left_elbow", "right_elbow", "left_wrist", "right_wrist"})
      arms += e[find_keypoint(k)] / 4, arms_kept += e_kept[find_keypoint(k)] / 4;
    INFO(c.name << ": mean " << e.mean() << " cm, worst " << e.maxCoeff() << ", elbows and wrists " << arms
                << "; the source's pose kept: mean " << e_kept.mean() << ", worst " << e_kept.maxCoeff() << ", elbows and wrists " << arms_kept);
    CHECK(t.limbs_turned_degrees > 20);
    CHECK(kept.limbs_turned_degrees == 0);
    CHECK(t.limbs_not_read.empty());
    CHECK(kept.limbs_not_read.empty());  // switched off, not failed
    CHECK(e.mean() <= c.mean_cm);
    CHECK(e.maxCoeff() <= c.worst_cm);
    CHECK(arms < 0.8 * arms_kept);
    if (c.better_overall) CHECK(e.mean() < 0.7 * e_kept.mean());
  }
  // An idle pose auto_annotate_humanoid refuses (an arm against the trunk): the limbs are kept, and
  // the transfer says why (here in its result, forced; in its refusal otherwise).
  const Annotated refused = posed(sample_rest_pose(BodyKind::Human, 84), 84);
  const AnnotationTransfer t = propagate(src, refused.mesh, 0);
  CHECK(t.limbs_turned_degrees == 0);
  CHECK(t.limbs_not_read.find("cannot annotate as a humanoid") != std::string::npos);
  CHECK_THROWS_WITH_AS(propagate(src, refused.mesh), doctest::Contains("the source's limbs were kept as they are: cannot annotate"),
                       AnnotationTransferRefused);
}

TEST_CASE("annotation transfer: keypoints of the radius rule placed by their joints, the source's convention kept") {
  // Step 4: a generated character's keypoint faces are balls of the depth-radius rule; each is
  // placed by its joint, read back on the source and carried onto --auto's reading of the target.
  const Annotated src = generated(BodyKind::Human, 9, 1500), dst = generated(BodyKind::Human, 10, 3000);
  const AnnotationTransfer t = propagate(src, dst.mesh), faces = propagate(src, dst.mesh, 0.5, true, false);
  const Eigen::ArrayXd e = errors_cm(dst, dst.mesh, t.annotation), e_faces = errors_cm(dst, dst.mesh, faces.annotation);
  const int spine1 = find_keypoint("spine1"), spine2 = find_keypoint("spine2");
  INFO("by joints: mean " << e.mean() << " cm, worst " << e.maxCoeff() << ", spine1 " << e[spine1] << ", spine2 " << e[spine2]
                          << "; faces carried: " << e_faces.mean() << ", " << e_faces.maxCoeff() << ", " << e_faces[spine1] << ", " << e_faces[spine2]);
  for (int k = 0; k < kNumKeypoints; ++k) CHECK(t.by_joint[size_t(k)]);
  for (int k = 0; k < kNumKeypoints; ++k) CHECK(!faces.by_joint[size_t(k)]);
  CHECK(t.joints_not_read.empty());
  CHECK(e.mean() < 0.6 * e_faces.mean());     // measured 1.40 against 3.68
  CHECK(e.maxCoeff() < e_faces.maxCoeff());    // 6.6 (spine1) against 9.2

  SUBCASE("a convention of the source's own (hips set 7 cm low, the lower spine forward) is carried") {
    // both characters annotated from joints moved alike; --auto (the generator's convention) misses it
    auto moved = [](uint64_t seed, int num_faces) {
      CharacterOptions opt;
      opt.target_faces = num_faces, opt.seed = seed;
      Character ch = make_character(sample_body_shape(BodyKind::Human, seed), opt);
      const double m = mesh_height(ch.rest.V) / 1.7;  // the generated characters face +Z
      ch.rest_joints(find_keypoint("left_hip"), 1) -= 0.07 * m, ch.rest_joints(find_keypoint("right_hip"), 1) -= 0.07 * m;
      ch.rest_joints(find_keypoint("spine1"), 2) += 0.04 * m;
      return Annotated{ch.rest, character_annotation(ch)};
    };
    const Annotated msrc = moved(9, 1500), mdst = moved(10, 3000);
    const Eigen::ArrayXd ej = errors_cm(mdst, mdst.mesh, propagate(msrc, mdst.mesh).annotation);
    const Eigen::ArrayXd ea = errors_cm(mdst, mdst.mesh, auto_annotate_humanoid(mdst.mesh.V, mdst.mesh.F).annotation);
    for (const std::string name : {"left_hip", "right_hip", "spine1"}) {
      const int k = find_keypoint(name);
      INFO(name << ": " << ej[k] << " cm by joints, " << ea[k] << " by --auto");
      CHECK(ej[k] <= 8.0);  // measured 2.1, 2.1, 6.7 (a spine joint moved deeper takes a wider patch)
      CHECK(ej[k] < 0.5 * ea[k]);  // --auto: 9.5, 10.7, 20.7
    }
  }
  SUBCASE("a keypoint whose faces are no ball keeps its carried faces") {
    Annotated odd = src;
    odd.exact.faces[size_t(spine1)] = {src.exact.faces[size_t(find_keypoint("head"))][0], src.exact.faces[size_t(find_keypoint("left_foot"))][0]};
    const AnnotationTransfer o = propagate(odd, dst.mesh, 0);
    CHECK(!o.by_joint[size_t(spine1)]);
    CHECK(o.by_joint[size_t(spine2)]);
  }
  SUBCASE("a source --auto does not read (an arm hanging against the trunk): its faces carried, and why") {
    const AnnotationTransfer o = propagate(posed(sample_rest_pose(BodyKind::Human, 84), 84), dst.mesh, 0);
    for (int k = 0; k < kNumKeypoints; ++k) CHECK(!o.by_joint[size_t(k)]);
    CHECK(o.joints_not_read.find("cannot annotate as a humanoid") != std::string::npos);
  }
}

TEST_CASE("annotation transfer: a genus-1 target, and a quadruped to a quadruped") {
  SUBCASE("genus 1") {
    const Annotated src = generated(BodyKind::Human, 9, 1500), dst = generated(BodyKind::HumanWithHole, 10, 2000);
    const AnnotationTransfer t = propagate(src, dst.mesh), faces = propagate(src, dst.mesh, 0.5, true, false);
    const Eigen::ArrayXd e = errors_cm(dst, dst.mesh, t.annotation), e_faces = errors_cm(dst, dst.mesh, faces.annotation);
    INFO("mean " << e.mean() << " cm, worst " << e.maxCoeff() << "; faces carried " << e_faces.mean() << ", " << e_faces.maxCoeff());
    CHECK(e.mean() <= 1.6);       // measured 1.28
    CHECK(e.maxCoeff() <= 6.0);   // measured 5.1
    CHECK(e_faces.mean() <= 4.5);  // measured 4.0 (front and back swapped: 40)
    // with its faces carried, the least confident keypoint is the one furthest off (right_hip, 9.3
    // cm, confidence 0.66)
    Eigen::Index worst = 0;
    e_faces.maxCoeff(&worst);
    CHECK(std::min_element(faces.confidence.begin(), faces.confidence.end()) - faces.confidence.begin() == worst);
    CHECK(std::abs(t.heading_degrees) < 10);
  }
  SUBCASE("quadruped") {
    // quadrupeds are reported, not held to the humans' confidence
    const Annotated src = generated(BodyKind::Quadruped, 9, 1500), dst = generated(BodyKind::Quadruped, 10, 2500);
    const AnnotationTransfer t = propagate(src, dst.mesh, 0);
    const Eigen::ArrayXd e = errors_cm(dst, dst.mesh, t.annotation);
    INFO("mean " << e.mean() << " cm, worst " << e.maxCoeff());
    CHECK(e.mean() <= 5.0);  // measured 4.6
  }
}

TEST_CASE("annotation transfer refuses a target of another kind, naming the keypoint") {
  const std::string why = refusal(generated(BodyKind::Human, 9, 1500), generated(BodyKind::Quadruped, 10, 1500).mesh);
  INFO(why);
  CHECK(why.find("cannot propagate the annotation: keypoint '") != std::string::npos);
}

TEST_CASE("annotation transfer: bad input is an error naming the mesh") {
  const Annotated src = generated(BodyKind::Human, 9, 1500);
  const Mesh& m = src.mesh;
  AnnotationTransferOptions opt;
  opt.source_name = "a.obj", opt.target_name = "b.obj";
  auto message = [&](const Eigen::MatrixXd& Vs, const Eigen::MatrixXi& Fs, const KeypointAnnotation& a, const Eigen::MatrixXd& Vt) -> std::string {
    try {
      transfer_annotation(Vs, Fs, a, Vt, m.F, opt);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  Eigen::MatrixXd nan = m.V;
  nan(3, 1) = std::nan("");
  CHECK(message(m.V, m.F, src.exact, nan).find("b.obj: a vertex coordinate is not finite") == 0);
  Eigen::MatrixXi bad = m.F;
  bad(0, 2) = int(m.V.rows());
  CHECK(message(m.V, bad, src.exact, m.V).find("a.obj: a face index is outside") == 0);
  KeypointAnnotation out_of_range = src.exact;
  out_of_range.faces[3].push_back(m.num_faces());
  CHECK(message(m.V, m.F, out_of_range, m.V).find("a.obj's annotation: keypoint 'spine1'") == 0);
  Eigen::MatrixXd flat = m.V;
  flat.col(1).setZero();
  CHECK(message(m.V, m.F, src.exact, flat).find("b.obj: the mesh is flat along Y") == 0);
  opt.joint_noise = -0.01;
  CHECK(message(m.V, m.F, src.exact, m.V).find("transfer_annotation: joint_noise must be a finite distance >= 0, got -0.01") == 0);
}

}  // namespace data_annotation_transfer_test
