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

#include "config/key_tables.hpp"
#include "config/toml_writer.hpp"
#include "core/error.hpp"

namespace tumble::config {

namespace {

namespace fs = std::filesystem;

/// Upper bound for a single element count along one direction (the total is bounded by
/// kMaxMeshElements anyway; this only keeps the products below overflow).
constexpr std::int64_t kMaxCount = 1 << 20;

int count(TableReader& r, std::string_view key, int def) {
  return static_cast<int>(r.integer(key, def, 1, kMaxCount));
}

std::string strs(const auto& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + toml_text::str(n);
  return "[" + out + "]";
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

/// The meridian: `profile` inline or from `profile_file`, exactly one of them.
void read_meridian(TableReader& r, TubeMeshParams& t) {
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
}

/// An element count along one direction, 1..2^20.
template <class S>
Key<S> count_key(std::string_view name, int S::*m, std::string_view doc) {
  return integer_key(name, m, Need::defaulted, 1, kMaxCount, doc);
}

}  // namespace

const KeyTable<MeshParams>& mesh_keys() {
  using M = MeshParams;
  static const KeyTable<M> keys = {
      required_enum_key("kind", &M::kind, "coarse mesh source"),
      integer_key("refinements", &M::refinements, Need::defaulted, 0, 9, "uniform refinements L"),
      written_if(
          custom_key<M>(
              "boundary_names", "none (no check)", "distinct non-empty strings",
              "the boundary part names the mesh must have",
              [](TableReader& r, M& m) {
                if (!r.has("boundary_names")) return r.declare({"boundary_names"});
                m.boundary_names = r.strings("boundary_names", std::nullopt);
                if (m.boundary_names.empty())
                  r.fail("boundary_names", "must list at least one name");
                std::set<std::string> seen;
                for (const std::string& n : m.boundary_names)
                  if (!seen.insert(n).second)
                    r.fail("boundary_names", "'" + n + "' is listed twice");
              },
              [](const M& m) { return strs(m.boundary_names); }),
          std::function<bool(const M&)>([](const M& m) { return !m.boundary_names.empty(); })),
  };
  return keys;
}

const KeyTable<BoxMeshParams>& box_mesh_keys() {
  using B = BoxMeshParams;
  static const KeyTable<B> keys = {
      custom_key<B>(
          "cells", "required", "3 integers [nx, ny, nz], each 1..2^20", "hexahedra per direction",
          [](TableReader& r, B& b) {
            const std::vector<std::int64_t> cells = r.integers("cells", std::nullopt);
            if (cells.size() != 3)
              r.fail("cells",
                     fmt::format("expected 3 integers [nx, ny, nz], got {}", cells.size()));
            for (int c = 0; c < 3; ++c) {
              if (cells[c] < 1 || cells[c] > kMaxCount)
                r.fail("cells", fmt::format("component {} must be in [1, {}] (got {})", c,
                                            kMaxCount, cells[c]));
              b.cells[c] = static_cast<int>(cells[c]);
            }
          },
          [](const B& b) {
            std::string s = "[";  // appended piecewise: "[" + std::string trips GCC 12's -Wrestrict
            for (int c = 0; c < 3; ++c) {
              if (c > 0) s += ", ";
              s += std::to_string(b.cells[c]);
            }
            return s + "]";
          }),
      vec3_key("lower", &B::lower, Need::defaulted, "lower corner [m]"),
      vec3_key("upper", &B::upper, Need::required, "upper corner [m]"),
      documented_default(
          custom_key<B>(
              "side_names", "", "6 non-empty strings, or 1 for all sides",
              "boundary part of each side",
              [](TableReader& r, B& b) {
                if (!r.has("side_names")) return r.declare({"side_names"});
                const std::vector<std::string> names = r.strings("side_names", std::nullopt);
                if (names.size() == 1) {
                  b.side_names.fill(names[0]);
                } else if (names.size() == 6) {
                  std::copy(names.begin(), names.end(), b.side_names.begin());
                } else {
                  r.fail("side_names",
                         fmt::format("expected 6 names (sides xmin, xmax, ymin, ymax, zmin, zmax) "
                                     "or one name for all sides, got {}",
                                     names.size()));
                }
              },
              [](const B& b) { return strs(b.side_names); }),
          "`" + strs(B{}.side_names) + "`"),
  };
  return keys;
}

const KeyTable<TubeMeshParams>& tube_mesh_keys() {
  using T = TubeMeshParams;
  static const KeyTable<T> keys = {
      custom_key<T>("profile", "one of `profile`, `profile_file` required", ">= 2 pairs [z, r]",
                    "meridian r(z)", read_meridian,
                    [](const T& t) { return profile_text(t.profile); }),
      // Read with `profile`; written inline as `profile` (effective_config.cpp names the file).
      written_if(
          custom_key<T>(
              "profile_file", "-", "path of a readable CSV file", "the meridian from a file",
              [](TableReader&, T&) {}, [](const T& t) { return toml_text::str(t.profile_file); }),
          std::function<bool(const T&)>([](const T&) { return false; })),
      count_key("n_square", &T::n_square, "elements along a side of the central square"),
      count_key("n_radial", &T::n_radial, "element layers between the square and the wall"),
      documented_default(
          custom_key<T>(
              "n_axial", "", "integer >= number of profile segments", "element layers along z",
              [](TableReader& r, T& t) {
                const std::int64_t segments = static_cast<std::int64_t>(t.profile.size()) - 1;
                t.n_axial = count(r, "n_axial",
                                  static_cast<int>(std::max<std::int64_t>(T{}.n_axial, segments)));
                if (t.n_axial < segments)
                  r.fail("n_axial",
                         fmt::format("must be at least the number of profile segments ({}), so "
                                     "that every knot is a vertex plane (got {})",
                                     segments, t.n_axial));
              },
              [](const T& t) { return std::to_string(t.n_axial); }),
          "`4`, or the number of profile segments if larger"),
      number_key("square_fraction", &T::square_fraction, Need::defaulted,
                 Bound{0.0, 0.7, true, true}, "half-side of the central square / r"),
  };
  return keys;
}

const KeyTable<DfgMeshParams>& dfg_mesh_keys() {
  using D = DfgMeshParams;
  static const KeyTable<D> keys = {
      count_key("n_ring", &D::n_ring, "elements around a quarter of the cylinder"),
      count_key("n_radial", &D::n_radial, "element layers between the cylinder and the square"),
      count_key("n_upstream", &D::n_upstream, "elements between the inflow and the square"),
      count_key("n_downstream", &D::n_downstream, "elements between the square and the outflow"),
      count_key("n_z", &D::n_z, "elements along z"),
  };
  return keys;
}

const KeyTable<GmshMeshParams>& gmsh_mesh_keys() {
  using G = GmshMeshParams;
  static const KeyTable<G> keys = {
      string_key("file", &G::file, "a hexahedral Gmsh MSH 2.2 or 4.1 file", Need::required),
  };
  return keys;
}

}  // namespace tumble::config

namespace tumble::config::schema {

namespace {

/// Reads the keys of the mesh's kind (table `keys` into `sub`) after rejecting those of the
/// other kinds ("not used by a mesh of kind ...").
template <class S>
void read_kind(TableReader& r, MeshKind kind, const KeyTable<S>& keys, S& sub) {
  const std::string reason =
      "not used by a mesh of kind '" + std::string(core::to_string(kind)) + "'";
  const std::vector<std::string_view> own = key_names(keys);
  for (const auto& names : {key_names(box_mesh_keys()), key_names(tube_mesh_keys()),
                            key_names(dfg_mesh_keys()), key_names(gmsh_mesh_keys())})
    for (std::string_view k : names)
      if (std::find(own.begin(), own.end(), k) == own.end()) r.reject({k}, reason);
  read_keys(r, keys, sub);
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
  read_keys(r, mesh_keys(), m);
  switch (m.kind) {
    case MeshKind::box:
      read_kind(r, m.kind, box_mesh_keys(), m.box);
      for (int c = 0; c < 3; ++c)
        if (!(m.box.upper[c] > m.box.lower[c]))
          r.fail("upper", fmt::format("component {} ({}) must be > lower's ({})", c, m.box.upper[c],
                                      m.box.lower[c]));
      break;
    case MeshKind::tube:
      read_kind(r, m.kind, tube_mesh_keys(), m.tube);
      break;
    case MeshKind::dfg_channel:
      read_kind(r, m.kind, dfg_mesh_keys(), m.dfg);
      break;
    case MeshKind::gmsh:
      read_kind(r, m.kind, gmsh_mesh_keys(), m.gmsh);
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
