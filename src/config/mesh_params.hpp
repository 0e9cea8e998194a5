/// MeshParams: the validated [mesh] table of a case file (docs/case-file.md, section "Mesh"):
/// which coarse mesh to build (a box, the O-grid tube of a surface of revolution r(z), the
/// DFG 3D channel with a cylinder, or a Gmsh file; issue 3, DESIGN.md section 2), how often to
/// refine it uniformly (MeshHierarchy levels 0..refinements) and the boundary part names the
/// mesh must have. The DFG channel is read straight into the generator's mesh::DfgSpec (config
/// sits above mesh); src/app/mesh_setup.cpp turns the rest into mesh::GeneratedMesh and
/// mesh::MeshHierarchy.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/vec3.hpp"
#include "mesh/dfg_channel_generator.hpp"

namespace tumble::config {

enum class MeshKind { box, tube, dfg_channel, gmsh };

constexpr auto enum_names(MeshKind) {
  return core::in_order<MeshKind>({"box", "tube", "dfg_channel", "gmsh"});
}

/// kind = "box": the axis-aligned box [lower, upper] in cells[0] x cells[1] x cells[2] equal
/// hexahedra (mesh/box_generator.hpp).
struct BoxMeshParams {
  std::array<int, 3> cells{1, 1, 1};
  core::Vec3 lower{0.0, 0.0, 0.0};
  core::Vec3 upper{1.0, 1.0, 1.0};
  /// Boundary part name of each side, order xmin, xmax, ymin, ymax, zmin, zmax; equal names
  /// merge sides into one part.
  std::array<std::string, 6> side_names{"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
};

/// kind = "tube": the solid of revolution 0 <= rho <= r(z) about the z axis with an O-grid
/// cross-section (mesh/tube_generator.hpp, TubeSpec).
struct TubeMeshParams {
  /// Meridian knots (z, r), z strictly increasing, r > 0; from `profile` or read from the CSV
  /// file `profile_file` (then also filled here).
  std::vector<std::array<double, 2>> profile;
  /// The CSV file as written in the case file (relative to its folder); empty = inline table.
  std::string profile_file;
  int n_square = 2;
  int n_radial = 2;
  int n_axial = 4;
  double square_fraction = 0.35;
};

/// kind = "dfg_channel": the DFG 3D benchmark channel, the generator's own settings.
using DfgMeshParams = mesh::DfgSpec;

/// kind = "gmsh": a hexahedral mesh from a Gmsh MSH 2.2/4.1 file (mesh/gmsh_reader.hpp).
struct GmshMeshParams {
  std::string file;  ///< as written in the case file (relative to its folder)
};

struct MeshParams {
  MeshKind kind = MeshKind::box;
  int refinements = 0;  ///< uniform refinements L: levels 0..L, 8^l E_0 elements on level l
  /// When not empty: the boundary part names the mesh must have (exactly this set, any
  /// order); checked when the mesh is built.
  std::vector<std::string> boundary_names;
  BoxMeshParams box;    ///< used when kind == box
  TubeMeshParams tube;  ///< used when kind == tube
  DfgMeshParams dfg;    ///< used when kind == dfg_channel
  GmshMeshParams gmsh;  ///< used when kind == gmsh
};

}  // namespace tumble::config
