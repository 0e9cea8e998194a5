/// NavierStokes: the incompressible Navier-Stokes solver of DESIGN.md section 2 and seed
/// (P1)-(P2), section 5.1: Q1~/Q0 on a MeshHierarchy, a one-step theta scheme per macro step
/// (time_scheme.hpp; fractional-step theta by default) and in every sub-step Turek's
/// discrete projection (PP3D):
///   1. Burgers step: [M + implicit K N(u~)] u~ = rhs - fraction K B p^n, N(u) = nu L + K(u)
///      (convection with the stabilisation of FluidSetup::convection), Dirichlet rows for the
///      boundary data; the nonlinearity by fixed-point defect correction (tolerance and
///      iteration limit of NonlinearControl) or linearised about an extrapolated velocity
///      (Linearisation::extrapolated), every linear solve by geometric multigrid on the
///      hierarchy with the operator re-assembled on every level (the convecting velocity
///      restricted level by level), the three velocity components sharing one matrix;
///   2. pressure Poisson (B^T M_L^-1 B) q = (1 / (fraction K)) B^T u~ by MG-preconditioned CG
///      (closed domain: mean-zero pressure);
///   3. update u = u~ - fraction K M_L^-1 B q (not at Dirichlet faces), p = p^n + q.
/// TimeScheme::steady replaces the sub-steps: each step solves the steady equations for the
/// data at its end time (steady_solve.hpp, a Picard iteration with FGMRES on the Oseen system).
/// Units: velocity [m/s]; the solver works with the kinematic pressure p / rho internally and
/// reports the dynamic pressure p [Pa] = rho * (kinematic pressure). No gravity in the fluid.
/// The whole macro step is visible in step() (navier_stokes.cpp).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fem/convection.hpp"
#include "fem/fem_hierarchy.hpp"
#include "fluid/boundary_conditions.hpp"
#include "fluid/face_constraints.hpp"
#include "fluid/linearisation.hpp"
#include "fluid/steady_control.hpp"
#include "fluid/time_scheme.hpp"
#include "mesh/mesh_hierarchy.hpp"
#include "solvers/solver_factory.hpp"

namespace tumble::fluid {

/// Nonlinear iteration of the Burgers step.
struct NonlinearControl {
  Linearisation method = Linearisation::defect_correction;
  double rel_tol = 1e-5;   ///< ||defect|| <= rel_tol * ||initial defect||
  double abs_tol = 1e-12;  ///< or ||defect|| <= abs_tol (Euclidean over the three components)
  int max_iter = 10;       ///< more iterations without convergence: the sub-step reports it
  int min_iter = 1;
  double damping = 1.0;  ///< u += damping * correction
};

struct FluidSetup {
  double density = 1.0;    ///< rho_f [kg/m^3] > 0
  double viscosity = 1.0;  ///< dynamic viscosity mu [Pa s] > 0 (nu = mu / rho)
  TimeScheme scheme = TimeScheme::fractional_step_theta;
  /// Stabilisation of K(u): kind, delta*, upwind theta (the viscosity field is set to nu by the
  /// solver). Stabilisation::none = Galerkin.
  fem::ConvectionOptions convection;
  bool convection_enabled = true;  ///< false: Stokes (N = nu L)
  /// M_L instead of M in the Burgers step (default, as in PP3D's discrete projection): with
  /// the consistent M the projection leaves an O(k h^s) splitting error and the theta scheme and
  /// Crank-Nicolson lose their clean second order in time (docs/fluid.md); lumped, the orders
  /// are 2.0 and the spatial error changes by about 0.1 %.
  bool lumped_mass = true;
  std::vector<VelocityBoundary> boundaries;  ///< parts not listed: no-slip
  /// Body force per unit mass [m/s^2] f(x, t) (manufactured solutions; empty = none).
  VelocityField body_force;
  NonlinearControl nonlinear;
  /// TimeScheme::steady: the Picard iteration and its Oseen solves (steady_solve.hpp).
  SteadyControl steady;
  /// Momentum (Burgers) solver per velocity component and pressure Poisson solver. Defaults
  /// (default_momentum_solver(), default_pressure_solver()) are documented in docs/fluid.md;
  /// a config with an empty key_path (the default-constructed SolverConfig) means the default.
  solvers::SolverConfig momentum_solver;
  solvers::SolverConfig pressure_solver;
};

solvers::SolverConfig default_momentum_solver();
solvers::SolverConfig default_pressure_solver();

/// What one sub-step did.
struct SubStepReport {
  double time = 0.0;  ///< time at the end of the sub-step
  int nonlinear_iterations = 0;
  bool nonlinear_converged = false;
  double nonlinear_initial = 0.0;  ///< ||defect|| before the first correction
  double nonlinear_final = 0.0;
  int momentum_iterations = 0;    ///< multigrid cycles summed over components and iterations
  bool momentum_ok = true;        ///< every momentum solve reported ok()
  solvers::SolveReport pressure;  ///< the pressure Poisson solve
  double divergence = 0.0;        ///< ||B^T u|| (Euclidean, per volume) after the projection
};

struct StepReport {
  double time = 0.0;  ///< time at the end of the macro step
  double dt = 0.0;
  std::vector<SubStepReport> sub_steps;
  /// Every nonlinear iteration converged and every linear solve reported ok().
  bool ok() const;
  int nonlinear_iterations() const;  ///< summed over sub-steps
  int momentum_iterations() const;
  int pressure_iterations() const;
  double max_divergence() const;
};

/// Wall time of the phases of step() [s], accumulated since construction.
struct FluidTimings {
  double assembly = 0.0;  ///< Burgers matrices on all levels, right-hand sides, defects
  double momentum = 0.0;  ///< multigrid solves of the Burgers step
  double pressure = 0.0;  ///< the pressure Poisson solves
  double update = 0.0;    ///< projection update, boundary data
};

/// The complete state of the solver between macro steps, for checkpoints: restore_state() of
/// it into a solver built on the same mesh with the same setup continues bit for bit as the
/// saved solver would (every linear solve starts from zero and every matrix is re-assembled
/// from this state, so nothing else carries over from one macro step to the next).
struct FluidState {
  double time = 0.0;
  long steps = 0;                  ///< macro steps done (step_count())
  double last_dt = 0.0;            ///< size of the last macro step; 0: none yet
  std::array<Vector, 3> velocity;  ///< finest-level face values [m/s]
  Vector kinematic_pressure;       ///< p / rho per finest-level element [m^2/s^2]
  /// Velocity at the start of the last macro step (the time term of momentum_residual());
  /// empty when last_dt = 0.
  std::array<Vector, 3> previous_velocity;
};

class NavierStokes {
 public:
  /// Assembles the level operators (FemHierarchy with the Dirichlet parts of the setup) and
  /// builds the solver trees. Starts at rest (u = 0 with the boundary data at t = 0, p = 0).
  /// Throws core::Error for an unknown boundary part or invalid settings.
  NavierStokes(const mesh::MeshHierarchy& mesh, FluidSetup setup);
  ~NavierStokes();

  /// Initial state: the Q1~ interpolant of u0 at time t0 (boundary data at t0 then imposed),
  /// pressure zero.
  void set_initial(const VelocityField& u0, double t0);
  /// Sets the state directly (restart from a checkpoint; verification tests that start from
  /// an exact pressure): finest-level velocity face values, kinematic pressure p / rho per
  /// element, time. The boundary data at t are imposed on u.
  void set_state(const std::array<Vector, 3>& u, const Vector& kinematic_pressure, double t);
  /// One macro step of size dt (all sub-steps of the scheme). The sub-steps take their times
  /// from the step's start time t and their fractions of dt; with `t_end` (the run clock's
  /// time of the step's end, app/run_clock.hpp) the last sub-step ends exactly at t_end instead
  /// of at the running sum, so that the fluid, the particles and every output carry the same
  /// time stamp for the same instant. t_end must lie within max(1e-9 dt, 1e-12 t_end) of t + dt
  /// (core::Error otherwise); it moves the time by round-off only, never the step's weights.
  StepReport step(double dt, std::optional<double> t_end = std::nullopt);

  /// Extra Dirichlet faces for the following steps (the fictitious boundary's rigid-body
  /// velocities, face_constraints.hpp), one entry per multigrid level (coarsest first; as many
  /// as the mesh has levels), replacing the previous ones; an empty vector of levels removes
  /// all. The finest level's values are imposed on u at the start of every sub-step, after the
  /// boundary data; faces on Dirichlet boundary parts keep their boundary values. When the
  /// faces of some level changed, S, its filters and the pressure solver are updated and the
  /// Burgers matrices get the unit rows at their next assembly (same faces: values only). The
  /// current u is left as it is (the next sub-step imposes). core::Error for a wrong number of
  /// levels, a face out of range, or value vectors whose size differs from the finest level's face
  /// count.
  void set_constraints(const std::vector<FaceConstraints>& levels);

  double time() const;
  /// Velocity face values (three components) on the finest level.
  const std::array<Vector, 3>& velocity() const;
  /// Dynamic pressure [Pa] per finest-level element.
  Vector pressure() const;
  /// Kinematic pressure p / rho per element (the solver's unknown).
  const Vector& kinematic_pressure() const;
  /// B^T u per element (the discrete divergence, [m^3/s]).
  Vector divergence() const;
  /// Kinetic energy (rho/2) int |u|^2 with the lumped mass [J].
  double kinetic_energy() const;
  /// Largest stable step for a CFL number: cfl * min over elements of h_T / |u_T| (infinity
  /// when the fluid is at rest).
  double cfl_time_step(double cfl) const;

  /// Momentum residual of the last macro step with the current state, per face and component,
  /// without Dirichlet filtering (for the volume-integral force of wall_forces.hpp):
  ///   r = M (u - u_prev) / dt + nu L u + K(u) u + B p_kin - M f
  /// (kinematic: multiply by rho for a force density). Zero time term before the first step.
  std::array<Vector, 3> momentum_residual() const;
  /// Element parts of momentum_residual(): out[k][c][i] is element elements[k]'s contribution
  /// to r_c at its local face i (mesh_types.hpp), i.e. the weak residual on that element
  /// tested with the face's basis function; summed over the two elements of a face they give
  /// momentum_residual() there to round-off. Used for the consistent tractions of the
  /// fictitious boundary (coupling/hydrodynamic_loads.hpp). core::Error for an element out of
  /// range or a degenerate one.
  using ElementRows = std::array<std::array<double, 6>, 3>;
  void element_momentum_residual(std::span<const Index> elements,
                                 std::vector<ElementRows>& out) const;

  /// Macro steps done since construction, set_initial() or set_state() (which reset it to 0),
  /// or as restored by restore_state().
  long step_count() const;
  /// Size of the last macro step (0 before the first, and after set_initial()/set_state()).
  double last_step_size() const;
  /// The state for a checkpoint (copies).
  FluidState save_state() const;
  /// Restores a saved state exactly (no boundary data re-imposed: the saved velocity holds the
  /// data at its time); the boundary data are evaluated at state.time for the next step.
  /// Throws core::Error when a vector size does not match the finest level, the time or
  /// last_dt is not finite, last_dt < 0, steps < 0, or the previous velocity is missing although
  /// last_dt > 0.
  void restore_state(const FluidState& state);

  const FluidSetup& setup() const;
  const fem::FemHierarchy& fem() const;
  const mesh::MeshHierarchy& mesh() const;
  /// The effective momentum and pressure solver trees (printed at start-up).
  std::string describe() const;
  const FluidTimings& timings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tumble::fluid
