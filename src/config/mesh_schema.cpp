/// Schema of [mesh]: generator kind and its parameters (box, tube, dfg_channel, gmsh), the
/// number of uniform refinements and the expected boundary part names; the tube profile CSV.
#include "config/mesh_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/error.hpp"

namespace tumble::config::schema {

namespace {

namespace fs = std::filesystem;

/// Keys of each kind; a key of another kind is rejected ("not used by a mesh of kind ...").
const std::vector<std::string_view> kBoxKeys = {"cells", "lower", "upper", "side_names"};
const std::vector<std::string_view> kTubeKeys = {"profile",  "profile_file", "n_square",
                                                 "n_radial", "n_axial",      "square_fraction"};
const std::vector<std::string_view> kDfgKeys = {"n_ring", "n_radial", "n_upstream", "n_downstream",
                                                "n_z"};
const std::vector<std::string_view> kGmshKeys = {"file"};

/// Upper bound for a single element count along one direction (the total is bounded by
/// kMaxMeshElements anyway; this only keeps the products below overflow).
constexpr std::int64_t kMaxCount = 1 << 20;

void reject_other_kinds(TableReader& r, MeshKind kind, const std::vector<std::string_view>& own) {
  const std::string reason =
      "not used by a mesh of kind '" + std::string(core::to_string(kind)) + "'";
  for (const auto* keys : {&kBoxKeys, &kTubeKeys, &kDfgKeys, &kGmshKeys})
    for (std::string_view k : *keys)
      if (std::find(own.begin(), own.end(), k) == own.end()) r.reject({k}, reason);
}

int count(TableReader& r, std::string_view key, int def) {
  return static_cast<int>(r.integer(key, def, 1, kMaxCount));
}

void read_box(TableReader& r, BoxMeshParams& b) {
  const std::vector<std::int64_t> cells = r.integers("cells", std::nullopt);
  if (cells.size() != 3)
    r.fail("cells", fmt::format("expected 3 integers [nx, ny, nz], got {}", cells.size()));
  for (int c = 0; c < 3; ++c) {
    if (cells[c] < 1 || cells[c] > kMaxCount)
      r.fail("cells",
             fmt::format("component {} must be in [1, {}] (got {})", c, kMaxCount, cells[c]));
    b.cells[c] = static_cast<int>(cells[c]);
  }
  b.lower = r.vec3("lower", core::Vec3{0, 0, 0});
  b.upper = r.vec3("upper", std::nullopt);
  for (int c = 0; c < 3; ++c)
    if (!(b.upper[c] > b.lower[c]))
      r.fail("upper",
             fmt::format("component {} ({}) must be > lower's ({})", c, b.upper[c], b.lower[c]));
  if (r.has("side_names")) {
    const std::vector<std::string> names = r.strings("side_names", std::nullopt);
    if (names.size() == 1) {
      b.side_names.fill(names[0]);
    } else if (names.size() == 6) {
      std::copy(names.begin(), names.end(), b.side_names.begin());
    } else {
      r.fail("side_names",
             fmt::format("expected 6 names (sides xmin, xmax, ymin, ymax, zmin, zmax) or one "
                         "name for all sides, got {}",
                         names.size()));
    }
  }
}

/// Knots: at least two, z strictly increasing, r > 0 (what the tube generator requires).
/// `fail_at(k, what)` throws for knot k.
template <class Fail>
void check_profile(const std::vector<std::array<double, 2>>& p, Fail fail_at) {
  if (p.size() < 2)
    fail_at(p.size(), fmt::format("needs at least two [z, r] points, got {}", p.size()));
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!(p[k][1] > 0))
      fail_at(k, fmt::format("radius r of point {} must be > 0 (got {})", k, p[k][1]));
    if (k > 0 && !(p[k][0] > p[k - 1][0]))
      fail_at(k, fmt::format("z must increase strictly: point {} has z = {} after {}", k, p[k][0],
                             p[k - 1][0]));
  }
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

bool parse_number(const std::string& f, double& v) {
  const char* b = f.data() + (!f.empty() && f[0] == '+' ? 1 : 0);
  const auto [end, ec] = std::from_chars(b, f.data() + f.size(), v);
  return !f.empty() && ec == std::errc() && end == f.data() + f.size() && std::isfinite(v);
}

/// The profile CSV: rows "z, r"; '#' comment lines and blank lines are skipped, an optional
/// first row "z,r" is the header. Errors name the CSV file and row.
std::vector<std::array<double, 2>> read_profile_csv(TableReader& r, const std::string& name) {
  const fs::path path = (fs::path(r.file()).parent_path() / name).lexically_normal();
  const std::string shown = path.string();
  std::ifstream in(path);
  if (!in) r.fail("profile_file", "cannot open the profile file '" + shown + "'");
  const std::string key = r.key_path("profile_file");
  std::vector<std::array<double, 2>> out;
  std::vector<int> lines;
  std::string text;
  int line = 0;
  bool first = true;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const std::string t = trim(text);
    if (t.empty() || t[0] == '#') continue;
    const std::size_t comma = t.find(',');
    const std::string a = trim(t.substr(0, comma));
    const std::string b = comma == std::string::npos ? "" : trim(t.substr(comma + 1));
    const bool is_first = first;
    first = false;
    if (is_first && a == "z" && b == "r") continue;  // header row
    std::array<double, 2> row{};
    if (comma == std::string::npos || b.find(',') != std::string::npos ||
        !parse_number(a, row[0]) || !parse_number(b, row[1]))
      throw core::InputError(shown, line, key,
                             "expected a row 'z, r' of two finite numbers (optional header row "
                             "'z,r', '#' comments), got '" +
                                 t + "'");
    out.push_back(row);
    lines.push_back(line);
  }
  check_profile(out, [&](std::size_t k, const std::string& what) {
    throw core::InputError(shown, k < lines.size() ? lines[k] : line, key, what);
  });
  return out;
}

void read_tube(TableReader& r, TubeMeshParams& t) {
  const bool inline_table = r.has("profile"), file = r.has("profile_file");
  if (inline_table && file)
    r.fail("profile_file", fmt::format("give the meridian either as profile (line {}) or as "
                                       "profile_file, not both",
                                       r.line_of("profile")));
  if (!inline_table && !file)
    r.fail("profile",
           "missing required key: give the meridian as profile = [[z, r], ...] or "
           "as profile_file = \"file.csv\"");
  if (inline_table) {
    t.profile = r.pairs("profile");
    check_profile(t.profile,
                  [&](std::size_t, const std::string& what) { r.fail("profile", what); });
  } else {
    t.profile_file = r.string("profile_file", std::nullopt);
    t.profile = read_profile_csv(r, t.profile_file);
  }
  t.n_square = count(r, "n_square", 2);
  t.n_radial = count(r, "n_radial", 2);
  const std::int64_t segments = static_cast<std::int64_t>(t.profile.size()) - 1;
  t.n_axial = count(r, "n_axial", static_cast<int>(std::max<std::int64_t>(4, segments)));
  if (t.n_axial < segments)
    r.fail("n_axial", fmt::format("must be at least the number of profile segments ({}), so "
                                  "that every knot is a vertex plane (got {})",
                                  segments, t.n_axial));
  t.square_fraction = r.number("square_fraction", 0.35, Bound{0.0, 0.7, true, true});
}

void read_dfg(TableReader& r, DfgMeshParams& d) {
  d.n_ring = count(r, "n_ring", 4);
  d.n_radial = count(r, "n_radial", 3);
  d.n_upstream = count(r, "n_upstream", 3);
  d.n_downstream = count(r, "n_downstream", 12);
  d.n_z = count(r, "n_z", 4);
}

}  // namespace

std::int64_t coarse_element_count(const MeshParams& m) {
  switch (m.kind) {
    case MeshKind::box:
      return std::int64_t{m.box.cells[0]} * m.box.cells[1] * m.box.cells[2];
    case MeshKind::tube: {
      const std::int64_t s = m.tube.n_square;
      return (s * s + 4 * s * m.tube.n_radial) * m.tube.n_axial;
    }
    case MeshKind::dfg_channel: {
      const std::int64_t ring = m.dfg.n_ring;
      return (4 * ring * m.dfg.n_radial + ring * (m.dfg.n_upstream + m.dfg.n_downstream)) *
             m.dfg.n_z;
    }
    case MeshKind::gmsh:
      return 0;
  }
  return 0;
}

MeshParams read_mesh(TableReader& r) {
  MeshParams m;
  m.kind = r.enumeration<MeshKind>("kind", std::nullopt);
  m.refinements = static_cast<int>(r.integer("refinements", 0, 0, 9));
  if (r.has("boundary_names")) {
    m.boundary_names = r.strings("boundary_names", std::nullopt);
    if (m.boundary_names.empty()) r.fail("boundary_names", "must list at least one name");
    std::set<std::string> seen;
    for (const std::string& n : m.boundary_names)
      if (!seen.insert(n).second) r.fail("boundary_names", "'" + n + "' is listed twice");
  }
  switch (m.kind) {
    case MeshKind::box:
      reject_other_kinds(r, m.kind, kBoxKeys);
      read_box(r, m.box);
      break;
    case MeshKind::tube:
      reject_other_kinds(r, m.kind, kTubeKeys);
      read_tube(r, m.tube);
      break;
    case MeshKind::dfg_channel:
      reject_other_kinds(r, m.kind, kDfgKeys);
      read_dfg(r, m.dfg);
      break;
    case MeshKind::gmsh:
      reject_other_kinds(r, m.kind, kGmshKeys);
      m.gmsh.file = r.string("file", std::nullopt);
      break;
  }
  r.finish();

  // Every refinement multiplies the element count by 8 (refine() holds 32-bit indices).
  const std::int64_t e0 = coarse_element_count(m);
  if (e0 > kMaxMeshElements)
    r.fail("", fmt::format("the coarse mesh would have {} elements, more than the {} that "
                           "32-bit indices allow",
                           e0, kMaxMeshElements));
  if (e0 > 0 && (e0 << (3 * m.refinements)) > kMaxMeshElements)
    r.fail("refinements",
           fmt::format("{} refinements of the {} coarse elements give {} elements on the finest "
                       "level, more than the {} that 32-bit indices allow",
                       m.refinements, e0, e0 << (3 * m.refinements), kMaxMeshElements));
  return m;
}

}  // namespace tumble::config::schema
