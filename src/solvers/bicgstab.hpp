/// Right-preconditioned BiCGStab for non-symmetric systems (van der Vorst 1992; Saad,
/// Iterative Methods, 2nd ed., Algorithm 7.7 applied to A M^-1 y = d, c = M^-1 y): the
/// residual it monitors is the true defect d - A c of the unpreconditioned system. Defects
/// (r, s, v = A M^-1 p, t = A M^-1 s) get the defect filter, preconditioned vectors the
/// correction filter. One iteration = two products and two preconditioner applications; when
/// the half-step defect s already meets the criteria the iteration ends there. A breakdown
/// (rho = (r^, r) = 0, (r^, v) = 0 or (t, t) = 0 with a non-zero defect, or NaN) is reported
/// as diverged. Default: criteria mode (StopCriteria{}).
#pragma once

#include <memory>
#include <string>

#include "solvers/krylov_solver.hpp"

namespace tumble::solvers {

class BicgstabSolver final : public KrylovSolver {
 public:
  using KrylovSolver::KrylovSolver;
  SolveReport apply(Vector& cor, const Vector& def) override;

 private:
  const char* method() const override { return "bicgstab"; }
  void resize_work(std::size_t n) override;
  Vector r_, rhat_, p_, phat_, v_, s_, shat_, t_;
};

}  // namespace tumble::solvers
