/// The key tables of the case-file sections that are read declaratively (key_table.hpp):
/// [run] and [output] (case_schema.cpp), [coupling] (coupling_schema.cpp), the top level of
/// [fluid] (fluid_schema.cpp), and of [dem] with its flat sub-tables (dem_schema.cpp). Each
/// drives the section's reader and its part of the effective configuration (effective_config.cpp).
/// Internal to config/ (and its tests).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "config/case_params.hpp"
#include "config/key_table.hpp"

namespace tumble::config {

const KeyTable<RunParams>& run_keys();
const KeyTable<OutputParams>& output_keys();
const KeyTable<CouplingParams>& coupling_keys();

/// The top-level keys of [fluid], [fluid.time], [fluid.stabilisation], [fluid.nonlinear],
/// [fluid.steady],
/// [[fluid.boundary]], [[fluid.force]] and [[fluid.probe]] (fluid_schema.cpp; the solver
/// tables have their own reader, solver_schema.hpp).
const KeyTable<FluidParams>& fluid_keys();
const KeyTable<FluidTimeParams>& fluid_time_keys();
const KeyTable<FluidStabilisationParams>& fluid_stabilisation_keys();
const KeyTable<FluidNonlinearParams>& fluid_nonlinear_keys();
const KeyTable<fluid::SteadyControl>& fluid_steady_keys();
const KeyTable<FluidBoundaryParams>& fluid_boundary_keys();
const KeyTable<FluidForceParams>& fluid_force_keys();
const KeyTable<FluidProbeParams>& fluid_probe_keys();

/// The top-level keys of [dem], [dem.contact], [dem.integrator], [dem.neighbours] and
/// [[dem.materials]] (dem_schema.cpp; the cross-checks stay in the reader).
const KeyTable<dem::DemParams>& dem_keys();
const KeyTable<dem::ContactModelParams>& contact_keys();
const KeyTable<dem::IntegratorParams>& integrator_keys();
const KeyTable<dem::NeighbourParams>& neighbour_keys();
const KeyTable<dem::MaterialParams>& material_keys();
const KeyTable<dem::AdhesionParams>& adhesion_keys();

/// [[dem.walls]] (the keys of each kind), [[dem.fill]], [dem.particles] and [dem.track]
/// (dem_geometry_keys.cpp; the cross-checks stay in dem_geometry_schema.cpp).
const KeyTable<dem::WallParams>& wall_keys();
const KeyTable<dem::FillParams>& fill_keys();
const KeyTable<dem::ParticleFileParams>& particle_file_keys();
const KeyTable<dem::TrackParams>& track_keys();
/// [mesh] (the keys of every kind) and the keys of each kind (mesh_schema.cpp).
const KeyTable<MeshParams>& mesh_keys();
const KeyTable<BoxMeshParams>& box_mesh_keys();
const KeyTable<TubeMeshParams>& tube_mesh_keys();
const KeyTable<DfgMeshParams>& dfg_mesh_keys();
const KeyTable<GmshMeshParams>& gmsh_mesh_keys();

/// A profile of [a, b] pairs as TOML, one pair per line.
std::string profile_text(const std::vector<std::array<double, 2>>& rows);

}  // namespace tumble::config
