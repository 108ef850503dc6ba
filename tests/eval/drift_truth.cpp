#include "smf/eval/drift_truth.hpp"

#include <doctest/doctest.h>

#include "support/test_models.hpp"

using namespace smf;

TEST_CASE("drift truth: a BVH clip's frames on a generated human, from the start frame asked for") {
  DriftOptions o;
  o.bvh = assimp_model("BVH/01_01.bvh");
  o.start = 5, o.frames = 12, o.faces = 500, o.seed = 3;
  const DriftTruth d = make_drift_truth(o);
  CHECK(d.start == 5);
  CHECK(d.frames == 12);
  REQUIRE(d.truth.frames.size() == 12);
  CHECK(d.truth.keypoints.rows() == 12);
  CHECK(d.truth.keypoints.cols() == 3 * kNumKeypoints);
  CHECK(d.truth.frames[0].rows() == d.target.rest.V.rows());
  CHECK((d.truth.frames[11] - d.truth.frames[0]).norm() > 0);  // it moves
  CHECK(d.target.name.find("seed 3") != std::string::npos);

  // frames past the end are cut at the clip's last frame; a rate resamples it
  const int clip_frames = read_bvh(o.bvh).num_frames();
  o.start = clip_frames - 3, o.frames = 1000000;
  CHECK(make_drift_truth(o).frames == 3);
  o.start = 5;
  o.frames = 4, o.fps = 30;
  CHECK(make_drift_truth(o).clip.fps() == doctest::Approx(30));

  o.start = clip_frames;
  CHECK_THROWS_WITH_AS(make_drift_truth(o), doctest::Contains("01_01.bvh"), std::invalid_argument);
  o.start = 1, o.faces = 0;
  CHECK_THROWS_AS(make_drift_truth(o), std::invalid_argument);
}
