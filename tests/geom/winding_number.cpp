#include "smf/geom/winding_number.hpp"

#include <doctest/doctest.h>

#include "smf/geom/primitives.hpp"

using namespace smf;

namespace {
// The exact sum: no cluster is ever far.
double exact_winding_number(const Mesh& m, const Eigen::Vector3d& p) { return WindingNumber(m.V, m.F, 1e30)(p); }
}  // namespace

TEST_CASE("WindingNumber: 1 inside a closed outward surface, 0 outside, -1 inside it reversed") {
  const Mesh s = icosphere(3);  // radius 1, outward
  const WindingNumber wn(s.V, s.F);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, -0.3, 0.2), Eigen::Vector3d(0, 0.9, 0)}) {
    CHECK(exact_winding_number(s, p) == doctest::Approx(1).epsilon(1e-9));
    CHECK(wn(p) == doctest::Approx(1).epsilon(0.02));
  }
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0, -1.2, 0.3), Eigen::Vector3d(5, 5, 5)}) {
    CHECK(std::abs(exact_winding_number(s, p)) < 1e-9);
    CHECK(std::abs(wn(p)) < 0.02);
  }
  Mesh r = s;
  r.F.col(1).swap(r.F.col(2));
  CHECK(WindingNumber(r.V, r.F)(Eigen::Vector3d::Zero()) == doctest::Approx(-1).epsilon(0.02));
}

TEST_CASE("WindingNumber: a torus's hole is outside; overlapping parts add up; an open hemisphere gives a half at its centre") {
  const Mesh t = torus(1.0, 0.3, 48, 24);
  const WindingNumber wt(t.V, t.F);
  CHECK(std::abs(wt(Eigen::Vector3d::Zero())) < 0.02);  // the hole
  CHECK(std::abs(wt(Eigen::Vector3d(1, 0, 0))) > 0.98);   // inside the tube (the axis lies in the ring's plane)

  // two unit spheres, the second shifted by 0.5: 2 where both hold p
  Mesh two = icosphere(3);
  const Eigen::Index n = two.V.rows(), f = two.F.rows();
  two.V.conservativeResize(2 * n, 3), two.F.conservativeResize(2 * f, 3);
  two.V.bottomRows(n) = two.V.topRows(n).rowwise() + Eigen::RowVector3d(0.5, 0, 0);
  two.F.bottomRows(f) = two.F.topRows(f).array() + int(n);
  const WindingNumber w2(two.V, two.F);
  CHECK(w2(Eigen::Vector3d(0.25, 0, 0)) == doctest::Approx(2).epsilon(0.02));
  CHECK(w2(Eigen::Vector3d(-0.8, 0, 0)) == doctest::Approx(1).epsilon(0.02));

  // the faces of the upper hemisphere: about a half at the centre (the lower half of the sphere missing)
  const Mesh s = icosphere(3);
  std::vector<Eigen::Vector3i> upper;
  for (Eigen::Index i = 0; i < s.F.rows(); ++i)
    if (s.V(s.F(i, 0), 1) + s.V(s.F(i, 1), 1) + s.V(s.F(i, 2), 1) > 0) upper.emplace_back(s.F(i, 0), s.F(i, 1), s.F(i, 2));
  Eigen::MatrixXi F(Eigen::Index(upper.size()), 3);
  for (size_t i = 0; i < upper.size(); ++i) F.row(Eigen::Index(i)) = upper[i].transpose();
  CHECK(WindingNumber(s.V, F)(Eigen::Vector3d::Zero()) == doctest::Approx(0.5).epsilon(0.05));
}

TEST_CASE("WindingNumber: the tree agrees with the exact sum near the surface too, and refuses a bad face") {
  const Mesh s = icosphere(4);
  const WindingNumber fast(s.V, s.F);
  double worst = 0;
  for (double r : {0.0, 0.5, 0.95, 0.99, 1.01, 1.05, 1.5, 3.0})
    for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, 0.8, -0.52).normalized()})
      worst = std::max(worst, std::abs(fast(r * dir) - exact_winding_number(s, r * dir)));
  CHECK(worst < 0.02);
  Eigen::MatrixXi bad = s.F;
  bad(3, 1) = int(s.V.rows());
  CHECK_THROWS_WITH_AS(WindingNumber(s.V, bad), doctest::Contains("face 3 names vertex"), std::invalid_argument);
}
