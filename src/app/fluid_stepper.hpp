/// FluidStepper: the fluid-only variant of the run loop's Stepper (stepper.hpp): the mesh
/// hierarchy and the fluid of the case (app/mesh_setup.hpp, app/fluid_setup.hpp), one
/// fluid::NavierStokes macro step per loop step (fluid.time.dt, or smaller under
/// fluid.time.cfl; the last step shortened to end at t_end), with the step checks of
/// fluid_step_checks.hpp (divergence, convergence, steady state by fluid.time.steady_tol).
#pragma once

#include <array>
#include <memory>

#include "app/fluid_setup.hpp"
#include "app/stepper.hpp"
#include "config/case_params.hpp"
#include "fluid/navier_stokes.hpp"
#include "fluid/wall_forces.hpp"
#include "mesh/mesh_hierarchy.hpp"

namespace tumble::app {

/// Per-step solver effort summed over the steps of a run (for the summary).
struct SolverEffort {
  double nonlinear = 0, momentum = 0, pressure = 0;  ///< summed counts
  void add(const StepFigures& f) {
    nonlinear += f.nonlinear;
    momentum += f.momentum;
    pressure += f.pressure;
  }
  /// "per step 6 nonlinear iterations, 18 multigrid cycles, 25 pressure iterations"
  std::string per_step(long steps) const;
};

/// The fluid of a case: the mesh hierarchy, the fluid case (setup, forces, probe points), the
/// located probes and, once make_solver() is called, the solver. Shared by the fluid-only and
/// the coupled stepper.
struct FluidModel {
  explicit FluidModel(const config::CaseParams& params);
  /// Builds the solver (assembles the level operators: the expensive part of the set-up).
  void make_solver();

  mesh::MeshHierarchy hierarchy;
  FluidCase fluid_case;
  std::unique_ptr<fluid::PressureProbes> probes;
  std::unique_ptr<fluid::NavierStokes> ns;
};

/// The outcome of a fluid macro step: the figures, the divergence reason (with the hint
/// `hint` for the user), what did not converge. `previous` / `previous_energy`: the velocity
/// and kinetic energy before the step.
StepOutcome check_fluid_step(const fluid::NavierStokes& ns, const fluid::StepReport& report,
                             const std::array<fluid::Vector, 3>& previous, double previous_energy,
                             const fluid::FluidSetup& setup, const char* hint);

class FluidStepper final : public Stepper {
 public:
  explicit FluidStepper(const config::CaseParams& params);

  const char* kind() const override { return "fluid"; }
  /// fluid.time.dt, uniform unless fluid.time.cfl limits it.
  double dt() const override { return params_.fluid->time.dt; }
  bool uniform() const override { return !params_.fluid->time.cfl; }
  bool shortens_last_step() const override { return true; }
  /// min(dt, the CFL step) with fluid.time.cfl, else dt.
  double next_step_size() const override;
  /// One macro step; diverged, not_converged and steady (fluid.time.steady_tol) as checked.
  StepOutcome advance(double h, double t_end) override;
  /// Levels, finest mesh, material, time scheme and step; the solver trees.
  void announce(const std::string& out_dir) const override;
  /// Step size, nonlinear / multigrid / pressure iterations and the divergence.
  std::string progress(const StepOutcome& last) const override;
  /// Seconds per step and the solver effort per step.
  std::string summary(long steps, double wall) const override;
  /// Assembly, momentum and pressure solves, projection update and the rest of the step.
  void add_timings(core::PhaseTimers& timers) const override;

 private:
  Parts parts() const override { return {nullptr, &fluid_, nullptr}; }

  FluidModel fluid_;
  SolverEffort effort_;
  double step_seconds_ = 0;
  std::array<fluid::Vector, 3> previous_;  ///< scratch: the velocity before a step
};

}  // namespace tumble::app
