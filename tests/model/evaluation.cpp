#include <doctest/doctest.h>

#include "smf/geom/primitives.hpp"
#include "smf/model/evaluation.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace model_evaluation_test {

using namespace smf;

namespace {

KeypointAnnotation spread_annotation(int num_faces) {
  KeypointAnnotation a;
  for (int k = 0; k < kNumKeypoints; ++k) a.faces[size_t(k)] = {(5 * k) % num_faces, (5 * k + 2) % num_faces};
  return a;
}

// T frames of the mesh, each bent and shifted differently.
std::vector<Eigen::MatrixXd> wobble(const Mesh& m, int T, double amount) {
  std::vector<Eigen::MatrixXd> out;
  for (int t = 0; t < T; ++t) {
    Eigen::MatrixXd X = m.V;
    for (Eigen::Index v = 0; v < X.rows(); ++v) X(v, 0) += amount * std::sin(3 * X(v, 1) + 0.7 * t) + 0.01 * t;
    out.push_back(X);
  }
  return out;
}

}  // namespace

TEST_CASE("evaluation: StreamingMetrics equals sequence_metrics frame by frame") {
  const Mesh m = icosphere(2);
  const auto pred = wobble(m, 5, 0.05), gt = wobble(m, 5, 0.02);
  const SequenceMetrics want = sequence_metrics(m, pred, gt, 42.0);
  StreamingMetrics s(m, 42.0);
  for (size_t t = 0; t < pred.size(); ++t) s.add(pred[t], gt[t]);
  const SequenceMetrics got = s.result();
  CHECK(s.frames() == 5);
  REQUIRE(got.dv.size() == 4);
  CHECK((got.v - want.v).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((got.dv - want.dv).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((got.j - want.j).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((got.n - want.n).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(got.mean_v == doctest::Approx(want.mean_v));
  CHECK(got.mean_dv == doctest::Approx(want.mean_dv));
  CHECK(got.mean_j == doctest::Approx(want.mean_j));
  CHECK(got.mean_n == doctest::Approx(want.mean_n));
  CHECK(got.mean_v > 0);
  CHECK_THROWS_WITH_AS(s.add(pred[0].topRows(3), gt[0]), doctest::Contains("expected 162 by 3"), std::invalid_argument);
  StreamingMetrics empty(m, 1.0);
  CHECK_THROWS_AS(empty.result(), std::logic_error);
}

TEST_CASE("evaluation: MetricsTotal weights sequences by their frames") {
  const Mesh m = icosphere(1);
  StreamingMetrics a(m, 1.0), b(m, 1.0);
  const auto p = wobble(m, 4, 0.05), g = wobble(m, 4, 0.0);
  a.add(p[0], g[0]);  // one frame: no velocity pair
  for (int t = 0; t < 4; ++t) b.add(p[size_t(t)], g[size_t(t)]);
  MetricsTotal total;
  total.add(a.result());
  total.add(b.result());
  CHECK(total.sequences == 2);
  CHECK(total.frames == 5);
  CHECK(total.pairs == 3);
  CHECK(total.v() == doctest::Approx((a.result().v.sum() + b.result().v.sum()) / 5));
  CHECK(total.dv() == doctest::Approx(b.result().mean_dv));
  MetricsTotal sum;
  sum.add(total);
  CHECK(sum.n() == doctest::Approx(total.n()));
  CHECK(std::isnan(MetricsTotal{}.v()));
}

TEST_CASE("evaluation: model_keypoints scales, and projects for 2D models") {
  Eigen::MatrixXd S = Eigen::MatrixXd::Random(3, 3 * kNumKeypoints);
  const Eigen::MatrixXd g3 = model_keypoints(S, 2.0, 3);
  CHECK((g3 - 2.0 * S).cwiseAbs().maxCoeff() < 1e-15);
  const Eigen::MatrixXd g2 = model_keypoints(S, 2.0, 2);
  REQUIRE(g2.cols() == 2 * kNumKeypoints);
  CHECK((g2 - project_orthographic(2.0 * S)).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(g2(1, 2) == doctest::Approx(2.0 * S(1, 3)));  // keypoint 1's x
  CHECK_THROWS_AS(model_keypoints(S.leftCols(10), 1.0, 3), std::invalid_argument);
  CHECK_THROWS_AS(model_keypoints(S, 1.0, 4), std::invalid_argument);
}

TEST_CASE("evaluation: the rest-pose baseline moves the rest mesh with the keypoints, undeformed") {
  const Mesh m = icosphere(2);
  const KeypointAnnotation a = spread_annotation(int(m.F.rows()));
  for (int D : {3, 2}) {
    // absolute (the default): each frame's anchor on the keypoints' mean (rest depth for 2D)
    const Eigen::MatrixXd ga = Eigen::MatrixXd::Random(2, kNumKeypoints * D);
    const KeypointPlacement anchor_of(m, a, D);
    BaselineMotion(m, a, 4.0, D).run(ga, [&](int64_t t, const Eigen::MatrixXd& V) {
      const Eigen::Matrix<double, 1, Eigen::Dynamic> row = ga.row(t);
      Eigen::RowVector3d want = anchor_of.keypoint_mean(row.data()) / 4.0;
      if (D == 2) want.z() = anchor_of.rest_anchor().z();
      CHECK((anchor_of.anchor(V) - want).norm() < 1e-12);
      const Eigen::MatrixXd e = V.rowwise() - V.row(0);
      CHECK((e - (m.V.rowwise() - m.V.row(0))).cwiseAbs().maxCoeff() < 1e-12);  // rigidly translated
    });
    // relative: frame 0 at rest, then the keypoints' mean displacement
    Eigen::MatrixXd g = Eigen::MatrixXd::Random(3, kNumKeypoints * D);
    const Eigen::RowVector3d d(0.3, -0.2, 0.5);
    for (int k = 0; k < kNumKeypoints; ++k)
      for (int c = 0; c < D; ++c) g(1, k * D + c) = g(0, k * D + c) + d[c];
    std::vector<Eigen::MatrixXd> frames;
    BaselineMotion(m, a, 4.0, D, Placement::relative).run(g, [&](int64_t t, const Eigen::MatrixXd& V) {
      CHECK(t == int64_t(frames.size()));
      frames.push_back(V);
    });
    REQUIRE(frames.size() == 3);
    CHECK((frames[0] - m.V).cwiseAbs().maxCoeff() < 1e-12);
    Eigen::RowVector3d shift = d / 4.0;  // network units back to the mesh's
    if (D == 2) shift[2] = 0;            // 2D motion says nothing about depth
    CHECK(((frames[1].rowwise() - shift) - m.V).cwiseAbs().maxCoeff() < 1e-12);
    const Eigen::MatrixXd e = frames[2].rowwise() - frames[2].row(0);
    CHECK((e - (m.V.rowwise() - m.V.row(0))).cwiseAbs().maxCoeff() < 1e-12);  // rigidly translated
  }
  CHECK_THROWS_AS(BaselineMotion(m, a, 1.0, 3).run(Eigen::MatrixXd::Zero(2, 44), [](int64_t, const Eigen::MatrixXd&) {}),
                  std::invalid_argument);
}

TEST_CASE("evaluation: codes_reconstruction is the mean keypoint distance of the autoencoder") {
  SmfConfig c = SmfConfig::preset("tiny");
  nn::Rng rng(3);
  KineticCodes<float> codes(c, rng);
  const int64_t T = 7;
  Tensor<float> gamma = Tensor<float>::empty({T, c.num_keypoints, 3});
  for (int64_t i = 0; i < gamma.numel(); ++i) gamma[i] = float(std::sin(0.37 * double(i)));
  const Tensor<float> gd = keypoint_displacements(gamma);
  const CodesReconstruction r = codes_reconstruction(codes, gd, 3);
  CHECK(r.count == T * c.num_keypoints);
  const Tensor<float> rec = codes.decode_sequence(codes.encode_sequence(gd));
  const Eigen::MatrixXf diff = (Eigen::Map<const Eigen::MatrixXf>(rec.data(), 3, T * c.num_keypoints) -
                                Eigen::Map<const Eigen::MatrixXf>(gd.data(), 3, T * c.num_keypoints));
  CHECK(r.mean() == doctest::Approx(diff.colwise().norm().mean()).epsilon(1e-5));
  CodesReconstruction sum;
  sum.add(r);
  sum.add(r);
  CHECK(sum.mean() == doctest::Approx(r.mean()));
  CHECK(std::isnan(CodesReconstruction{}.mean()));
}

TEST_CASE("evaluation: the keypoint-skinning baseline returns the rest mesh at the rest keypoints and follows a rigid motion") {
  const Mesh m = icosphere(2);
  const KeypointAnnotation a = spread_annotation(int(m.F.rows()));
  const double scale = 4.0;  // network units per mesh unit
  const Eigen::MatrixXd P = keypoint_positions(Mesh{m.V * scale, m.F}, a);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 0.5).normalized()).toRotationMatrix();
  Eigen::MatrixXd g(2, 3 * kNumKeypoints);
  for (int k = 0; k < kNumKeypoints; ++k) {
    g.block<1, 3>(0, 3 * k) = P.row(k);
    g.block<1, 3>(1, 3 * k) = P.row(k) * R.transpose() + Eigen::RowVector3d(1, 0, -2);
  }
  std::vector<Eigen::MatrixXd> frames;
  BaselineMotion(m, a, scale, 3, Placement::absolute, Baseline::keypoint_skinning).run(g, [&](int64_t, const Eigen::MatrixXd& V) {
    frames.push_back(V);
  });
  REQUIRE(frames.size() == 2);
  CHECK((frames[0] - m.V).cwiseAbs().maxCoeff() < 1e-9);
  const Eigen::MatrixXd rigid = (m.V * R.transpose()).rowwise() + Eigen::RowVector3d(1, 0, -2) / scale;
  CHECK((frames[1] - rigid).cwiseAbs().maxCoeff() < 1e-9);
}

}  // namespace model_evaluation_test
