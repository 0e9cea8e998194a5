/// The key tables of the geometric parts of [dem] (key_tables.hpp): [[dem.walls]] (the keys
/// of each wall kind), [[dem.fill]], [dem.particles] and [dem.track]. Their cross-checks
/// (material names, boxes, profiles, the region in the domain) are in dem_geometry_schema.cpp.
#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "config/key_tables.hpp"

namespace tumble::config {

namespace {

using dem::WallKind;
using dem::WallParams;

/// A vector key that must not be zero; required when `def` is nullopt.
template <class S>
Key<S> nonzero_vec3_key(std::string_view name, core::Vec3 S::*m, std::optional<core::Vec3> def,
                        std::string_view doc) {
  Key<S> k = vec3_key(name, m, def ? Need::defaulted : Need::required, doc);
  k.allowed = "non-zero 3-vector";
  k.read = [=](TableReader& r, S& s) {
    s.*m = r.vec3(name, def);
    if (!(core::norm(s.*m) > 0)) r.fail(name, "must be a non-zero vector");
  };
  return k;
}

/// Applies to the walls of the given kinds.
std::function<bool(const WallParams&)> kinds(std::initializer_list<WallKind> list) {
  const std::vector<WallKind> v(list);
  return [=](const WallParams& w) { return std::find(v.begin(), v.end(), w.kind) != v.end(); };
}

std::string not_this_kind(const WallParams& w) {
  return "not used by a wall of kind '" + std::string(core::to_string(w.kind)) + "'";
}

}  // namespace

std::string profile_text(const std::vector<std::array<double, 2>>& rows) {
  std::string out;
  for (const auto& row : rows)
    out += "  [" + toml_text::num(row[0]) + ", " + toml_text::num(row[1]) + "],\n";
  return "[\n" + out + "]";
}

const KeyTable<WallParams>& wall_keys() {
  using W = WallParams;
  const auto plane = kinds({WallKind::plane}), box = kinds({WallKind::box});
  const auto axial = kinds({WallKind::cylinder, WallKind::revolution});
  const auto pointed = kinds({WallKind::plane, WallKind::cylinder, WallKind::revolution});
  static const KeyTable<W> keys = {
      documented_default(
          custom_key<W>(
              "name", "", "non-empty, unique", "wall name",
              [](TableReader& r, W& w) { w.name = r.string("name", w.name); },  // "wall<i>"
              [](const W& w) { return toml_text::str(w.name); }),
          "`\"wall<i>\"` (i = index)"),
      required_enum_key("kind", &W::kind, "wall type"),
      string_key("material", &W::material, "wall material", Need::required),
      number_key("work_of_adhesion", &W::work_of_adhesion, Need::defaulted, non_negative(),
                 "W_PW [J/m^2]"),
      vec3_key("velocity", &W::velocity, Need::defaulted, "velocity of the wall surface [m/s]"),
      only_if(custom_key<W>(
                  "point", "plane: required; others `[0.0, 0.0, 0.0]`", "3 numbers",
                  "a point on the plane, or on the axis",
                  [](TableReader& r, W& w) {
                    w.point = r.vec3("point", w.kind == WallKind::plane
                                                  ? std::nullopt
                                                  : std::optional<core::Vec3>(core::Vec3{}));
                  },
                  [](const W& w) { return toml_text::vec(w.point); }),
              pointed, not_this_kind),
      only_if(nonzero_vec3_key("normal", &W::normal, std::nullopt, "normal to the particle side"),
              plane, not_this_kind),
      only_if(vec3_key("box_min", &W::box_min, Need::required, "lower corner of the box [m]"), box,
              not_this_kind),
      only_if(vec3_key("box_max", &W::box_max, Need::required, "upper corner of the box [m]"), box,
              not_this_kind),
      only_if(nonzero_vec3_key("axis", &W::axis, core::Vec3{0, 0, 1}, "axis direction"), axial,
              not_this_kind),
      only_if(number_key("radius", &W::radius, Need::required, positive(), "cylinder radius [m]"),
              kinds({WallKind::cylinder}), not_this_kind),
      only_if(bool_key("inside", &W::inside, "particles inside the surface"), axial, not_this_kind),
      only_if(custom_key<W>(
                  "profile", "required", ">= 2 pairs [s, r]", "radius r(s) along the axis",
                  [](TableReader& r, W& w) { w.profile = r.pairs("profile"); },
                  [](const W& w) { return profile_text(w.profile); }),
              kinds({WallKind::revolution}), not_this_kind),
  };
  return keys;
}

const KeyTable<dem::FillParams>& fill_keys() {
  using F = dem::FillParams;
  static const KeyTable<F> keys = {
      enum_key("kind", &F::kind, "random sequential placement or lattice sites"),
      only_if(enum_key("packing", &F::packing, "lattice: simple cubic or hexagonal close packing"),
              std::function<bool(const F&)>(
                  [](const F& f) { return f.kind == dem::FillKind::lattice; }),
              std::function<std::string(const F&)>(
                  [](const F&) { return std::string("only used by kind = 'lattice'"); })),
      vec3_key("region_min", &F::region_min, Need::required, "lower corner of the region [m]"),
      vec3_key("region_max", &F::region_max, Need::required, "upper corner of the region [m]"),
      integer_key("count", &F::count, Need::required, 1, 100'000'000, "number of spheres"),
      number_key("radius", &F::radius, Need::required, positive(), "mean radius r [m]"),
      number_key("radius_spread", &F::radius_spread, Need::defaulted, Bound{0.0, 1.0, false, true},
                 "radii uniform in r (1 - s) .. r (1 + s)"),
      string_key("material", &F::material, "material of the spheres", Need::required),
      vec3_key("velocity", &F::velocity, Need::defaulted, "initial velocity [m/s]"),
      integer_key("seed", &F::seed, Need::defaulted, 0, 4'294'967'295LL,
                  "seed of the random numbers"),
  };
  return keys;
}

const KeyTable<dem::ParticleFileParams>& particle_file_keys() {
  using P = dem::ParticleFileParams;
  static const KeyTable<P> keys = {
      string_key("file", &P::path, "CSV file of the initial particles", Need::required),
  };
  return keys;
}

const KeyTable<dem::TrackParams>& track_keys() {
  using T = dem::TrackParams;
  static const KeyTable<T> keys = {
      documented_default(
          custom_key<T>(
              "ids", "", "distinct integers in 0..N-1", "particles with their own CSV rows",
              [](TableReader& r, T& t) {
                std::set<std::int64_t> seen;
                for (std::int64_t id : r.integers("ids", std::vector<std::int64_t>{})) {
                  if (id < 0) r.fail("ids", fmt::format("particle ids are >= 0 (got {})", id));
                  if (!seen.insert(id).second)
                    r.fail("ids", fmt::format("id {} is listed twice", id));
                  t.ids.push_back(static_cast<long>(id));
                }
              },
              [](const T& t) {
                std::string ids;
                for (const long id : t.ids) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
                return "[" + ids + "]";
              }),
          "`[]`"),
  };
  return keys;
}

}  // namespace tumble::config
