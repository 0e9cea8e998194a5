/// Fluid checkpoint (see fluid_checkpoint.hpp).
#include "io/fluid_checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.hpp"
#include "io/hdf5_file.hpp"

namespace tumble::io {

namespace {

constexpr const char* kFormat = "tumble-fluid-checkpoint";
constexpr const char* kComponent[3] = {"_x", "_y", "_z"};

void write_vec3(hid_t loc, const char* name, const core::Vec3& v) {
  const double d[3] = {v.x, v.y, v.z};
  h5::write_dataset(loc, name, d, {3});
}

core::Vec3 read_vec3(hid_t loc, const char* name) {
  double d[3];
  h5::read_dataset(loc, name, d, {3});
  return {d[0], d[1], d[2]};
}

std::int64_t read_count(hid_t loc, const char* name) {
  const std::int64_t v = h5::read_attribute_int64(loc, name);
  if (v < 0) throw core::Error(fmt::format("attribute '{}' is negative ({})", name, v));
  return v;
}

void read_vector(hid_t loc, const std::string& name, std::int64_t n, std::vector<double>& out) {
  out.resize(static_cast<std::size_t>(n));
  h5::read_dataset(loc, name, out.data(), {static_cast<hsize_t>(n)});
}

/// Names of the direct members of group `g`, in HDF5's name order.
std::vector<std::string> member_names(hid_t g) {
  H5G_info_t info;
  h5::check(H5Gget_info(g, &info), "cannot list the extra arrays");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len =
        H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    h5::check(len < 0 ? -1 : 0, "cannot read an extra array name");
    std::string name(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1,
                       H5P_DEFAULT);
    names.push_back(std::move(name));
  }
  return names;
}

std::string cfl_text(double cfl) { return cfl > 0 ? fmt::format("{}", cfl) : "none"; }

}  // namespace

MeshSignature mesh_signature(const mesh::MeshLevel& m, std::int64_t levels) {
  MeshSignature s;
  s.vertices = m.num_vertices();
  s.faces = m.num_faces();
  s.elements = m.num_elements();
  s.levels = levels;
  if (!m.vertices.empty()) {
    s.lo = s.hi = m.vertices.front();
    for (const core::Vec3& v : m.vertices) {
      for (int c = 0; c < 3; ++c) {
        s.lo[c] = std::min(s.lo[c], v[c]);
        s.hi[c] = std::max(s.hi[c], v[c]);
      }
    }
  }
  return s;
}

MeshSignature mesh_signature(const mesh::MeshHierarchy& h) {
  return mesh_signature(h.finest(), h.num_levels());
}

std::string signature_mismatch(const MeshSignature& a, const MeshSignature& b) {
  const std::pair<const char*, std::int64_t MeshSignature::*> counts[] = {
      {"levels", &MeshSignature::levels},
      {"elements", &MeshSignature::elements},
      {"faces", &MeshSignature::faces},
      {"vertices", &MeshSignature::vertices}};
  for (const auto& [what, member] : counts) {
    if (a.*member != b.*member)
      return fmt::format("the checkpoint has {} {}, the mesh {}", a.*member, what, b.*member);
  }
  // The box is compared with a tolerance: it is exact for the same mesh, but a tolerance
  // keeps a restart valid across compilers that round the refined vertices differently.
  const double tol = 1e-12 * core::norm(b.hi - b.lo);
  for (int c = 0; c < 3; ++c) {
    if (!(std::abs(a.lo[c] - b.lo[c]) <= tol) || !(std::abs(a.hi[c] - b.hi[c]) <= tol))
      return fmt::format(
          "the checkpoint's mesh spans [{}, {}] x [{}, {}] x [{}, {}], the mesh [{}, {}] x "
          "[{}, {}] x [{}, {}]",
          a.lo.x, a.hi.x, a.lo.y, a.hi.y, a.lo.z, a.hi.z, b.lo.x, b.hi.x, b.lo.y, b.hi.y, b.lo.z,
          b.hi.z);
  }
  return {};
}

void write_fluid_state(hid_t loc, const FluidCheckpoint& c) {
  const auto faces = static_cast<std::size_t>(c.mesh.faces);
  const auto elements = static_cast<std::size_t>(c.mesh.elements);
  for (int k = 0; k < 3; ++k) {
    if (c.velocity[k].size() != faces)
      throw core::Error(fmt::format("fluid checkpoint: velocity{} has {} values, the mesh {} faces",
                                    kComponent[k], c.velocity[k].size(), faces));
  }
  const bool previous = !c.previous_velocity[0].empty() || !c.previous_velocity[1].empty() ||
                        !c.previous_velocity[2].empty();
  for (int k = 0; previous && k < 3; ++k) {
    if (c.previous_velocity[k].size() != faces)
      throw core::Error(
          fmt::format("fluid checkpoint: previous_velocity{} has {} values, the mesh {} faces",
                      kComponent[k], c.previous_velocity[k].size(), faces));
  }
  if (c.pressure.size() != elements)
    throw core::Error(fmt::format("fluid checkpoint: pressure has {} values, the mesh {} elements",
                                  c.pressure.size(), elements));
  for (const auto& [name, values] : c.extra) {
    if (name.empty() || name.find('/') != std::string::npos || name == ".")
      throw core::Error(fmt::format("fluid checkpoint: invalid extra array name '{}'", name));
  }

  h5::write_attribute(loc, "format", std::string(kFormat));
  h5::write_attribute(loc, "version", kFluidCheckpointVersion);
  h5::write_attribute(loc, "time", c.time);
  h5::write_attribute(loc, "steps", c.steps);
  h5::write_attribute(loc, "dt", c.dt);
  h5::write_attribute(loc, "mesh_vertices", c.mesh.vertices);
  h5::write_attribute(loc, "mesh_faces", c.mesh.faces);
  h5::write_attribute(loc, "mesh_elements", c.mesh.elements);
  h5::write_attribute(loc, "mesh_levels", c.mesh.levels);
  write_vec3(loc, "mesh_lo", c.mesh.lo);
  write_vec3(loc, "mesh_hi", c.mesh.hi);
  for (int k = 0; k < 3; ++k) {
    h5::write_dataset(loc, std::string("velocity") + kComponent[k], c.velocity[k].data(), {faces});
    if (previous)
      h5::write_dataset(loc, std::string("previous_velocity") + kComponent[k],
                        c.previous_velocity[k].data(), {faces});
  }
  h5::write_dataset(loc, "pressure", c.pressure.data(), {elements});
  h5::Group g = h5::create_group(loc, "extra");
  for (const auto& [name, values] : c.extra)
    h5::write_dataset(g.get(), name, values.data(), {values.size()});
}

FluidCheckpoint read_fluid_state(hid_t loc) {
  if (H5Aexists(loc, "format") <= 0 || h5::read_attribute_string(loc, "format") != kFormat)
    throw core::Error(fmt::format("not a fluid checkpoint (no attribute format = '{}')", kFormat));
  if (const std::int64_t v = h5::read_attribute_int64(loc, "version"); v != kFluidCheckpointVersion)
    throw core::Error(fmt::format("fluid checkpoint format version {}, this tumble reads {}", v,
                                  kFluidCheckpointVersion));
  FluidCheckpoint c;
  c.time = h5::read_attribute_double(loc, "time");
  c.steps = read_count(loc, "steps");
  c.dt = h5::read_attribute_double(loc, "dt");
  c.mesh.vertices = read_count(loc, "mesh_vertices");
  c.mesh.faces = read_count(loc, "mesh_faces");
  c.mesh.elements = read_count(loc, "mesh_elements");
  c.mesh.levels = read_count(loc, "mesh_levels");
  c.mesh.lo = read_vec3(loc, "mesh_lo");
  c.mesh.hi = read_vec3(loc, "mesh_hi");
  const bool previous = h5::has_member(loc, "previous_velocity_x");
  for (int k = 0; k < 3; ++k) {
    read_vector(loc, std::string("velocity") + kComponent[k], c.mesh.faces, c.velocity[k]);
    if (previous)
      read_vector(loc, std::string("previous_velocity") + kComponent[k], c.mesh.faces,
                  c.previous_velocity[k]);
  }
  read_vector(loc, "pressure", c.mesh.elements, c.pressure);
  h5::Group g = h5::open_group(loc, "extra");
  for (const std::string& name : member_names(g.get())) {
    const std::vector<hsize_t> shape = h5::dataset_shape(g.get(), name);
    if (shape.size() != 1)
      throw core::Error(fmt::format("extra array '{}' is not one-dimensional", name));
    read_vector(g.get(), name, static_cast<std::int64_t>(shape[0]), c.extra[name]);
  }
  return c;
}

std::string stepping_mismatch(const FluidTimeStepping& a, const FluidTimeStepping& b) {
  if (a.scheme != b.scheme)
    return fmt::format(
        "time scheme fluid.time.scheme differs: {} in the checkpoint, {} in the "
        "case",
        a.scheme, b.scheme);
  if (a.dt != b.dt)
    return fmt::format("time step fluid.time.dt differs: {} s in the checkpoint, {} s in the case",
                       a.dt, b.dt);
  if (a.cfl != b.cfl)
    return fmt::format("step limit fluid.time.cfl differs: {} in the checkpoint, {} in the case",
                       cfl_text(a.cfl), cfl_text(b.cfl));
  return {};
}

void write_fluid_stepping(hid_t loc, const FluidTimeStepping& s) {
  h5::write_attribute(loc, "dt", s.dt);
  h5::write_attribute(loc, "scheme", s.scheme);
  h5::write_attribute(loc, "cfl", s.cfl);
}

FluidTimeStepping read_fluid_stepping(hid_t loc) {
  FluidTimeStepping s;
  s.dt = h5::read_attribute_double(loc, "dt");
  s.scheme = h5::read_attribute_string(loc, "scheme");
  s.cfl = h5::read_attribute_double(loc, "cfl");
  return s;
}

}  // namespace tumble::io
