/// Steady incompressible Navier-Stokes solve (TimeScheme::steady, docs/fluid.md "Steady
/// state"): the discrete equations of every sub-step without their time terms,
///   N(u) u + B p = M f,   B^T u = 0,   u = g at the Dirichlet faces,
/// N(u) = nu L + K(u) with the case's stabilisation, p the kinematic pressure. These are the
/// equations a time-marching run satisfies at its fixed point, solved directly:
///
/// Picard (Oseen) defect correction. At the iterate (u_k, p_k) the defect
///   d_u = M f - N(u_k) u_k - B p_k  (zero at Dirichlet faces),   d_p = -B^T u_k
/// is corrected by an approximate solve of the Oseen system
///   [A  B; B^T  0] [du; dp] = [d_u; d_p],   A = alpha M + N(u_k)
/// (M the Burgers step's mass, lumped or consistent; alpha = 1 / pseudo_dt, 0 by default:
/// plain Picard), u_{k+1} = u_k + du, p_{k+1} = p_k + dp, until ||d|| <= abs_tol or
/// ||d|| <= rel_tol max(||d_0||, ||d_g||) (Euclidean over velocity and pressure), d_g the defect
/// of the data alone (u = g on the Dirichlet faces and 0 elsewhere, p = 0): a state that
/// already solves the equations (a second step, a restart) needs no iteration.
///
/// The Oseen solve: flexible GMRES (solvers/fgmres.hpp) to linear_rel_tol, right-
/// preconditioned by the block upper-triangular P = [A B; 0 -S~] (Elman, Silvester & Wathen,
/// "Finite Elements and Fast Iterative Solvers", 2nd ed., 2014, 9.2):
///   dp = -S~^-1 r_p,   du = A^-1 (r_u - B dp),
/// with A^-1 momentum_cycles fixed cycles of the momentum solver (the multigrid of the Burgers
/// step, the three components in one pass; 0: the solver with its own tolerance) and a
/// Cahouet-Chabard Schur complement approximation (Cahouet & Chabard 1988, Int. J. Numer.
/// Meth. Fluids 8)
///   S~^-1 = nu M_p^-1 + (alpha + 1 / k_s) S^-1,   M_p = diag(element volumes),
///   S = B^T M_L^-1 B  (the pressure solver of the projection),
/// where the convection of A is modelled like the mass term of a time step k_s: schur_dt, or
/// by default min_T h_T / |u_T| of the iterate (the CFL-1 step). Without that term
/// (S~^-1 = nu M_p^-1 alone, exact for Stokes) FGMRES stagnated on DFG level 1 at cell Reynolds
/// numbers near 10; with it each Oseen solve took 25-60 iterations to 1e-2 (docs/fluid.md).
/// With an exact S the
/// preconditioned operator has eigenvalues 1 and those of S_true S~^-1, so the GMRES
/// iterations depend on how well S~ approximates B^T A^-1 B (it degrades as the Reynolds
/// number grows).
#pragma once

#include <array>
#include <vector>

#include "fluid/burgers_step.hpp"
#include "fluid/projection.hpp"
#include "fluid/steady_control.hpp"
#include "solvers/iterative_solver.hpp"

namespace tumble::fluid {

/// Velocity components and pressure of the Oseen system (the FGMRES vectors).
struct OseenVector {
  std::array<Vector, 3> u;
  Vector p;
};

class SteadySolve {
 public:
  SteadySolve(const fem::FemHierarchy& fem, BurgersStep& burgers, Projection& projection,
              const SteadyControl& control, double nu);
  /// Solves in place: u holds the Dirichlet data on entry (kept), p is the initial pressure.
  /// force: the Q1~ interpolant of the body force, or null. Fills rep (nonlinear_* = the
  /// Picard iteration, momentum_iterations = momentum solver cycles, pressure = the FGMRES
  /// iterations summed over the Oseen solves, status converged when each reached its
  /// tolerance) and adds the phase times (assembly: matrices, defects and Oseen products;
  /// momentum: A^-1; pressure: S~^-1; update: the Krylov vector work).
  void solve(std::array<Vector, 3>& u, Vector& p, const std::array<Vector, 3>* force,
             SubStepReport& rep, FluidTimings& timings);

 private:
  /// y = [A B; B^T 0] x (velocity rows filtered at the Dirichlet faces, pressure rows by the
  /// Schur filter).
  void apply_oseen(const OseenVector& x, OseenVector& y);
  /// z = P^-1 r.
  void precondition(const OseenVector& r, OseenVector& z);
  /// The time scale k_s of the Schur approximation's S^-1 / k_s term: schur_dt, or min over
  /// elements of h_T / |u_T| for the iterate u.
  double schur_time(const std::array<Vector, 3>& u) const;
  /// ||defect|| of the data alone: u = the Dirichlet values on their faces and 0 elsewhere,
  /// p = 0, with the current matrices (the scale of the Picard tolerance).
  double data_defect(const std::array<Vector, 3>& u, const std::array<Vector, 3>* force);
  /// d = the nonlinear defect at (u, p); returns ||d||.
  double defect(const std::array<Vector, 3>& u, const Vector& p, const std::array<Vector, 3>* force,
                OseenVector& d);

  const fem::FemHierarchy* fem_;
  BurgersStep* burgers_;
  Projection* projection_;
  SteadyControl control_;
  double nu_;
  double alpha_;
  double schur_alpha_ = 0.0;                  ///< alpha + 1 / k_s of the current Picard iteration
  std::vector<OseenVector> basis_, precond_;  ///< FGMRES work
  OseenVector d_, delta_;
  Vector tmp_;                         ///< M x (defect)
  mutable std::vector<double> speed_;  ///< element speeds (schur_time)
  Vector c3_, d3_;                     ///< interleaved components for the momentum solver
  SubStepReport* rep_ = nullptr;
  FluidTimings* timings_ = nullptr;
  bool schur_ok_ = true;
};

}  // namespace tumble::fluid
