#include "smf/data/synth/character.hpp"

#include <doctest/doctest.h>

#include "support/meshes.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_character_test {

using namespace smf;

namespace {
void check_character(const Character& ch, int target, int genus) {
  INFO(ch.name << " target " << target << " faces " << ch.rest.num_faces());
  const auto r = smf::test::check_mesh(ch.rest);
  CHECK(r.problem == "");
  CHECK(r.edges_ok);
  CHECK(r.vertices_ok);
  CHECK(r.components == 1);
  CHECK(r.degenerate == 0);
  CHECK(r.volume > 0);
  CHECK(r.euler == 2 - 2 * genus);
  CHECK(ch.rest.num_faces() <= target);
  CHECK(ch.rest.num_faces() >= 0.9 * target);
  REQUIRE(ch.weights.rows() == ch.rest.num_vertices());
  CHECK((ch.weights.rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-12);
  CHECK(ch.weights.minCoeff() >= 0.0);
  // The surface spans the skeleton: height within 15% of the shape's.
  const double top = ch.rest.V.col(1).maxCoeff(), bottom = ch.rest.V.col(1).minCoeff();
  if (ch.skeleton.shape.kind != BodyKind::Quadruped) CHECK(std::abs((top - bottom) / ch.skeleton.shape.height - 1.0) < 0.15);
  CHECK(bottom > -0.05);
  CHECK(bottom < 0.05);
}
}  // namespace

TEST_CASE("make_character: humans are watertight, manifold, one component at every resolution") {
  int seed = 1;
  for (int target : {1000, 3000, 8000}) {
    const BodyShape s = sample_body_shape(BodyKind::Human, uint64_t(seed));
    const Character ch = make_character(s, {target, uint64_t(seed++), true}, "human");
    check_character(ch, target, 0);
  }
}

TEST_CASE("make_character: the holed human has genus 1 and the quadruped genus 0") {
  const Character holed = make_character(sample_body_shape(BodyKind::HumanWithHole, 7), {2000, 7, true}, "holed");
  check_character(holed, 2000, 1);
  const Character quad = make_character(sample_body_shape(BodyKind::Quadruped, 8), {2000, 8, true}, "quadruped");
  check_character(quad, 2000, 0);
}

TEST_CASE("make_character: tessellation differs across seeds, geometry is deterministic per seed") {
  const BodyShape s = sample_body_shape(BodyKind::Human, 3);
  const Character a = make_character(s, {1500, 1, true}), b = make_character(s, {1500, 2, true}), c = make_character(s, {1500, 1, true});
  CHECK(a.rest.V == c.rest.V);
  CHECK(a.rest.F == c.rest.F);
  CHECK(a.weights == c.weights);
  CHECK((a.rest.num_vertices() != b.rest.num_vertices() || a.rest.V != b.rest.V));
}

TEST_CASE("make_character: the same seed gives the same character with every compiler") {
  // Recorded from `make_character OUT --seed 3 --faces 1500` (gcc). Random draws in one call's
  // arguments, whose order is unspecified, made clang's characters others.
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 3), {1500, 3, true});
  REQUIRE(ch.rest.num_vertices() == 752);
  const std::pair<double, double> sums = smf::test::vertex_sums(ch.rest.V);
  CHECK(sums.first == doctest::Approx(739.995796807).epsilon(1e-10));
  CHECK(sums.second == doctest::Approx(283715.913703191).epsilon(1e-10));
}

TEST_CASE("make_character: a coarse character keeps its hands, feet and crown") {
  // Decimation once wore thin parts away below ~2000 faces: seed 1 at 1200 faces had 17 cm of its
  // left hand gone and the soles 4 cm up (eval/probes/decimation_tips.cpp).
  for (int seed : {1, 4, 8}) {
    const BodyShape s = sample_body_shape(BodyKind::Human, uint64_t(seed));
    const Mesh fine = make_character(s, {6000, uint64_t(seed), false}).rest, coarse = make_character(s, {1200, uint64_t(seed), false}).rest;
    const Eigen::RowVector3d lost_min = coarse.V.colwise().minCoeff() - fine.V.colwise().minCoeff();
    const Eigen::RowVector3d lost_max = fine.V.colwise().maxCoeff() - coarse.V.colwise().maxCoeff();
    INFO("seed " << seed << ": lost at the minima " << lost_min << ", at the maxima " << lost_max << " m");
    CHECK(std::max(lost_min.maxCoeff(), lost_max.maxCoeff()) < 0.015 * s.height / 1.7);
  }
}

TEST_CASE("skinning weights follow the bones") {
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 5), {2000, 5, true});
  // The vertex nearest the middle of the left forearm is driven by the left elbow; the one nearest
  // the left shin's middle by the left knee, with nothing from the right leg.
  auto nearest = [&](const Eigen::RowVector3d& p) {
    Eigen::Index i;
    (ch.rest.V.rowwise() - p).rowwise().squaredNorm().minCoeff(&i);
    return int(i);
  };
  const auto& J = ch.skeleton.joints;
  const int fore = nearest(0.5 * (J.row(18) + J.row(20)));
  const int shin = nearest(0.5 * (J.row(4) + J.row(7)) + Eigen::RowVector3d(-0.06, 0, 0));  // inner side
  CHECK(ch.weights(fore, 18) > 0.7);
  CHECK(ch.weights(shin, 4) > 0.5);
  CHECK(ch.weights(shin, 1) + ch.weights(shin, 4) + ch.weights(shin, 7) > 0.97);
  CHECK(ch.weights(shin, 5) + ch.weights(shin, 8) + ch.weights(shin, 2) == 0.0);
}

TEST_CASE("make_character rejects bad options") {
  BodyShape s;
  CHECK_THROWS_WITH_AS(make_character(s, {50, 0, true}), doctest::Contains("target_faces"), std::invalid_argument);
  s.height = std::nan("");
  CHECK_THROWS_WITH_AS(make_character(s, {1000, 0, true}), doctest::Contains("height"), std::invalid_argument);
  s = BodyShape{};
  s.limb_girth = 9;
  CHECK_THROWS_WITH_AS(make_skeleton(s), doctest::Contains("limb_girth"), std::invalid_argument);
}

}  // namespace data_character_test
