/// Internal to the schema: readers of the [dem] tables (dem_schema.cpp: scalars, contact slots,
/// integrator, neighbours, materials, adhesion; dem_geometry_schema.cpp: walls, particle file,
/// fills, track). Used only by case_schema.cpp; see docs/case-file.md for every key.
#pragma once

#include <string>
#include <vector>

#include "config/toml_reader.hpp"
#include "dem/dem_settings.hpp"

namespace tumble::config::schema {

/// Reads the whole [dem] table (including walls, fills, ...) and finishes it.
void read_dem(TableReader& dem, dem::DemParams& out);

/// Index of the material called `name`, or fails on `key` of `r` with the defined names.
int material_index(const dem::DemParams& dem, TableReader& r, std::string_view key,
                   const std::string& name);

void read_walls(TableReader& dem, dem::DemParams& out);
void read_particle_sources(TableReader& dem, dem::DemParams& out);

}  // namespace tumble::config::schema
