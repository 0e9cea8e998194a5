/// Damped Jacobi: c_{k+1} = c_k + omega D^-1 (d - A c_k), thread-parallel (OpenMP static
/// schedule over rows: the result does not depend on the thread count). For the 1D Poisson
/// matrix with n interior points the iteration matrix I - omega D^-1 A has the eigenvalues
/// 1 - omega (1 - cos(j pi h)), j = 1..n, h = 1/(n+1) (Saad, Iterative Methods, 2nd ed., 4.2).
/// Default: fixed-steps mode, one step (a smoother); set_stop_criteria() makes it a solver.
#pragma once

#include <memory>
#include <string>

#include "solvers/matrix_smoother.hpp"

namespace tumble::solvers {

class JacobiSolver final : public MatrixSmoother {
 public:
  JacobiSolver(std::shared_ptr<const linalg::CsrMatrix> a,
               std::shared_ptr<const linalg::Filter> filter = nullptr, double omega = 0.7);
  /// Inverts the diagonal (throws core::Error naming a row with a zero or missing diagonal).
  void init_numeric() override;
  SolveReport apply(Vector& cor, const Vector& def) override;
  std::string describe(int indent = 0) const override;
  double omega() const { return omega_; }

 private:
  double omega_;
  Vector omega_dinv_;  ///< omega / a_ii
  Vector r_, t_;       ///< work vectors
};

}  // namespace tumble::solvers
