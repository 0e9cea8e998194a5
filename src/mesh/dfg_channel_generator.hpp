/// DFG 3D benchmark channel with a cylinder (Schaefer & Turek 1996, case 3D-1Z/3D-2Z; see
/// shared/reference/dfg3d.md): channel [0, 2.5] x [0, 0.41] x [0, 0.41], cylinder of diameter
/// 0.1 with axis along z through the whole height, centre (x, y) = (0.5, 0.2) (0.005 below the
/// channel's mid-plane). A 2D quadrilateral layout in (x, y) extruded uniformly in z:
///
///   - an O-grid ring around the cylinder inside the square [0.295, 0.705] x [0, 0.41] (side
///     = the channel height, centred on the cylinder's x): four blocks of n_ring x n_radial
///     elements, one per square side. Cylinder points are equally spaced in angle from -135
///     degrees; the inner layers k < n_radial are circles about the cylinder axis with radii
///     R q^k, q^M = 0.205 / 0.05 (a log-polar grid, which keeps the ring elements near the
///     cylinder close to square); the outermost layer joins the last circle to the square;
///   - an upstream block [0, 0.295] x [0, 0.41] of n_upstream x n_ring elements and a downstream
///     block [0.705, 2.5] x [0, 0.41] of n_downstream x n_ring elements, uniform in x; in y (and
///     on the square's vertical sides) uniform below and above y = 0.2, which is a grid line for
///     even n_ring.
/// So the mesh near the cylinder (the circular layers) is mirror-symmetric about the cylinder's
/// centre line y = 0.2, and the rest of the grid has that line as a grid line (the spacing
/// differs by 5 % above and below, as the walls do). That matters for the lift, the small
/// difference of the forces on the two halves: an
/// earlier layout spread the ring towards the square, which is centred on y = 0.205, so the
/// bottom and top quarters differed by 3 % in angle and 7 % in the first layer's thickness,
/// and c_L came out 38 % low on level 3 (docs/validation.md, "DFG 3D-1Z").
/// The corner elements of the ring have 45-degree angles at the square's corners, as in every
/// O-grid inside a square. Use n_ring >= 2: with one element per quarter the coarse cylinder is
/// a square and the first refinement's projection (a sagitta of 0.29 R) can fold a thin first
/// ring layer, which refine() reports.
/// Coarse level: (4 n_ring n_radial + n_ring (n_upstream + n_downstream)) n_z hexahedra, 560
/// with the defaults (35,840 after two refinements, 286,720 after three).
///
/// Boundary parts: 0 "inflow" (x = 0), 1 "outflow" (x = 2.5), 2 "walls" (y = 0, y = 0.41,
/// z = 0, z = 0.41), 3 "cylinder". The cylinder's BoundaryProjection moves a point radially
/// (in x, y) onto the circle, keeping z; the other parts are planar.
#pragma once

#include "mesh/generated_mesh.hpp"

namespace tumble::mesh {

/// The benchmark geometry (SI units, metres).
inline constexpr double kDfgLength = 2.5;
inline constexpr double kDfgHeight = 0.41;
inline constexpr double kDfgCylinderX = 0.5;
inline constexpr double kDfgCylinderY = 0.2;
inline constexpr double kDfgCylinderRadius = 0.05;

struct DfgSpec {
  int n_ring = 4;         ///< elements around a quarter of the cylinder (= along a square side)
  int n_radial = 5;       ///< element layers between the cylinder and the square
  int n_upstream = 3;     ///< elements along x between the inflow and the square
  int n_downstream = 12;  ///< elements along x between the square and the outflow
  int n_z = 4;            ///< elements along z (the cylinder axis)
};

/// The mesh described above; core::Error if any count is < 1.
GeneratedMesh make_dfg_channel(const DfgSpec& spec);

}  // namespace tumble::mesh
