/// Checkpoints of a fluid-only run (docs/case-file.md "Checkpoints and restart"; DESIGN.md
/// section 6, "checkpoints in HDF5 that restart to the same answer"): the solver state of
/// fluid_checkpoint.hpp (time, macro steps, last step size, velocity, kinematic pressure, the
/// previous macro step's velocity, mesh signature) in the group /fluid, so that the coupled run
/// can put the DEM state next to it; the time stepping of the case (fluid.time.dt, scheme, cfl)
/// that a restart must use; and the output cursor (io::OutputCursor of checkpoint_file.hpp).
/// Layout (format "tumble-fluid-run-checkpoint", version 1):
///   /              attrs format, version, case_name, index, time, steps
///   /fluid         io::write_fluid_state (format "tumble-fluid-checkpoint")
///   /time_stepping attrs dt, scheme (name), cfl (0 = none)
///   /output        attrs next_frame, next_series, next_checkpoint, frame_count
/// Files are numbered and linked as the DEM run's (OUTDIR/checkpoints/checkpoint_NNNNNN.h5,
/// OUTDIR/checkpoint_latest.h5), each written to a temporary name, fsync'ed and renamed.
/// (FluidTimeStepping and stepping_mismatch are in fluid_checkpoint.hpp.)
/// Reference: HDF5 1.10; POSIX link(2), rename(2).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "io/checkpoint_file.hpp"
#include "io/fluid_checkpoint.hpp"

namespace tumble::io {

struct FluidRunCheckpoint {
  std::string case_name;
  std::int64_t index = 0;  ///< sequence number of this checkpoint (0, 1, ...)
  FluidTimeStepping stepping;
  FluidCheckpoint fluid;
  OutputCursor output;
};

inline constexpr std::int64_t kFluidRunCheckpointVersion = 1;

/// Writes `c` to `path` atomically (path + ".tmp", fsync, rename, fsync of the folder).
/// Throws core::Error (write_fluid_state's checks, I/O); `path` is then untouched.
void write_fluid_run_checkpoint(const std::filesystem::path& path, const FluidRunCheckpoint& c);

/// Reads a file written by write_fluid_run_checkpoint(). Throws core::InputError(path, ...)
/// when the file does not exist ("cannot open the checkpoint"), is not HDF5, is the checkpoint
/// of a DEM run, is not a fluid-run checkpoint of this version or is inconsistent ("invalid
/// checkpoint: ..."), naming the problem.
FluidRunCheckpoint read_fluid_run_checkpoint(const std::filesystem::path& path);

/// The checkpoints of one fluid run, named as CheckpointWriter's: write() puts checkpoint
/// c.index into OUTDIR/checkpoints/checkpoint_NNNNNN.h5 and makes OUTDIR/checkpoint_latest.h5
/// a hard link to it (a copy where there are no hard links), replaced atomically by rename(2).
class FluidRunCheckpointWriter {
 public:
  explicit FluidRunCheckpointWriter(std::filesystem::path directory);
  /// Returns the path written; throws core::Error on I/O failure.
  std::filesystem::path write(const FluidRunCheckpoint& c);
  std::filesystem::path path(std::int64_t index) const { return names_.path(index); }
  std::filesystem::path latest_path() const { return names_.latest_path(); }

 private:
  std::filesystem::path directory_;
  CheckpointWriter names_;  ///< only for the file names
};

}  // namespace tumble::io
