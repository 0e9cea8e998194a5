/// Preconditioned conjugate gradients for symmetric positive (semi-)definite systems (Hestenes &
/// Stiefel 1952; Saad, Iterative Methods, 2nd ed., Algorithm 9.1). With the filters: the
/// defect r is filtered (Dirichlet rows zero, mean removed) after every update and the
/// preconditioned defect z with the correction filter, so the iteration stays in the
/// constrained subspace, where a unit-row (filter_mat) matrix acts as its symmetric interior
/// block and a singular matrix with a MeanFilter acts on the complement of its kernel.
/// Error bound: ||e_k||_A <= 2 ((sqrt(kappa) - 1) / (sqrt(kappa) + 1))^k ||e_0||_A.
/// Breakdown (p^T A p <= 0 or not finite: the matrix or preconditioner is not SPD) is
/// reported as diverged. Default: criteria mode (StopCriteria{}).
#pragma once

#include <memory>
#include <string>

#include "solvers/krylov_solver.hpp"

namespace tumble::solvers {

class CgSolver final : public KrylovSolver {
 public:
  using KrylovSolver::KrylovSolver;
  SolveReport apply(Vector& cor, const Vector& def) override;

 private:
  const char* method() const override { return "cg"; }
  void resize_work(std::size_t n) override;
  Vector r_, z_, p_, q_;
};

}  // namespace tumble::solvers
