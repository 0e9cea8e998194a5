/// The case-file schema: TOML text -> validated config::CaseParams, and back.
/// Every key, unit, default and admissible range is listed in docs/case-file.md. Any unknown
/// key, missing required key, wrong type, unknown enum spelling or non-physical value throws
/// core::InputError naming the file, the line and the key path ("dem.materials[1].density").
/// Checks that need the initial particles (overlaps, domain, walls, Verlet skin versus the JKR
/// detachment distance) are done by dem::make_initial_particles.
#pragma once

#include <string>
#include <string_view>

#include "config/case_params.hpp"

namespace tumble::config {

/// Reads and validates a case file. Throws core::InputError.
CaseParams load_case(const std::string& path);

/// Same as load_case for TOML text; `source_file` names it in errors and is the base of
/// relative paths ([dem.particles] file).
CaseParams parse_case(std::string_view text, const std::string& source_file);

/// The effective configuration with every default filled in, as TOML that load_case accepts
/// and that reads back to the same parameters. The particle file and Gmsh mesh paths are written
/// absolute.
std::string effective_config_toml(const CaseParams& params);

/// The settings part of `tumble check`, from the same key tables and in the same order as the
/// effective configuration: one line per table, "    [section] key = value, ..." with the
/// keys that are not at their default (required keys always), "defaults" when all are.
/// Lines are wrapped at 100 columns. The solver tables are left out (check prints the trees).
std::string settings_summary(const CaseParams& params);

}  // namespace tumble::config
