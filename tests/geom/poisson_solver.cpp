#include "smf/geom/poisson_solver.hpp"

#include <doctest/doctest.h>

#include <random>

#include "smf/geom/jacobians.hpp"
#include "smf/geom/primitives.hpp"
#include "smf/geom/validate_mesh.hpp"
#include "support/meshes.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_poisson_solver_test {

namespace {
using smf::test::centred;

double solve_error(const smf::Mesh& rest, const Eigen::MatrixXd& X, smf::PoissonBackend b = smf::PoissonBackend::Auto) {
  smf::PoissonSolver solver(rest, {b});
  Eigen::MatrixXd Y = solver.solve(smf::jacobians(solver.gradient(), X));
  return (Y - centred(X)).cwiseAbs().maxCoeff();
}

smf::Mesh open_cap() {  // a sphere with a hole: boundary loop around z = 0.6
  smf::Mesh s = smf::icosphere(3);
  std::vector<int> keep;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f)
    if ((s.V(s.F(f, 0), 2) + s.V(s.F(f, 1), 2) + s.V(s.F(f, 2), 2)) / 3 < 0.6) keep.push_back(int(f));
  smf::Mesh m{s.V, Eigen::MatrixXi(Eigen::Index(keep.size()), 3)};
  for (size_t i = 0; i < keep.size(); ++i) m.F.row(Eigen::Index(i)) = s.F.row(keep[i]);
  smf::ValidateOptions o;
  o.quiet = true;
  return smf::validate_mesh(m, "open_cap", nullptr, o);
}

// A body (unit sphere) and a loose piece beside it (a small sphere, like an eye or a pendant).
smf::Mesh body_and_piece() {
  smf::Mesh a = smf::icosphere(3), b = smf::icosphere(1);
  b.V = (b.V * 0.25).rowwise() + Eigen::RowVector3d(1.4, 0.2, 0.1);
  return smf::test::join_meshes(a, b);
}
}  // namespace

TEST_CASE("PoissonSolver: a posed copy's Jacobians give back the pose (closed, open, genus 2)") {
  for (const smf::Mesh& m : {smf::icosphere(3), open_cap(), smf::genus2(2)}) {
    CHECK(solve_error(m, smf::test::smooth_pose(m.V)) < 1e-9);
    CHECK(solve_error(m, smf::test::rigid_pose(m.V)) < 1e-9);
  }
}

TEST_CASE("PoissonSolver: two components move as one") {
  smf::Mesh m = body_and_piece();
  smf::PoissonSolver solver(m);
  REQUIRE(solver.num_components() == 2);
  REQUIRE(solver.joins().size() == 1);
  CHECK(solver.joins()[0].j >= 642);  // the piece joins the body (the larger component)
  CHECK(solve_error(m, smf::test::rigid_pose(m.V)) < 1e-9);
  Eigen::Matrix3d A;
  A << 1.1, 0.2, 0.0, -0.1, 0.9, 0.3, 0.05, 0.0, 1.3;
  CHECK(solve_error(m, (m.V * A.transpose()).rowwise() + Eigen::RowVector3d(3, 2, 1)) < 1e-9);
  // Smooth non-rigid pose: the body is exact up to the shift of the common mean; the piece keeps
  // its own shape exactly and is placed by the pair's Jacobian prediction.
  Eigen::MatrixXd X = smf::test::smooth_pose(m.V), Y = solver.solve(smf::jacobians(solver.gradient(), X));
  Eigen::MatrixXd E = Y - centred(X);
  const double diag = (X.colwise().maxCoeff() - X.colwise().minCoeff()).norm();
  Eigen::MatrixXd Ep = E.bottomRows(42), Eb = E.topRows(642);
  Eigen::RowVector3d shift_body = Eb.colwise().mean(), shift_piece = Ep.colwise().mean();
  double body_shape = (Eb.rowwise() - shift_body).cwiseAbs().maxCoeff(), piece_shape = (Ep.rowwise() - shift_piece).cwiseAbs().maxCoeff();
  double misplacement = (shift_piece - shift_body).norm() / diag;
  MESSAGE("two components, smooth pose: loose piece displaced by " << misplacement * 100 << "% of the diagonal relative to the body");
  CHECK(body_shape < 1e-9);
  CHECK(piece_shape < 1e-9);
  CHECK(misplacement < 0.01);
}

TEST_CASE("PoissonSolver: batches, float, adjoint and one factorization") {
  smf::Mesh m = smf::torus(2.0, 0.7, 24, 12);
  const long before = smf::PoissonSolver::total_factorizations();
  smf::PoissonSolver solver(m);
  const Eigen::Index T = 5, nf = m.F.rows(), nv = m.V.rows();
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  std::vector<double> J(static_cast<size_t>(T * nf * 9)), gX(size_t(T * nv * 3)), X(gX.size()), gJ(J.size());
  for (auto& x : J) x = g(rng);
  for (auto& x : gX) x = g(rng);
  for (int rep = 0; rep < 3; ++rep) {
    solver.solve(J.data(), T, X.data());
    solver.solve_adjoint(gX.data(), T, gJ.data());
  }
  // <solve(J), gX> = <J, solve_adjoint(gX)>
  double lhs = 0, rhs = 0;
  for (size_t i = 0; i < X.size(); ++i) lhs += X[i] * gX[i];
  for (size_t i = 0; i < J.size(); ++i) rhs += J[i] * gJ[i];
  CHECK(std::abs(lhs - rhs) < 1e-10 * std::abs(lhs));
  // Each frame of the batch equals its own single-frame solve; float agrees with double.
  std::vector<float> Jf(J.begin(), J.end()), Xf(X.size());
  solver.solve(Jf.data(), T, Xf.data());
  for (Eigen::Index t = 0; t < T; t += 2) {
    std::vector<double> X1(static_cast<size_t>(nv * 3));
    solver.solve(J.data() + t * nf * 9, 1, X1.data());
    for (Eigen::Index i = 0; i < nv * 3; ++i) {
      CHECK(std::abs(X1[size_t(i)] - X[size_t(t * nv * 3 + i)]) < 1e-12);
      CHECK(std::abs(Xf[size_t(t * nv * 3 + i)] - X[size_t(t * nv * 3 + i)]) < 1e-4);
    }
  }
  CHECK(solver.factorizations() == 1);
  CHECK(smf::PoissonSolver::total_factorizations() - before == 1);
  CHECK_THROWS_AS(solver.solve(Eigen::MatrixXd(nf, 8)), std::invalid_argument);
  smf::Mesh bad = m;
  bad.F(3, 1) = int(nv);
  CHECK_THROWS_WITH_AS(smf::PoissonSolver{bad}, doctest::Contains("not valid"), std::invalid_argument);
  bad = m;
  bad.V(2, 2) = std::nan("");
  CHECK_THROWS_AS(smf::PoissonSolver{bad}, std::invalid_argument);
  bad = m;
  bad.V.row(bad.F(0, 1)) = bad.V.row(bad.F(0, 0));  // a zero-area face
  CHECK_THROWS_WITH_AS(smf::PoissonSolver{bad}, doctest::Contains("zero area"), std::invalid_argument);
}

TEST_CASE("PoissonSolver: every available backend gives the same solution") {
  smf::Mesh m = body_and_piece();
  Eigen::MatrixXd X = smf::test::smooth_pose(m.V);
  smf::PoissonSolver ref(m, {smf::PoissonBackend::Eigen});
  Eigen::MatrixXd Y = ref.solve(smf::jacobians(ref.gradient(), X));
  for (auto b : {smf::PoissonBackend::CholmodSimplicial, smf::PoissonBackend::CholmodSupernodal}) {
    if (!smf::poisson_backend_available(b)) {
      CHECK_THROWS_AS(smf::PoissonSolver(m, {b}), std::invalid_argument);
      continue;
    }
    smf::PoissonSolver s(m, {b});
    CHECK((s.solve(smf::jacobians(s.gradient(), X)) - Y).cwiseAbs().maxCoeff() < 1e-10);
  }
}

}  // namespace geom_poisson_solver_test
