#include "smf/data/keypoints/body_faces.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "smf/data/synth/character.hpp"
#include "smf/geom/primitives.hpp"
#include "support/meshes.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_body_faces_test {

using namespace smf;

namespace {

// Appends part to m as a component of its own.
void append(Mesh& m, const Mesh& part) { m = test::join_meshes(m, part); }

Mesh sphere(double radius, const Eigen::RowVector3d& centre) {
  Mesh s = icosphere(2);
  s.V = (s.V * radius).rowwise() + centre;
  return s;
}

}  // namespace

TEST_CASE("body_faces: the body and a head modelled apart, not a wing, a button or a floating hat") {
  CharacterOptions opt;
  opt.seed = 14;
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 14), opt);
  Mesh m = ch.rest;
  const Eigen::Index body_faces_count = m.F.rows();
  // the head modelled apart: the faces above the neck get vertices of their own (it touches the
  // body along the cut)
  const double neck_y = ch.rest_joints(12, 1);
  const Eigen::Index nv = m.V.rows();
  std::vector<int> copy(size_t(nv), -1);
  std::vector<Eigen::RowVector3d> extra;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3;
    if (c.y() < neck_y || std::abs(c.x() - ch.rest_joints(12, 0)) > 0.15) continue;
    for (int c = 0; c < 3; ++c) {
      int& v = copy[size_t(m.F(f, c))];
      if (v < 0) v = int(nv + Eigen::Index(extra.size())), extra.push_back(m.V.row(m.F(f, c)));
      m.F(f, c) = v;
    }
  }
  REQUIRE(extra.size() > 20);
  m.V.conservativeResize(nv + Eigen::Index(extra.size()), 3);
  for (size_t i = 0; i < extra.size(); ++i) m.V.row(nv + Eigen::Index(i)) = extra[i];
  // a wing from the back (a sheet larger than a hand), a button on the chest (under 1% of the
  // body's area), a hat 5 cm above the head (as thick and large as a body part, but apart)
  Eigen::Index back = 0, chest = 0, top = 0;
  for (Eigen::Index v = 0; v < nv; ++v) {
    const double y = m.V(v, 1);
    if (std::abs(y - ch.rest_joints(9, 1)) < 0.05 && m.V(v, 2) < m.V(back, 2)) back = v;
    if (std::abs(y - ch.rest_joints(9, 1)) < 0.05 && m.V(v, 2) > m.V(chest, 2)) chest = v;
    if (y > m.V(top, 1)) top = v;
  }
  const Eigen::RowVector3d b = m.V.row(back);
  Mesh wing;
  wing.V.resize(3, 3);
  wing.V << b, b + Eigen::RowVector3d(0.5, 0.2, -0.4), b + Eigen::RowVector3d(0.5, 0.6, -0.4);
  wing.F = Eigen::RowVector3i(0, 1, 2);
  append(m, wing);
  append(m, sphere(0.025, m.V.row(chest) + Eigen::RowVector3d(0, 0, 0.02)));
  append(m, sphere(0.06, m.V.row(top) + Eigen::RowVector3d(0, 0.11, 0)));
  std::vector<int> want(static_cast<size_t>(body_faces_count));
  std::iota(want.begin(), want.end(), 0);
  CHECK(body_faces(m.V, m.F) == want);
  CHECK(body_faces(ch.rest.V, ch.rest.F) == want);
  CHECK(body_faces(m.V, Eigen::MatrixXi(0, 3)).empty());
}

}  // namespace data_body_faces_test
