/// FluidStepper (fluid_stepper.hpp).
#include "app/fluid_stepper.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>

#include "app/fluid_state_io.hpp"
#include "app/fluid_step_checks.hpp"
#include "app/mesh_setup.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"

namespace tumble::app {

std::string SolverEffort::per_step(long steps) const {
  const double per = steps > 0 ? 1.0 / static_cast<double>(steps) : 0.0;
  return fmt::format(
      "per step {:.3g} nonlinear iterations, {:.3g} multigrid cycles, {:.3g} pressure iterations",
      nonlinear * per, momentum * per, pressure * per);
}

StepOutcome check_fluid_step(const fluid::NavierStokes& ns, const fluid::StepReport& report,
                             const std::array<fluid::Vector, 3>& previous, double previous_energy,
                             const fluid::FluidSetup& setup, const char* hint) {
  StepOutcome out;
  out.figures = figures(report, relative_change(ns.velocity(), previous));
  out.diverged = divergence_reason(report, ns.kinetic_energy(), previous_energy);
  if (!out.diverged.empty()) {
    out.diverged_subject = "the fluid solver";
    out.hint = hint;
  } else if (!out.figures.ok)
    out.not_converged = not_converged(report, setup);
  return out;
}

FluidModel::FluidModel(const config::CaseParams& params)
    : hierarchy(build_mesh_hierarchy(params)), fluid_case(make_fluid_case(params, hierarchy)) {
  if (!fluid_case.probe_points.empty())
    probes = std::make_unique<fluid::PressureProbes>(
        locate_probes(params, fluid_case, hierarchy.finest()));
}

void FluidModel::make_solver() {
  ns = std::make_unique<fluid::NavierStokes>(hierarchy, fluid_case.setup);
}

FluidStepper::FluidStepper(const config::CaseParams& params) : Stepper(params), fluid_(params) {
  fluid_.make_solver();
}

double FluidStepper::next_step_size() const {
  const double dt = params_.fluid->time.dt;
  const auto& cfl = params_.fluid->time.cfl;
  return cfl ? std::min(dt, fluid_.ns->cfl_time_step(*cfl)) : dt;
}

StepOutcome FluidStepper::advance(double h, double t_end) {
  previous_ = fluid_.ns->velocity();
  const double previous_energy = fluid_.ns->kinetic_energy();
  const double start = core::wall_seconds();
  const fluid::StepReport report = fluid_.ns->step(h, t_end);
  step_seconds_ += core::wall_seconds() - start;
  StepOutcome out =
      check_fluid_step(*fluid_.ns, report, previous_, previous_energy, fluid_.fluid_case.setup,
                       "Try a smaller fluid.time.dt, a CFL limit (fluid.time.cfl), a stabilisation "
                       "(fluid.stabilisation) or other solver settings (fluid.momentum.solver, "
                       "fluid.pressure.solver)");
  effort_.add(out.figures);
  const auto& tol = params_.fluid->time.steady_tol;
  if (out.diverged.empty() && tol && out.figures.velocity_change < *tol)
    out.steady = fmt::format("steady state: relative velocity change {:.3e} < steady_tol {:g}",
                             out.figures.velocity_change, *tol);
  return out;
}

void FluidStepper::announce(const std::string& out_dir) const {
  const config::FluidParams& fp = *params_.fluid;
  const mesh::MeshLevel& finest = fluid_.hierarchy.finest();
  core::log_info(
      "tumble: fluid case '{}', {} levels, finest {} elements / {} faces ({} unknowns), "
      "rho = {:g} kg/m^3, mu = {:g} Pa s, {}, dt = {:g} s{}, t_end = {:g} s, {} threads, "
      "output in {}",
      params_.run.name, fluid_.hierarchy.num_levels(), finest.num_elements(), finest.num_faces(),
      3LL * finest.num_faces() + finest.num_elements(), fp.density, fp.viscosity,
      fluid::to_string(fluid_.fluid_case.setup.scheme), fp.time.dt,
      fp.time.cfl ? fmt::format(" (CFL {:g})", *fp.time.cfl) : "", params_.run.t_end,
      omp_get_max_threads(), out_dir);
  core::log_info("solver trees (also in {}/solvers.txt):\n{}", out_dir, fluid_.ns->describe());
}

std::string FluidStepper::progress(const StepOutcome& last) const {
  const StepFigures& s = last.figures;
  return fmt::format("dt {:.3g} s  nonlinear {}  MG {}  pressure {}  div {:.2e}", s.dt, s.nonlinear,
                     s.momentum, s.pressure, s.divergence);
}

std::string FluidStepper::summary(long steps, double /*wall*/) const {
  const mesh::MeshLevel& finest = fluid_.hierarchy.finest();
  return fmt::format("{} elements / {} faces on the finest of {} levels, {:.4g} s per step; {}",
                     finest.num_elements(), finest.num_faces(), fluid_.hierarchy.num_levels(),
                     steps > 0 ? step_seconds_ / static_cast<double>(steps) : 0.0,
                     effort_.per_step(steps));
}

void FluidStepper::add_timings(core::PhaseTimers& timers) const {
  const fluid::FluidTimings& ft = fluid_.ns->timings();
  timers.add(timers.phase("assembly"), ft.assembly);
  timers.add(timers.phase("momentum solves"), ft.momentum);
  timers.add(timers.phase("pressure solves"), ft.pressure);
  timers.add(timers.phase("projection update"), ft.update);
  timers.add(timers.phase("step, rest"),
             std::max(0.0, step_seconds_ - ft.assembly - ft.momentum - ft.pressure - ft.update));
}

}  // namespace tumble::app
