/// DemStepper (dem_stepper.hpp).
#include "app/dem_stepper.hpp"

#include <fmt/format.h>
#include <omp.h>

#include "app/particle_checks.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "dem/particle_init.hpp"

namespace tumble::app {

DemStepper::DemStepper(const config::CaseParams& params)
    : Stepper(params),
      system_(std::make_unique<dem::DemSystem>(params.dem,
                                               dem::make_initial_particles(params.dem, params))) {}

StepOutcome DemStepper::advance(double /*h: always dem.dt*/, double t_end) {
  system_->step();
  system_->stamp_time(t_end);
  StepOutcome out;
  out.diverged = non_finite_particle(system_->particles());
  out.diverged_subject = "the DEM";
  if (out.diverged.empty())
    out.left_domain = particle_outside(system_->particles(), params_.dem.domain_min,
                                       params_.dem.domain_max, "dem.domain_min .. dem.domain_max");
  return out;
}

void DemStepper::announce(const std::string& out_dir) const {
  core::log_info(
      "tumble: case '{}', {} particles, {} wall surfaces, dt = {:g} s, t_end = {:g} s,"
      " {} threads, output in {}",
      params_.run.name, system_->particles().size(), system_->walls().size(), system_->dt(),
      params_.run.t_end, omp_get_max_threads(), out_dir);
}

std::string DemStepper::progress(const StepOutcome& /*last*/) const {
  const dem::DemStatistics& st = system_->statistics();
  return fmt::format("contacts {}  max overlap/d {:.2e}  rebuilds {}", st.contacts,
                     st.max_overlap_ratio, st.rebuilds);
}

std::string DemStepper::summary(long steps, double wall) const {
  const double particle_steps =
      static_cast<double>(steps) * static_cast<double>(system_->particles().size());
  return fmt::format(
      "{} particles, {:.1f} ns per particle-step, {} list rebuilds", system_->particles().size(),
      particle_steps > 0 ? 1e9 * wall / particle_steps : 0.0, system_->statistics().rebuilds);
}

void DemStepper::add_timings(core::PhaseTimers& timers) const {
  const core::PhaseTimers& dem_timers = system_->timers();
  for (std::size_t k = 0; k < dem_timers.names().size(); ++k)
    timers.add(timers.phase(dem_timers.names()[k]), dem_timers.seconds(static_cast<int>(k)));
}

}  // namespace tumble::app
