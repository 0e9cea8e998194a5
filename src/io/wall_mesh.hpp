/// Wall geometry for ParaView: the analytic wall surfaces of dem::WallSurface (DESIGN.md
/// section 3) triangulated into one surface mesh and written once as walls.h5 + walls.xdmf
/// (XDMF 3 Triangle topology with cell attributes). Planes are clipped to the domain box
/// (for the faces of a box container: to the box as well) by Sutherland-Hodgman clipping of a
/// covering square; cylinders span the part of their axis inside the domain box; surfaces of
/// revolution r(s) span their profile table, with a ring of vertices at every table entry
/// (exact, since r(s) is piecewise linear). Round surfaces use `segments` vertices per ring.
/// Every triangle is wound counter-clockwise seen from the particle side, so its geometric
/// normal points to the particles (as WallSurface::direction does for a plane).
/// Reference: Sutherland & Hodgman, Comm. ACM 17 (1974) 32-42; XDMF Model and Format.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "dem/dem_settings.hpp"
#include "dem/walls.hpp"

namespace tumble::io {

struct WallMesh {
  std::vector<core::Vec3> vertices;
  std::vector<std::array<std::int64_t, 3>> triangles;  ///< vertex indices, CCW from particles
  std::vector<std::int32_t> surface;                   ///< per triangle: index into the walls
  std::vector<core::Vec3> normal;                      ///< per triangle: unit, to particle side
};

/// Default number of vertices around a cylinder or revolution ring (chord sag R(1-cos(pi/n))
/// = 5.4e-4 R for n = 96).
inline constexpr int default_wall_segments = 96;

/// Triangulates every surface of `walls` (surfaces that do not meet the domain box, and
/// revolution profiles with fewer than two entries, contribute nothing). Uses
/// params.domain_min/max and, for faces of a [[dem.walls]] entry of kind box (found through
/// WallSurface::wall_index), that entry's box. Throws core::Error for a zero direction vector,
/// a non-positive cylinder radius or a segments count below 3.
WallMesh triangulate_walls(std::span<const dem::WallSurface> walls, const dem::DemParams& params,
                           int segments = default_wall_segments);

/// Writes `directory`/walls.h5 (datasets vertices (V,3) float64, triangles (T,3) int64, cell
/// data surface, wall_index, material (T) int32, normal and velocity (T,3) float64) and then
/// `directory`/walls.xdmf atomically. Writes nothing and returns false when `mesh` has no
/// triangle. `walls` must be the list `mesh` was made from.
bool write_walls(const std::filesystem::path& directory, const WallMesh& mesh,
                 std::span<const dem::WallSurface> walls);

}  // namespace tumble::io
