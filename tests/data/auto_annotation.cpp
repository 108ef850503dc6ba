#include "smf/data/keypoints/auto_annotation.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "smf/data/synth/character.hpp"
#include "smf/data/synth/rest_pose.hpp"
#include "smf/data/dataset/sequence.hpp"
#include "smf/data/formats/md2.hpp"
#ifdef SMF_HAVE_ASSIMP
#include "smf/data/formats/assimp_scene.hpp"
#include "smf/data/formats/read_mesh.hpp"
#endif
#include "smf/geom/connected_components.hpp"
#include "smf/geom/face_centroids.hpp"
#include "smf/data/keypoints/vertex_graph.hpp"
#include "smf/geom/primitives.hpp"
#include "support/meshes.hpp"
#include "support/test_models.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_auto_annotation_test {

using namespace smf;

namespace {

Character human(uint64_t seed, int faces, BodyKind kind = BodyKind::Human) {
  CharacterOptions opt;
  opt.target_faces = faces;
  opt.seed = seed;
  return make_character(sample_body_shape(kind, seed), opt);
}

// Keypoint errors (cm, the mesh scaled to 1.7 m) of the automatic annotation against the
// generator's own (character_annotation: what the model is trained with).
Eigen::ArrayXd keypoint_errors_cm(const Mesh& m, const KeypointAnnotation& exact, const KeypointAnnotation& found) {
  const double height = mesh_height(m.V);
  return (keypoint_positions(m, found) - keypoint_positions(m, exact)).rowwise().norm().array() * 100 * 1.7 / height;
}

// Checks the mean and worst keypoint errors and every confidence; returns the errors (cm).
Eigen::ArrayXd check_found(const Mesh& m, const KeypointAnnotation& exact, double mean_cm, double worst_cm) {
  const AutoAnnotation a = auto_annotate_humanoid(m.V, m.F);
  validate_keypoint_annotation(a.annotation, m.num_faces(), "auto");
  const Eigen::ArrayXd e = keypoint_errors_cm(m, exact, a.annotation);
  Eigen::Index worst = 0;
  e.maxCoeff(&worst);
  INFO("mean " << e.mean() << " cm, worst " << e.maxCoeff() << " cm at " << keypoint_names()[size_t(worst)]);
  CHECK(e.mean() <= mean_cm);
  CHECK(e.maxCoeff() <= worst_cm);
  for (int k = 0; k < kNumKeypoints; ++k) CHECK(a.confidence[size_t(k)] >= 0.5);
  return e;
}

// Annotated with no confidence threshold: what a refused mesh would have been given.
AutoAnnotation forced(const Mesh& m) {
  AutoAnnotationOptions anyway;
  anyway.min_confidence = 0;
  return auto_annotate_humanoid(m.V, m.F, anyway);
}

std::string refusal(const Mesh& m) {
  try {
    auto_annotate_humanoid(m.V, m.F);
  } catch (const AutoAnnotationRefused& e) {
    return e.what();
  }
  return "";
}

// An idle rest pose the annotation should refuse at `keypoint`: annotated anyway, that keypoint's
// confidence is below 0.5; returns the keypoint errors (cm) of that forced annotation and, in
// `why`, the refusal's message.
Eigen::ArrayXd forced_idle_pose(uint64_t seed, const std::string& keypoint, std::string& why) {
  const Character ch = posed_at_rest(human(seed, 2000), sample_rest_pose(BodyKind::Human, seed));
  const AutoAnnotation a = forced(ch.rest);
  CHECK(a.confidence[size_t(keypoint_index(keypoint))] < 0.5);
  why = refusal(ch.rest);
  return keypoint_errors_cm(ch.rest, character_annotation(ch), a.annotation);
}

// A closed tube of radius r from a to b (n around, m along, capped): a tail.
Mesh tube(const Eigen::RowVector3d& a, const Eigen::RowVector3d& b, double r, int n = 12, int m = 16) {
  const Eigen::Vector3d d = (b - a).transpose().normalized(), u = d.cross(Eigen::Vector3d::UnitX()).normalized(), w = d.cross(u);
  Mesh t;
  t.V.resize(n * (m + 1) + 2, 3);
  t.F.resize(2 * n * m + 2 * n, 3);
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i < n; ++i)
      t.V.row(j * n + i) = a + (b - a) * double(j) / m + r * (std::cos(2 * M_PI * i / n) * u + std::sin(2 * M_PI * i / n) * w).transpose();
  const int ca = n * (m + 1), cb = ca + 1;
  t.V.row(ca) = a, t.V.row(cb) = b;
  int f = 0;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const int p = j * n + i, q = j * n + (i + 1) % n;
      t.F.row(f++) << p, q, q + n;
      t.F.row(f++) << p, q + n, p + n;
    }
  for (int i = 0; i < n; ++i) {
    t.F.row(f++) << ca, (i + 1) % n, i;
    t.F.row(f++) << cb, m * n + i, m * n + (i + 1) % n;
  }
  return t;
}

}  // namespace

TEST_CASE("vertex_graph distances: a straight path on a grid, components joined") {
  Mesh a = icosphere(2), b = icosphere(2);
  b.V.col(0).array() += 3.0;  // a second sphere 1 apart from the first
  Mesh both = test::join_meshes(a, b);
  const VertexGraph G = vertex_graph(both.V, both.F);
  Eigen::Index top = 0;
  both.V.col(1).head(a.V.rows()).maxCoeff(&top);
  const Eigen::VectorXd d = graph_distances(G, {int(top)});
  CHECK(d.allFinite());  // the second sphere is reached through the join
  Eigen::Index bottom = 0;
  both.V.col(1).head(a.V.rows()).minCoeff(&bottom);
  CHECK(d[bottom] == doctest::Approx(M_PI).epsilon(0.06));  // half a great circle of the unit sphere
  CHECK(std::isinf(graph_distances(vertex_graph(both.V, both.F, false), {int(top)}).tail(b.V.rows()).minCoeff()));
}

TEST_CASE("auto annotation: a generated human not used for tuning is within the target (mean 2 cm here, worst 8)") {
  const Character ch = human(13, 2000);
  check_found(ch.rest, character_annotation(ch), 2.0, 8.0);
}

TEST_CASE("auto annotation: a bellied human's lower spine lies near the back, not at the trunk's centre") {
  // Seed 17: the trunk 33 cm deep at spine1, its joint 4 cm behind the section's centroid (the
  // centroid rule put spine1's keypoint 12.5 cm off; eval/probes/spine_depth.cpp).
  const Character ch = human(17, 2000);
  REQUIRE(ch.skeleton.shape.belly > 0.5);
  check_found(ch.rest, character_annotation(ch), 2.0, 8.0);
}

TEST_CASE("auto annotation: an A-pose human, the hanging arms kept out of the trunk's slices") {
  // Seed 82's A-pose: its upper arms cross the slice at spine2's height beside the trunk; taken
  // into the section they widened it and put spine2's keypoint 19 cm off (trunk_section).
  const Character ch = posed_at_rest(human(82, 2000), sample_a_pose(82));
  check_found(ch.rest, character_annotation(ch), 2.5, 8.0);
}

TEST_CASE("auto annotation: the keypoint a joint's small error moves far is the one it names as most sensitive") {
  // A-pose 92: spine1's joint lies 0.9 cm behind the generator's, and its ball, reaching across the
  // trunk to graze the belly, takes 90 of the reference's 160 faces: the keypoint lies 8.4 cm off.
  const Character ch = posed_at_rest(human(92, 2000), sample_a_pose(92));
  const AutoAnnotation a = auto_annotate_humanoid(ch.rest.V, ch.rest.F);
  const Eigen::ArrayXd e = keypoint_errors_cm(ch.rest, character_annotation(ch), a.annotation);
  const int spine1 = keypoint_index("spine1");
  CHECK(e[spine1] > 6);
  CHECK(*std::max_element(a.sensitivity.begin(), a.sensitivity.end()) == a.sensitivity[size_t(spine1)]);
  CHECK(a.sensitivity[size_t(spine1)] > 5);
  for (int k = 0; k < kNumKeypoints; ++k) {
    INFO(keypoint_names()[size_t(k)] << ": error " << e[k] << " cm, sensitivity " << a.sensitivity[size_t(k)]);
    CHECK((a.sensitivity[size_t(k)] >= 0 && std::isfinite(a.sensitivity[size_t(k)])));
  }
}

TEST_CASE("auto annotation: A-poses, the shoulders above a hanging arm's axis and spine2 by the waist's width") {
  // Seed 73's left shoulder was 2.8 cm low (the axis at the armpit ring lies further below the joint
  // the more the upper arm hangs): keypoint 9.9 cm off. Seed 53's spine2 was 1.7 cm behind (its
  // section narrows as the arms come down, and the rule took its width): keypoint 11.1 cm off.
  SUBCASE("seed 73") {
    const Character ch = posed_at_rest(human(73, 2000), sample_a_pose(73));
    check_found(ch.rest, character_annotation(ch), 2.5, 8.0);
  }
  SUBCASE("seed 53") {
    const Character ch = posed_at_rest(human(53, 2000), sample_a_pose(53));
    const Eigen::ArrayXd e = check_found(ch.rest, character_annotation(ch), 1.5, 8.0);
    CHECK(e[keypoint_index("spine2")] < 3);
  }
  SUBCASE("seed 81: spine3 stays on the midline when its slice meets an arm") {
    const Character ch = posed_at_rest(human(81, 2000), sample_a_pose(81));
    check_found(ch.rest, character_annotation(ch), 2.0, 8.0);
  }
}

TEST_CASE("auto annotation: a tail hanging behind the legs is left out, not sliced with them") {
  // Before the appendage rule: 2.3-4.9 cm mean, 7.9-17.9 worst on these bodies (the tail in the
  // trunk's and the legs' slices).
  for (const uint64_t seed : {14u, 15u, 16u})
    for (const double end_y : {0.25, 0.45}) {
      CAPTURE(seed);
      CAPTURE(end_y);
      const Character ch = human(seed, 2000);
      // from the back at the pelvis's height, 35 cm back and down to end_y
      Eigen::Index root = -1;
      for (Eigen::Index v = 0; v < ch.rest.V.rows(); ++v)
        if (std::abs(ch.rest.V(v, 1) - ch.rest_joints(0, 1)) < 0.04 && std::abs(ch.rest.V(v, 0)) < 0.05 &&
            (root < 0 || ch.rest.V(v, 2) < ch.rest.V(root, 2)))
          root = v;
      REQUIRE(root >= 0);
      const Eigen::RowVector3d a = ch.rest.V.row(root) + Eigen::RowVector3d(0, 0, 0.01);
      const Mesh tail = tube(a, Eigen::RowVector3d(0, end_y, a.z() - 0.35), 0.03);
      const Mesh m = test::join_meshes(ch.rest, tail);
      check_found(m, character_annotation(ch), 1.5, 6.0);
      const AutoAnnotation found = auto_annotate_humanoid(m.V, m.F);
      CHECK(found.left_out.size() >= size_t(tail.F.rows()));
      CHECK(std::binary_search(found.left_out.begin(), found.left_out.end(), int(m.F.rows()) - 1));  // the tail's end
    }
}

TEST_CASE("auto annotation: rotated about up, re-tessellated, with a detached part") {
  const Character ch = human(14, 3000);
  const KeypointAnnotation exact = character_annotation(ch);
  SUBCASE("rotated 130 degrees about Y and moved") {
    Mesh m = ch.rest;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(130 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
    m.V = (m.V * R.transpose()).rowwise() + Eigen::RowVector3d(5, -2, 1);
    const AutoAnnotation a = auto_annotate_humanoid(m.V, m.F);
    CHECK((a.facing - R * Eigen::Vector3d::UnitZ()).norm() < 0.2);
    check_found(m, exact, 2.0, 8.0);
  }
  SUBCASE("another tessellation of the same body") {
    CharacterOptions opt;
    opt.target_faces = 1200;
    opt.seed = 99;
    const Character coarse = make_character(ch.skeleton.shape, opt);
    check_found(coarse.rest, character_annotation(coarse), 2.0, 8.0);
  }
  SUBCASE("a detached part (a hat floating above the head)") {
    Mesh hat = icosphere(1);
    hat.V = (hat.V * 0.06).rowwise() + Eigen::RowVector3d(0, ch.rest.V.col(1).maxCoeff() + 0.02, 0);
    const Mesh m = test::join_meshes(ch.rest, hat);
    const AutoAnnotation a = auto_annotate_humanoid(m.V, m.F);
    // the hat's 8 cm move the scale a little: keypoints stay close
    const Eigen::ArrayXd e = keypoint_errors_cm(m, exact, a.annotation);
    CHECK(e.mean() <= 4.0);
  }
}

TEST_CASE("auto annotation: a body modelled in pieces whose seams repeat the same positions reads as one") {
  // The arms cut off at the shoulders, each arm's faces on copies of its vertices: the same
  // surface in pieces. Unwelded, an arm was a part apart (touching the body) and its
  // rings ended at the cut: no armpit.
  const Character ch = human(12, 2000);
  const Mesh& whole = ch.rest;
  const Eigen::MatrixXd C = face_centroids(whole.V, whole.F);
  const double cut = ch.skeleton.joints(16, 0);  // the left shoulder's x
  Mesh pieces = whole;
  std::vector<int> copy(size_t(whole.V.rows()), -1);
  std::vector<Eigen::RowVector3d> extra;
  for (Eigen::Index f = 0; f < whole.F.rows(); ++f)
    if (std::abs(C(f, 0)) > cut)
      for (int c = 0; c < 3; ++c) {
        int& v = copy[size_t(whole.F(f, c))];
        if (v < 0) v = int(whole.V.rows() + Eigen::Index(extra.size())), extra.push_back(whole.V.row(whole.F(f, c)));
        pieces.F(f, c) = v;
      }
  pieces.V.conservativeResize(whole.V.rows() + Eigen::Index(extra.size()), 3);
  for (size_t i = 0; i < extra.size(); ++i) pieces.V.row(whole.V.rows() + Eigen::Index(i)) = extra[i];
  REQUIRE(connected_components(pieces.F, pieces.V.rows()).count >= 3);  // body, arms (and slivers of the cut)
  const AutoAnnotation a = auto_annotate_humanoid(whole.V, whole.F), b = auto_annotate_humanoid(pieces.V, pieces.F);
  CHECK((a.joints - b.joints).cwiseAbs().maxCoeff() < 1e-12);
  for (int k = 0; k < kNumKeypoints; ++k) CHECK(a.annotation.faces[size_t(k)] == b.annotation.faces[size_t(k)]);
}

#ifdef SMF_HAVE_ASSIMP
TEST_CASE("auto annotation: an artist-rigged human in pieces (BCN_Epileptic.X) against its rig's joints") {
  // Legs, torso (with the arms) and head are meshes of their own, joined at repeated positions;
  // arms hang by the sides. Refused before the weld (the head apart from the legs, the largest
  // piece: "no cross-section of the trunk at its height").
  const std::string path = assimp_model("X/BCN_Epileptic.X");
  const Mesh m = read_mesh(path);  // RiggedAsset's rest mesh, the file's units
  const RiggedAsset asset(path, 0.0);
  const AutoAnnotation a = auto_annotate_humanoid(m.V, m.F);
  const double cm = 170.0 / mesh_height(m.V);
  const std::pair<int, const char*> limbs[] = {{1, "B_Hip_Left"}, {2, "B_Hip_Right"}, {4, "B_Knee_Left"}, {5, "B_Knee_Right"},
                                               {7, "B_Ankle_Left"}, {8, "B_Ankle_Right"}, {16, "B_UpperArm_Left"},
                                               {17, "B_UpperArm_Right"}, {18, "B_ForeArm_Left"}, {19, "B_ForeArm_Right"},
                                               {20, "B_Hand_Left"}, {21, "B_Hand_Right"}};
  double sum = 0;
  for (const auto& [k, name] : limbs) {
    const double e = (a.joints.row(k) - asset.rest_node_position(name).transpose()).norm() * cm;
    INFO(keypoint_names()[size_t(k)] << " " << e << " cm from " << name);
    CHECK(e < 5.0);  // 0.6-4.2 (the hips 3.7 cm above the rig's: the generated skeleton's)
    sum += e;
  }
  CHECK(sum / 12 < 2.5);  // 2.1
}
#endif

TEST_CASE("auto annotation: faerie.md2, wings apart and hair from the head to the calves, read as a body") {
  // Refused before: the wings' tips were taken for a head and a hand, the hair's end for a third leg.
  const Mesh m = read_md2(assimp_model("MD2/faerie.md2")).rest();
  const AutoAnnotation a = auto_annotate_humanoid(m.V, m.F);
  const KeypointAnnotation hand = read_keypoint_annotation(std::string(SMF_SOURCE_DIR) + "/data/annotations/faerie.json", m.num_faces());
  const Eigen::ArrayXd e = keypoint_errors_cm(m, hand, a.annotation);
  INFO("mean " << e.mean() << " cm, worst " << e.maxCoeff());
  CHECK(e.mean() < 7);
  CHECK(e.maxCoeff() < 15);
  // left out: the 12 parts apart from the body (8 wing sheets, 4 hair pieces) and the hair's branch
  const Components c = connected_components(m.F, m.V.rows());
  std::vector<int> faces_of(size_t(c.count), 0);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) ++faces_of[size_t(c.face[f])];
  const int body = int(std::max_element(faces_of.begin(), faces_of.end()) - faces_of.begin());
  std::vector<int> apart, body_left_out;
  for (int f : a.left_out) (c.face[f] == body ? body_left_out : apart).push_back(f);
  CHECK(apart.size() == 72);
  CHECK(body_left_out.size() > 40);
  double lowest = 1e9;  // the hair's end is among them
  for (int f : body_left_out) lowest = std::min(lowest, m.V(m.F(f, 0), 1));
  CHECK(lowest < m.V.col(1).minCoeff() + 0.2 * mesh_height(m.V));
  for (const std::vector<int>& faces : a.annotation.faces)
    for (int f : faces) CHECK(!std::binary_search(a.left_out.begin(), a.left_out.end(), f));
}

TEST_CASE("auto annotation: a genus-1 human") {
  const Character ch = human(14, 2000, BodyKind::HumanWithHole);
  check_found(ch.rest, character_annotation(ch), 2.0, 8.0);
}

TEST_CASE("auto annotation refuses what is not a standing humanoid, naming the keypoint") {
  const std::string quad = refusal(human(3, 1500, BodyKind::Quadruped).rest);
  INFO(quad);
  CHECK(quad.find("keypoint '") != std::string::npos);
  Mesh ball = icosphere(3);
  ball.V *= 0.85;
  const std::string sphere = refusal(ball);
  INFO(sphere);
  CHECK(sphere.find("keypoint '") != std::string::npos);
  const Mesh ring = torus(0.6, 0.2, 40, 16);
  CHECK(refusal(ring).find("keypoint '") != std::string::npos);
  // A human lying down (Z up): refused, and told why.
  const Mesh upright = human(12, 1500).rest;
  Mesh lying = upright;
  lying.V = (lying.V * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix().transpose()).eval();
  const std::string down = refusal(lying);
  INFO(down);
  CHECK(down.find("is it lying down? Rotate it so that Y is up") != std::string::npos);
  CHECK(refusal(upright).empty());
}

TEST_CASE("auto annotation: the hands are the two extremities farthest apart along the surface") {
  // Idle rest pose 57: the left arm hangs in front of the thigh, the right elbow is held out and
  // back. Taken by their spread across the floor the hands were the left hand and the right
  // elbow, and the left arm was refused as one hanging against the trunk; along the surface
  // hand to hand runs over both arms.
  const Character ch = posed_at_rest(human(57, 2000), sample_rest_pose(BodyKind::Human, 57));
  const AutoAnnotation a = auto_annotate_humanoid(ch.rest.V, ch.rest.F);
  const Eigen::ArrayXd e = keypoint_errors_cm(ch.rest, character_annotation(ch), a.annotation);
  INFO("wrists " << e[keypoint_index("left_wrist")] << ", " << e[keypoint_index("right_wrist")] << " cm; mean " << e.mean());
  CHECK(e[keypoint_index("left_wrist")] < 3);
  CHECK(e[keypoint_index("right_wrist")] < 3);
  CHECK(e.mean() < 4);
}

TEST_CASE("auto annotation: left to right from hip to hip, not from hand to hand") {
  // Idle rest poses 71 and 79 (they face +Z) hold one hand forward of the other: the hands' line
  // turned the facing 23 and 26 degrees; the hips, each on its thigh's axis, stand level.
  for (int seed : {71, 79}) {
    const Character ch = posed_at_rest(human(uint64_t(seed), 2000), sample_rest_pose(BodyKind::Human, uint64_t(seed)));
    const AutoAnnotation a = auto_annotate_humanoid(ch.rest.V, ch.rest.F);
    const double degrees = std::atan2(a.facing.x(), a.facing.z()) * 180 / M_PI;
    INFO("idle pose " << seed << ": facing " << degrees << " degrees off");
    CHECK(std::abs(degrees) < 3);
  }
}

TEST_CASE("auto annotation: a flexed hip's joint lies on the thigh's axis, behind the thigh's section") {
  // Idle rest pose 42 stands with its hips flexed: the thigh's section below the crotch lies forward
  // of the hip joint, and a hip placed at its centre put the pelvis's keypoint 9.0 cm off and the
  // left hip's 9.5.
  const Character ch = posed_at_rest(human(42, 2000), sample_rest_pose(BodyKind::Human, 42));
  const AutoAnnotation a = auto_annotate_humanoid(ch.rest.V, ch.rest.F);
  const Eigen::ArrayXd e = keypoint_errors_cm(ch.rest, character_annotation(ch), a.annotation);
  for (const char* k : {"pelvis", "left_hip", "right_hip"}) {
    INFO(std::string(k) << " " << e[keypoint_index(k)] << " cm");
    CHECK(e[keypoint_index(k)] < 3);
  }
}

namespace {
// How far (cm, the mesh scaled to 1.7 m) the automatic annotation's joint `name` lies from the
// generator's on idle rest pose `seed`.
double idle_joint_error_cm(uint64_t seed, const char* name) {
  const Character ch = posed_at_rest(human(seed, 2000), sample_rest_pose(BodyKind::Human, seed));
  const AutoAnnotation a = auto_annotate_humanoid(ch.rest.V, ch.rest.F);
  const int k = keypoint_index(name);
  return (a.joints.row(k) - ch.rest_joints.row(k)).norm() * 100 * 1.7 / mesh_height(ch.rest.V);
}
}  // namespace

TEST_CASE("auto annotation: a bent knee's foot off the floor has its ankle above its own sole") {
  // Idle rest poses 53, 60 and 67 bend one knee and lift that foot off the floor: the ankle placed
  // 8 cm above the lower foot's sole was 8.5-11.1 cm off.
  for (auto [seed, ankle] : {std::pair{53, "right_ankle"}, {60, "left_ankle"}, {67, "left_ankle"}}) {
    const double e = idle_joint_error_cm(uint64_t(seed), ankle);
    INFO("idle pose " << seed << ": " << std::string(ankle) << " " << e << " cm off");
    CHECK(e < 2.5);
  }
}

TEST_CASE("auto annotation: a bent elbow lies between the rings' centre and where the arm's two axes meet") {
  // Idle rest poses 42, 53, 56 and 67 bend an elbow 85-135 degrees: the rings' centre at the bend
  // cut its inside, 5.0-6.6 cm off the joint.
  for (auto [seed, elbow] : {std::pair{42, "right_elbow"}, {53, "right_elbow"}, {56, "right_elbow"}, {67, "left_elbow"}}) {
    const double e = idle_joint_error_cm(uint64_t(seed), elbow);
    INFO("idle pose " << seed << ": " << std::string(elbow) << " " << e << " cm off");
    CHECK(e < 3.5);
  }
}

TEST_CASE("auto annotation: a bent knee lies towards where the shin's axis and the thigh's meet") {
  // Idle rest poses 57 and 96 bend both knees: the knee's height, a fixed fraction of the way from
  // ankle to hip, put their knees 4.5-5.9 cm high.
  for (auto [seed, knee] : {std::pair{57, "left_knee"}, {57, "right_knee"}, {96, "left_knee"}, {96, "right_knee"}}) {
    const double e = idle_joint_error_cm(uint64_t(seed), knee);
    INFO("idle pose " << seed << ": " << std::string(knee) << " " << e << " cm off");
    CHECK(e < 3.5);
  }
}

TEST_CASE("auto annotation: a hand against the thigh is left out of the leg's slices") {
  // Idle rest pose 85 hangs its right hand against the thigh, where the thigh's slice below the
  // crotch took it in: the hip joint 10.6 cm off, the pelvis's keypoint 13.9.
  CHECK(idle_joint_error_cm(85, "right_hip") < 4);
}

TEST_CASE("auto annotation: the shoulder's height from both the arm's axis and the shoulder's top") {
  // The joint's height above the arm's axis and below the surface over it err opposite ways: their
  // mean was 0.59 -> 0.18 cm off on T-poses of seeds 11-14, and on idle poses 47, 54, 70 and 73
  // (arms hanging, one shoulder 3-5 cm low by the axis alone) 2.8 -> 1.6.
  auto mean_height_error_cm = [](bool idle, std::initializer_list<int> seeds) {
    double sum = 0;
    for (int seed : seeds) {
      Character ch = human(uint64_t(seed), 2000);
      if (idle) ch = posed_at_rest(std::move(ch), sample_rest_pose(BodyKind::Human, uint64_t(seed)));
      const AutoAnnotation a = auto_annotate_humanoid(ch.rest.V, ch.rest.F);
      for (const char* k : {"left_shoulder", "right_shoulder"})
        sum += std::abs(a.joints(keypoint_index(k), 1) - ch.rest_joints(keypoint_index(k), 1)) * 100 * 1.7 / mesh_height(ch.rest.V);
    }
    return sum / double(2 * seeds.size());
  };
  const double t_pose = mean_height_error_cm(false, {11, 12, 13, 14}), idle = mean_height_error_cm(true, {47, 54, 70, 73});
  INFO("shoulders' heights off: T-poses " << t_pose << " cm, idle poses " << idle);
  CHECK(t_pose < 0.3);
  CHECK(idle < 2.0);
}

TEST_CASE("auto annotation: an arm hanging against the trunk is refused, naming the elbow, not annotated wrongly") {
  // Idle rest pose 48: the right arm meets the trunk near the hand, so shoulder, elbow and
  // wrist run together (an upper arm of 7 cm). Annotated anyway (no confidence threshold) a
  // keypoint is 28 cm off.
  std::string why;
  CHECK(forced_idle_pose(48, "right_elbow", why).maxCoeff() > 20);
  INFO(why);
  CHECK(why.find("keypoint 'right_elbow': the upper arm found is") != std::string::npos);
  CHECK(why.find("want 14 cm or more") != std::string::npos);
  // Another idle pose whose arms hang free is annotated (seed 58: mean 2.6 cm).
  const Character free_arms = posed_at_rest(human(58, 2000), sample_rest_pose(BodyKind::Human, 58));
  check_found(free_arms.rest, character_annotation(free_arms), 3.0, 10.0);
}

TEST_CASE("auto annotation: an arm lost before its shoulder is refused, naming the elbow") {
  // Idle rest pose 75: the rings from the right finger tip lose the arm and find its upper arm
  // half as long as the left's (14 cm, the other 29). Annotated anyway: a keypoint 26 cm off.
  std::string why;
  CHECK(forced_idle_pose(75, "right_elbow", why).maxCoeff() > 15);
  INFO(why);
  CHECK(why.find("keypoint 'right_elbow': the upper arm found is 1") != std::string::npos);
  CHECK(why.find("the rings from the finger tip lost this arm before its shoulder") != std::string::npos);
}

TEST_CASE("auto annotation: bad input is an error, not a crash") {
  Mesh m = icosphere(1);
  CHECK_THROWS_AS(auto_annotate_humanoid(m.V, Eigen::MatrixXi(0, 3)), std::invalid_argument);
  Eigen::MatrixXi bad = m.F;
  bad(0, 0) = int(m.V.rows());
  CHECK_THROWS_AS(auto_annotate_humanoid(m.V, bad), std::invalid_argument);
  Eigen::MatrixXd nan = m.V;
  nan(0, 0) = std::nan("");
  CHECK_THROWS_AS(auto_annotate_humanoid(nan, m.F), std::invalid_argument);
  Eigen::MatrixXd flat = m.V;
  flat.col(1).setZero();
  CHECK_THROWS_AS(auto_annotate_humanoid(flat, m.F), std::invalid_argument);
}

}  // namespace data_auto_annotation_test
