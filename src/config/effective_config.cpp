/// effective_config_toml: CaseParams -> TOML text with every default written out, in the
/// layout of docs/case-file.md. Numbers are written in the shortest form that reads back to
/// the same double (toml_writer.hpp), so load_case(effective_config_toml(p)) reproduces p
/// exactly. The fluid solver tables are written back as they were given (keys sorted; text
/// kept by the reader, config::SolverTableParams::written): their defaults are filled in by
/// the reader, the effective solver trees go to solvers.txt.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>
#include <string>

#include "config/case_schema.hpp"
#include "config/key_tables.hpp"
#include "config/toml_writer.hpp"
#include "core/enum_names.hpp"

namespace tumble::config {

namespace {

using toml_text::boolean;
using toml_text::name;
using toml_text::num;
using toml_text::str;
using toml_text::vec;

struct Writer {
  std::string out;
  void header(const std::string& h) { out += "\n" + h + "\n"; }
  void kv(const std::string& k, const std::string& v) { out += k + " = " + v + "\n"; }
};

void write_material(Writer& w, const dem::MaterialParams& m) {
  w.header("[[dem.materials]]");
  w.out += write_keys(material_keys(), m);
}

void write_wall(Writer& w, const dem::WallParams& wall) {
  w.header("[[dem.walls]]");
  w.kv("name", str(wall.name));
  w.kv("kind", name(wall.kind));
  w.kv("material", str(wall.material));
  w.kv("work_of_adhesion", num(wall.work_of_adhesion));
  w.kv("velocity", vec(wall.velocity));
  switch (wall.kind) {
    case dem::WallKind::plane:
      w.kv("point", vec(wall.point));
      w.kv("normal", vec(wall.normal));
      break;
    case dem::WallKind::box:
      w.kv("box_min", vec(wall.box_min));
      w.kv("box_max", vec(wall.box_max));
      break;
    case dem::WallKind::cylinder:
      w.kv("point", vec(wall.point));
      w.kv("axis", vec(wall.axis));
      w.kv("radius", num(wall.radius));
      w.kv("inside", boolean(wall.inside));
      break;
    case dem::WallKind::revolution: {
      w.kv("point", vec(wall.point));
      w.kv("axis", vec(wall.axis));
      w.kv("inside", boolean(wall.inside));
      std::string rows;
      for (const auto& row : wall.profile)
        rows += "  [" + num(row[0]) + ", " + num(row[1]) + "],\n";
      w.kv("profile", "[\n" + rows + "]");
      break;
    }
  }
}

void write_fill(Writer& w, const dem::FillParams& f) {
  w.header("[[dem.fill]]");
  w.kv("kind", name(f.kind));
  if (f.kind == dem::FillKind::lattice) w.kv("packing", name(f.packing));
  w.kv("region_min", vec(f.region_min));
  w.kv("region_max", vec(f.region_max));
  w.kv("count", std::to_string(f.count));
  w.kv("radius", num(f.radius));
  w.kv("radius_spread", num(f.radius_spread));
  w.kv("material", str(f.material));
  w.kv("velocity", vec(f.velocity));
  w.kv("seed", std::to_string(f.seed));
}

/// [dem] and its sub-tables.
void write_dem(Writer& w, const CaseParams& p) {
  const dem::DemParams& d = p.dem;
  w.header("[dem]");
  w.out += write_keys(dem_keys(), d);

  w.header("[dem.contact]");
  w.out += write_keys(contact_keys(), d.contact);

  w.header("[dem.integrator]");
  w.out += write_keys(integrator_keys(), d.integrator);

  w.header("[dem.neighbours]");
  w.out += write_keys(neighbour_keys(), d.neighbours);

  for (const dem::MaterialParams& m : d.materials) write_material(w, m);
  for (const dem::AdhesionParams& a : d.adhesion) {
    w.header("[[dem.adhesion]]");
    w.kv("materials", "[" + str(a.material_a) + ", " + str(a.material_b) + "]");
    w.kv("work_of_adhesion", num(a.work_of_adhesion));
  }
  for (const dem::WallParams& wall : d.walls) write_wall(w, wall);
  if (d.particle_file) {
    // Absolute, so that the file also reads correctly from the output folder.
    namespace fs = std::filesystem;
    const fs::path base = fs::path(p.source_file).parent_path();
    const fs::path file = fs::absolute(base / d.particle_file->path).lexically_normal();
    w.header("[dem.particles]");
    w.kv("file", str(file.string()));
  }
  for (const dem::FillParams& f : d.fills) write_fill(w, f);

  w.header("[dem.track]");
  std::string ids;
  for (const long id : d.track.ids) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
  w.kv("ids", "[" + ids + "]");
}

/// Absolute, so that a file named in the case also reads correctly from the output folder.
std::string absolute_path(const std::string& source_file, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path base = fs::path(source_file).parent_path();
  return fs::absolute(base / path).lexically_normal().string();
}

std::string ints(const std::array<int, 3>& v) {
  std::string s = "[";  // appended piecewise: "[" + std::string trips GCC 12's -Wrestrict
  s += std::to_string(v[0]);
  s += ", ";
  s += std::to_string(v[1]);
  s += ", ";
  s += std::to_string(v[2]);
  return s + "]";
}

std::string strs(const auto& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + str(n);
  return "[" + out + "]";
}

/// [mesh]: the keys of its kind only. A tube profile read from a CSV file is written inline
/// (the file is named in a comment), so that the output folder keeps the profile used.
void write_mesh(Writer& w, const MeshParams& m, const std::string& source_file) {
  w.header("[mesh]");
  w.kv("kind", name(m.kind));
  w.kv("refinements", std::to_string(m.refinements));
  if (!m.boundary_names.empty()) w.kv("boundary_names", strs(m.boundary_names));
  switch (m.kind) {
    case MeshKind::box:
      w.kv("cells", ints(m.box.cells));
      w.kv("lower", vec(m.box.lower));
      w.kv("upper", vec(m.box.upper));
      w.kv("side_names", strs(m.box.side_names));
      break;
    case MeshKind::tube: {
      if (!m.tube.profile_file.empty())
        w.out += "# profile read from " + absolute_path(source_file, m.tube.profile_file) + "\n";
      std::string rows;
      for (const auto& row : m.tube.profile)
        rows += "  [" + num(row[0]) + ", " + num(row[1]) + "],\n";
      w.kv("profile", "[\n" + rows + "]");
      w.kv("n_square", std::to_string(m.tube.n_square));
      w.kv("n_radial", std::to_string(m.tube.n_radial));
      w.kv("n_axial", std::to_string(m.tube.n_axial));
      w.kv("square_fraction", num(m.tube.square_fraction));
      break;
    }
    case MeshKind::dfg_channel:
      w.kv("n_ring", std::to_string(m.dfg.n_ring));
      w.kv("n_radial", std::to_string(m.dfg.n_radial));
      w.kv("n_upstream", std::to_string(m.dfg.n_upstream));
      w.kv("n_downstream", std::to_string(m.dfg.n_downstream));
      w.kv("n_z", std::to_string(m.dfg.n_z));
      break;
    case MeshKind::gmsh:
      w.kv("file", str(absolute_path(source_file, m.gmsh.file)));
      break;
  }
}

void write_fluid_boundary(Writer& w, const FluidBoundaryParams& b) {
  w.header("[[fluid.boundary]]");
  w.kv("part", str(b.part));
  w.kv("type", name(b.type));
  if (b.type == FluidBoundaryType::moving_wall) w.kv("velocity", vec(b.velocity));
  if (b.type == FluidBoundaryType::inflow) {
    w.kv("profile", name(b.profile));
    switch (b.profile) {
      case InflowProfile::constant:
        w.kv("velocity", vec(b.velocity));
        break;
      case InflowProfile::dfg:
        w.kv("u_max", num(b.u_max));
        w.kv("height", num(b.height));
        w.kv("corner", vec(b.corner));
        break;
      case InflowProfile::poiseuille_tube:
        w.kv("u_max", num(b.u_max));
        w.kv("radius", num(b.radius));
        w.kv("axis_point", vec(b.axis_point));
        w.kv("axis_direction", vec(b.axis_direction));
        break;
    }
  }
  if (b.type == FluidBoundaryType::moving_wall || b.type == FluidBoundaryType::inflow)
    w.kv("ramp_time", num(b.ramp_time));
}

/// [fluid] and its sub-tables.
void write_fluid(Writer& w, const FluidParams& f) {
  w.header("[fluid]");
  w.out += write_keys(fluid_keys(), f);

  w.header("[fluid.time]");
  w.kv("dt", num(f.time.dt));
  w.kv("scheme", name(f.time.scheme));
  if (f.time.cfl) w.kv("cfl", num(*f.time.cfl));
  if (f.time.steady_tol) w.kv("steady_tol", num(*f.time.steady_tol));

  const FluidStabilisationParams& s = f.stabilisation;
  w.header("[fluid.stabilisation]");
  w.kv("kind", name(s.kind));
  if (s.kind == fem::ConvectionOptions::Stabilisation::streamline_diffusion) {
    w.kv("delta_star", num(s.delta_star));
    w.kv("local_h", name(s.local_h));
    w.kv("velocity_scale", name(s.velocity_scale));
  }
  if (s.kind == fem::ConvectionOptions::Stabilisation::upwind)
    w.kv("upwind_theta", num(s.upwind_theta));
  else
    w.kv("form", name(s.form));

  w.header("[fluid.nonlinear]");
  w.kv("rel_tol", num(f.nonlinear.rel_tol));
  w.kv("abs_tol", num(f.nonlinear.abs_tol));
  w.kv("max_iter", std::to_string(f.nonlinear.max_iter));
  w.kv("min_iter", std::to_string(f.nonlinear.min_iter));
  w.kv("damping", num(f.nonlinear.damping));

  for (const FluidBoundaryParams& b : f.boundaries) write_fluid_boundary(w, b);
  for (const SolverTableParams* t : {&f.momentum_solver, &f.pressure_solver})
    if (t->present()) w.out += t->written;
  for (const FluidForceParams& force : f.forces) {
    w.header("[[fluid.force]]");
    w.kv("name", str(force.name));
    w.kv("part", str(force.part));
    if (force.reference_velocity) w.kv("reference_velocity", num(*force.reference_velocity));
    if (force.reference_area) w.kv("reference_area", num(*force.reference_area));
  }
  for (const FluidProbeParams& probe : f.probes) {
    w.header("[[fluid.probe]]");
    w.kv("name", str(probe.name));
    w.kv("position", vec(probe.position));
  }
}

}  // namespace

std::string effective_config_toml(const CaseParams& p) {
  Writer w;
  w.out = "# Effective configuration of case " + str(p.run.name) +
          " with every default filled in (docs/case-file.md).\n";
  if (!p.source_file.empty()) w.out += "# Read from " + p.source_file + "\n";

  w.header("[run]");
  w.out += write_keys(run_keys(), p.run);

  w.header("[output]");
  w.out += write_keys(output_keys(), p.output);

  if (p.has_dem) write_dem(w, p);
  if (p.mesh) write_mesh(w, *p.mesh, p.source_file);
  if (p.fluid) write_fluid(w, *p.fluid);
  if (p.coupled()) {
    w.header("[coupling]");
    w.out += write_keys(coupling_keys(), p.coupling);
  }
  return w.out;
}

}  // namespace tumble::config
