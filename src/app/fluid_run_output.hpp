/// FluidRunOutput: what a fluid-only run (fluid_run.hpp) writes into its output folder as it
/// goes, and its checkpoints: case.effective.toml, solvers.txt, fluid.csv (one row per
/// output.series_interval, flushed per row) and fluid.xdmf + frames (every
/// output.frame_interval) by FluidSeries and FluidFrames (fluid_output_files.hpp),
/// checkpoints every run.checkpoint_interval of simulated time (and whenever the run asks for
/// one, e.g. at a signal) in the layout of io/fluid_run_checkpoint.hpp, summary.txt. It owns the
/// output schedules (rows, frames, checkpoints at whole multiples of their intervals, counted so
/// that they do not drift), so that a checkpoint records them and a restarted run continues the
/// same schedule, the same files (rows and frames after the checkpoint time dropped) and the
/// same frame numbering, as the DEM run's RunOutput (run_output.hpp) does.
/// restore_fluid_run(): reads a checkpoint, checks that it fits the case (mesh signature, time
/// stepping) and restores the solver (fluid::NavierStokes::restore_state), bit for bit.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/fluid_output_files.hpp"
#include "app/output_schedule.hpp"
#include "app/fluid_setup.hpp"
#include "config/case_params.hpp"
#include "fluid/navier_stokes.hpp"
#include "fluid/wall_forces.hpp"
#include "io/csv_writers.hpp"
#include "io/fluid_frame_writer.hpp"
#include "io/fluid_run_checkpoint.hpp"

namespace tumble::app {

/// The solver's state (NavierStokes::save_state()) with the signature of its mesh, as a
/// checkpoint stores it, and back (for NavierStokes::restore_state()).
io::FluidCheckpoint fluid_checkpoint(const fluid::NavierStokes& ns);
fluid::FluidState fluid_state(const io::FluidCheckpoint& c);

/// The case's [fluid.time] step rules as a checkpoint records them.
io::FluidTimeStepping fluid_time_stepping(const config::CaseParams& params);

/// Reads the checkpoint `file`, checks it against the case and the solver's mesh and restores
/// it into `ns`. Throws core::InputError naming the file and the problem (tumble exits with
/// status 2): a missing, non-HDF5 or invalid file, a DEM checkpoint, "checkpoint does not fit
/// the case 'CASE': it was written for another mesh: ..." or "...: time step fluid.time.dt
/// differs: ...". Warns when the checkpoint was written by a case of another run.name.
io::FluidRunCheckpoint restore_fluid_run(fluid::NavierStokes& ns, const std::string& file,
                                         const config::CaseParams& params);

class FluidRunOutput {
 public:
  /// Output of a new run (resume == nullptr: files created afresh), or the continuation of the
  /// run that wrote the checkpoint `resume`. `ns` and `probes` (may be null) are read at every
  /// write and must outlive this object. Throws core::Error when an existing file cannot be
  /// resumed (another CSV header or mesh) or on I/O failure.
  FluidRunOutput(const config::CaseParams& params, const std::filesystem::path& directory,
                 const FluidCase& fc, const fluid::NavierStokes& ns,
                 const fluid::PressureProbes* probes,
                 const io::FluidRunCheckpoint* resume = nullptr);
  ~FluidRunOutput();

  /// Whether a row / frame / checkpoint is due at the solver's time after a step of size h;
  /// each is true once per crossing of a multiple of its interval (rows: every step when
  /// output.series_interval = 0; frames and checkpoints: never when their interval is 0).
  bool row_due(double h);
  bool frame_due(double h);
  bool checkpoint_due(double h);

  /// Appends the row of the solver's current state with the figures of the last step.
  void write_row(const StepFigures& s);
  /// Writes a frame (when output.frame_interval > 0; nothing otherwise).
  void write_frame();
  /// Writes a checkpoint of the solver and of the output schedule and returns its path; does
  /// nothing (returns an empty path) when one was already written at this step.
  std::filesystem::path write_checkpoint();
  void write_summary(const std::string& text);

  bool has_frames() const { return frames_ != nullptr; }
  std::size_t rows() const;    ///< rows of fluid.csv (kept ones included)
  std::size_t frames() const;  ///< frames in fluid.xdmf (kept ones included)
  const std::filesystem::path& directory() const { return directory_; }
  std::filesystem::path latest_checkpoint() const { return checkpoints_.latest_path(); }

 private:

  const fluid::NavierStokes& ns_;
  const fluid::PressureProbes* probes_;
  std::string case_name_;
  io::FluidTimeStepping stepping_;
  std::filesystem::path directory_;
  OutputSchedule series_schedule_, frame_schedule_, checkpoint_schedule_;
  std::unique_ptr<FluidSeries> series_;
  std::unique_ptr<FluidFrames> frames_;
  io::FluidRunCheckpointWriter checkpoints_;
  std::int64_t next_checkpoint_index_ = 0;
  long last_checkpoint_step_ = -1;
  /// Frame count recorded when this run writes no frames (kept from the checkpoint resumed).
  std::int64_t frame_count_without_frames_ = 0;
};

}  // namespace tumble::app
