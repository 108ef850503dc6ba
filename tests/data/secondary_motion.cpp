#include "smf/data/synth/secondary_motion.hpp"

#include <doctest/doctest.h>

#include "smf/data/dataset/dataset.hpp"
#include "smf/data/dataset/dataset_loader.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_secondary_motion_test {

using namespace smf;

namespace {
// T frames of one vertex at x(t), two vertices: the second has flesh weight 0.
std::vector<Eigen::MatrixXd> path(int T, const std::function<double(int)>& x) {
  std::vector<Eigen::MatrixXd> f;
  for (int t = 0; t < T; ++t) {
    Eigen::MatrixXd V = Eigen::MatrixXd::Zero(2, 3);
    V(0, 0) = V(1, 0) = x(t);
    f.push_back(V);
  }
  return f;
}
const Eigen::VectorXd kWeights = (Eigen::VectorXd(2) << 1.0, 0.0).finished();
}  // namespace

TEST_CASE("secondary motion: still and uniformly moving bodies stay on their skinned path") {
  SecondaryMotionOptions o;
  o.amplitude = 1;
  for (double v : {0.0, 0.05}) {
    const auto skinned = path(60, [&](int t) { return 0.3 + v * t; });
    auto f = skinned;
    add_secondary_motion(f, kWeights, 30, o);
    for (int t = 0; t < 60; ++t) CHECK((f[size_t(t)] - skinned[size_t(t)]).norm() < 1e-12);
  }
}

TEST_CASE("secondary motion: after a sudden stop the flesh carries on, swings back at the spring's frequency and settles") {
  SecondaryMotionOptions o;
  o.amplitude = 1, o.frequency = 2, o.damping = 0.1;
  const int stop = 10, T = 160;
  const auto skinned = path(T, [&](int t) { return 0.05 * std::min(t, stop); });  // 1.5 m/s, then still
  auto f = skinned;
  add_secondary_motion(f, kWeights, 30, o);
  std::vector<double> off;
  for (int t = 0; t < T; ++t) off.push_back(f[size_t(t)](0, 0) - skinned[size_t(t)](0, 0));
  for (int t = 0; t <= stop; ++t) CHECK(std::abs(off[size_t(t)]) < 1e-12);  // no acceleration yet
  CHECK(off[stop + 2] > 0.01);                                               // inertia: past the stop
  // zero crossings: two per period of a damped spring (about 1 / 2 Hz = 15 frames)
  std::vector<int> crossings;
  for (int t = stop + 2; t + 1 < T; ++t)
    if ((off[size_t(t)] > 0) != (off[size_t(t + 1)] > 0)) crossings.push_back(t);
  REQUIRE(crossings.size() >= 4);
  const double period = crossings[3] - crossings[1];  // frames
  CHECK(period == doctest::Approx(30 / (2 * std::sqrt(1 - 0.01))).epsilon(0.15));
  double late = 0, early = 0;
  for (int t = stop; t < stop + 30; ++t) early = std::max(early, std::abs(off[size_t(t)]));
  for (int t = T - 30; t < T; ++t) late = std::max(late, std::abs(off[size_t(t)]));
  CHECK(late < 0.2 * early);  // damped
  // the weight-0 vertex and amplitude 0 follow the skinning exactly
  for (int t = 0; t < T; ++t) CHECK(f[size_t(t)].row(1) == skinned[size_t(t)].row(1));
  auto g = skinned;
  o.amplitude = 0;
  add_secondary_motion(g, kWeights, 30, o);
  for (int t = 0; t < T; ++t) CHECK(g[size_t(t)] == skinned[size_t(t)]);
}

TEST_CASE("secondary motion: bad options and shapes are named") {
  auto f = path(5, [](int t) { return 0.1 * t; });
  SecondaryMotionOptions o;
  o.amplitude = 1, o.frequency = 10;  // 2 pi 10 / 30 > 1: the step would not be stable
  CHECK_THROWS_WITH_AS(add_secondary_motion(f, kWeights, 30, o), doctest::Contains("frequency 10"), std::invalid_argument);
  o.frequency = 3, o.amplitude = std::nan("");
  CHECK_THROWS_WITH_AS(add_secondary_motion(f, kWeights, 30, o), doctest::Contains("amplitude"), std::invalid_argument);
  o.amplitude = 1;
  CHECK_THROWS_WITH_AS(add_secondary_motion(f, Eigen::VectorXd::Ones(3), 30, o), doctest::Contains("3 weights for 2 vertices"), std::invalid_argument);
}

TEST_CASE("secondary motion: flesh weights, animate and a data set made with it") {
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 5), {800, 5, true}, "h5");
  const Eigen::VectorXd w = flesh_weights(ch.rest, ch.skeleton);
  REQUIRE(w.size() == ch.rest.num_vertices());
  CHECK(w.minCoeff() >= 0);
  CHECK(w.maxCoeff() == doctest::Approx(1));
  CHECK(w.mean() < 0.5);  // most of the surface is close to a bone

  const KeypointAnnotation ann = character_annotation(ch);
  const Motion m = procedural_motion("jumping_jacks", ch.skeleton, 40, 30, 3);
  SecondaryMotionOptions o;
  o.amplitude = 1;
  const Sequence plain = animate(ch, m, ann), soft = animate(ch, m, ann, o);
  double most = 0;
  for (int t = 0; t < 40; ++t) most = std::max(most, (soft.frames[size_t(t)] - plain.frames[size_t(t)]).rowwise().norm().maxCoeff());
  CHECK(most > 0.002);  // metres: the flesh moves by millimetres to centimetres
  CHECK(most < 0.1);
  CHECK((soft.keypoints.row(39) - keypoint_sequence(soft.frames, ch.rest.F, ann).row(39)).norm() < 1e-12);
  CHECK(soft.extra["secondary_motion"]["amplitude"] == 1.0);
  CHECK(!plain.extra.contains("secondary_motion"));

  smf::test::TempDir dir("secondary_motion");
  DatasetOptions d;
  d.characters = 1, d.holed = 0, d.quadrupeds = 0, d.min_faces = d.max_faces = 400, d.frames = 4, d.motions = {"walk"};
  d.secondary_motion = o;
  make_dataset(dir.path.string(), d);
  const SecondaryMotionOptions back = DatasetLoader(dir.path.string()).secondary_motion();
  CHECK(back.amplitude == 1.0);
  CHECK(back.frequency == o.frequency);
  CHECK(back.damping == o.damping);
  d.secondary_motion.frequency = 1000;
  CHECK_THROWS_WITH_AS(make_dataset((dir.path / "bad").string(), d), doctest::Contains("secondary motion: frequency"), std::invalid_argument);
}

}  // namespace data_secondary_motion_test
