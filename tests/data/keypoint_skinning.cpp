#include "smf/data/keypoints/keypoint_skinning.hpp"

#include <doctest/doctest.h>

#include "smf/data/synth/character.hpp"
#include "smf/data/synth/motion.hpp"
#include "smf/data/dataset/sequence.hpp"
#include "smf/geom/primitives.hpp"
#include "support/meshes.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_keypoint_skinning_test {

using namespace smf;

namespace {
struct Fixture {
  Character ch;
  KeypointAnnotation a;
  KeypointSkinning ks;
  KeypointMatrix rest;
};
Fixture human(uint64_t seed = 3) {
  Fixture f;
  f.ch = make_character(sample_body_shape(BodyKind::Human, seed), {1200, seed, true}, "human");
  f.a = character_annotation(f.ch);
  f.ks = KeypointSkinning(f.ch.rest, f.a);
  f.rest = f.ks.rest_keypoints();
  return f;
}
double mean_distance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return (A - B).rowwise().norm().mean(); }
}  // namespace

TEST_CASE("keypoint skinning: weights are a partition of unity; the rest keypoints give the rest mesh exactly") {
  Fixture f = human();
  CHECK(f.ks.weights().rows() == f.ch.rest.num_vertices());
  CHECK((f.ks.weights().rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-12);
  CHECK(f.ks.face_weights().rows() == f.ch.rest.num_faces());
  CHECK((f.ks.deform(f.rest) - f.ch.rest.V).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("keypoint skinning, bones seen: with the mesh's winding number as the solid it finds the generator's weights") {
  // The generator skins with its solid's visibility; the mesh alone, at the skeleton's joints, has
  // to find the same bones through its winding number.
  Fixture f = human(5);
  const KeypointSkinning all(f.ch.rest, KeypointMatrix(f.ch.skeleton.joints)), seen(f.ch.rest, KeypointMatrix(f.ch.skeleton.joints), true);
  CHECK(seen.bones_seen());
  CHECK(!all.bones_seen());
  const double d_all = (all.weights() - f.ch.weights).cwiseAbs().rowwise().sum().mean();
  const double d_seen = (seen.weights() - f.ch.weights).cwiseAbs().rowwise().sum().mean();
  MESSAGE("mean L1 distance to the generator's weights: all bones " << d_all << ", bones seen " << d_seen);
  // On a generated body the 2.5 x nearest-distance cut already leaves out most unseen bones; where
  // the two differ is where parts touch (below).
  CHECK(d_seen < 0.05);
  CHECK((seen.weights().rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-12);
  CHECK((seen.deform(KeypointMatrix(f.ch.skeleton.joints)) - f.ch.rest.V).cwiseAbs().maxCoeff() < 1e-12);
  // set_weights replaces them; with_own_weights brings back its own (and keeps bones_seen)
  KeypointSkinning changed = seen;
  changed.set_weights(all.weights());
  CHECK((changed.weights() - all.weights()).cwiseAbs().maxCoeff() == 0);
  const KeypointSkinning back = changed.with_own_weights();
  CHECK((back.weights() - seen.weights()).cwiseAbs().maxCoeff() == 0);
  CHECK(back.bones_seen());
}

TEST_CASE("keypoint skinning, bones seen: a thigh does not follow the other thigh it touches") {
  // Two balls, one about the middle of each thigh bone, a fifth of their distance apart: all bones near, the inner
  // side of each follows the other leg; bones seen, not at all (the segment leaves its ball).
  Fixture f = human(5);
  const KeypointMatrix& r = f.rest;
  const Eigen::RowVector3d a = 0.5 * (r.row(1) + r.row(4)), b = 0.5 * (r.row(2) + r.row(5));
  const double radius = 0.4 * (a - b).norm();
  const Mesh ball = icosphere(3);
  Mesh ball_a = ball, ball_b = ball;
  ball_a.V = (ball.V * radius).rowwise() + a;
  ball_b.V = (ball.V * radius).rowwise() + b;
  const Mesh two = test::join_meshes(ball_a, ball_b);
  const KeypointSkinning all(two, r), seen(two, r, true);
  const Eigen::Index n = ball.V.rows();
  // joint 2 (right hip) drives the right thigh bone, joint 1 the left one
  const double all_cross = std::max(all.weights().col(2).head(n).maxCoeff(), all.weights().col(1).tail(n).maxCoeff());
  const double seen_cross = std::max(seen.weights().col(2).head(n).maxCoeff(), seen.weights().col(1).tail(n).maxCoeff());
  MESSAGE("the most a vertex follows the other thigh: all bones " << all_cross << ", bones seen " << seen_cross);
  CHECK(all_cross > 0.1);
  CHECK(seen_cross == 0);
}

TEST_CASE("keypoint skinning: a rigid motion of the keypoints moves the mesh rigidly") {
  Fixture f = human();
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, 1, -0.2).normalized())).toRotationMatrix();
  const Eigen::RowVector3d t(0.4, -0.2, 1.3);
  const KeypointMatrix g = (f.rest * R.transpose()).rowwise() + t;
  const Eigen::MatrixXd expected = (f.ch.rest.V * R.transpose()).rowwise() + t;
  CHECK((f.ks.deform(g) - expected).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("keypoint skinning: a bent elbow moves the forearm and leaves the other side of the body") {
  Fixture f = human();
  KeypointMatrix g = f.rest;
  // Left forearm (elbow 18 -> wrist 20) swung 90 degrees about an axis across it: the minimal
  // rotation onto the new direction is exactly that rotation.
  const Eigen::Vector3d forearm_dir = (f.rest.row(20) - f.rest.row(18)).transpose();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, forearm_dir.cross(Eigen::Vector3d::UnitY()).normalized()).toRotationMatrix();
  g.row(20) = g.row(18) + (R * (f.rest.row(20) - f.rest.row(18)).transpose()).transpose();
  const Eigen::MatrixXd X = f.ks.deform(g);
  const Eigen::MatrixXd& W = f.ks.weights();
  int forearm = 0, right = 0;
  for (Eigen::Index v = 0; v < X.rows(); ++v) {
    const double moved = (X.row(v) - f.ch.rest.V.row(v)).norm();
    const double w = W(v, 18) + W(v, 20);
    if (w > 0.8) {  // on the forearm or hand: follows the rotation, up to the other joints' share
      const Eigen::RowVector3d want = g.row(18) + (R * (f.ch.rest.V.row(v) - f.rest.row(18)).transpose()).transpose();
      CHECK((X.row(v) - want).norm() <= 2 * (1 - w) * (f.ch.rest.V.row(v) - f.rest.row(18)).norm() + 1e-9);
      ++forearm;
    }
    if (f.ch.rest.V(v, 0) < f.rest(0, 0) - 0.05) {  // the right half of the body (-X) stays
      CHECK(moved < 1e-12);
      ++right;
    }
  }
  CHECK(forearm > 10);
  CHECK(right > 100);
}

TEST_CASE("keypoint skinning: on a generated motion it is far closer to the truth than the rest pose") {
  Fixture f = human(5);
  const Motion m = procedural_motion("kicks", f.ch.skeleton, 24, 30, 2);
  const Sequence s = animate(f.ch, m, f.a);
  double skin = 0, still = 0;
  for (int t = 0; t < s.num_frames(); ++t) {
    const KeypointMatrix g = keypoint_positions(s.frames[size_t(t)], s.rest.F, f.a);
    skin += mean_distance(f.ks.deform(g), s.frames[size_t(t)]);
    const Eigen::RowVector3d shift = g.colwise().mean() - f.rest.colwise().mean();
    still += mean_distance(f.ch.rest.V.rowwise() + shift, s.frames[size_t(t)]);
  }
  CHECK(skin < 0.2 * still);
}

TEST_CASE("keypoint skinning: lifting 2D keypoints keeps the rest bone lengths and is exact at the rest pose") {
  Fixture f = human();
  Eigen::Matrix<double, 1, 2 * kNumKeypoints> g2;
  for (int k = 0; k < kNumKeypoints; ++k) g2(2 * k) = f.rest(k, 0), g2(2 * k + 1) = f.rest(k, 1);
  CHECK((f.ks.lift(g2.data()) - f.rest).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((f.ks.deform(g2.data(), 2) - f.ch.rest.V).cwiseAbs().maxCoeff() < 1e-9);
  // The left arm raised in the image plane: every bone keeps its rest length.
  KeypointMatrix g = f.rest;
  for (int k : {18, 20}) g(k, 0) = g(16, 0) + 0.6 * (f.rest(k, 0) - f.rest(16, 0)), g(k, 1) = g(16, 1) + 0.6 * std::abs(f.rest(k, 0) - f.rest(16, 0));
  for (int k = 0; k < kNumKeypoints; ++k) g2(2 * k) = g(k, 0), g2(2 * k + 1) = g(k, 1);
  const KeypointMatrix lifted = f.ks.lift(g2.data());
  for (int k = 1; k < kNumKeypoints; ++k) {
    const int p = keypoint_parents()[size_t(k)];
    const double rest_len = (f.rest.row(k) - f.rest.row(p)).norm(), xy = (lifted.row(k).head<2>() - lifted.row(p).head<2>()).norm();
    if (xy <= rest_len) CHECK((lifted.row(k) - lifted.row(p)).norm() == doctest::Approx(rest_len).epsilon(1e-9));
  }
}

TEST_CASE("keypoint skinning: a keypoint on its parent (zero-length bone) and non-finite keypoints") {
  Fixture f = human();
  KeypointMatrix r = f.rest;
  r.row(10) = r.row(7);  // left foot on the left ankle
  KeypointSkinning ks(f.ch.rest, r);
  CHECK(ks.deform(r).allFinite());
  CHECK((ks.deform(r) - f.ch.rest.V).cwiseAbs().maxCoeff() < 1e-12);
  KeypointMatrix bad = f.rest;
  bad(3, 1) = NAN;
  CHECK_THROWS_WITH_AS(f.ks.deform(bad), doctest::Contains("NaN"), std::invalid_argument);
}

}  // namespace data_keypoint_skinning_test
