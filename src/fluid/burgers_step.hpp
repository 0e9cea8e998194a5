/// Burgers step of the discrete projection (DESIGN.md section 2, step 1; seed (P29), section
/// 5.1; Turek 1999, "Efficient Solvers for Incompressible Flow Problems", 3.1-3.3): for a
/// sub-step with implicit weight theta_1 K
///   [M + theta_1 K N(u~)] u~ = rhs,   N(u) = nu L + K(u),   rhs = [M - theta_e K N(u_old)] u_old
///                                     + K (theta_1 f_new + theta_e f_old) - fraction K B p^n
/// (mass form M f of the load; the pressure term is added by the caller), Dirichlet rows for
/// the boundary data. The nonlinearity by fixed-point defect correction:
///   d_k = rhs - A(u_k) u_k (filtered: zero at Dirichlet rows, where u_k holds the data),
///   A(u_k) c = d_k by geometric multigrid, u_{k+1} = u_k + damping c,
/// until ||d_k|| <= rel_tol ||d_0|| or <= abs_tol (NonlinearControl). A(u_k) =
/// M + theta_1 K (nu L + K(u_k)) is re-assembled on every level for every iteration
/// (fem::assemble_burgers_matrix with alpha = 1, beta = theta_1 K; the convecting velocity of the
/// coarse levels restricted from the finest, level_velocity.hpp), given unit rows by the
/// level's Dirichlet filter, then the multigrid's init_numeric(). The three components share
/// the matrix. Patterns are built and matrix objects created once (the multigrid keeps
/// shared_ptrs to them). Stokes (no convection): A depends only on theta_1 K and is assembled
/// only when that changes. Linearisation::extrapolated (solve_linear): one linear solve with
/// A(w) for a given convecting velocity w, no nonlinear loop. The three components are solved
/// in one Solver::apply_multi (one pass over each matrix for all of them). The explicit part of the
/// right-hand side and apply_operator() run element by element without a matrix
/// (fem::apply_burgers_operator).
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "fem/fem_hierarchy.hpp"
#include "fluid/level_velocity.hpp"
#include "fluid/navier_stokes.hpp"

namespace tumble::fluid {

class BurgersStep {
 public:
  /// setup: viscosity (nu = mu / rho), convection, lumped_mass, nonlinear control and the
  /// momentum solver configuration (already defaulted).
  BurgersStep(const mesh::MeshHierarchy& mesh, const fem::FemHierarchy& fem,
              const FluidSetup& setup);

  /// rhs[c] = [M - explicit_k N(u_old)] u_old[c] (explicit_k = 0: M u_old).
  void explicit_rhs(const std::array<Vector, 3>& u_old, double explicit_k,
                    std::array<Vector, 3>& rhs) const;
  /// rhs[c] += w M f[c] (the mass form of a load given by its Q1~ interpolant).
  void add_mass_times(const std::array<Vector, 3>& f, double w, std::array<Vector, 3>& rhs);
  /// Defect correction for [M + implicit_k N(u)] u = rhs; u holds the Dirichlet values on
  /// entry (they are kept). Fills the nonlinear and momentum fields of rep and adds the times.
  /// The Dirichlet faces of some level changed (FemHierarchy::set_extra_dirichlet): every level
  /// matrix is re-assembled (with the new unit rows) and the solver set up again at the next
  /// solve().
  void constraints_changed() {
    for (double& b : a_beta_) b = std::nan("");
    numeric_ready_ = false;
  }

  void solve(std::array<Vector, 3>& u, const std::array<Vector, 3>& rhs, double implicit_k,
             SubStepReport& rep, FluidTimings& timings);
  /// One linear solve of [M + implicit_k N(w)] u = rhs (Linearisation::extrapolated): A(w)
  /// assembled on every level, d = rhs - A(w) u, A(w) c = d per component by the momentum
  /// solver, u += c. w must hold the Dirichlet values (as u). rep: one nonlinear iteration,
  /// converged when every component solve is ok(); nonlinear_initial = ||d||, nonlinear_final
  /// = the Euclidean sum of the solvers' final residuals.
  void solve_linear(std::array<Vector, 3>& u, const std::array<Vector, 3>& rhs,
                    const std::array<Vector, 3>& w, double implicit_k, SubStepReport& rep,
                    FluidTimings& timings);

  /// The steady solver's Oseen operator (steady_solve.hpp): A = alpha M + N(w) on every level
  /// (the convecting velocity w restricted level by level), unit rows at the Dirichlet faces;
  /// the next time step re-assembles its own matrices.
  void assemble_oseen(const std::array<Vector, 3>& w, double alpha);
  /// The finest level's matrix as last assembled (with unit rows).
  const linalg::CsrMatrix& finest_matrix() const { return *a_.back(); }
  /// A c = d for the three components (interleaved, linalg/components.hpp) by the momentum
  /// solver (its numeric set-up first if the matrices changed); d is used as work space.
  void solve_components(Vector& c, Vector& d, solvers::SolveReport* reports);

  /// The momentum solver (for solvers::FixedStepsScope).
  solvers::Solver& momentum_solver() { return *solver_; }

  /// y[c] = N(u) u[c] = nu L u[c] + K(u) u[c] (no filtering; for the momentum residual).
  void apply_operator(const std::array<Vector, 3>& u, std::array<Vector, 3>& y) const;
  /// y = M x (or M_L x with lumped_mass).
  void apply_mass(const Vector& x, Vector& y) const;

  std::string describe(int indent = 0) const { return solver_->describe(indent); }

  /// The convection options of the assembly (viscosity nu, flux parts of the outflow), whether
  /// convection is on (false: N = nu L) and whether the mass is lumped: the terms of
  /// apply_operator() and apply_mass(), for element-wise residuals.
  const fem::ConvectionOptions& convection_options() const { return conv_; }
  bool convection() const { return convection_; }
  bool lumped_mass() const { return lumped_; }

 private:
  /// a = alpha M + beta N(conv) on level l (pattern kept).
  void assemble(int l, const std::array<const Vector*, 3>& conv, double alpha, double beta,
                linalg::CsrMatrix& a) const;
  void assemble_system(int l, double implicit_k);
  /// y[c] = (alpha M + beta N(conv)) x[c] on the finest level, without a matrix.
  void apply(const std::array<Vector, 3>& conv, const fem::BurgersCoefficients& bc,
             const std::array<Vector, 3>& x, std::array<Vector, 3>& y) const;
  bool must_assemble(int l, double implicit_k) const {
    return convection_ || a_beta_[static_cast<std::size_t>(l)] != implicit_k;
  }
  /// d_ = rhs - A_top u per component (interleaved), filtered; returns the Euclidean norm over
  /// the components.
  double defect(const std::array<Vector, 3>& u, const std::array<Vector, 3>& rhs);
  /// A c = d_ for the three components in one apply_multi (the numeric set-up first if
  /// needed), u[c] += damping c. Adds the cycles and the final residuals' squares; false if a
  /// component's solve diverged (u is then left without any correction).
  bool correct(std::array<Vector, 3>& u, double damping, SubStepReport& rep, double& final_sq);

  const mesh::MeshHierarchy* mesh_;
  const fem::FemHierarchy* fem_;
  fem::ConvectionOptions conv_;
  bool convection_ = true;
  bool lumped_ = false;
  NonlinearControl control_;

  std::vector<std::shared_ptr<linalg::CsrMatrix>> a_;  ///< A on every level (unit rows)
  std::vector<double> a_beta_;  ///< implicit_k of the assembled A per level (Stokes cache)
  std::shared_ptr<solvers::Solver> solver_;
  bool numeric_ready_ = false;  ///< solver_->init_numeric() done for the current matrices
  LevelVelocity conv_u_;        ///< convecting velocity per level
  /// Zero field on every level: the matrices' set-up, and Stokes (no convection); released
  /// after the set-up when convection is on.
  std::unique_ptr<LevelVelocity> zero_u_;
  linalg::CsrMatrix mass_;  ///< consistent M on the finest level (unless lumped)
  Vector d_, c_;  ///< defect and correction, components interleaved (linalg/components.hpp)
  Vector tmp_;    ///< M f of add_mass_times (consistent mass only)
};

}  // namespace tumble::fluid
