/// run_case: the DEM-only time loop of a case; a fluid-only case (no [dem], a [fluid]) goes to
/// run_fluid_case (fluid_run.hpp), a coupled case ([dem] and [fluid]) to run_coupled_case
/// (coupled_run.hpp). The DEM loop:
///   set-up (or restart from a checkpoint) ->
///   [DEM step; CSV row and frame; checkpoint; progress] until t_end or a signal -> summary.
/// Output is written as the run goes, so an interrupted or killed run keeps its results; a
/// signal (SIGINT, SIGTERM) ends the run after a last row, frame and checkpoint.
#include "app/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "app/coupled_run.hpp"
#include "app/fluid_run.hpp"
#include "app/run_control.hpp"
#include "app/run_output.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"
#include "dem/dem_system.hpp"
#include "dem/particle_init.hpp"
#include "io/checkpoint_file.hpp"

namespace tumble::app {

namespace {

/// The progress line, at most every run.progress_interval wall seconds (and at the end).
class Progress {
 public:
  Progress(const config::CaseParams& p, bool quiet, std::size_t steps)
      : t_end_(p.run.t_end),
        interval_(p.run.progress_interval),
        quiet_(quiet),
        last_(core::wall_seconds()),
        last_steps_(steps) {}

  void report(const dem::DemSystem& system, bool last) {
    const double now = core::wall_seconds();
    if (quiet_ || (now - last_ < interval_ && !last)) return;
    const double rate =
        static_cast<double>(system.step_count() - last_steps_) / std::max(now - last_, 1e-9);
    const double remaining = (t_end_ - system.time()) / system.dt() / std::max(rate, 1e-9);
    const auto& st = system.statistics();
    fmt::print(stderr,
               "t = {:.6g} s ({:5.1f}%)  step {}  {:.3g} steps/s  ETA {}  contacts {}  "
               "max overlap/d {:.2e}  rebuilds {}\n",
               system.time(), 100.0 * system.time() / t_end_, system.step_count(), rate,
               hms(remaining), st.contacts, st.max_overlap_ratio, st.rebuilds);
    last_ = now;
    last_steps_ = system.step_count();
  }

 private:
  double t_end_, interval_;
  bool quiet_;
  double last_;
  std::size_t last_steps_;
};

/// Reads the checkpoint `file`, checks it against the case and restores it into `system`.
/// Throws core::InputError naming the file and the mismatch (tumble exits with status 2).
io::Checkpoint restore(dem::DemSystem& system, const std::string& file,
                       const config::CaseParams& params) {
  io::Checkpoint c = io::read_checkpoint(file);
  if (c.fluid)
    throw core::InputError(file, 0, "",
                           "this is the checkpoint of a coupled (fluid-particle) run; the case "
                           "is a DEM-only case");
  if (const std::string why = system.check_compatible(c.dem); !why.empty())
    throw core::InputError(
        file, 0, "",
        fmt::format("checkpoint does not fit the case '{}': {}", params.source_file, why));
  try {
    system.restore_state(c.dem);
  } catch (const core::Error& e) {
    throw core::InputError(file, 0, "", std::string("invalid checkpoint: ") + e.what());
  }
  if (c.case_name != params.run.name)
    core::log_warning("checkpoint {} was written by case '{}', this case is '{}'", file,
                      c.case_name, params.run.name);
  return c;
}

bool finished(const dem::DemSystem& system, const config::CaseParams& params) {
  return !(system.time() < params.run.t_end - 0.5 * system.dt());
}

}  // namespace

int run_case(const config::CaseParams& params, const RunOptions& options) {
  if (!params.has_dem && params.fluid) return run_fluid_case(params, options);
  if (params.coupled()) return run_coupled_case(params, options);
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const std::string out_dir =
      options.output_dir.empty() ? params.output.directory : options.output_dir;

  dem::DemSystem system(params.dem, dem::make_initial_particles(params));
  std::optional<io::Checkpoint> restart;
  if (!options.restart_file.empty()) restart = restore(system, options.restart_file, params);
  RunOutput output(params, out_dir, system, restart ? &*restart : nullptr);
  const SignalCatcher signals;

  core::log_info(
      "tumble: case '{}', {} particles, {} wall surfaces, dt = {:g} s, t_end = {:g} s,"
      " {} threads, output in {}",
      params.run.name, system.particles().size(), system.walls().size(), system.dt(),
      params.run.t_end, omp_get_max_threads(), out_dir);
  if (restart)
    core::log_info("restarted from {} at t = {:.9g} s (step {})", options.restart_file,
                   system.time(), system.step_count());

  core::PhaseTimers& timers = system.timers();
  const int t_output = timers.phase("output");
  const int t_checkpoint = timers.phase("checkpoint");
  auto write_output = [&](bool force) {
    core::ScopedPhase timer(timers, t_output);
    output.write_due(force);
  };
  auto write_checkpoint = [&] {
    core::ScopedPhase timer(timers, t_checkpoint);
    output.write_checkpoint();
  };
  const double wall_start = core::wall_seconds();
  const std::size_t first_step = system.step_count();
  Progress progress(params, options.quiet, first_step);

  if (!restart) write_output(true);  // the initial state (a restart has it already)
  int status = 0;
  while (!finished(system, params)) {
    system.step();
    const bool last = finished(system, params);
    write_output(last);
    if (output.checkpoint_due()) write_checkpoint();
    progress.report(system, last);
    if (const int sig = signals.caught()) {
      write_output(true);
      write_checkpoint();
      core::log_warning(
          "stopped by signal {} at t = {:.9g} s; output up to now is kept in {}; "
          "continue with --restart {}",
          sig, system.time(), out_dir,
          (std::filesystem::path(out_dir) / "checkpoint_latest.h5").string());
      status = 130;
      break;
    }
  }

  const double wall = core::wall_seconds() - wall_start;
  const std::size_t steps = system.step_count() - first_step;
  const double particle_steps =
      static_cast<double>(steps) * static_cast<double>(system.particles().size());
  std::string summary = fmt::format(
      "run summary: {} steps{}, {} particles, {:.3f} s wall, {:.1f} ns per particle-step, "
      "{} list rebuilds\n{}",
      steps, restart ? fmt::format(" (from step {})", first_step) : std::string(),
      system.particles().size(), wall, particle_steps > 0 ? 1e9 * wall / particle_steps : 0.0,
      system.statistics().rebuilds, timers.summary(wall));
  if (!options.quiet) fmt::print(stderr, "{}", summary);
  output.write_summary(summary);
  return status;
}

}  // namespace tumble::app
