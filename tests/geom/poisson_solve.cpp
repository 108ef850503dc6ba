#include "smf/geom/poisson_solve.hpp"

#include <doctest/doctest.h>

#include <random>

#include "smf/geom/jacobians.hpp"
#include "smf/geom/primitives.hpp"
#include "smf/tensor/gradcheck.hpp"
#include "support/meshes.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_poisson_solve_test {

namespace {
smf::Mesh two_tori() {
  smf::Mesh a = smf::torus(1.0, 0.4, 8, 6), b = smf::torus(0.5, 0.2, 6, 4);
  b.V.col(0).array() += 2.0;
  return smf::test::join_meshes(a, b);
}
}  // namespace

TEST_CASE("poisson_solve: gradcheck w.r.t. J (one and two components)") {
  for (const smf::Mesh& m : {smf::torus(1.0, 0.4, 8, 6), two_tori()}) {
    auto solver = std::make_shared<const smf::PoissonSolver>(m);
    std::mt19937 rng(5);
    smf::Tensor<double> J = smf::Tensor<double>::randn(smf::Shape{2, m.F.rows(), 3, 3}, rng);
    smf::GradcheckOptions opt;
    opt.max_points_per_input = 200;
    auto r = smf::gradcheck([&](const std::vector<smf::Var<double>>& in) { return smf::poisson_solve(solver, in[0]); }, {J}, opt);
    CHECK_MESSAGE(r.ok, r.report);
    smf::Tensor<double> J1 = smf::Tensor<double>::randn(smf::Shape{m.F.rows(), 3, 3}, rng);
    auto r1 = smf::gradcheck([&](const std::vector<smf::Var<double>>& in) { return smf::poisson_solve(solver, in[0]); }, {J1}, opt);
    CHECK_MESSAGE(r1.ok, r1.report);
  }
}

TEST_CASE("poisson_solve: one factorization however many forward and backward passes; float works") {
  smf::Mesh m = smf::icosphere(2);
  const long before = smf::PoissonSolver::total_factorizations();
  auto solver = std::make_shared<const smf::PoissonSolver>(m);
  Eigen::MatrixXd X = smf::test::smooth_pose(m.V), J = smf::jacobians(solver->gradient(), X);
  const int64_t T = 3, nf = m.F.rows(), nv = m.V.rows();
  smf::Tensor<float> Jt(smf::Shape{T, nf, 3, 3});
  for (int64_t t = 0; t < T; ++t)
    for (int64_t f = 0; f < nf; ++f)
      for (int k = 0; k < 9; ++k) Jt[(t * nf + f) * 9 + k] = float(J(f, k));
  Eigen::MatrixXd expected = smf::test::centred(X);
  for (int step = 0; step < 4; ++step) {
    smf::Var<float> Jv = smf::Var<float>::param(Jt);
    smf::Var<float> Xv = smf::poisson_solve(solver, Jv);
    REQUIRE(Xv.shape() == smf::Shape{T, nv, 3});
    float worst = 0;
    for (int64_t t = 0; t < T; ++t)
      for (int64_t v = 0; v < nv; ++v)
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(Xv.value()[(t * nv + v) * 3 + c] - float(expected(v, c))));
    CHECK(worst < 1e-4f);
    // d/dJ of sum(X * W) = adjoint(W); a constant W = 1 is centred away, so the gradient is 0.
    smf::backward(Xv, smf::Tensor<float>::full(Xv.shape(), 1.0f));
    CHECK(Jv.grad().array().abs().maxCoeff() < 1e-4f);
  }
  CHECK(solver->factorizations() == 1);
  CHECK(smf::PoissonSolver::total_factorizations() - before == 1);
  CHECK_THROWS_AS(smf::poisson_solve(solver, smf::Var<float>::constant(smf::Tensor<float>(smf::Shape{T, nf + 1, 3, 3}))), std::invalid_argument);
}

}  // namespace geom_poisson_solve_test
