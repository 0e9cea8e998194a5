/// FluidFrameWriter: fluid fields on the hexahedral mesh for ParaView as XDMF 3 + HDF5,
/// written as the run goes (DESIGN.md section 6 "fluid velocity/pressure/flags per cell or
/// vertex"; the fields themselves, e.g. of (P1)-(P2), come from fluid_fields.hpp). The mesh is
/// written once to <name>_mesh.h5: vertex coordinates (V, 3) float64 and the hexahedra (E, 8)
/// int64 in XDMF/VTK Hexahedron order, which is the local vertex order of mesh_types.hpp
/// (bottom face 0 1 2 3 counter-clockwise seen from the top face 4 5 6 7, vertex 4 above 0), so
/// MeshLevel::elem_vertices is written unpermuted. Each frame is its own HDF5 file
/// frames/<name>_NNNNNN.h5 (closed and fsync'ed before it is referenced) holding any number of
/// named cell fields (group /cell, (E) or (E, 3)) and vertex fields (group /node, (V) or (V, 3)).
/// After every frame the temporal collection <name>.xdmf (Topology Hexahedron and Geometry XYZ
/// referencing the mesh file, Cell and Node attributes referencing the frame file) is
/// rewritten atomically (temp file, fsync, rename), so a run killed at any moment leaves an
/// XDMF file that references exactly the frames completed so far. After a restart the writer
/// resumes the collection like ParticleFrameWriter: frames up to the checkpoint time are kept,
/// later ones (and their files) dropped, new frames continue the numbering.
/// Reference: XDMF Model and Format (XDMF3, Hexahedron topology); VTK file formats
/// (VTK_HEXAHEDRON = 12 vertex order).
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec3.hpp"
#include "io/csv_writers.hpp"
#include "mesh/mesh_level.hpp"

namespace tumble::io {

/// One named field of a frame: count * components doubles, row-major (count = elements for a
/// cell field, vertices for a vertex field). components: 1 (XDMF Scalar) or 3 (Vector). The
/// name must be 1-64 characters of [A-Za-z0-9_.+-], not starting with '.'; a cell field and a
/// vertex field may share a name.
struct Field {
  std::string name;
  int components = 1;
  std::span<const double> data;
};

/// Field of one double per entry.
Field scalar_field(std::string name, std::span<const double> values);
/// Field of one Vec3 per entry.
Field vector_field(std::string name, std::span<const core::Vec3> values);

/// Frame file layout: root attributes time (float64), frame, elements, vertices (int64);
/// groups /cell and /node with one dataset per field (float64, (n) or (n, 3)).
/// Mesh file layout: /vertices (V, 3) float64, /hexahedra (E, 8) int64; attributes vertices,
/// elements (int64).
class FluidFrameWriter {
 public:
  /// Output goes to `directory` (created if missing): `<name>_mesh.h5` is written now (and
  /// atomically), `<name>.xdmf` and `frames/<name>_NNNNNN.h5` at every frame. `mesh` is only
  /// read here (its sizes are kept). Throws core::Error for an invalid name or on I/O failure.
  FluidFrameWriter(std::filesystem::path directory, const mesh::MeshLevel& mesh,
                   std::string name = "fluid");

  /// Resumes after a restart from a checkpoint at time at.time that had written `next_frame`
  /// frames: the mesh file is rewritten; the existing `<name>.xdmf` (if any) keeps the frames
  /// numbered below next_frame with time <= at.time and is rewritten atomically; frame files
  /// numbered from next_frame on are deleted; the next write() is frame `next_frame`. Throws
  /// core::Error when the existing XDMF file cannot be read, is not one this writer wrote, or
  /// a kept frame has another number of elements or vertices than `mesh`.
  FluidFrameWriter(std::filesystem::path directory, const mesh::MeshLevel& mesh, std::string name,
                   ResumeAt at, std::size_t next_frame);

  /// Writes one frame at simulated time `time` [s] with the given cell and vertex fields (any
  /// number, including none) and rewrites the XDMF collection; returns the frame index.
  /// Throws core::Error (before writing anything) for an invalid or repeated name, components
  /// other than 1 or 3, or a data length other than count * components; on I/O failure the
  /// previous XDMF file is left intact.
  std::size_t write(double time, const std::vector<Field>& cell_fields,
                    const std::vector<Field>& vertex_fields = {});

  std::size_t frame_count() const { return grids_.size(); }  ///< frames in the collection
  std::size_t next_frame() const { return next_frame_; }     ///< number of the next frame
  std::filesystem::path xdmf_path() const;
  std::filesystem::path mesh_path() const;
  /// Path of frame `frame`'s HDF5 file (whether written or not).
  std::filesystem::path frame_path(std::size_t frame) const;

 private:
  std::string frame_file_name(std::size_t frame) const;  ///< relative to directory_
  std::string mesh_file_name() const { return name_ + "_mesh.h5"; }
  void write_mesh(const mesh::MeshLevel& mesh) const;
  /// Topology and Geometry elements of a grid (referencing the mesh file).
  std::string mesh_items() const;
  /// Rewrites <name>.xdmf atomically with grids_ and then `extra`.
  void write_collection(std::string_view extra) const;

  std::filesystem::path directory_;
  std::string name_;
  std::size_t elements_ = 0, vertices_ = 0;
  std::vector<std::string> grids_;  ///< XDMF <Grid> text of each frame in the collection
  std::size_t next_frame_ = 0;
};

}  // namespace tumble::io
