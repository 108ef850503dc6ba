#pragma once
// poisson_solve(solver, J) -> X: the differentiable Poisson solve on the tape.
//   J  Var of shape [T, F, 3, 3] (J[t, f, r, c]: r = output coordinate, c = ambient direction)
//      or [F, 3, 3] for one frame;
//   X  Var of shape [T, V, 3] (or [V, 3]): centred vertex positions, see PoissonSolver.
// Forward and backward (grad_J = solve_adjoint(grad_X): the same factor, K symmetric) both reuse
// the solver's single factorization; float and double work (the factor is double). The closure
// holds the solver, so it lives until the tape is cleared.
#include <memory>
#include <stdexcept>
#include <string>

#include "smf/geom/poisson_solver.hpp"
#include "smf/tensor/var.hpp"

namespace smf {

template <class T>
Var<T> poisson_solve(const std::shared_ptr<const PoissonSolver>& solver, const Var<T>& J) {
  if (!solver) throw std::invalid_argument("poisson_solve: no solver");
  const Shape& s = J.shape();
  const bool batched = s.rank() == 4;
  if (!((s.rank() == 4 || s.rank() == 3) && s[s.rank() - 3] == solver->num_faces() && s[s.rank() - 2] == 3 && s[s.rank() - 1] == 3))
    throw std::invalid_argument("poisson_solve: Jacobians have shape " + s.str() + ", expected [T, " + std::to_string(solver->num_faces()) +
                                ", 3, 3] or [" + std::to_string(solver->num_faces()) + ", 3, 3]");
  const int64_t frames = batched ? s[0] : 1, nv = solver->num_vertices();
  Tensor<T> X = Tensor<T>::empty(batched ? Shape{frames, nv, 3} : Shape{nv, 3});
  solver->solve(J.value().data(), frames, X.data());
  return record_op<T>("poisson_solve", std::move(X), {J}, [solver, J, frames](const Tensor<T>& grad_X) {
    if (!J.requires_grad()) return;
    Tensor<T> grad_J = Tensor<T>::empty(J.shape());
    solver->solve_adjoint(grad_X.data(), frames, grad_J.data());
    J.accumulate_grad(std::move(grad_J));
  });
}

}  // namespace smf
