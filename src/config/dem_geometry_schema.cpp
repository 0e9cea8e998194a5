/// Schema of the geometric parts of [dem]: walls (plane, box, cylinder, surface of revolution;
/// DESIGN.md section 3), the initial particles ([dem.particles] CSV file and [[dem.fill]]
/// regions) and the tracked particle ids.
#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "config/dem_schema.hpp"

namespace tumble::config::schema {

namespace {

std::string vec_text(const core::Vec3& v) { return fmt::format("[{}, {}, {}]", v.x, v.y, v.z); }

core::Vec3 nonzero_vec3(TableReader& r, std::string_view key, std::optional<core::Vec3> def) {
  const core::Vec3 v = r.vec3(key, def);
  if (!(core::norm(v) > 0)) r.fail(key, "must be a non-zero vector");
  return v;
}

/// Requires max > min componentwise (an axis-aligned box of positive size).
void check_box(TableReader& r, std::string_view max_key, const core::Vec3& lo,
               const core::Vec3& hi) {
  for (int c = 0; c < 3; ++c)
    if (!(hi[c] > lo[c]))
      r.fail(max_key, fmt::format("must exceed the minimum corner in every component: {} vs {}",
                                  vec_text(hi), vec_text(lo)));
}

dem::WallParams read_wall(TableReader& r, std::size_t index, const dem::DemParams& dem) {
  dem::WallParams w;
  w.line = r.line();
  w.name = r.string("name", fmt::format("wall{}", index));
  w.kind = r.enumeration<dem::WallKind>("kind", std::nullopt);
  w.material = r.string("material", std::nullopt);
  material_index(dem, r, "material", w.material);
  w.work_of_adhesion = r.number("work_of_adhesion", 0.0, non_negative());
  w.velocity = r.vec3("velocity", core::Vec3{});
  const std::string reason =
      "not used by a wall of kind '" + std::string(core::to_string(w.kind)) + "'";
  switch (w.kind) {
    case dem::WallKind::plane:
      r.reject({"box_min", "box_max", "axis", "radius", "inside", "profile"}, reason);
      w.point = r.vec3("point", std::nullopt);
      w.normal = nonzero_vec3(r, "normal", std::nullopt);
      break;
    case dem::WallKind::box:
      r.reject({"point", "normal", "axis", "radius", "inside", "profile"}, reason);
      w.box_min = r.vec3("box_min", std::nullopt);
      w.box_max = r.vec3("box_max", std::nullopt);
      check_box(r, "box_max", w.box_min, w.box_max);
      break;
    case dem::WallKind::cylinder:
      r.reject({"normal", "box_min", "box_max", "profile"}, reason);
      w.point = r.vec3("point", core::Vec3{});
      w.axis = nonzero_vec3(r, "axis", core::Vec3{0, 0, 1});
      w.radius = r.number("radius", std::nullopt, positive());
      w.inside = r.boolean("inside", true);
      break;
    case dem::WallKind::revolution: {
      r.reject({"normal", "box_min", "box_max", "radius"}, reason);
      w.point = r.vec3("point", core::Vec3{});
      w.axis = nonzero_vec3(r, "axis", core::Vec3{0, 0, 1});
      w.inside = r.boolean("inside", true);
      w.profile = r.pairs("profile");
      if (w.profile.size() < 2) r.fail("profile", "needs at least two [s, r] points");
      for (std::size_t k = 0; k < w.profile.size(); ++k) {
        if (!(w.profile[k][1] > 0))
          r.fail("profile",
                 fmt::format("radius r of point {} must be > 0 (got {})", k, w.profile[k][1]));
        if (k > 0 && !(w.profile[k][0] > w.profile[k - 1][0]))
          r.fail("profile", fmt::format("s must increase strictly: point {} has s = {} after {}", k,
                                        w.profile[k][0], w.profile[k - 1][0]));
      }
      break;
    }
  }
  r.finish();
  return w;
}

dem::FillParams read_fill(TableReader& r, const dem::DemParams& dem) {
  dem::FillParams f;
  f.line = r.line();
  f.kind = r.enumeration<dem::FillKind>("kind", dem::FillKind::random);
  f.region_min = r.vec3("region_min", std::nullopt);
  f.region_max = r.vec3("region_max", std::nullopt);
  check_box(r, "region_max", f.region_min, f.region_max);
  f.count = static_cast<int>(r.integer("count", std::nullopt, 1, 100'000'000));
  f.radius = r.number("radius", std::nullopt, positive());
  f.radius_spread = r.number("radius_spread", 0.0, Bound{0.0, 1.0, false, true});
  f.material = r.string("material", std::nullopt);
  material_index(dem, r, "material", f.material);
  f.velocity = r.vec3("velocity", core::Vec3{});
  f.seed = static_cast<unsigned>(r.integer("seed", 1, 0, 4'294'967'295LL));
  if (f.kind == dem::FillKind::lattice)
    f.packing = r.enumeration<dem::LatticePacking>("packing", dem::LatticePacking::cubic);
  else
    r.reject({"packing"}, "only used by kind = 'lattice'");
  r.finish();
  // The region must lie in the domain, and hold at least one sphere of the largest radius.
  for (int c = 0; c < 3; ++c) {
    if (f.region_min[c] < dem.domain_min[c])
      r.fail("region_min", fmt::format("lies outside dem.domain_min = {} (component {})",
                                       vec_text(dem.domain_min), c));
    if (f.region_max[c] > dem.domain_max[c])
      r.fail("region_max", fmt::format("lies outside dem.domain_max = {} (component {})",
                                       vec_text(dem.domain_max), c));
  }
  const double d_max = 2.0 * f.radius * (1.0 + f.radius_spread);
  for (int c = 0; c < 3; ++c)
    if (f.region_max[c] - f.region_min[c] < d_max)
      r.fail("region_max", fmt::format("the region is narrower ({:.6g}) than the largest particle "
                                       "diameter {:.6g} in component {}",
                                       f.region_max[c] - f.region_min[c], d_max, c));
  return f;
}

}  // namespace

void read_walls(TableReader& dem, dem::DemParams& out) {
  std::vector<TableReader> walls = dem.tables("walls");
  for (std::size_t i = 0; i < walls.size(); ++i) {
    dem::WallParams w = read_wall(walls[i], i, out);
    for (const dem::WallParams& other : out.walls)
      if (other.name == w.name)
        walls[i].fail("name",
                      fmt::format("wall '{}' is already defined at line {}", w.name, other.line));
    out.walls.push_back(std::move(w));
  }
}

void read_particle_sources(TableReader& dem, dem::DemParams& out) {
  TableReader p = dem.table("particles");
  if (p.present()) {
    dem::ParticleFileParams file;
    file.path = p.string("file", std::nullopt);
    file.line = p.line_of("file");
    p.finish();
    out.particle_file = file;
  }
  for (TableReader r : dem.tables("fill")) out.fills.push_back(read_fill(r, out));

  TableReader t = dem.table("track");
  const std::vector<std::int64_t> ids = t.integers("ids", std::vector<std::int64_t>{});
  t.finish();
  std::set<std::int64_t> seen;
  for (std::int64_t id : ids) {
    if (id < 0) t.fail("ids", fmt::format("particle ids are >= 0 (got {})", id));
    if (!seen.insert(id).second) t.fail("ids", fmt::format("id {} is listed twice", id));
    out.track.ids.push_back(static_cast<long>(id));
  }
}

}  // namespace tumble::config::schema
