#include "smf/eval/predictor.hpp"

#include <doctest/doctest.h>

#include "smf/data/synth/character.hpp"

using namespace smf;

namespace {

// The character's rest keypoints held for T frames: T by 66.
Eigen::MatrixXd held_rest_keypoints(const EvaluationTarget& t, int T) {
  const Eigen::MatrixXd P = keypoint_positions(t.rest, t.annotation);
  Eigen::MatrixXd S(T, 3 * kNumKeypoints);
  for (int f = 0; f < T; ++f)
    for (int k = 0; k < kNumKeypoints; ++k) S.block<1, 3>(f, 3 * k) = P.row(k);
  return S;
}

}  // namespace

TEST_CASE("predictor: both baselines, held at the rest keypoints, return the rest mesh in every frame") {
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 3), {600, 4, true}, "h");
  const EvaluationTarget t = make_evaluation_target("h", ch.rest, character_annotation(ch));
  for (Baseline b : {Baseline::rest_pose, Baseline::keypoint_skinning}) {
    CAPTURE(baseline_name(b));
    const Predictor p = Predictor::of_baseline(b);
    CHECK(p.name == baseline_name(b));
    CHECK(!p.model);
    const PreparedPredictor r = prepare_predictor(p, t, InferenceOptions{});
    CHECK(r.scale == doctest::Approx(1.7 / mesh_height(t.rest.V)));
    int frames = 0;
    double worst = 0;
    run_predictor(r, held_rest_keypoints(t, 3), [&](int64_t, const Eigen::MatrixXd& V) {
      ++frames;
      worst = std::max(worst, (V - t.rest.V).cwiseAbs().maxCoeff());
    });
    CHECK(frames == 3);
    CHECK(worst < 1e-6);
  }
  CHECK(Predictor::of_baseline(Baseline::rest_pose).describe() != Predictor::of_baseline(Baseline::keypoint_skinning).describe());
}

TEST_CASE("predictor: frames aligned for the metrics: centred, depth from the truth, or as placed") {
  Eigen::MatrixXd pred(3, 3), gt(3, 3);
  pred << 0, 0, 0, 1, 0, 4, 0, 2, 8;
  gt << 5, 5, 1, 6, 5, 1, 5, 7, 1;
  const auto centred = aligned_frames(pred, gt, true, false);
  CHECK(centred.first.colwise().mean().norm() < 1e-12);
  CHECK(centred.second.colwise().mean().norm() < 1e-12);
  const auto depth = aligned_frames(pred, gt, false, true);
  CHECK(depth.first.col(2).mean() == doctest::Approx(gt.col(2).mean()));
  CHECK(depth.first.leftCols(2) == pred.leftCols(2));
  const auto placed = aligned_frames(pred, gt, false, false);
  CHECK(placed.first == pred);
  CHECK(placed.second == gt);
}
