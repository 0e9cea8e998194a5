/// Initial particles: CSV rows, random and lattice fills, validation (see particle_init.hpp).
#include "dem/particle_init.hpp"

#include "dem/contact/contact_model.hpp"
#include "dem/contact/pair_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/error.hpp"
#include "dem/walls.hpp"

namespace tumble::dem {

namespace {

namespace fs = std::filesystem;

constexpr double kLatticeGap = 1e-6;             ///< relative gap between lattice neighbours
constexpr long kMaxConsecutiveMisses = 200'000;  ///< random fill: trials for one sphere
constexpr double kMaxSolidFraction = 0.64;       ///< random close packing of spheres

std::string vec_text(const Vec3& v) {
  return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.x, v.y, v.z);
}

/// Hashed uniform grid of cubic cells with edge >= the largest diameter, filled incrementally:
/// two overlapping spheres lie in the same or adjacent cells. Distant cells may share a hash
/// key (coordinates wrap at 2^21), which only adds candidates, never loses one.
class HashGrid {
 public:
  HashGrid(const Vec3& origin, double edge) : origin_(origin), inv_edge_(1.0 / edge) {}

  void insert(const Vec3& x) {
    const auto c = coords(x);
    auto [it, fresh] = head_.try_emplace(key(c[0], c[1], c[2]), -1);
    next_.push_back(it->second);
    it->second = static_cast<int>(next_.size()) - 1;
  }

  /// First point index j (in the 27 cells around x) for which hit(j) is true, or -1.
  template <class Hit>
  int find(const Vec3& x, Hit&& hit) const {
    const auto c = coords(x);
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = head_.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == head_.end()) continue;
          for (int j = it->second; j >= 0; j = next_[j])
            if (hit(j)) return j;
        }
    return -1;
  }

 private:
  std::array<std::int64_t, 3> coords(const Vec3& x) const {
    return {cell((x.x - origin_.x) * inv_edge_), cell((x.y - origin_.y) * inv_edge_),
            cell((x.z - origin_.z) * inv_edge_)};
  }
  /// floor(t), clamped to +-2^52 before the conversion (a CSV row far outside the domain, which
  /// is rejected only after its insertion, or a tiny radius would overflow std::int64_t, which
  /// is undefined behaviour; found by fuzzing). Beyond 2^52 doubles no longer resolve single
  /// cells anyway, and merging the far cells only adds candidates. NaN goes to -2^52.
  static std::int64_t cell(double t) {
    constexpr double lim = 0x1.0p52;
    const double c = std::floor(t);
    return static_cast<std::int64_t>(c > -lim ? (c < lim ? c : lim) : -lim);
  }
  static std::uint64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
    constexpr std::uint64_t m = (std::uint64_t{1} << 21) - 1;
    return ((static_cast<std::uint64_t>(i) & m) << 42) |
           ((static_cast<std::uint64_t>(j) & m) << 21) | (static_cast<std::uint64_t>(k) & m);
  }

  Vec3 origin_;
  double inv_edge_;
  std::unordered_map<std::uint64_t, int> head_;
  std::vector<int> next_;
};

/// Uniform double in [0, 1) from the top 53 bits (independent of the standard library).
double uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

class Builder {
 public:
  Builder(const DemParams& dem, const core::KeySource& source) : source_(source), dem_(dem) {
    try {
      walls_ = make_wall_surfaces(dem_);
    } catch (const core::Error& e) {
      throw core::InputError(source_.source_file, 0, "dem.walls", e.what());
    }
  }

  ParticleSet build();

 private:
  struct Source {
    std::string file, key;
  };

  std::vector<CsvParticle> read_csv(const std::string& shown, const fs::path& path, int& source);
  void fill(std::size_t k);
  void fill_random(std::size_t k, int source);
  void fill_lattice(std::size_t k, int source);
  /// Whether a sphere (x, r) is clear of every wall and every particle placed so far.
  bool fits(const Vec3& x, double r) const;
  void add(const Vec3& x, double r, int mat, const Vec3& v, const Vec3& w, int source, int line);
  void check_particle(std::size_t i) const;
  int material_of(const std::string& name) const;
  void check_track_and_skin() const;
  /// "particle 7 (file:line[, key])" for a particle other than the one the error is about.
  std::string where(std::size_t i) const;
  /// "particle 7[ of key]" for the particle the error is about (its file:line lead the message).
  std::string self(std::size_t i) const {
    const std::string& key = sources_[src_[i]].key;
    return fmt::format("particle {}{}", i, key.empty() ? "" : " of " + key);
  }
  [[noreturn]] void fail(std::size_t i, const std::string& what) const {
    throw core::InputError(sources_[src_[i]].file, line_[i], sources_[src_[i]].key, what);
  }
  [[noreturn]] void fail_case(const std::string& key, int fallback_line,
                              const std::string& what) const {
    const int l = source_.line_of(key);
    throw core::InputError(source_.source_file, l > 0 ? l : fallback_line, key, what);
  }

  const core::KeySource& source_;  ///< the case file and its key lines, for errors
  const DemParams& dem_;
  std::vector<WallSurface> walls_;
  ParticleSet set_;
  std::vector<int> src_, line_;  ///< per particle: index into sources_, source line
  std::vector<Source> sources_;
  std::unique_ptr<HashGrid> grid_;
};

std::string Builder::where(std::size_t i) const {
  const Source& s = sources_[src_[i]];
  return fmt::format("particle {} ({}:{}{})", i, s.file, line_[i],
                     s.key.empty() ? "" : ", " + s.key);
}

void Builder::add(const Vec3& x, double r, int mat, const Vec3& v, const Vec3& w, int source,
                  int line) {
  set_.add(static_cast<std::int64_t>(set_.size()), x, r, mat, dem_.materials[mat].density, v, w);
  src_.push_back(source);
  line_.push_back(line);
  grid_->insert(x);
}

bool Builder::fits(const Vec3& x, double r) const {
  Vec3 n;
  for (const WallSurface& s : walls_)
    if (s.distance(x, n) < r) return false;
  return grid_->find(x, [&](int j) {
    const double rr = r + set_.radius[j];
    return core::norm2(x - set_.position[j]) < rr * rr;
  }) < 0;
}

void Builder::check_particle(std::size_t i) const {
  const Vec3& x = set_.position[i];
  const double r = set_.radius[i];
  for (int c = 0; c < 3; ++c)
    if (x[c] - r < dem_.domain_min[c] || x[c] + r > dem_.domain_max[c])
      fail(i, fmt::format("{} at {} with radius {:.6g} is not inside the domain "
                          "[dem.domain_min, dem.domain_max] = [{}, {}]",
                          self(i), vec_text(x), r, vec_text(dem_.domain_min),
                          vec_text(dem_.domain_max)));
  Vec3 n;
  for (const WallSurface& s : walls_) {
    const double d = s.distance(x, n);
    if (d < r) {
      const WallParams& w = dem_.walls[s.wall_index];
      fail(i, fmt::format("{} at {} with radius {:.6g} penetrates wall '{}' ({}:{}, "
                          "dem.walls[{}]): signed distance of its centre {:.6g}",
                          self(i), vec_text(x), r, s.name, source_.source_file, w.line,
                          s.wall_index, d));
    }
  }
}

std::vector<CsvParticle> Builder::read_csv(const std::string& shown, const fs::path& path,
                                           int& source) {
  std::ifstream in(path);
  if (!in)
    fail_case("dem.particles.file", dem_.particle_file->line,
              "cannot open the particle file '" + shown + "'");
  sources_.push_back({shown, ""});
  source = static_cast<int>(sources_.size()) - 1;
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return parse_particle_csv(text, shown, dem_.materials);
}

void Builder::fill(std::size_t k) {
  const FillParams& f = dem_.fills[k];
  sources_.push_back({source_.source_file, fmt::format("dem.fill[{}]", k)});
  const int source = static_cast<int>(sources_.size()) - 1;
  if (f.kind == FillKind::random)
    fill_random(k, source);
  else
    fill_lattice(k, source);
}

void Builder::fill_random(std::size_t k, int source) {
  const FillParams& f = dem_.fills[k];
  const int mat = material_of(f.material);
  std::mt19937_64 rng(f.seed);
  const Vec3 lo = f.region_min, hi = f.region_max;
  const Vec3 e = hi - lo;
  const double region_volume = e.x * e.y * e.z;
  // Mean sphere volume for radii uniform in r (1 +- s): <r^3> = r^3 (1 + s^2).
  const double wanted = f.count * 4.0 / 3.0 * std::numbers::pi * f.radius * f.radius * f.radius *
                        (1.0 + f.radius_spread * f.radius_spread);
  if (wanted > kMaxSolidFraction * region_volume)
    fail_case(fmt::format("dem.fill[{}].count", k), f.line,
              fmt::format("{} particles would fill {:.3f} of the region's volume, more than any "
                          "random packing ({}); enlarge the region or lower the count",
                          f.count, wanted / region_volume, kMaxSolidFraction));
  double solid = 0;  // sphere volume placed
  for (int placed = 0; placed < f.count; ++placed) {
    const double r = f.radius * (1.0 + f.radius_spread * (2.0 * uniform(rng) - 1.0));
    bool done = false;
    for (long trial = 0; trial < kMaxConsecutiveMisses && !done; ++trial) {
      Vec3 x;
      for (int c = 0; c < 3; ++c) x[c] = lo[c] + r + uniform(rng) * (hi[c] - lo[c] - 2.0 * r);
      if (fits(x, r)) {
        add(x, r, mat, f.velocity, Vec3{}, source, f.line);
        solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
        done = true;
      }
    }
    if (!done) {
      fail_case(fmt::format("dem.fill[{}].count", k), f.line,
                fmt::format("random fill placed only {} of {} particles: no free spot for the "
                            "next one in {} trials (solid fraction of the region so far {:.3f}; "
                            "random placement jams near 0.3). Enlarge the region, lower the "
                            "count, or use kind = 'lattice'",
                            placed, f.count, kMaxConsecutiveMisses, solid / region_volume));
    }
  }
}

void Builder::fill_lattice(std::size_t k, int source) {
  const FillParams& f = dem_.fills[k];
  const int mat = material_of(f.material);
  std::mt19937_64 rng(f.seed);
  const double rmax = f.radius * (1.0 + f.radius_spread);
  const double d = 2.0 * rmax * (1.0 + kLatticeGap);
  const bool hex = f.packing == LatticePacking::hexagonal;
  const double dy = hex ? d * std::sqrt(3.0) / 2.0 : d;
  const double dz = hex ? d * std::sqrt(2.0 / 3.0) : d;
  const Vec3 lo = f.region_min + Vec3{rmax, rmax, rmax};
  const Vec3 hi = f.region_max - Vec3{rmax, rmax, rmax};
  const double tol = 1e-9 * d;
  int placed = 0, skipped = 0;
  double r = f.radius * (1.0 + f.radius_spread * (2.0 * uniform(rng) - 1.0));
  for (int kz = 0; placed < f.count; ++kz) {
    // Hexagonal close packing: B layers sit over the centroids of the A triangles.
    const double ox = hex && kz % 2 ? d / 2.0 : 0.0;
    const double oy = hex && kz % 2 ? d * std::sqrt(3.0) / 6.0 : 0.0;
    const double z = lo.z + kz * dz;
    if (z > hi.z + tol) break;
    for (int ky = 0; placed < f.count; ++ky) {
      const double y = lo.y + oy + ky * dy;
      if (y > hi.y + tol) break;
      const double rx = ox + (hex && ky % 2 ? d / 2.0 : 0.0);
      for (int kx = 0; placed < f.count; ++kx) {
        const double x = lo.x + rx + kx * d;
        if (x > hi.x + tol) break;
        const Vec3 site{std::min(x, hi.x), std::min(y, hi.y), std::min(z, hi.z)};
        if (!fits(site, r)) {
          ++skipped;
          continue;
        }
        add(site, r, mat, f.velocity, Vec3{}, source, f.line);
        ++placed;
        r = f.radius * (1.0 + f.radius_spread * (2.0 * uniform(rng) - 1.0));
      }
    }
  }
  if (placed < f.count)
    fail_case(fmt::format("dem.fill[{}].count", k), f.line,
              fmt::format("the {} lattice of spacing {:.6g} m holds only {} particles in the "
                          "region ({} further sites overlap walls or earlier particles), but "
                          "count = {}",
                          hex ? "hexagonal" : "cubic", d, placed, skipped, f.count));
}

int Builder::material_of(const std::string& name) const {
  for (std::size_t m = 0; m < dem_.materials.size(); ++m)
    if (dem_.materials[m].name == name) return static_cast<int>(m);
  throw core::InputError(source_.source_file, 0, "", "unknown material '" + name + "'");
}

void Builder::check_track_and_skin() const {
  for (const long id : dem_.track.ids)
    if (id >= static_cast<long>(set_.size()))
      fail_case("dem.track.ids", 0,
                fmt::format("particle id {} does not exist: the case has {} particles (ids 0..{})",
                            id, set_.size(), set_.size() - 1));
  if (dem_.contact.normal == NormalLaw::none) return;
  const double delta_c = max_jkr_detachment_distance(dem_, set_);
  if (delta_c <= 0) return;
  const bool automatic = !(dem_.neighbours.skin > 0);
  const double skin = automatic ? 0.2 * set_.max_radius() : dem_.neighbours.skin;
  if (!(skin > delta_c)) {
    const int line = source_.line_of("dem.neighbours.skin") > 0
                         ? source_.line_of("dem.neighbours.skin")
                         : source_.line_of("dem.neighbours");
    throw core::InputError(
        source_.source_file, line, "dem.neighbours.skin",
        fmt::format("the Verlet skin {:.6g} m{} must exceed the largest JKR detachment distance "
                    "delta_c = {:.6g} m, or a stretched adhesive contact could leave the "
                    "neighbour list before it breaks; set skin > {:.6g}",
                    skin, automatic ? " (automatic: 0.1 x largest diameter)" : "", delta_c,
                    delta_c));
  }
}

ParticleSet Builder::build() {
  // CSV rows first (they fix the largest radius together with the fills).
  std::vector<CsvParticle> rows;
  int csv_source = -1;
  if (dem_.particle_file) {
    const fs::path base = fs::path(source_.source_file).parent_path();
    const fs::path path = (base / dem_.particle_file->path).lexically_normal();
    rows = read_csv(path.string(), path, csv_source);
  }
  double rmax = 0;
  for (const CsvParticle& r : rows) rmax = std::max(rmax, r.radius);
  for (const FillParams& f : dem_.fills) rmax = std::max(rmax, f.radius * (1.0 + f.radius_spread));
  grid_ = std::make_unique<HashGrid>(dem_.domain_min, 2.0 * rmax);

  for (const CsvParticle& row : rows) {
    const std::size_t i = set_.size();
    // Overlap with an earlier row: query before inserting, so each pair is seen once.
    const int j = grid_->find(row.x, [&](int q) {
      const double rr = row.radius + set_.radius[q];
      return core::norm2(row.x - set_.position[q]) < rr * rr;
    });
    add(row.x, row.radius, row.material, row.v, row.w, csv_source, row.line);
    if (j >= 0)
      fail(i, fmt::format("{} overlaps {}: centre distance {:.6g} < R_i + R_j = {:.6g}", self(i),
                          where(static_cast<std::size_t>(j)), core::norm(row.x - set_.position[j]),
                          row.radius + set_.radius[j]));
    check_particle(i);
  }
  for (std::size_t k = 0; k < dem_.fills.size(); ++k) {
    const std::size_t first = set_.size();
    fill(k);
    // By construction inside the region and clear of walls; this guards params built in code.
    for (std::size_t i = first; i < set_.size(); ++i) check_particle(i);
  }
  check_track_and_skin();
  return std::move(set_);
}

}  // namespace

std::vector<CsvParticle> parse_particle_csv(std::string_view csv, const std::string& file,
                                            const std::vector<MaterialParams>& materials) {
  std::istringstream in{std::string(csv)};
  auto error = [&](int line, const std::string& key, const std::string& what) {
    throw core::InputError(file, line, key, what);
  };
  static const std::vector<std::string> columns = {"x",  "y",  "z",  "radius", "vx",      "vy",
                                                   "vz", "wx", "wy", "wz",     "material"};
  std::vector<int> column_of(columns.size(), -1);  // column index of each required name
  std::vector<std::string> header;
  std::vector<CsvParticle> rows;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    // A comment is a line whose first non-blank character is '#' (it may contain commas).
    if (const auto first = text.find_first_not_of(" \t");
        first != std::string::npos && text[first] == '#')
      continue;
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = text.find(',', start);
      std::string f =
          text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const auto b = f.find_first_not_of(" \t"), e = f.find_last_not_of(" \t");
      fields.push_back(b == std::string::npos ? "" : f.substr(b, e - b + 1));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (fields.size() == 1 && (fields[0].empty() || fields[0][0] == '#')) continue;
    if (header.empty()) {
      header = fields;
      for (std::size_t f = 0; f < header.size(); ++f) {
        const auto it = std::find(columns.begin(), columns.end(), header[f]);
        if (it == columns.end())
          error(line, header[f],
                "unknown column; the columns are x,y,z,radius,vx,vy,vz,wx,wy,"
                "wz,material (any order, header row first)");
        int& slot = column_of[it - columns.begin()];
        if (slot >= 0) error(line, header[f], "column given twice");
        slot = static_cast<int>(f);
      }
      for (std::size_t c = 0; c < columns.size(); ++c)
        if (column_of[c] < 0) error(line, columns[c], "missing column in the header row");
      continue;
    }
    if (fields.size() != header.size())
      error(
          line, "",
          fmt::format("expected {} comma-separated fields, got {}", header.size(), fields.size()));
    double val[10];
    for (std::size_t c = 0; c < 10; ++c) {
      const std::string& f = fields[column_of[c]];
      const char* b = f.data() + (!f.empty() && f[0] == '+' ? 1 : 0);
      const auto [end, ec] = std::from_chars(b, f.data() + f.size(), val[c]);
      if (ec != std::errc() || end != f.data() + f.size() || f.empty() || !std::isfinite(val[c]))
        error(line, columns[c], "expected a finite number, got '" + f + "'");
    }
    CsvParticle row;
    row.x = {val[0], val[1], val[2]};
    row.radius = val[3];
    row.v = {val[4], val[5], val[6]};
    row.w = {val[7], val[8], val[9]};
    row.line = line;
    if (!(row.radius > 0)) error(line, "radius", fmt::format("must be > 0 (got {})", row.radius));
    const std::string& mat = fields[column_of[10]];
    row.material = -1;
    for (std::size_t m = 0; m < materials.size(); ++m)
      if (materials[m].name == mat) row.material = static_cast<int>(m);
    if (row.material < 0) {
      std::string names;
      for (const auto& m : materials) names += (names.empty() ? "'" : ", '") + m.name + "'";
      error(line, "material", "unknown material '" + mat + "'; defined: " + names);
    }
    rows.push_back(row);
  }
  if (header.empty()) error(line, "", "empty particle file: no header row");
  if (rows.empty()) error(line, "", "the particle file has a header but no particle rows");
  return rows;
}

double max_jkr_detachment_distance(const DemParams& dem, const ParticleSet& particles) {
  // delta_c grows with R (as R^(1/3)); R_i R_j / (R_i + R_j) <= R_max / 2 bounds every pair and
  // R_i <= R_max every wall contact. Uses the contact model's own delta_c and pair rules.
  const double rmax = particles.max_radius();
  if (!(rmax > 0)) return 0.0;
  const contact::PairTable table(dem.materials, dem.adhesion);
  const int nm = static_cast<int>(dem.materials.size());
  double out = 0;
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b)
      out = std::max(
          out, contact::ContactModel::detachment_distance(0.5 * rmax, table.particle_pair(a, b)));
  for (const WallSurface& w : make_wall_surfaces(dem))
    for (int a = 0; a < nm; ++a)
      out = std::max(out, contact::ContactModel::detachment_distance(
                              rmax, table.wall_pair(a, w.material, w.work_of_adhesion)));
  return out;
}

ParticleSet make_initial_particles(const DemParams& dem, const core::KeySource& source) {
  return Builder(dem, source).build();
}

}  // namespace tumble::dem
