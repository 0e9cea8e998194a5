/// [mesh] -> coarse mesh -> hierarchy, with mesh-module errors mapped to case-file keys, and
/// the `tumble check` mesh report (see mesh_setup.hpp).
#include "app/mesh_setup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <utility>

#include "core/enum_names.hpp"
#include "core/error.hpp"
#include "mesh/box_generator.hpp"
#include "mesh/dfg_channel_generator.hpp"
#include "mesh/gmsh_reader.hpp"
#include "mesh/mesh_quality.hpp"
#include "mesh/tube_generator.hpp"

namespace tumble::app {

namespace {

namespace fs = std::filesystem;

/// InputError on `key` of the case file (line of the key, or of [mesh] if it was defaulted).
[[noreturn]] void fail(const config::CaseParams& p, const std::string& key,
                       const std::string& what) {
  const int line = p.line_of(key);
  throw core::InputError(p.source_file, line > 0 ? line : p.line_of("mesh"), key, what);
}

mesh::GeneratedMesh read_gmsh_file(const config::CaseParams& p, const std::string& file) {
  const fs::path path = (fs::path(p.source_file).parent_path() / file).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    fail(p, "mesh.file",
         "cannot open the Gmsh mesh file '" + path.string() +
             "' (no such regular file; the path is relative to the case file)");
  try {
    return mesh::read_gmsh(path.string());
  } catch (const core::InputError&) {
    throw;
  } catch (const core::Error& e) {
    fail(p, "mesh.file", std::string("invalid Gmsh mesh: ") + e.what());
  }
}

mesh::GeneratedMesh generate(const config::CaseParams& p, const config::MeshParams& m) {
  switch (m.kind) {
    case config::MeshKind::box:
      return mesh::make_box(m.box.cells[0], m.box.cells[1], m.box.cells[2], m.box.lower,
                            m.box.upper, m.box.side_names);
    case config::MeshKind::tube: {
      mesh::TubeSpec spec;
      spec.profile = m.tube.profile;
      spec.n_square = m.tube.n_square;
      spec.n_radial = m.tube.n_radial;
      spec.n_axial = m.tube.n_axial;
      spec.square_fraction = m.tube.square_fraction;
      return mesh::make_tube(spec);
    }
    case config::MeshKind::dfg_channel:
      return mesh::make_dfg_channel(m.dfg);
    case config::MeshKind::gmsh:
      return read_gmsh_file(p, m.gmsh.file);
  }
  fail(p, "mesh.kind", "unknown mesh kind");
}

/// The key most likely responsible for a generator error.
std::string generator_key(const config::MeshParams& m) {
  switch (m.kind) {
    case config::MeshKind::box:
      return "mesh.cells";
    case config::MeshKind::tube:
      return m.tube.profile_file.empty() ? "mesh.profile" : "mesh.profile_file";
    case config::MeshKind::dfg_channel:
      return "mesh.kind";
    case config::MeshKind::gmsh:
      return "mesh.file";
  }
  return "mesh";
}

std::string name_list(const auto& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
  return out.empty() ? "none" : out;
}

void check_boundary_names(const config::CaseParams& p, const mesh::MeshLevel& coarse) {
  const std::vector<std::string>& want = p.mesh->boundary_names;
  if (want.empty()) return;
  std::vector<std::string> have;
  for (const mesh::BoundaryPart& b : coarse.boundary_parts) have.push_back(b.name);
  std::vector<std::string> missing, extra;
  for (const std::string& n : want)
    if (std::find(have.begin(), have.end(), n) == have.end()) missing.push_back(n);
  for (const std::string& n : have)
    if (std::find(want.begin(), want.end(), n) == want.end()) extra.push_back(n);
  if (missing.empty() && extra.empty()) return;
  std::string what = "the mesh's boundary parts are " + name_list(have);
  if (!missing.empty()) what += "; missing: " + name_list(missing);
  if (!extra.empty()) what += "; not listed: " + name_list(extra);
  fail(p, "mesh.boundary_names", what);
}

}  // namespace

mesh::GeneratedMesh generate_coarse_mesh(const config::CaseParams& p) {
  if (!p.mesh) throw core::InputError(p.source_file, 0, "mesh", "the case has no [mesh] table");
  try {
    return generate(p, *p.mesh);
  } catch (const core::InputError&) {
    throw;
  } catch (const core::Error& e) {
    fail(p, generator_key(*p.mesh), std::string("cannot build the coarse mesh: ") + e.what());
  }
}

mesh::MeshHierarchy build_mesh_hierarchy(const config::CaseParams& p) {
  mesh::GeneratedMesh g = generate_coarse_mesh(p);
  check_boundary_names(p, g.coarse);
  const int levels = p.mesh->refinements;
  // The hierarchy is built in one go; only if that fails are the levels refined once more one
  // by one, to name the failing level in the message.
  try {
    return mesh::MeshHierarchy(g.coarse, levels, g.projections);
  } catch (const core::Error& e) {
    const std::string first = e.what();
    mesh::MeshLevel m = std::move(g.coarse);
    for (int l = 1; l <= levels; ++l) {
      mesh::LevelTransfer t;
      try {
        m = mesh::refine(m, g.projections, t);
      } catch (const core::Error& e2) {
        fail(p, "mesh.refinements",
             fmt::format("refinement to level {} ({} elements) failed: {}", l,
                         8LL * m.num_elements(), e2.what()));
      }
    }
    fail(p, "mesh.refinements", "building the mesh hierarchy failed: " + first);
  }
}

std::string mesh_report(const config::MeshParams& params, const mesh::MeshHierarchy& h,
                        const std::string& indent) {
  const mesh::MeshLevel& coarse = h.level(0);
  std::vector<std::string> parts;
  for (const mesh::BoundaryPart& b : coarse.boundary_parts) parts.push_back(b.name);
  std::string out = fmt::format(
      "{}mesh: {}{}, {} refinement{}, {} level{}; boundary parts {}\n", indent,
      core::to_string(params.kind),
      params.kind == config::MeshKind::gmsh ? " (" + params.gmsh.file + ")" : std::string(),
      params.refinements, params.refinements == 1 ? "" : "s", h.num_levels(),
      h.num_levels() == 1 ? "" : "s", name_list(parts));
  for (int l = 0; l < h.num_levels(); ++l) {
    const mesh::MeshLevel& m = h.level(l);
    double volume = 0.0;
    for (const double v : m.elem_volume) volume += v;
    out += fmt::format("{}  level {}: {} elements (volume {:.12g}), {} faces, {} vertices\n",
                       indent, l, m.num_elements(), volume, m.num_faces(), m.num_vertices());
    std::vector<long long> faces(m.boundary_parts.size(), 0);
    std::vector<double> area(m.boundary_parts.size(), 0.0);
    for (const mesh::Index f : m.boundary_faces) {
      ++faces[static_cast<std::size_t>(m.face_boundary[f])];
      area[static_cast<std::size_t>(m.face_boundary[f])] += m.face_area[f];
    }
    for (std::size_t b = 0; b < m.boundary_parts.size(); ++b)
      out += fmt::format("{}    part '{}' (id {}): {} faces, area {:.12g}\n", indent,
                         m.boundary_parts[b].name, b, faces[b], area[b]);
    const std::string quality = mesh::quality_report(mesh::compute_quality(m));
    std::size_t start = 0;
    while (start < quality.size()) {
      const std::size_t end = quality.find('\n', start);
      const std::size_t stop = end == std::string::npos ? quality.size() : end;
      out += indent + "    " + quality.substr(start, stop - start) + "\n";
      start = stop + 1;
    }
  }
  return out;
}

}  // namespace tumble::app
