/// The time loop of a coupled fluid-particle case ([dem], [mesh] and [fluid], optional
/// [coupling]; docs/case-file.md section "Coupling"), the fictitious boundary method of
/// DESIGN.md section 4 and seed sections 4-5: set-up (mesh hierarchy, fluid solver at rest,
/// particles, coupling; or the restart of both states from a checkpoint) -> the density-ratio
/// diagnostic of the explicit coupling -> [one staggered step:
///   1-2. element flags on every level and velocity constraints (P26)-(P28) from the particles,
///   3.   fluid macro step,
///   4.   hydrodynamic force and torque (P5) by AP1 or AP2,
///   5.   DEM sub-cycling with the loads held, buoyancy (P3) and wall contacts;
/// checks; rows, frames, checkpoint; progress line] until run.t_end or a signal -> summary with
/// the wall time per phase. Output: CoupledRunOutput (coupled_run_output.hpp).
/// Exit status: 0 finished, 130 stopped by SIGINT/SIGTERM (last rows, frame and a checkpoint
/// written), kExitDiverged (3) when the fluid solver diverged (last rows written, no checkpoint).
#pragma once

#include "app/simulation.hpp"
#include "config/case_params.hpp"

namespace tumble::app {

/// Runs params (params.coupled() must hold). Throws core::InputError for case errors found while
/// setting up (part names, solver tables, probes, particles outside the mesh) and for a restart
/// checkpoint that is missing, invalid or does not fit the case, before anything is written.
int run_coupled_case(const config::CaseParams& params, const RunOptions& options);

}  // namespace tumble::app
