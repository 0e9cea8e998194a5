/// FluidParams: the validated [fluid] table of a case file (docs/case-file.md, section
/// "Fluid"): material (rho, mu), time discretisation (theta schemes of DESIGN.md section 2,
/// seed (P29); fixed or CFL-limited step, optional steady-state stop), stabilisation of the
/// convection, the fixed-point control of the Burgers step, boundary conditions by mesh
/// boundary part, the momentum and pressure solver tables, and the outputs (forces on parts
/// with optional coefficients c = 2 F / (rho U^2 A), pressure probes).
/// Plain data. The option enums are the modules' own (fluid::TimeScheme in
/// fluid/time_scheme.hpp, the fem::ConvectionOptions enums in fem/convection_options.hpp),
/// named here by their case-file spellings; the solver tables are read into the solvers
/// module's solvers::SolverConfig (SolverTableParams). src/app/fluid_setup.cpp maps part names
/// onto mesh part ids.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/vec3.hpp"
#include "fem/convection_options.hpp"
#include "fluid/linearisation.hpp"
#include "fluid/steady_control.hpp"
#include "fluid/time_scheme.hpp"
#include "solvers/solver_config.hpp"

namespace tumble::config {

enum class FluidBoundaryType { no_slip, moving_wall, inflow, outflow };
constexpr auto enum_names(FluidBoundaryType) {
  return core::in_order<FluidBoundaryType>({"no_slip", "moving_wall", "inflow", "outflow"});
}
enum class InflowProfile { constant, dfg, poiseuille_tube };
constexpr auto enum_names(InflowProfile) {
  return core::in_order<InflowProfile>({"constant", "dfg", "poiseuille_tube"});
}

/// [fluid.time]
struct FluidTimeParams {
  double dt = 0;  ///< macro step [s] > 0 (required)
  fluid::TimeScheme scheme = fluid::TimeScheme::fractional_step_theta;
  /// When set: every step is min(dt, NavierStokes::cfl_time_step(cfl)).
  std::optional<double> cfl;
  /// When set: the run stops once ||u^{n+1} - u^n|| / ||u^{n+1}|| < steady_tol.
  std::optional<double> steady_tol;
};

/// [fluid.stabilisation] (fem::ConvectionOptions)
struct FluidStabilisationParams {
  fem::ConvectionOptions::Stabilisation kind = fem::ConvectionOptions::Stabilisation::upwind;
  double delta_star = 0.1;    ///< streamline diffusion delta* >= 0 (0 = Galerkin)
  double upwind_theta = 1.0;  ///< Samarskij parameter of the upwind
  fem::ConvectionOptions::LocalH local_h = fem::ConvectionOptions::LocalH::ray;
  fem::ConvectionOptions::VelocityScale velocity_scale =
      fem::ConvectionOptions::VelocityScale::domain_max;
  /// Galerkin / streamline diffusion only (the upwind replaces the Galerkin term).
  fem::ConvectionOptions::Form form = fem::ConvectionOptions::Form::advective;
};

/// [fluid.nonlinear] (fluid::NonlinearControl)
struct FluidNonlinearParams {
  fluid::Linearisation method = fluid::Linearisation::defect_correction;
  double rel_tol = 1e-5;
  double abs_tol = 1e-12;
  int max_iter = 10;
  int min_iter = 1;
  double damping = 1.0;
};

/// One [[fluid.boundary]] table. The part name is checked against the mesh by the app layer.
struct FluidBoundaryParams {
  std::string part;
  FluidBoundaryType type = FluidBoundaryType::no_slip;
  InflowProfile profile = InflowProfile::constant;  ///< inflow only
  core::Vec3 velocity;                              ///< moving_wall; inflow "constant" [m/s]
  double u_max = 0;                    ///< inflow "dfg", "poiseuille_tube": peak velocity [m/s]
  double height = 0.41;                ///< inflow "dfg": channel height H [m]
  core::Vec3 corner;                   ///< inflow "dfg": lower channel corner [m]
  core::Vec3 axis_point;               ///< inflow "poiseuille_tube" [m]
  core::Vec3 axis_direction{0, 0, 1};  ///< inflow "poiseuille_tube" (flow direction)
  double radius = 0;                   ///< inflow "poiseuille_tube" [m]
  double ramp_time = 0;  ///< moving_wall, inflow: smooth start over this time [s]; 0 = none
  int line = 0;          ///< line of the [[fluid.boundary]] table
};

/// One [[fluid.force]] table: the force on a boundary part as CSV columns.
struct FluidForceParams {
  std::string name;  ///< column prefix (default: the part name)
  std::string part;
  /// Both or neither: coefficients c = 2 F / (rho U^2 A) are written too.
  std::optional<double> reference_velocity;  ///< U [m/s]
  std::optional<double> reference_area;      ///< A [m^2]
  int line = 0;
};

/// One [[fluid.probe]] table: the dynamic pressure at a point as a CSV column.
struct FluidProbeParams {
  std::string name;
  core::Vec3 position;
  int line = 0;
};

/// [fluid.momentum.solver] or [fluid.pressure.solver]: read and validated into the solvers
/// module's plain settings (config/solver_schema.hpp) when the case is loaded.
struct SolverTableParams {
  std::optional<solvers::SolverConfig> config;  ///< nullopt: table absent (solver default)
  std::string key_path;                         ///< "fluid.momentum.solver"
  std::string file;                             ///< the case file
  int line = 0;                                 ///< line of the table
  /// The table as the effective configuration writes it back: as given (keys sorted), its
  /// defaults not filled in (the effective solver trees go to solvers.txt).
  std::string written;
  bool present() const { return config.has_value(); }
};

struct FluidParams {
  double density = 0;        ///< rho [kg/m^3] > 0 (required)
  double viscosity = 0;      ///< dynamic viscosity mu [Pa s] > 0 (required)
  bool convection = true;    ///< false: Stokes (no convection term)
  bool lumped_mass = false;  ///< M_L instead of M in the Burgers step
  FluidTimeParams time;
  FluidStabilisationParams stabilisation;
  FluidNonlinearParams nonlinear;
  /// [fluid.steady] (scheme = "steady" only); `steady_given`: the table is in the file.
  fluid::SteadyControl steady;
  bool steady_given = false;
  std::vector<FluidBoundaryParams> boundaries;  ///< parts not listed: no-slip
  SolverTableParams momentum_solver;
  SolverTableParams pressure_solver;
  std::vector<FluidForceParams> forces;
  std::vector<FluidProbeParams> probes;
};

}  // namespace tumble::config
