/// Pressure Poisson problem and velocity update of the discrete projection (DESIGN.md section 2,
/// steps 2 and 3; Turek 1999, "Efficient Solvers for Incompressible Flow Problems", 3.3;
/// seed section 5.1): after the Burgers step u~ of a sub-step of length k = fraction K,
///   S q = (1/k) B^T u~,   S = B^T M_L^-1 B without the Dirichlet rows of B (FemLevel::schur),
///   u = u~ - k M_L^-1 B q  at the non-Dirichlet faces,   p = p^n + q.
/// Then B^T u = B^T u~ - k S q = k (r - S q) with r the right-hand side: the divergence left is
/// k times the residual of the pressure solve (at its tolerance). S is solved by the
/// configured solver on the FemHierarchy's levels {S_l, schur_filter_l, Q0 prolongation_l}
/// (default: CG preconditioned by one multigrid V-cycle). Closed domain (every boundary face
/// Dirichlet): the MeanFilter projects r onto the range of S (the part removed is the net
/// boundary flux of the Dirichlet data, which no pressure can change) and gives q zero mean.
/// B^T u is formed with the explicitly assembled divergence matrices (parallel rows).
/// Extra Dirichlet faces (the fictitious boundary's constraints, FemHierarchy::
/// set_extra_dirichlet) change the mask, S and its filter per level: constraints_changed()
/// then rebuilds the solver tree on the new filters and sets it up again.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "fem/fem_hierarchy.hpp"
#include "solvers/solver_factory.hpp"

namespace tumble::fluid {

using linalg::Vector;

class Projection {
 public:
  Projection(const fem::FemHierarchy& fem, const solvers::SolverConfig& pressure_solver);

  /// Step 2 for a sub-step of length k: q from S q = (1/k) B^T u~ (kept for update()).
  solvers::SolveReport solve(const std::array<Vector, 3>& u, double k);
  /// Step 3: u -= k M_L^-1 B q at the non-Dirichlet faces, p += q.
  void update(std::array<Vector, 3>& u, Vector& p, double k);
  /// q = S^-1 r by the pressure solver (r filtered by the Schur filter as a right-hand side;
  /// for the steady solver's Schur complement approximation, steady_solve.hpp).
  solvers::SolveReport solve_schur(const Vector& r, Vector& q);
  /// out = B^T u = sum_c B_c^T u_c (per element).
  void divergence(const std::array<Vector, 3>& u, Vector& out) const;
  /// (sum_e (B^T u)_e^2 / |T_e|)^(1/2): the L2 norm of the element-mean divergence.
  double divergence_norm(const std::array<Vector, 3>& u) const;
  std::string describe(int indent = 0) const { return solver_->describe(indent); }
  /// The pressure solver (for solvers::FixedStepsScope).
  solvers::Solver& solver() { return *solver_; }
  /// After FemHierarchy::set_extra_dirichlet on any level: the solver is rebuilt on the levels'
  /// current S and filters (init_symbolic, init_numeric).
  void constraints_changed();

 private:
  void build();

  const fem::FemHierarchy* fem_;
  solvers::SolverConfig config_;
  std::array<linalg::CsrMatrix, 3> bt_;  ///< B_c^T on the finest level
  std::shared_ptr<solvers::Solver> solver_;
  mutable Vector r_, q_, tmp_e_;
};

}  // namespace tumble::fluid
