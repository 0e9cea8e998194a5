/// CoupledStepper: the coupled (fluid-particle) variant of the run loop's Stepper
/// (stepper.hpp): the mesh hierarchy, the fluid, the particles and the fictitious boundary
/// coupling of the case; one coupling::CoupledSystem::step per loop step (the only way a
/// coupled run advances: flags, constraints, fluid macro step, loads, DEM sub-steps), checked
/// as the fluid step (fluid_stepper.hpp) and for a particle leaving the mesh or dem.domain.
#pragma once

#include <array>
#include <memory>

#include "app/fluid_setup.hpp"
#include "app/fluid_stepper.hpp"
#include "app/stepper.hpp"
#include "config/case_params.hpp"
#include "coupling/coupled_step.hpp"
#include "dem/dem_system.hpp"
#include "fluid/navier_stokes.hpp"
#include "fluid/wall_forces.hpp"
#include "mesh/mesh_hierarchy.hpp"

namespace tumble::app {

/// The case's [coupling] table as the coupling module's settings.
coupling::CouplingSettings coupling_settings(const config::CouplingParams& c);

class CoupledStepper final : public Stepper {
 public:
  /// core::InputError (at the [mesh] line) when a particle does not lie inside the mesh's
  /// bounding box.
  explicit CoupledStepper(const config::CaseParams& params);

  const char* kind() const override { return "coupled"; }
  /// fluid.time.dt (the DEM sub-cycles within it).
  double dt() const override { return params_.fluid->time.dt; }
  /// One CoupledSystem::step; the fluid's checks plus particles leaving the domain or mesh.
  StepOutcome advance(double h, double t_end) override;
  /// Particles, walls, fluid mesh and material, both steps, the load method; the solver trees.
  void announce(const std::string& out_dir) const override;
  /// Fluid iterations and divergence, the largest particle speed and the contacts.
  std::string progress(const StepOutcome& last) const override;
  /// Seconds per step, the coupling's share of it and the solver effort per step.
  std::string summary(long steps, double wall) const override;
  /// Flags, constraints, the fluid's phases, loads and DEM.
  void add_timings(core::PhaseTimers& timers) const override;

 private:
  Parts parts() const override { return {dem_.get(), &fluid_, coupled_.get()}; }

  FluidModel fluid_;
  std::unique_ptr<dem::DemSystem> dem_;
  std::unique_ptr<coupling::CoupledSystem> coupled_;
  core::Vec3 mesh_lo_, mesh_hi_;  ///< bounding box of the finest level's vertices
  SolverEffort effort_;
  std::array<fluid::Vector, 3> previous_;
};

}  // namespace tumble::app
