/// CaseParams: the whole validated case file (run control, output, DEM, mesh, fluid, coupling).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "config/coupling_params.hpp"
#include "config/fluid_params.hpp"
#include "config/mesh_params.hpp"
#include "core/key_source.hpp"
#include "dem/dem_settings.hpp"

namespace tumble::config {

struct RunParams {
  std::string name = "case";
  double t_end = 0;                ///< simulated end time [s], > 0
  double progress_interval = 2.0;  ///< wall seconds between progress lines
  double checkpoint_interval = 0;  ///< simulated seconds between checkpoints; 0 = off
  /// Fluid steps that may fail to converge before the run stops (exit 3, final checkpoint).
  std::int64_t max_unconverged_steps = 50;
};

struct OutputParams {
  std::string directory = "out";  ///< default output folder (CLI -o overrides)
  double frame_interval = 0;      ///< simulated seconds between XDMF/HDF5 frames; 0 = off
  double series_interval = 0;     ///< simulated seconds between CSV rows; 0 = every step
  bool write_walls = true;        ///< wall geometry in the XDMF output
};

/// The source (core::KeySource) is the case file as given and the line of every key and
/// table read, by key path ("dem.materials[1].density", "dem.fill[0]"); filled by load_case,
/// empty for programmatically built params.
struct CaseParams : core::KeySource {
  RunParams run;
  OutputParams output;
  dem::DemParams dem;
  /// False for a case without a [dem] table (allowed only with a [mesh] table: a fluid-only
  /// case, run by `tumble run` when it has a [fluid] table); `dem` then keeps its defaults
  /// and is not used.
  bool has_dem = true;
  std::optional<MeshParams> mesh;    ///< the [mesh] table, if present
  std::optional<FluidParams> fluid;  ///< the [fluid] table, if present (needs [mesh])
  /// The [coupling] table (defaults when absent); used when coupled().
  CouplingParams coupling;
  /// A coupled (fluid-particle) case: [dem], [mesh] and [fluid].
  bool coupled() const { return has_dem && fluid.has_value(); }
};

}  // namespace tumble::config
