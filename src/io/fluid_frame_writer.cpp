/// FluidFrameWriter implementation (see fluid_frame_writer.hpp).
#include "io/fluid_frame_writer.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>

#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_files.hpp"
#include "io/xdmf_collection.hpp"
#include "io/xdmf_text.hpp"

namespace tumble::io {

namespace fs = std::filesystem;

static_assert(sizeof(core::Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<core::Vec3>);

namespace {

constexpr int kIndent = 8;  // indentation of a frame grid's children

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '+' || c == '-';
    if (!ok) return false;
  }
  return true;
}

/// Checks names, components and lengths of one kind of field (count entries each).
void check_fields(const std::vector<Field>& fields, std::size_t count, const char* kind) {
  std::set<std::string> seen;
  for (const Field& f : fields) {
    if (!valid_name(f.name))
      throw core::Error(
          fmt::format("fluid frame output: invalid {} field name '{}'", kind, f.name));
    if (!seen.insert(f.name).second)
      throw core::Error(fmt::format("fluid frame output: {} field '{}' given twice", kind, f.name));
    if (f.components != 1 && f.components != 3)
      throw core::Error(fmt::format("fluid frame output: {} field '{}' has {} components (1 or 3)",
                                    kind, f.name, f.components));
    const std::size_t want = count * static_cast<std::size_t>(f.components);
    if (f.data.size() != want)
      throw core::Error(fmt::format("fluid frame output: {} field '{}' has {} values, expected {}",
                                    kind, f.name, f.data.size(), want));
  }
}

void write_fields(hid_t file, const char* group, const std::vector<Field>& fields,
                  std::size_t count) {
  h5::Group g = h5::create_group(file, group);
  const hsize_t n = count;
  for (const Field& f : fields) {
    const double* data = f.data.empty() ? nullptr : f.data.data();
    if (f.components == 1) {
      h5::write_dataset(g.get(), f.name, data, {n});
    } else {
      h5::write_dataset(g.get(), f.name, data, {n, 3});
    }
  }
}

}  // namespace

Field scalar_field(std::string name, std::span<const double> values) {
  return Field{std::move(name), 1, values};
}

Field vector_field(std::string name, std::span<const core::Vec3> values) {
  return Field{
      std::move(name), 3,
      std::span<const double>(values.empty() ? nullptr : &values.front().x, 3 * values.size())};
}

FluidFrameWriter::FluidFrameWriter(fs::path directory, const mesh::MeshLevel& mesh,
                                   std::string name)
    : directory_(std::move(directory)),
      name_(std::move(name)),
      elements_(mesh.elem_vertices.size()),
      vertices_(mesh.vertices.size()) {
  if (!valid_name(name_))
    throw core::Error(fmt::format("fluid frame output: invalid name '{}'", name_));
  create_output_directory(directory_ / "frames");
  write_mesh(mesh);
}

FluidFrameWriter::FluidFrameWriter(fs::path directory, const mesh::MeshLevel& mesh,
                                   std::string name, ResumeAt at, std::size_t next_frame)
    : directory_(std::move(directory)),
      name_(std::move(name)),
      elements_(mesh.elem_vertices.size()),
      vertices_(mesh.vertices.size()),
      next_frame_(next_frame) {
  if (!valid_name(name_))
    throw core::Error(fmt::format("fluid frame output: invalid name '{}'", name_));
  create_output_directory(directory_ / "frames");
  const fs::path xdmf = xdmf_path();
  // Each kept frame must describe this mesh (same topology and geometry text).
  const std::string mesh_text = mesh_items();
  for (xdmf::FrameGrid& g : xdmf::read_frame_grids(xdmf, name_)) {
    if (g.frame >= next_frame || g.time > at.time) continue;
    if (g.text.find(mesh_text) == std::string::npos)
      throw core::Error(fmt::format(
          "cannot resume '{}': frame {} was written for another mesh (not {} hexahedra and "
          "{} vertices in '{}')",
          xdmf.string(), g.frame, elements_, vertices_, mesh_file_name()));
    grids_.push_back(std::move(g.text));
  }
  // The kept frames describe this mesh: rewriting its file leaves them valid.
  write_mesh(mesh);
  std::error_code ec;
  if (fs::exists(xdmf, ec)) write_collection({});
  // Frame files of the dropped frames (a killed run may have written past its checkpoint).
  remove_frame_files_from(directory_ / "frames", name_ + "_", next_frame);
}

fs::path FluidFrameWriter::xdmf_path() const { return directory_ / (name_ + ".xdmf"); }
fs::path FluidFrameWriter::mesh_path() const { return directory_ / mesh_file_name(); }

std::string FluidFrameWriter::frame_file_name(std::size_t frame) const {
  return fmt::format("frames/{}_{:06d}.h5", name_, frame);
}

fs::path FluidFrameWriter::frame_path(std::size_t frame) const {
  return directory_ / frame_file_name(frame);
}

void FluidFrameWriter::write_mesh(const mesh::MeshLevel& mesh) const {
  // XDMF/VTK Hexahedron order = mesh_types.hpp local order: no permutation.
  std::vector<std::int64_t> hexes(8 * elements_);
  for (std::size_t e = 0; e < elements_; ++e)
    for (int k = 0; k < 8; ++k) hexes[8 * e + k] = mesh.elem_vertices[e][k];
  write_file_atomic(mesh_path(), [&](const fs::path& tmp) {
    h5::File file = h5::create_file(tmp);
    const hid_t f = file.get();
    h5::write_attribute(f, "vertices", static_cast<std::int64_t>(vertices_));
    h5::write_attribute(f, "elements", static_cast<std::int64_t>(elements_));
    h5::write_dataset(f, "vertices", vertices_ ? &mesh.vertices.front().x : nullptr,
                      {vertices_, 3});
    h5::write_dataset(f, "hexahedra", hexes.data(), {elements_, 8});
    file.close(fmt::format("cannot close '{}'", tmp.string()));
  });
}

std::string FluidFrameWriter::mesh_items() const {
  using xdmf::Number;
  const std::string mesh_file = mesh_file_name();
  std::string g =
      fmt::format("{:{}}<Topology TopologyType=\"Hexahedron\" NumberOfElements=\"{}\">\n", "",
                  kIndent, elements_);
  g += xdmf::hdf_item(mesh_file, "/hexahedra", Number::int64, {elements_, 8}, kIndent + 2);
  g += fmt::format("{:{}}</Topology>\n", "", kIndent);
  g += fmt::format("{:{}}<Geometry GeometryType=\"XYZ\">\n", "", kIndent);
  g += xdmf::hdf_item(mesh_file, "/vertices", Number::float64, {vertices_, 3}, kIndent + 2);
  g += fmt::format("{:{}}</Geometry>\n", "", kIndent);
  return g;
}

void FluidFrameWriter::write_collection(std::string_view extra) const {
  write_text_file_atomic(xdmf_path(), xdmf::temporal_collection(name_, grids_, extra));
}

std::size_t FluidFrameWriter::write(double time, const std::vector<Field>& cell_fields,
                                    const std::vector<Field>& vertex_fields) {
  check_fields(cell_fields, elements_, "cell");
  check_fields(vertex_fields, vertices_, "vertex");
  const std::size_t frame = next_frame_;
  const std::string rel = frame_file_name(frame);
  const fs::path path = directory_ / rel;

  // 1. Heavy data: one self-contained file, closed and on disk before anything refers to it.
  {
    h5::File file = h5::create_file(path);
    const hid_t f = file.get();
    h5::write_attribute(f, "time", time);
    h5::write_attribute(f, "frame", static_cast<std::int64_t>(frame));
    h5::write_attribute(f, "elements", static_cast<std::int64_t>(elements_));
    h5::write_attribute(f, "vertices", static_cast<std::int64_t>(vertices_));
    write_fields(f, "cell", cell_fields, elements_);
    write_fields(f, "node", vertex_fields, vertices_);
    file.close(fmt::format("cannot close '{}'", path.string()));
  }
  sync_path(path);

  // 2. Light data: this frame's grid, then the whole collection replaced atomically.
  using xdmf::Center;
  using xdmf::Number;
  std::string g =
      fmt::format("      <Grid Name=\"{}_{:06d}\" GridType=\"Uniform\">\n", name_, frame);
  g += fmt::format("{:{}}<Time Value=\"{}\"/>\n", "", kIndent, format_exact(time));
  g += mesh_items();
  for (const Field& f : cell_fields)
    g += xdmf::attribute(f.name, f.components == 3, Center::cell, rel, "/cell/" + f.name,
                         Number::float64, elements_, kIndent);
  for (const Field& f : vertex_fields)
    g += xdmf::attribute(f.name, f.components == 3, Center::node, rel, "/node/" + f.name,
                         Number::float64, vertices_, kIndent);
  g += "      </Grid>\n";

  write_collection(g);
  grids_.push_back(std::move(g));  // only after the file is in place (strong guarantee)
  ++next_frame_;
  return frame;
}

}  // namespace tumble::io
