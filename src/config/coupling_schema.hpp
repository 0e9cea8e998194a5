/// Internal to the schema: the reader of the [coupling] table and the cross-checks of a
/// coupled case ([dem] + [mesh] + [fluid]; docs/case-file.md, section "Coupling"), used by
/// case_schema.cpp. Every failure is a core::InputError naming the file, the line and the key.
#pragma once

#include "config/case_params.hpp"
#include "config/toml_reader.hpp"

namespace tumble::config::schema {

/// Reads the whole [coupling] table (an absent table gives the defaults) and finishes it.
CouplingParams read_coupling(TableReader& coupling);

/// The checks of a coupled case, after every table is read: fluid.time.dt a whole multiple of
/// dem.dt (the DEM sub-cycles the fluid step), no fluid.time.cfl or steady_tol (fixed steps),
/// run.t_end >= fluid.time.dt, dem.fluid_density equal to fluid.density when given (it is set
/// to fluid.density when left out, so that the buoyancy (P3) uses the fluid's density).
void finish_coupled_case(CaseParams& p);

}  // namespace tumble::config::schema
