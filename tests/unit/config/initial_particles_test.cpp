/// dem::make_initial_particles: random and lattice fills (count honoured, no overlaps by brute
/// force, inside the region, deterministic per seed, lattice capacity and coordination from
/// geometry), CSV particles, and every validation error naming file, line and key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "config/case_schema.hpp"
#include "core/error.hpp"
#include "dem/particle_init.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tumble;
using core::InputError;
using core::Vec3;

std::string dir(const std::string& name) {
  const std::string d = std::string(TUMBLE_TEST_TMP) + "/initial_particles/" + name;
  fs::create_directories(d);
  return d;
}

/// A case in [0,1]^3 with materials "glass" and "steel" plus `extra` tables.
std::string case_text(const std::string& extra) {
  return R"([run]
t_end = 0.01
[dem]
dt = 1e-5
domain_min = [0, 0, 0]
domain_max = [1, 1, 1]
[[dem.materials]]
name = "glass"
youngs_modulus = 1e7
density = 2500
tangential_stiffness = 1e3
rolling_stiffness = 1e-6
[[dem.materials]]
name = "steel"
youngs_modulus = 2e8
density = 7800
tangential_stiffness = 1e3
rolling_stiffness = 1e-6
)" + extra;
}

config::CaseParams load(const std::string& name, const std::string& extra,
                        const std::string& csv = "") {
  const std::string d = dir(name);
  if (!csv.empty()) std::ofstream(d + "/particles.csv") << csv;
  std::ofstream(d + "/case.toml") << case_text(extra);
  return config::load_case(d + "/case.toml");
}

/// The initial particles of a loaded case (its [dem] settings, errors naming its lines).
dem::ParticleSet particles_of(const config::CaseParams& p) {
  return dem::make_initial_particles(p.dem, p);
}

int line_containing(const std::string& text, const std::string& needle) {
  const std::size_t pos = text.find(needle);
  if (pos == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

/// Smallest gap |x_i - x_j| - R_i - R_j over all pairs (brute force O(N^2)).
double min_gap(const dem::ParticleSet& s) {
  double g = 1e300;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j)
      g = std::min(g, core::norm(s.position[i] - s.position[j]) - s.radius[i] - s.radius[j]);
  return g;
}

const std::string kRandom = R"([[dem.fill]]
kind = "random"
region_min = [0.1, 0.1, 0.1]
region_max = [0.9, 0.9, 0.9]
count = 3000
radius = 0.01
radius_spread = 0.3
material = "steel"
velocity = [0, 0, -1]
seed = 42
)";

TEST(RandomFill, CountRegionNoOverlapRadiiMassAndSeed) {
  const config::CaseParams p = load("random", kRandom);
  const dem::ParticleSet s = dem::make_initial_particles(p.dem, p);
  ASSERT_EQ(s.size(), 3000u);
  EXPECT_GE(min_gap(s), 0.0);
  double mean_r = 0;
  Vec3 mean_x{};
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s.id[i], static_cast<std::int64_t>(i));
    EXPECT_EQ(s.material[i], 1);
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(s.position[i][c] - s.radius[i], 0.1);
      EXPECT_LE(s.position[i][c] + s.radius[i], 0.9);
    }
    EXPECT_GE(s.radius[i], 0.007);
    EXPECT_LE(s.radius[i], 0.013);
    const double r = s.radius[i];
    EXPECT_NEAR(s.mass[i], 7800 * 4.0 / 3.0 * std::numbers::pi * r * r * r, 1e-14 * s.mass[i]);
    EXPECT_EQ(s.velocity[i], (Vec3{0, 0, -1}));
    EXPECT_EQ(s.omega[i], (Vec3{}));
    mean_r += r / 3000.0;
    mean_x += s.position[i] / 3000.0;
  }
  // Uniform radii on [0.007, 0.013]: standard error of the mean 0.006/sqrt(12)/sqrt(3000)
  // = 3.2e-5; 4 sigma = 1.3e-4. Centres uniform on ~[0.11, 0.89]: standard error
  // 0.78/sqrt(12)/sqrt(3000) = 4.1e-3 per component; 4 sigma = 0.017.
  EXPECT_NEAR(mean_r, 0.01, 1.3e-4);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean_x[c], 0.5, 0.017);

  const dem::ParticleSet again = dem::make_initial_particles(p.dem, p);
  config::CaseParams q = p;
  q.dem.fills[0].seed = 43;
  const dem::ParticleSet other = dem::make_initial_particles(q.dem, q);
  ASSERT_EQ(other.size(), s.size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(again.position[i], s.position[i]);
    EXPECT_EQ(again.radius[i], s.radius[i]);
    moved += other.position[i] == s.position[i] ? 0 : 1;
  }
  EXPECT_EQ(moved, s.size());  // another seed: every particle elsewhere
}

TEST(RandomFill, AvoidsWallsAndEarlierParticles) {
  const std::string extra = R"([[dem.walls]]
name = "pipe"
kind = "cylinder"
material = "steel"
point = [0.5, 0.5, 0]
axis = [0, 0, 1]
radius = 0.05
[dem.particles]
file = "particles.csv"
[[dem.fill]]
region_min = [0.45, 0.45, 0.1]
region_max = [0.55, 0.55, 0.3]
count = 150
radius = 0.004
material = "glass"
)";
  const std::string csv =
      "x,y,z,radius,vx,vy,vz,wx,wy,wz,material\n"
      "0.5,0.5,0.2,0.02,0,0,0,0,0,0,glass\n";
  const dem::ParticleSet s = particles_of(load("avoid", extra, csv));
  ASSERT_EQ(s.size(), 151u);
  EXPECT_GE(min_gap(s), 0.0);  // includes the big CSV sphere (index 0)
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double rho = std::hypot(s.position[i].x - 0.5, s.position[i].y - 0.5);
    EXPECT_LE(rho, 0.05 - s.radius[i]);  // inside the pipe
  }
}

TEST(RandomFill, TooFullRegionIsAnErrorNamingTheFill) {
  // 700 spheres of r = 0.01 in 0.1^3 fill 2.9 times its volume and 200 fill 0.84 > 0.64
  // (random close packing): rejected before any trial. 100 fill 0.42, above the jamming
  // fraction of random sequential placement (0.38): rejected after the trials run out.
  for (const std::string c : {"count = 700", "count = 200", "count = 100"}) {
    const std::string fill =
        "[[dem.fill]]\nregion_min = [0, 0, 0]\nregion_max = [0.1, 0.1, 0.1]\n" + c +
        "\nradius = 0.01\nmaterial = \"glass\"\n";
    const config::CaseParams p = load("too_full", fill);
    try {
      dem::make_initial_particles(p.dem, p);
      FAIL() << c;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "dem.fill[0].count") << e.what();
      EXPECT_EQ(e.line(), line_containing(case_text(fill), c)) << e.what();
    }
  }
}

std::string lattice(const std::string& packing, int count, double width) {
  return "[[dem.fill]]\nkind = \"lattice\"\npacking = \"" + packing +
         "\"\nregion_min = [0, 0, 0]\nregion_max = [" + std::to_string(width) + ", " +
         std::to_string(width) + ", " + std::to_string(width) +
         "]\ncount = " + std::to_string(count) + "\nradius = 0.01\nmaterial = \"glass\"\n";
}

TEST(LatticeFill, CubicCapacityIsTheClosedForm) {
  // Sites per axis floor((L - 2r) / d) + 1 with d = 2r (1 + 1e-6): L = 0.1001 gives 5.
  const dem::ParticleSet s = particles_of(load("cubic", lattice("cubic", 125, 0.1001)));
  ASSERT_EQ(s.size(), 125u);
  const double d = 0.02 * (1 + 1e-6);
  EXPECT_NEAR(min_gap(s), d - 0.02, 1e-12);  // neighbours at the lattice spacing
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(s.position[i][c], 0.01 - 1e-15);
      EXPECT_LE(s.position[i][c], 0.0901 + 1e-15);
    }
  const config::CaseParams p = load("cubic_full", lattice("cubic", 126, 0.1001));
  try {
    dem::make_initial_particles(p.dem, p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "dem.fill[0].count");
    EXPECT_EQ(e.line(), p.line_of("dem.fill[0].count"));
    EXPECT_NE(std::string(e.what()).find("holds only 125"), std::string::npos) << e.what();
  }
}

/// Number of neighbours of particle i at the lattice spacing d (relative tolerance 1e-9).
int coordination(const dem::ParticleSet& s, std::size_t i, double d) {
  int n = 0;
  for (std::size_t j = 0; j < s.size(); ++j)
    if (j != i && std::abs(core::norm(s.position[i] - s.position[j]) - d) < 1e-9 * d) ++n;
  return n;
}

TEST(LatticeFill, HexagonalIsCloserPackedThanCubic) {
  // 0.2001^3 holds 10^3 = 1000 cubic sites; hexagonal close packing holds more.
  const double d = 0.02 * (1 + 1e-6);
  const dem::ParticleSet hex = particles_of(load("hex", lattice("hexagonal", 1100, 0.2001)));
  ASSERT_EQ(hex.size(), 1100u);
  EXPECT_NEAR(min_gap(hex), d - 0.02, 1e-12);
  int max_hex = 0;
  for (std::size_t i = 0; i < hex.size(); ++i) max_hex = std::max(max_hex, coordination(hex, i, d));
  EXPECT_EQ(max_hex, 12);  // close packing: 12 touching neighbours in the interior

  const dem::ParticleSet cubic = particles_of(load("cubic1000", lattice("cubic", 1000, 0.2001)));
  int max_cubic = 0;
  for (std::size_t i = 0; i < cubic.size(); ++i)
    max_cubic = std::max(max_cubic, coordination(cubic, i, d));
  EXPECT_EQ(max_cubic, 6);
  EXPECT_THROW(particles_of(load("cubic1100", lattice("cubic", 1100, 0.2001))), InputError);
}

const std::string kCsvCase = "[dem.particles]\nfile = \"particles.csv\"\n";

TEST(CsvParticles, ColumnsInAnyOrderCommentsAndMaterials) {
  const std::string csv =
      "# two spheres\n"
      "  # a comment may hold commas: x, y, z\n"
      "material, radius, x, y, z, vx, vy, vz, wx, wy, wz\n"
      "\n"
      "# steel, 0.02, 9, 9, 9, 0, 0, 0, 0, 0, 0 (a row commented out)\n"
      "steel, 0.02, 0.5, 0.5, 0.5, 1, 2, 3, 4, 5, 6\r\n"
      "glass, 1e-2, 0.2, 0.3, 0.4, -1, -2, -3, 0, 0, +7.5\n";
  const dem::ParticleSet s = particles_of(load("csv_ok", kCsvCase, csv));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.material[0], 1);
  EXPECT_EQ(s.material[1], 0);
  EXPECT_EQ(s.position[0], (Vec3{0.5, 0.5, 0.5}));
  EXPECT_EQ(s.velocity[0], (Vec3{1, 2, 3}));
  EXPECT_EQ(s.omega[0], (Vec3{4, 5, 6}));
  EXPECT_EQ(s.omega[1], (Vec3{0, 0, 7.5}));
  EXPECT_EQ(s.radius[1], 0.01);
  EXPECT_NEAR(s.mass[1], 2500 * 4.0 / 3.0 * std::numbers::pi * 1e-6, 1e-18);
}

struct CsvError {
  std::string name, extra, csv;
  std::string file;  ///< "csv" or "case"
  int line;          ///< expected line (csv line, or 0: look up `key` in the case)
  std::string key, fragment;
};

/// Short test names in ctest's listing (instead of a byte dump of the parameter).
void PrintTo(const CsvError& c, std::ostream* os) { *os << c.name; }

class CsvErrors : public ::testing::TestWithParam<CsvError> {};

TEST_P(CsvErrors, NameFileLineAndKey) {
  const CsvError& c = GetParam();
  const config::CaseParams p = load("csv_" + c.name, kCsvCase + c.extra, c.csv);
  const std::string csv_path = dir("csv_" + c.name) + "/particles.csv";
  try {
    dem::make_initial_particles(p.dem, p);
    FAIL() << c.name;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.file(), c.file == "csv" ? csv_path : p.source_file) << msg;
    EXPECT_EQ(e.line(), c.line > 0 ? c.line : p.line_of(c.key)) << msg;
    EXPECT_GT(e.line(), 0) << msg;
    EXPECT_EQ(e.key(), c.key) << msg;
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << msg;
  }
}

const std::string kHeader = "x,y,z,radius,vx,vy,vz,wx,wy,wz,material\n";
const std::string kRow = "0.5,0.5,0.5,0.01,0,0,0,0,0,0,glass\n";

INSTANTIATE_TEST_SUITE_P(
    Init, CsvErrors,
    ::testing::Values(
        CsvError{"Overlap", "",
                 kHeader + kRow + "0.1,0.1,0.1,0.01,0,0,0,0,0,0,glass\n" +
                     "0.515,0.5,0.5,0.01,0,0,0,0,0,0,glass\n",
                 "csv", 4, "", "overlaps particle 0 ("},
        CsvError{"OverlapNamesBothLines", "",
                 kHeader + kRow + "0.5,0.5,0.51,0.01,0,0,0,0,0,0,glass\n", "csv", 3, "",
                 "particles.csv:2)"},
        CsvError{"OutsideDomain", "", kHeader + "0.995,0.5,0.5,0.01,0,0,0,0,0,0,glass\n", "csv", 2,
                 "", "is not inside the domain"},
        // Found by fuzzing: the overlap grid's cell index overflowed (undefined behaviour)
        // before the domain check rejected the row.
        CsvError{"FarOutsideDomain", "",
                 kHeader + kRow + "0.5,1e300,-1e300,0.01,0,0,0,0,0,0,glass\n", "csv", 3, "",
                 "is not inside the domain"},
        CsvError{"PenetratesWall",
                 "[[dem.walls]]\nname = \"floor\"\nkind = \"plane\"\nmaterial = \"steel\"\n"
                 "point = [0, 0, 0.495]\nnormal = [0, 0, 1]\n",
                 kHeader + kRow, "csv", 2, "", "penetrates wall 'floor'"},
        CsvError{"BadNumber", "", kHeader + "0.5,0.5,abc,0.01,0,0,0,0,0,0,glass\n", "csv", 2, "z",
                 "expected a finite number, got 'abc'"},
        CsvError{"NegativeRadius", "", kHeader + "0.5,0.5,0.5,-0.01,0,0,0,0,0,0,glass\n", "csv", 2,
                 "radius", "must be > 0"},
        CsvError{"UnknownMaterial", "", kHeader + kRow + "0.2,0.2,0.2,0.01,0,0,0,0,0,0,gold\n",
                 "csv", 3, "material", "unknown material 'gold'"},
        CsvError{"UnknownColumn", "", "x,y,z,r,vx,vy,vz,wx,wy,wz,material\n" + kRow, "csv", 1, "r",
                 "unknown column"},
        CsvError{"MissingColumn", "", "x,y,z,radius,vx,vy,vz,wx,wy,material\n" + kRow, "csv", 1,
                 "wz", "missing column"},
        CsvError{"FieldCount", "", kHeader + "0.5,0.5,0.5,0.01,0,0,0,0,0,glass\n", "csv", 2, "",
                 "expected 11 comma-separated fields, got 10"},
        CsvError{"NoRows", "", kHeader, "csv", 1, "", "no particle rows"},
        CsvError{"TrackUnknownId", "[dem.track]\nids = [0, 5]\n", kHeader + kRow, "case", 0,
                 "dem.track.ids", "particle id 5 does not exist"},
        CsvError{"FillOverlapsNothingButTooMany",
                 "[[dem.fill]]\nkind = \"lattice\"\nregion_min = [0.45, 0.45, 0.45]\n"
                 "region_max = [0.55, 0.55, 0.55]\ncount = 125\nradius = 0.01\n"
                 "material = \"glass\"\n",
                 kHeader + kRow, "case", 0, "dem.fill[0].count",
                 "further sites overlap walls or earlier particles"}),
    [](const auto& param_info) { return param_info.param.name; });

TEST(CsvParticles, TinyRadiiAreAccepted) {
  // 2 r_max = 1e-323 m: the overlap grid's inverse cell edge is infinite (tests/fuzz).
  const std::string csv =
      kHeader + "0.5,0.5,0.5,4.9e-324,0,0,0,0,0,0,glass\n0.25,0.5,0.5,5e-324,0,0,0,0,0,0,steel\n";
  const dem::ParticleSet s = particles_of(load("csv_tiny", kCsvCase, csv));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_GT(s.radius[0], 0.0);
}

TEST(CsvParticles, ParsedFromTextWithLinesAndMaterialIndices) {
  const config::CaseParams p = config::parse_case(case_text(kCsvCase), "case.toml");
  const auto rows = dem::parse_particle_csv(
      "# comment\n" + kHeader + "\n0.1,0.2,0.3,0.01,1,2,3,4,5,6,steel\n" + kRow, "mem.csv",
      p.dem.materials);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].line, 4);
  EXPECT_EQ(rows[0].material, 1);
  EXPECT_EQ(rows[0].x, (Vec3{0.1, 0.2, 0.3}));
  EXPECT_EQ(rows[0].v, (Vec3{1, 2, 3}));
  EXPECT_EQ(rows[0].w, (Vec3{4, 5, 6}));
  EXPECT_EQ(rows[1].line, 5);
  EXPECT_EQ(rows[1].material, 0);
  EXPECT_EQ(rows[1].radius, 0.01);
  try {
    dem::parse_particle_csv(kHeader + "1,2\n", "mem.csv", p.dem.materials);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "mem.csv");
    EXPECT_EQ(e.line(), 2);
  }
}

TEST(CsvParticles, MissingFileNamesTheCaseKey) {
  const config::CaseParams p = load("csv_missing", "[dem.particles]\nfile = \"nope.csv\"\n");
  try {
    dem::make_initial_particles(p.dem, p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), p.source_file);
    EXPECT_EQ(e.key(), "dem.particles.file");
    EXPECT_EQ(e.line(),
              line_containing(case_text("[dem.particles]\nfile = \"nope.csv\"\n"), "file = "));
    EXPECT_NE(std::string(e.what()).find("nope.csv"), std::string::npos) << e.what();
  }
}

TEST(SkinCheck, SkinMustExceedTheJkrDetachmentDistance) {
  // Two glass-like spheres R = 1 mm, E = 1e6 Pa, nu = 0.3, W = 0.5 J/m^2. Reference
  // (contact_theory.md): R_eff = 0.5 mm, 1/E = 2 (1 - nu^2)/E_i, a0 = (9 pi W R^2/(2E))^(1/3),
  // delta0 = a0^2/(3R), delta_c = 0.8255 delta0 = 1.199e-5 m.
  const std::string soft = R"([[dem.materials]]
name = "soft"
youngs_modulus = 1e6
density = 1000
tangential_stiffness = 1
rolling_stiffness = 1
[[dem.adhesion]]
materials = ["soft", "soft"]
work_of_adhesion = 0.5
[[dem.fill]]
kind = "lattice"
region_min = [0, 0, 0]
region_max = [0.01, 0.01, 0.01]
count = 8
radius = 1e-3
material = "soft"
)";
  const double e_eff = 1e6 / (2 * (1 - 0.09)), r = 5e-4;
  const double a0 = std::cbrt(9 * std::numbers::pi * 0.5 * r * r / (2 * e_eff));
  const double delta_c = 0.8255 * a0 * a0 / (3 * r);
  const config::CaseParams ok = load("skin_auto", soft);  // automatic skin 2e-4 >> delta_c
  const dem::ParticleSet s = dem::make_initial_particles(ok.dem, ok);
  // 0.8255 is the reference's 4-digit rounding of 3/48^(1/3) = 0.825482: half a unit in its
  // last digit is 0.00005 / 0.8255 = 6e-5 relative.
  EXPECT_NEAR(dem::max_jkr_detachment_distance(ok.dem, s), delta_c, 6e-5 * delta_c);

  const std::string small = "[dem.neighbours]\nskin = 1e-5\n" + soft;
  const config::CaseParams bad = load("skin_small", small);
  try {
    dem::make_initial_particles(bad.dem, bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "dem.neighbours.skin");
    EXPECT_EQ(e.line(), line_containing(case_text(small), "skin = 1e-5"));
    EXPECT_NE(std::string(e.what()).find("JKR detachment"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(particles_of(load("skin_big", "[dem.neighbours]\nskin = 1.3e-5\n" + soft)));
}

}  // namespace
