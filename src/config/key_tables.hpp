/// The key tables of the case-file sections that are read declaratively (key_table.hpp):
/// [run] and [output] (case_schema.cpp), [coupling] (coupling_schema.cpp), the top level of
/// [fluid] (fluid_schema.cpp), and of [dem] with its flat sub-tables (dem_schema.cpp). Each
/// drives the section's reader and its part of the effective configuration (effective_config.cpp).
/// Internal to config/ (and its tests).
#pragma once

#include "config/case_params.hpp"
#include "config/key_table.hpp"

namespace tumble::config {

const KeyTable<RunParams>& run_keys();
const KeyTable<OutputParams>& output_keys();
const KeyTable<CouplingParams>& coupling_keys();

/// The top-level keys of [fluid] (fluid_schema.cpp; its sub-tables are read by hand).
const KeyTable<FluidParams>& fluid_keys();

/// The top-level keys of [dem], [dem.contact], [dem.integrator], [dem.neighbours] and
/// [[dem.materials]] (dem_schema.cpp; the cross-checks stay in the reader).
const KeyTable<dem::DemParams>& dem_keys();
const KeyTable<dem::ContactModelParams>& contact_keys();
const KeyTable<dem::IntegratorParams>& integrator_keys();
const KeyTable<dem::NeighbourParams>& neighbour_keys();
const KeyTable<dem::MaterialParams>& material_keys();

}  // namespace tumble::config
