/// run_fluid_case: the fluid-only time loop (fluid_run.hpp):
///   mesh + setup, or restart from a checkpoint (errors before any output) -> output folder
///   (FluidRunOutput) -> row and frame at t = 0 (not after a restart) ->
///   [step; checks; row; frame; checkpoint; progress; signal / steady / t_end] -> summary.
/// Output is written as the run goes (every CSV row flushed), so an interrupted or killed run
/// keeps its results.
#include "app/fluid_run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "app/fluid_run_output.hpp"
#include "app/fluid_setup.hpp"
#include "app/fluid_step_checks.hpp"
#include "app/mesh_setup.hpp"
#include "app/run_control.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"
#include "fluid/navier_stokes.hpp"
#include "fluid/wall_forces.hpp"

namespace tumble::app {

namespace {

/// The progress line, at most every run.progress_interval wall seconds (and at the end).
class Progress {
 public:
  Progress(const config::CaseParams& p, bool quiet, const fluid::NavierStokes& ns)
      : t_end_(p.run.t_end),
        interval_(p.run.progress_interval),
        quiet_(quiet),
        last_(core::wall_seconds()),
        last_step_(ns.step_count()),
        last_time_(ns.time()) {}

  void report(const fluid::NavierStokes& ns, long step, const StepFigures& s, bool last) {
    const double now = core::wall_seconds();
    if (quiet_ || (now - last_ < interval_ && !last)) return;
    const double wall = std::max(now - last_, 1e-9);
    const double rate = static_cast<double>(step - last_step_) / wall;
    const double sim_rate = (ns.time() - last_time_) / wall;  // simulated s per wall s
    fmt::print(stderr,
               "t = {:.6g} s ({:5.1f}%)  step {}  dt {:.3g} s  {:.3g} steps/s  ETA {}  "
               "nonlinear {}  MG {}  pressure {}  div {:.2e}\n",
               ns.time(), 100.0 * ns.time() / t_end_, step, s.dt, rate,
               hms(sim_rate > 0 ? (t_end_ - ns.time()) / sim_rate : -1.0), s.nonlinear, s.momentum,
               s.pressure, s.divergence);
    last_ = now;
    last_step_ = step;
    last_time_ = ns.time();
  }

 private:
  double t_end_, interval_;
  bool quiet_;
  double last_;
  long last_step_;
  double last_time_;
};

}  // namespace

int run_fluid_case(const config::CaseParams& params, const RunOptions& options) {
  if (!params.fluid || !params.mesh)
    throw core::InputError(params.source_file, 0, "fluid", "the case has no [fluid] and [mesh]");
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const config::FluidParams& fp = *params.fluid;
  const std::string out_dir =
      options.output_dir.empty() ? params.output.directory : options.output_dir;
  core::PhaseTimers timers;
  const double wall_start = core::wall_seconds();

  // Set-up and restart: every case or checkpoint error is found here, before anything is
  // written.
  const int t_setup = timers.phase("setup");
  const double setup_start = core::wall_seconds();
  const mesh::MeshHierarchy hierarchy = build_mesh_hierarchy(params);
  FluidCase fc = make_fluid_case(params, hierarchy);
  const mesh::MeshLevel& finest = hierarchy.finest();
  std::unique_ptr<fluid::PressureProbes> probes;
  if (!fc.probe_points.empty())
    probes = std::make_unique<fluid::PressureProbes>(locate_probes(params, fc, finest));
  fluid::NavierStokes ns(hierarchy, fc.setup);
  std::optional<io::FluidRunCheckpoint> restart;
  if (!options.restart_file.empty())
    restart = restore_fluid_run(ns, options.restart_file, params);
  timers.add(t_setup, core::wall_seconds() - setup_start);

  FluidRunOutput output(params, out_dir, fc, ns, probes.get(), restart ? &*restart : nullptr);
  const SignalCatcher signals;

  core::log_info(
      "tumble: fluid case '{}', {} levels, finest {} elements / {} faces ({} unknowns), "
      "rho = {:g} kg/m^3, mu = {:g} Pa s, {}, dt = {:g} s{}, t_end = {:g} s, {} threads, "
      "output in {}",
      params.run.name, hierarchy.num_levels(), finest.num_elements(), finest.num_faces(),
      3LL * finest.num_faces() + finest.num_elements(), fp.density, fp.viscosity,
      fluid::to_string(fc.setup.scheme), fp.time.dt,
      fp.time.cfl ? fmt::format(" (CFL {:g})", *fp.time.cfl) : "", params.run.t_end,
      omp_get_max_threads(), out_dir);
  core::log_info("solver trees (also in {}):\n{}", (output.directory() / "solvers.txt").string(),
                 ns.describe());
  if (restart)
    core::log_info("restarted from {} at t = {:.9g} s (step {})", options.restart_file, ns.time(),
                   ns.step_count());

  const int t_diag = timers.phase("forces, probes, rows");
  const int t_frames = timers.phase("frames");
  const int t_checkpoint = timers.phase("checkpoint");
  StepFigures last;
  auto write_row = [&] {
    core::ScopedPhase t(timers, t_diag);
    output.write_row(last);
  };
  auto write_frame = [&] {
    core::ScopedPhase t(timers, t_frames);
    output.write_frame();
  };
  auto write_checkpoint = [&] {
    core::ScopedPhase t(timers, t_checkpoint);
    output.write_checkpoint();
  };
  if (!restart) {  // the initial state (a restart has it already)
    write_row();
    write_frame();
  }

  const double t_end = params.run.t_end, dt = fp.time.dt;
  const double t_tol = 1e-9 * dt;  // round-off of the accumulated time
  Progress progress(params, options.quiet, ns);
  std::array<fluid::Vector, 3> previous;
  const long first_step = ns.step_count();
  long warnings = 0;
  double nonlinear_total = 0, momentum_total = 0, pressure_total = 0;  // summed counts
  double step_seconds = 0;
  int status = 0;
  std::string stop_reason = "reached t_end";
  while (ns.time() < t_end - t_tol) {
    double h = dt;
    if (fp.time.cfl) h = std::min(h, ns.cfl_time_step(*fp.time.cfl));
    // The last step ends at t_end; a remainder equal to h up to round-off keeps h exactly.
    if (t_end - ns.time() < h * (1.0 - 1e-9)) h = t_end - ns.time();
    previous = ns.velocity();
    const double previous_energy = ns.kinetic_energy();
    const double step_start = core::wall_seconds();
    const fluid::StepReport report = ns.step(h);
    step_seconds += core::wall_seconds() - step_start;
    const long step = ns.step_count();
    last = figures(report, relative_change(ns.velocity(), previous));
    nonlinear_total += last.nonlinear;
    momentum_total += last.momentum;
    pressure_total += last.pressure;

    if (const std::string why = divergence_reason(report, ns.kinetic_energy(), previous_energy);
        !why.empty()) {
      write_row();  // no checkpoint of a diverged state
      core::log_error(
          "the fluid solver diverged in step {} (t = {:.9g} s, dt = {:g} s): {}; "
          "the output up to now is kept in {}. Try a smaller fluid.time.dt, a CFL "
          "limit (fluid.time.cfl), a stabilisation (fluid.stabilisation) or other "
          "solver settings (fluid.momentum.solver, fluid.pressure.solver)",
          step, ns.time(), h, why, out_dir);
      status = kExitDiverged;
      stop_reason = "diverged";
      break;
    }
    if (!last.ok && ++warnings <= 10)
      core::log_warning("fluid step {} (t = {:.9g} s) did not converge:{}{}", step, ns.time(),
                        not_converged(report, fc.setup),
                        warnings == 10 ? " (further such warnings are not shown; their count "
                                         "is in the summary)"
                                       : "");
    const bool steady = fp.time.steady_tol && last.velocity_change < *fp.time.steady_tol;
    const int sig = signals.caught();
    const bool end = !(ns.time() < t_end - t_tol) || steady || sig != 0;
    // Each schedule is asked first, so that it advances past this step's time in any case.
    if (output.row_due(h) || end) write_row();
    if (output.has_frames() && (output.frame_due(h) || end)) write_frame();
    if (output.checkpoint_due(h) || sig != 0) write_checkpoint();
    progress.report(ns, step, last, end);
    if (sig) {
      core::log_warning(
          "stopped by signal {} at t = {:.9g} s (step {}); the output up to now is kept in {}; "
          "continue with --restart {}",
          sig, ns.time(), step, out_dir, output.latest_checkpoint().string());
      status = 130;
      stop_reason = fmt::format("stopped by signal {}", sig);
      break;
    }
    if (steady) {
      stop_reason = fmt::format("steady state: relative velocity change {:.3e} < steady_tol {:g}",
                                last.velocity_change, *fp.time.steady_tol);
      core::log_info("{} at t = {:.9g} s (step {})", stop_reason, ns.time(), step);
      break;
    }
  }

  const fluid::FluidTimings& ft = ns.timings();
  timers.add(timers.phase("assembly"), ft.assembly);
  timers.add(timers.phase("momentum solves"), ft.momentum);
  timers.add(timers.phase("pressure solves"), ft.pressure);
  timers.add(timers.phase("projection update"), ft.update);
  timers.add(timers.phase("step, rest"),
             std::max(0.0, step_seconds - ft.assembly - ft.momentum - ft.pressure - ft.update));
  const double wall = core::wall_seconds() - wall_start;
  const long steps = ns.step_count() - first_step;
  const double per = steps > 0 ? 1.0 / static_cast<double>(steps) : 0.0;
  const std::string summary = fmt::format(
      "fluid run summary: {} steps{} to t = {:.9g} s ({}), {} elements / {} faces on the "
      "finest of {} levels, {:.3f} s wall, {:.4g} s per step; per step {:.3g} nonlinear "
      "iterations, {:.3g} multigrid cycles, {:.3g} pressure iterations; {} steps not converged; "
      "{} CSV rows, {} frames\n{}",
      steps, restart ? fmt::format(" (from step {})", first_step) : std::string(), ns.time(),
      stop_reason, finest.num_elements(), finest.num_faces(), hierarchy.num_levels(), wall,
      step_seconds * per, nonlinear_total * per, momentum_total * per, pressure_total * per,
      warnings, output.rows(), output.frames(), timers.summary(wall));
  if (!options.quiet) fmt::print(stderr, "{}", summary);
  output.write_summary(summary);
  return status;
}

}  // namespace tumble::app
