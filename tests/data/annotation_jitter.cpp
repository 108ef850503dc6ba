#include "smf/data/keypoints/annotation_jitter.hpp"

#include <doctest/doctest.h>

#include "smf/data/dataset/sequence.hpp"
#include "smf/data/synth/character.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_annotation_jitter_test {

using namespace smf;

namespace {
// Mean keypoint distance (cm, the mesh scaled to 1.7 m) between two annotations of m.
double mean_shift_cm(const Mesh& m, const KeypointAnnotation& a, const KeypointAnnotation& b) {
  return (keypoint_positions(m, a) - keypoint_positions(m, b)).rowwise().norm().mean() * 170 / mesh_height(m.V);
}
}  // namespace

TEST_CASE("jittered_annotation moves the keypoints, further for a larger sigma, the same for a seed") {
  CharacterOptions opt;
  opt.target_faces = 1200, opt.seed = 5;
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 5), opt);
  const KeypointAnnotation exact = character_annotation(ch);
  const double cm = mesh_height(ch.rest.V) / 170;
  std::mt19937_64 rng(1), same(1);
  const KeypointAnnotation still = jittered_annotation(ch.rest.V, ch.rest.F, exact, 0, rng);
  validate_keypoint_annotation(still, int(ch.rest.F.rows()), "still");
  const double still_shift = mean_shift_cm(ch.rest, exact, still);
  CHECK(still_shift < 3.5);  // the faces about the keypoint are not those about the joint they were chosen around
  rng.seed(2), same.seed(2);
  const KeypointAnnotation moved = jittered_annotation(ch.rest.V, ch.rest.F, exact, 2 * cm, rng);
  CHECK(moved.faces == jittered_annotation(ch.rest.V, ch.rest.F, exact, 2 * cm, same).faces);
  const double shift = mean_shift_cm(ch.rest, exact, moved);
  CHECK(shift > still_shift);
  CHECK(shift < 6.0);
  CHECK_THROWS_WITH_AS(jittered_annotation(ch.rest.V, ch.rest.F, exact, -1, rng), doctest::Contains("sigma"), std::invalid_argument);
}

}  // namespace data_annotation_jitter_test
