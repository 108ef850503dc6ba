#include "smf/eval/evaluation_target.hpp"

#include <doctest/doctest.h>

#include "smf/geom/primitives.hpp"
#include "support/annotations.hpp"

using namespace smf;

namespace {

// An icosphere with one unreferenced vertex (index 0) and one zero-area face (index 5) added:
// what validate_mesh drops.
Mesh sphere_with_debris(int* degenerate_face) {
  const Mesh s = icosphere(1);
  Mesh m;
  m.V.resize(s.V.rows() + 1, 3);
  m.V.row(0) = Eigen::RowVector3d(5, 5, 5);
  m.V.bottomRows(s.V.rows()) = s.V;
  m.F.resize(s.F.rows() + 1, 3);
  m.F.topRows(5) = s.F.topRows(5).array() + 1;
  m.F.row(5) = Eigen::RowVector3i(1, 1, 2);
  m.F.bottomRows(s.F.rows() - 5) = s.F.bottomRows(s.F.rows() - 5).array() + 1;
  *degenerate_face = 5;
  return m;
}

}  // namespace

TEST_CASE("evaluation target: the annotation keeps meaning the file's faces after validation drops some") {
  int bad = -1;
  const Mesh m = sphere_with_debris(&bad);
  KeypointAnnotation a = test::spread_annotation(int(m.F.rows()));
  for (auto& faces : a.faces)
    for (int& f : faces)
      if (f == bad) f = bad + 1;  // a keypoint on the degenerate face would have no position
  const EvaluationTarget t = make_evaluation_target("debris.obj", m, a);
  CHECK(t.rest.V.rows() == m.V.rows() - 1);
  CHECK(t.rest.F.rows() == m.F.rows() - 1);
  REQUIRE(t.vertex_map.size() == size_t(m.V.rows()));
  CHECK(t.vertex_map[0] == -1);
  // the keypoints sit where the file's annotation put them
  const Eigen::MatrixXd want = keypoint_positions(m.V, m.F, a), got = keypoint_positions(t.rest, t.annotation);
  CHECK((want - got).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(t.cm == doctest::Approx(centimetre_scale(t.rest)));
}

TEST_CASE("evaluation target: ground-truth frames come into the validated vertex order, wrong sizes are refused") {
  int bad = -1;
  const Mesh m = sphere_with_debris(&bad);
  const EvaluationTarget t = make_evaluation_target("debris.obj", m, test::spread_annotation(int(m.F.rows()), 4));
  Eigen::MatrixXd X = m.V;
  X.col(0).array() += 0.25;
  const Eigen::MatrixXd Y = target_frame(t, X, "frames.npy");
  REQUIRE(Y.rows() == t.rest.V.rows());
  for (size_t i = 0; i < t.vertex_map.size(); ++i)
    if (t.vertex_map[i] >= 0) CHECK(Y.row(t.vertex_map[i]) == X.row(Eigen::Index(i)));
  CHECK((Y - t.rest.V).col(0).minCoeff() == doctest::Approx(0.25));
  CHECK_THROWS_WITH_AS(target_frame(t, X.topRows(10), "frames.npy"),
                       doctest::Contains("frames.npy: a frame is 10 by 3, the rest mesh has 43 vertices"), std::runtime_error);
  // nothing dropped: the frame as it is, still size-checked
  const Mesh s = icosphere(1);
  const EvaluationTarget clean = make_evaluation_target("sphere", s, test::spread_annotation(int(s.F.rows())));
  CHECK(clean.vertex_map.empty());
  CHECK(target_frame(clean, s.V, "gt") == s.V);
  CHECK_THROWS_AS(target_frame(clean, Eigen::MatrixXd::Zero(s.V.rows(), 2), "gt"), std::runtime_error);
}
