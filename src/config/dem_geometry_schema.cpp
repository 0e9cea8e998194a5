/// Schema of the geometric parts of [dem]: walls (plane, box, cylinder, surface of revolution;
/// DESIGN.md section 3), the initial particles ([dem.particles] CSV file and [[dem.fill]]
/// regions) and the tracked particle ids.
#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "config/dem_schema.hpp"
#include "config/key_tables.hpp"

namespace tumble::config::schema {

namespace {

std::string vec_text(const core::Vec3& v) { return fmt::format("[{}, {}, {}]", v.x, v.y, v.z); }

/// Requires max > min componentwise (an axis-aligned box of positive size).
void check_box(TableReader& r, std::string_view max_key, const core::Vec3& lo,
               const core::Vec3& hi) {
  for (int c = 0; c < 3; ++c)
    if (!(hi[c] > lo[c]))
      r.fail(max_key, fmt::format("must exceed the minimum corner in every component: {} vs {}",
                                  vec_text(hi), vec_text(lo)));
}

/// A wall's profile: at least two points, s strictly increasing, r > 0.
void check_wall_profile(TableReader& r, const std::vector<std::array<double, 2>>& p) {
  if (p.size() < 2) r.fail("profile", "needs at least two [s, r] points");
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!(p[k][1] > 0))
      r.fail("profile", fmt::format("radius r of point {} must be > 0 (got {})", k, p[k][1]));
    if (k > 0 && !(p[k][0] > p[k - 1][0]))
      r.fail("profile", fmt::format("s must increase strictly: point {} has s = {} after {}", k,
                                    p[k][0], p[k - 1][0]));
  }
}

dem::WallParams read_wall(TableReader& r, std::size_t index, const dem::DemParams& dem) {
  dem::WallParams w;
  w.line = r.line();
  w.name = fmt::format("wall{}", index);  // the default of `name`
  read_keys(r, wall_keys(), w);
  material_index(dem, r, "material", w.material);
  if (w.kind == dem::WallKind::box) check_box(r, "box_max", w.box_min, w.box_max);
  if (w.kind == dem::WallKind::revolution) check_wall_profile(r, w.profile);
  r.finish();
  return w;
}

dem::FillParams read_fill(TableReader& r, const dem::DemParams& dem) {
  dem::FillParams f;
  f.line = r.line();
  read_keys(r, fill_keys(), f);
  check_box(r, "region_max", f.region_min, f.region_max);
  material_index(dem, r, "material", f.material);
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
    read_keys(p, particle_file_keys(), file);
    file.line = p.line_of("file");
    p.finish();
    out.particle_file = file;
  }
  for (TableReader r : dem.tables("fill")) out.fills.push_back(read_fill(r, out));

  TableReader t = dem.table("track");
  read_keys(t, track_keys(), out.track);
  t.finish();
}

}  // namespace tumble::config::schema
