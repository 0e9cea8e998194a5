/// Solver interface (one lifecycle for every solver-like object, after FEAT3's SolverBase and
/// PETSc's KSP/PC): init_symbolic() once per matrix pattern, init_numeric() whenever matrix
/// values change, then apply(cor, def) any number of times. A solver used as a preconditioner
/// or smoother is the same object. Every apply returns a SolveReport; divergence and
/// stagnation are reported as such, never silently accepted.
#pragma once

#include <memory>
#include <string>

#include "core/enum_names.hpp"
#include "linalg/csr_matrix.hpp"
#include "linalg/filter.hpp"

namespace tumble::solvers {

using linalg::Index;
using linalg::Vector;

enum class SolveStatus {
  converged,       ///< reached the relative or absolute tolerance
  max_iterations,  ///< stopped at the iteration limit without converging
  diverged,        ///< residual grew above divergence_factor * initial, or became NaN/inf
  stagnated,       ///< no progress over the stagnation window
  fixed_steps,     ///< ran a fixed number of iterations by design (smoothers, preconditioners)
};

/// The status names in reports and logs (core/enum_names.hpp).
constexpr auto enum_names(SolveStatus) {
  return core::in_order<SolveStatus>(
      {"converged", "max_iterations", "diverged", "stagnated", "fixed_steps"});
}
inline const char* to_string(SolveStatus s) { return core::to_string(s).data(); }

struct SolveReport {
  SolveStatus status = SolveStatus::fixed_steps;
  int iterations = 0;
  double initial_residual = 0.0;  ///< Euclidean norm of the filtered defect
  double final_residual = 0.0;
  /// Mean convergence rate (final / initial)^(1 / iterations), 0 when iterations == 0.
  double rate() const;
  bool ok() const { return status == SolveStatus::converged || status == SolveStatus::fixed_steps; }
};

/// Stopping rules of iterative solvers.
struct StopCriteria {
  double rel_tol = 1e-8;  ///< ||d_k|| <= rel_tol ||d_0||
  double abs_tol = 0.0;   ///< or ||d_k|| <= abs_tol
  int max_iter = 100;
  int min_iter = 0;
  double divergence_factor = 1e6;  ///< ||d_k|| > factor ||d_0|| -> diverged
  int stagnation_window = 10;      ///< no 1 % improvement over this many iterations
  double stagnation_ratio = 0.99;
};

class Solver {
 public:
  virtual ~Solver() = default;
  /// Structure-dependent set-up (e.g. symbolic factorisation).
  virtual void init_symbolic() {}
  /// Value-dependent set-up (e.g. ILU factors, numeric factorisation, smoother diagonals).
  virtual void init_numeric() {}
  /// Solves A cor = def approximately; cor is overwritten (initial guess zero unless the
  /// solver documents otherwise). def is the (filtered) defect.
  virtual SolveReport apply(Vector& cor, const Vector& def) = 0;
  /// The same for m systems with one matrix, components interleaved (v[m i + c],
  /// linalg/components.hpp): reports[c] is component c's report, and each component gets the
  /// correction apply() would give it (a solver in criteria mode stops each component by its
  /// own criteria; to round-off). def may be overwritten (it is used as work space). Solvers whose kernels
  /// read the matrix once for all components (multigrid, ILU(0)) override this; the default
  /// copies each component out, calls apply() and copies the correction back. m = 1 is apply().
  virtual void apply_multi(int m, Vector& cor, Vector& def, SolveReport* reports);
  /// Effective settings as an indented tree, one line per solver (printed at start-up).
  virtual std::string describe(int indent = 0) const = 0;

 private:
  Vector part_cor_, part_def_;  ///< one component, for the default apply_multi()
};

}  // namespace tumble::solvers
