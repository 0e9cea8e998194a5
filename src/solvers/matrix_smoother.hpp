/// MatrixSmoother: what the stationary iterations on an assembled matrix (JacobiSolver,
/// SsorSolver, Ilu0Solver) share: the square matrix and optional filter, fixed-steps mode
/// with one step by default, the checks and monitor start of an apply, and the filtered
/// defect r = d - A c. Also omega / a_ii, the scaled inverse diagonal of Jacobi and SSOR.
/// No equations of its own.
#pragma once

#include <cstddef>
#include <memory>

#include "solvers/iterative_solver.hpp"

namespace tumble::solvers {

/// omega / a_ii for every row; throws core::Error("<who>: zero or missing diagonal in row i").
Vector scaled_inverse_diagonal(const linalg::CsrMatrix& a, double omega, const char* who);

class MatrixSmoother : public IterativeSolver {
 protected:
  /// `name` ("SsorSolver") in errors; throws core::Error unless `a` is a square matrix.
  MatrixSmoother(const char* name, std::shared_ptr<const linalg::CsrMatrix> a,
                 std::shared_ptr<const linalg::Filter> filter);

  /// Checks that init_numeric() prepared `prepared` rows (core::Error "<name>::apply before
  /// init_numeric()") and def's size, sizes cor and starts the monitor with ||def|| (when
  /// residuals are measured). true: stop at once, with cor = 0.
  bool begin_apply(Vector& cor, const Vector& def, std::size_t prepared);
  /// r = def - A cor, defect-filtered.
  void defect(const Vector& cor, const Vector& def, Vector& r) const;
  void filter_cor(Vector& v) const {
    if (filter_) filter_->filter_cor(v);
  }

  std::shared_ptr<const linalg::CsrMatrix> a_;
  std::shared_ptr<const linalg::Filter> filter_;

 private:
  const char* name_;
};

}  // namespace tumble::solvers
