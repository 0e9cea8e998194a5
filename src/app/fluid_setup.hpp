/// The fluid of a case: config::FluidParams ([fluid], docs/case-file.md section "Fluid") and
/// the mesh hierarchy -> fluid::FluidSetup for fluid::NavierStokes (DESIGN.md section 2):
/// boundary part names -> mesh part ids (parts not listed: no-slip), inflow profiles through
/// fluid/inflow_profiles.hpp (with the optional smooth start), the solver configurations read
/// by the schema (config/solver_schema.hpp; defaults fluid::default_momentum_solver() /
/// default_pressure_solver() for an absent table), force outputs (parts, coefficient scale
/// 2 / (rho U^2 A)) and pressure probes located on the finest level; and the fluid part of
/// the `tumble check` report.
/// Every error is a core::InputError naming the case file, the line and the key
/// ("fluid.boundary[1].part: unknown boundary part 'inlet'; the mesh's boundary parts are ...");
/// a bad solver key ("fluid.pressure.solver.preconditioner.smoother.omga: unknown key ...") is
/// already refused by config::load_case.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "config/case_params.hpp"
#include "fluid/navier_stokes.hpp"
#include "fluid/wall_forces.hpp"
#include "mesh/mesh_hierarchy.hpp"
#include "solvers/solver_factory.hpp"

namespace tumble::app {

/// A [[fluid.force]] entry resolved on the mesh.
struct FluidForceOutput {
  std::string name;
  fluid::Index part = 0;
  /// 2 / (rho U^2 A) when reference_velocity and reference_area are given: c = scale * F.
  std::optional<double> coefficient_scale;
};

/// Everything a fluid run needs besides the mesh.
struct FluidCase {
  fluid::FluidSetup setup;
  std::vector<FluidForceOutput> forces;
  std::vector<std::string> probe_names;
  std::vector<core::Vec3> probe_points;
};

/// The solver tables as solvers::SolverConfig (absent table: the fluid module's default).
solvers::SolverConfig momentum_solver_config(const config::FluidParams& f);
solvers::SolverConfig pressure_solver_config(const config::FluidParams& f);

/// params.fluid (which must be present) on the hierarchy's finest level. Throws
/// core::InputError (unknown part, force on an outflow part).
FluidCase make_fluid_case(const config::CaseParams& params, const mesh::MeshHierarchy& h);

/// The probes located on the finest level; a point outside the mesh is a core::InputError on
/// fluid.probe[i].position.
fluid::PressureProbes locate_probes(const config::CaseParams& params, const FluidCase& c,
                                    const mesh::MeshLevel& finest);

/// A configured solver tree for a hierarchy of `levels` levels, one line per solver in the
/// format of solvers::Solver::describe() (without assembling anything; `tumble check`).
/// `mean_filter`: the system carries a mean-value filter (the pressure of a closed domain), so
/// that an UMFPACK with automatic pinning is shown pinned, as the assembled tree shows it.
std::string describe_solver_config(const solvers::SolverConfig& c, int levels, int indent = 0,
                                   bool mean_filter = false);

/// The fluid part of `tumble check` beyond the settings (config::settings_summary): nu and the
/// equations, the condition of every boundary part of the mesh (ids, unlisted parts too),
/// forces, probes (with the element found), and both configured solver trees.
std::string fluid_report(const config::CaseParams& params, const FluidCase& c,
                         const mesh::MeshHierarchy& h, const std::string& indent = "  ");

}  // namespace tumble::app
