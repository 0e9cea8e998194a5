/// Common machinery of the iterative solvers (Jacobi, SSOR, ILU(0), CG, BiCGStab, multigrid):
/// the two modes of an iterative method and the convergence monitor.
///
/// Fixed-steps mode (smoothers, preconditioners): exactly `steps` iterations, status
/// fixed_steps. Residual norms are not computed unless `monitor` is set (they cost a product
/// for some methods); unmonitored reports have initial/final residual 0 (rate() 0).
/// Criteria mode (solvers): iterate until StopCriteria decide (solver.hpp):
///   converged       ||d_k|| <= rel_tol ||d_0|| or ||d_k|| <= abs_tol, and k >= min_iter;
///   diverged        ||d_k|| not finite, or ||d_k|| > divergence_factor ||d_0||;
///   stagnated       the residual is flat: ||d_{k-w}||, ..., ||d_k|| (w = stagnation_window)
///                   all lie within the factor stagnation_ratio of each other, so there was
///                   less than 1 % improvement over the window. A flat window, not "no new
///                   best", because CG and BiCGStab residuals may rise for many iterations
///                   (BiCGStab on convection-diffusion: x1000 and back) and still converge;
///   max_iterations  k reached max_iter without any of the above.
/// The residual history is kept in a buffer sized in set_*(), so iterations do not allocate.
#pragma once

#include <string>
#include <vector>

#include "solvers/solver.hpp"

namespace tumble::solvers {

/// Tracks ||d_k|| of one apply() and decides when to stop.
class ConvergenceMonitor {
 public:
  ConvergenceMonitor() { hist_.reserve(2); }
  /// Solver mode with these criteria.
  void set_criteria(const StopCriteria& c);
  /// Fixed-steps mode; `monitor` records residuals (and flags NaN/inf as diverged).
  void set_fixed(int steps, bool monitor);

  bool fixed() const { return fixed_; }
  int steps() const { return steps_; }
  bool monitored() const { return fixed_ ? monitor_ : true; }
  /// Whether the solver must compute residual norms.
  bool needs_residuals() const { return monitored(); }
  const StopCriteria& criteria() const { return criteria_; }

  /// Starts an apply with ||d_0|| (pass 0 when !needs_residuals()); true: stop at once.
  bool start(double r0);
  /// Records ||d_k|| after iteration k = iterations()+1; true: stop.
  bool step(double r);
  /// Ends the apply with `status` after iteration k+1 (a breakdown: diverged; an exact
  /// solution: converged); the residual recorded is r.
  void force(SolveStatus status, double r);
  int iterations() const { return k_; }
  SolveReport report() const;
  /// ||d_0||, ..., ||d_k|| of the last apply (empty when unmonitored).
  std::vector<double> history() const;

 private:
  bool decide();

  bool fixed_ = true;
  bool monitor_ = false;
  int steps_ = 1;
  StopCriteria criteria_;
  std::vector<double> hist_;  ///< capacity max_iter + 1 (or steps + 1)
  int k_ = 0;
  SolveStatus status_ = SolveStatus::fixed_steps;
};

/// Base of the iterative solvers: mode selection, report, describe helpers.
class IterativeSolver : public Solver {
 public:
  /// Solver mode (the default of Krylov methods and multigrid).
  void set_stop_criteria(const StopCriteria& c) { monitor_.set_criteria(c); }
  /// Fixed-steps mode (the default of Jacobi, SSOR and ILU(0) with one step).
  void set_fixed_steps(int steps, bool monitor = false) { monitor_.set_fixed(steps, monitor); }
  bool fixed_steps() const { return monitor_.fixed(); }
  int steps() const { return monitor_.steps(); }
  const StopCriteria& stop_criteria() const { return monitor_.criteria(); }
  /// Residual norms of the last apply (criteria mode or monitored fixed mode).
  std::vector<double> residual_history() const { return monitor_.history(); }
  /// Fixed-steps mode with residual monitoring (set_fixed_steps(steps, true)).
  bool monitored_fixed() const { return monitor_.fixed() && monitor_.monitored(); }

 protected:
  /// "steps=2" or "rel_tol=1e-8 max_iter=100" (plus non-default abs_tol/min_iter).
  std::string describe_iteration() const;
  ConvergenceMonitor monitor_;
};

/// While alive, an IterativeSolver runs `steps` fixed iterations instead of its own mode (a
/// fixed-cost inner solve, e.g. inside a flexible Krylov method); the destructor restores the
/// mode it had. steps <= 0, or a solver that is not an IterativeSolver: nothing changes.
class FixedStepsScope {
 public:
  FixedStepsScope(Solver& s, int steps);
  ~FixedStepsScope();
  FixedStepsScope(const FixedStepsScope&) = delete;
  FixedStepsScope& operator=(const FixedStepsScope&) = delete;

 private:
  IterativeSolver* solver_ = nullptr;
  bool was_fixed_ = false;
  bool was_monitored_ = false;
  int old_steps_ = 0;
  StopCriteria old_criteria_;
};

/// Shortest round-trip text of a number with a compact exponent: 1e-8, 1.0, 0.7, 2.5e+6 -> 2.5e6.
std::string format_number(double v);
/// A child's describe() text with `role` ("smoother", "coarse") put before its first line.
std::string with_role(const std::string& child, int indent, const std::string& role);

}  // namespace tumble::solvers
