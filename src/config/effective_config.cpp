/// effective_config_toml: CaseParams -> TOML text with every default written out, in the
/// layout of docs/case-file.md; settings_summary: the same walk over the key tables, listing
/// the keys not at their default (the settings part of `tumble check`). Numbers are written in the
/// shortest form that reads back to the same double (toml_writer.hpp), so
/// load_case(effective_config_toml(p)) reproduces p exactly. The fluid solver tables are written
/// back as they were given (keys sorted; text kept by the reader,
/// config::SolverTableParams::written): their defaults are filled in by the reader, the effective
/// solver trees go to solvers.txt.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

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

/// Writes the tables either as TOML (every key that applies) or as the check summary (one
/// line per table with the keys whose value is not the default text, required keys always).
struct Writer {
  bool summary = false;
  std::string out;
  std::string open;                ///< summary: the header of the table being collected
  std::vector<std::string> items;  ///< summary: its "key = value" items

  void header(const std::string& h) {
    if (!summary) {
      out += "\n" + h + "\n";
      return;
    }
    flush();
    open = h;
  }
  /// The keys of a table that apply to s, into the open table.
  template <class S>
  void keys(const KeyTable<S>& table, const S& s) {
    if (!summary) {
      out += write_keys(table, s);
      return;
    }
    for (const Key<S>& k : table) {
      if (!is_written(k, s)) continue;
      const std::string v = k.write(s);
      // At its default: the member initializer's text, or the documented default of a key
      // whose default is not a member initializer (a list, a derived value).
      if ((!k.default_text.empty() && v == k.default_text) || k.doc_default == "`" + v + "`")
        continue;
      // A long value (a profile table, a list of names) is cut: the effective configuration
      // has it whole.
      items.push_back(std::string(k.name) + " = " +
                      (v.size() <= 60 ? v : v.substr(0, 48) + " ..."));
    }
  }
  template <class S>
  void section(const std::string& h, const KeyTable<S>& table, const S& s) {
    header(h);
    keys(table, s);
  }
  /// TOML-only text (comments, the solver tables as given).
  void raw(const std::string& text) {
    if (!summary) out += text;
  }
  /// Summary: the open table's line, wrapped at 100 columns with a 6-space indent.
  void flush() {
    if (open.empty()) return;
    std::string line = "    " + open;
    if (items.empty()) items.push_back("defaults");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string item = items[i] + (i + 1 < items.size() ? "," : "");
      if (line.size() + 1 + item.size() > 100 && line.size() > 6) {
        out += line + "\n";
        line = "      " + item;
      } else {
        line += " " + item;
      }
    }
    out += line + "\n";
    open.clear();
    items.clear();
  }
};

/// Absolute, so that a file named in the case also reads correctly from the output folder.
std::string absolute_path(const std::string& source_file, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path base = fs::path(source_file).parent_path();
  return fs::absolute(base / path).lexically_normal().string();
}

/// [dem] and its sub-tables.
void write_dem(Writer& w, const CaseParams& p) {
  const dem::DemParams& d = p.dem;
  w.section("[dem]", dem_keys(), d);
  w.section("[dem.contact]", contact_keys(), d.contact);
  w.section("[dem.integrator]", integrator_keys(), d.integrator);
  w.section("[dem.neighbours]", neighbour_keys(), d.neighbours);
  for (const dem::MaterialParams& m : d.materials)
    w.section("[[dem.materials]]", material_keys(), m);
  for (const dem::AdhesionParams& a : d.adhesion) w.section("[[dem.adhesion]]", adhesion_keys(), a);
  for (const dem::WallParams& wall : d.walls) w.section("[[dem.walls]]", wall_keys(), wall);
  if (d.particle_file) {
    // Absolute, so that the file also reads correctly from the output folder.
    dem::ParticleFileParams file = *d.particle_file;
    file.path = absolute_path(p.source_file, file.path);
    w.section("[dem.particles]", particle_file_keys(), file);
  }
  for (const dem::FillParams& f : d.fills) w.section("[[dem.fill]]", fill_keys(), f);
  w.section("[dem.track]", track_keys(), d.track);
}

/// [mesh]: the keys of its kind only. A tube profile read from a CSV file is written inline
/// (the file is named in a comment), so that the output folder keeps the profile used; a Gmsh
/// file is written absolute.
void write_mesh(Writer& w, const MeshParams& m, const std::string& source_file) {
  w.section("[mesh]", mesh_keys(), m);
  switch (m.kind) {
    case MeshKind::box:
      w.keys(box_mesh_keys(), m.box);
      break;
    case MeshKind::tube:
      if (!m.tube.profile_file.empty())
        w.raw("# profile read from " + absolute_path(source_file, m.tube.profile_file) + "\n");
      w.keys(tube_mesh_keys(), m.tube);
      break;
    case MeshKind::dfg_channel:
      w.keys(dfg_mesh_keys(), m.dfg);
      break;
    case MeshKind::gmsh:
      w.keys(gmsh_mesh_keys(), GmshMeshParams{absolute_path(source_file, m.gmsh.file)});
      break;
  }
}

/// [fluid] and its sub-tables.
void write_fluid(Writer& w, const FluidParams& f) {
  w.section("[fluid]", fluid_keys(), f);
  w.section("[fluid.time]", fluid_time_keys(), f.time);
  w.section("[fluid.stabilisation]", fluid_stabilisation_keys(), f.stabilisation);
  if (f.time.scheme == fluid::TimeScheme::steady)
    w.section("[fluid.steady]", fluid_steady_keys(), f.steady);
  else
    w.section("[fluid.nonlinear]", fluid_nonlinear_keys(), f.nonlinear);
  for (const FluidBoundaryParams& b : f.boundaries)
    w.section("[[fluid.boundary]]", fluid_boundary_keys(), b);
  for (const SolverTableParams* t : {&f.momentum_solver, &f.pressure_solver})
    if (t->present()) w.raw(t->written);
  for (const FluidForceParams& force : f.forces)
    w.section("[[fluid.force]]", fluid_force_keys(), force);
  for (const FluidProbeParams& probe : f.probes)
    w.section("[[fluid.probe]]", fluid_probe_keys(), probe);
}

/// Every table of the case, in the order of docs/case-file.md.
void write_case(Writer& w, const CaseParams& p) {
  w.section("[run]", run_keys(), p.run);
  w.section("[output]", output_keys(), p.output);
  if (p.has_dem) write_dem(w, p);
  if (p.mesh) write_mesh(w, *p.mesh, p.source_file);
  if (p.fluid) write_fluid(w, *p.fluid);
  if (p.coupled()) w.section("[coupling]", coupling_keys(), p.coupling);
  w.flush();
}

}  // namespace

std::string effective_config_toml(const CaseParams& p) {
  Writer w;
  w.out = "# Effective configuration of case " + str(p.run.name) +
          " with every default filled in (docs/case-file.md).\n";
  if (!p.source_file.empty()) w.out += "# Read from " + p.source_file + "\n";
  write_case(w, p);
  return w.out;
}

std::string settings_summary(const CaseParams& p) {
  Writer w;
  w.summary = true;
  write_case(w, p);
  return w.out;
}

}  // namespace tumble::config
