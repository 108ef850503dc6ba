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

AnnotationTransfer propagate(const Annotated& src, const Mesh& target, double min_confidence = 0.5, bool pose_limbs = true) {
  AnnotationTransferOptions opt;
  opt.min_confidence = min_confidence, opt.pose_limbs = pose_limbs;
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
    CHECK(e.mean() <= 4.0);      // measured 3.7 (3.3 before decimation kept the hands)
    CHECK(e.maxCoeff() <= 9.5);  // measured 9.2 (the right wrist)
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
    CHECK(e.mean() <= 4.0);      // measured 3.7
    CHECK(e.maxCoeff() <= 9.5);  // measured 9.2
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
  // cannot swing an arm held out down to one that hangs.
  const Annotated src = generated(BodyKind::Human, 9, 1500);
  auto posed = [](const Pose& p, uint64_t seed) {
    CharacterOptions opt;
    opt.target_faces = 2000, opt.seed = seed;
    const Character ch = posed_at_rest(make_character(sample_body_shape(BodyKind::Human, seed), opt), p);
    return Annotated{ch.rest, character_annotation(ch)};
  };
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
    const AnnotationTransfer t = propagate(src, c.target.mesh, 0), kept = propagate(src, c.target.mesh, 0, false);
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

TEST_CASE("annotation transfer: a genus-1 target, and a quadruped to a quadruped") {
  SUBCASE("genus 1") {
    const Annotated src = generated(BodyKind::Human, 9, 1500), dst = generated(BodyKind::HumanWithHole, 10, 2000);
    const AnnotationTransfer t = propagate(src, dst.mesh);
    const Eigen::ArrayXd e = errors_cm(dst, dst.mesh, t.annotation);
    INFO("mean " << e.mean() << " cm, worst " << e.maxCoeff());
    CHECK(e.mean() <= 4.5);  // measured 4.0 (front and back swapped: 40)
    // the least confident keypoint is the one furthest off (right_hip, 9.3 cm, confidence 0.66)
    Eigen::Index worst = 0;
    e.maxCoeff(&worst);
    CHECK(std::min_element(t.confidence.begin(), t.confidence.end()) - t.confidence.begin() == worst);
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
}

}  // namespace data_annotation_transfer_test
