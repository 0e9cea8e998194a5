/// RunOutput: everything a run writes into its output folder, as it goes: the effective
/// configuration, the wall geometry (once), particle frames (XDMF + HDF5), the CSV time
/// series (global figures and tracked particles), checkpoints (io/checkpoint_file.hpp) and the
/// final timing summary. It owns the output schedules (frames, rows and checkpoints at whole
/// multiples of their intervals), so that a checkpoint records them and a restarted run
/// continues the same schedule, the same files and the same frame numbering.
/// Each write is guarded by the step number, so calling it twice in a step writes once.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

#include "app/output_schedule.hpp"
#include "config/case_params.hpp"
#include "dem/dem_system.hpp"
#include "io/checkpoint_file.hpp"
#include "io/csv_writers.hpp"
#include "io/particle_frame_writer.hpp"

namespace tumble::app {

class RunOutput {
 public:
  /// Output of a new run (resume == nullptr: files created afresh), or the continuation of
  /// the run that wrote the checkpoint `resume` (CSV rows and frames after its time dropped,
  /// new ones appended, schedules and numbering continued).
  RunOutput(const config::CaseParams& params, const std::filesystem::path& directory,
            const dem::DemSystem& system, const io::Checkpoint* resume = nullptr);

  /// Writes the CSV rows and the frame due at the system's current time; both when `force`.
  void write_due(bool force);
  /// True once per crossing of a multiple of run.checkpoint_interval (never when it is 0).
  bool checkpoint_due();
  /// Writes a checkpoint of the system and of the output state and returns its path; does
  /// nothing (returns an empty path) when one was already written at this step.
  std::filesystem::path write_checkpoint();
  void write_summary(const std::string& text);

  const std::filesystem::path& directory() const { return directory_; }

 private:

  void write_series_row();
  void write_frame();

  const dem::DemSystem& system_;
  std::string case_name_;
  std::filesystem::path directory_;
  OutputSchedule frame_schedule_, series_schedule_, checkpoint_schedule_;
  io::ParticleFrameWriter frames_;
  io::SeriesWriter series_;
  std::unique_ptr<io::TrackedParticlesWriter> tracked_;
  io::CheckpointWriter checkpoints_;
  std::int64_t next_checkpoint_index_ = 0;
  std::size_t last_series_step_ = static_cast<std::size_t>(-1);
  std::size_t last_frame_step_ = static_cast<std::size_t>(-1);
  std::size_t last_checkpoint_step_ = static_cast<std::size_t>(-1);
};

}  // namespace tumble::app
