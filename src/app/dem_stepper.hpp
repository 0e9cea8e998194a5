/// DemStepper: the DEM-only variant of the run loop's Stepper (stepper.hpp): the particles and
/// walls of the case (dem::make_initial_particles, dem::DemSystem), one DEM step of dem.dt per
/// loop step, checked for a non-finite state and for a particle leaving dem.domain_min/max.
#pragma once

#include <memory>

#include "app/stepper.hpp"
#include "config/case_params.hpp"
#include "dem/dem_system.hpp"

namespace tumble::app {

class DemStepper final : public Stepper {
 public:
  explicit DemStepper(const config::CaseParams& params);

  const char* kind() const override { return "dem"; }
  /// dem.dt: every step is one DEM step.
  double dt() const override { return system_->dt(); }
  /// One DEM step; diverged on a non-finite particle state, left_domain outside dem.domain.
  StepOutcome advance(double h, double t_end) override;
  /// Particles, wall surfaces, dt, t_end and threads.
  void announce(const std::string& out_dir) const override;
  /// Contacts, largest overlap / d and list rebuilds.
  std::string progress(const StepOutcome& last) const override;
  /// Nanoseconds per particle-step and list rebuilds.
  std::string summary(long steps, double wall) const override;
  /// The DemSystem's own phases (contacts, integration, neighbour lists).
  void add_timings(core::PhaseTimers& timers) const override;

 private:
  Parts parts() const override { return {system_.get(), nullptr, nullptr}; }

  std::unique_ptr<dem::DemSystem> system_;
};

}  // namespace tumble::app
