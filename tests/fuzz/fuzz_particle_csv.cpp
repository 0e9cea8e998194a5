/// Fuzz target for the [dem.particles] CSV reader: dem::parse_particle_csv on the input, then
/// dem::make_initial_particles with the input as the particle file of a fixed case (see
/// fuzz_targets.hpp). With TUMBLE_LIBFUZZER defined this file is a libFuzzer target; without,
/// it only provides tumble::fuzz::particle_csv.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "config/case_schema.hpp"
#include "core/error.hpp"
#include "dem/particle_init.hpp"
#include "fuzz_targets.hpp"

namespace tumble::fuzz {

namespace {

namespace fs = std::filesystem;

/// The materials of the shipped particle files (nylon: ten_cate_*, sphere: dkt) and two more
/// with adhesion, box walls, a plane, a cylindrical obstacle and a lattice fill, in a domain
/// that holds every shipped CSV file's particles.
constexpr const char* kCase = R"([run]
t_end = 0.01
[dem]
dt = 1e-6
domain_min = [0, 0, 0]
domain_max = [0.1, 0.1, 0.16]
[dem.contact]
normal = "hertz_jkr"
[dem.neighbours]
skin = 1e-3
[[dem.materials]]
name = "glass"
youngs_modulus = 2e7
density = 2500
tangential_stiffness = 300
rolling_stiffness = 7.5e-5
[[dem.materials]]
name = "steel"
youngs_modulus = 2e8
density = 7800
tangential_stiffness = 300
rolling_stiffness = 7.5e-5
[[dem.materials]]
name = "nylon"
youngs_modulus = 1e8
density = 1120
tangential_stiffness = 300
rolling_stiffness = 7.5e-5
[[dem.materials]]
name = "sphere"
youngs_modulus = 1e8
density = 1140
tangential_stiffness = 300
rolling_stiffness = 7.5e-5
[[dem.adhesion]]
materials = ["glass", "glass"]
work_of_adhesion = 0.05
[[dem.walls]]
name = "box"
kind = "box"
material = "steel"
work_of_adhesion = 0.02
box_min = [0, 0, 0]
box_max = [0.1, 0.1, 0.16]
[[dem.walls]]
name = "floor"
kind = "plane"
material = "steel"
point = [0, 0, 0.001]
normal = [0, 0, 1]
[[dem.walls]]
name = "post"
kind = "cylinder"
material = "steel"
point = [0.085, 0.085, 0]
axis = [0, 0, 1]
radius = 0.005
inside = false
[dem.particles]
file = "particles.csv"
[[dem.fill]]
kind = "lattice"
region_min = [0.06, 0.0, 0.0]
region_max = [0.1, 0.03, 0.03]
count = 8
radius = 2e-3
radius_spread = 0.1
material = "glass"
[dem.track]
ids = [0]
)";

/// The fixed case, read from a folder of this process's own in the temporary directory.
struct Fixture {
  fs::path dir, csv;
  config::CaseParams params;
  Fixture() {
    dir = fs::temp_directory_path() / ("tumble-fuzz-csv-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    csv = dir / "particles.csv";
    params = config::parse_case(kCase, (dir / "case.toml").string());
  }
  ~Fixture() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

void check(bool ok, const std::string& what) {
  if (!ok) throw FuzzFinding("particle_csv: " + what);
}

}  // namespace

void particle_csv(std::string_view input) {
  static const Fixture fx;
  const auto& materials = fx.params.dem.materials;
  // The string entry point (may throw core::Error).
  const std::vector<dem::CsvParticle> rows =
      dem::parse_particle_csv(input, "particles.csv", materials);
  check(!rows.empty(), "accepted a file without rows");
  for (const dem::CsvParticle& r : rows) {
    check(r.material >= 0 && r.material < static_cast<int>(materials.size()), "material index");
    check(std::isfinite(r.radius) && r.radius > 0, "radius not finite and positive");
    check(r.line >= 1, "line number");
    for (int c = 0; c < 3; ++c)
      check(std::isfinite(r.x[c]) && std::isfinite(r.v[c]) && std::isfinite(r.w[c]),
            "non-finite position or velocity");
  }
  // The path version and the checks of the whole set (overlaps, domain, walls, fill, skin).
  {
    std::ofstream out(fx.csv, std::ios::binary | std::ios::trunc);
    out.write(input.data(), static_cast<std::streamsize>(input.size()));
    if (!out) throw core::Error("particle_csv: cannot write " + fx.csv.string());
  }
  const dem::ParticleSet set =
      dem::make_initial_particles(fx.params.dem, fx.params);  // may throw core::Error
  check(set.size() == rows.size() + static_cast<std::size_t>(fx.params.dem.fills[0].count),
        "the set does not hold the CSV rows and the fill");
  for (std::size_t i = 0; i < rows.size(); ++i)
    check(set.position[i].x == rows[i].x.x && set.position[i].y == rows[i].x.y &&
              set.position[i].z == rows[i].x.z && set.radius[i] == rows[i].radius &&
              set.material[i] == rows[i].material,
          "particle " + std::to_string(i) + " differs from its CSV row");
}

}  // namespace tumble::fuzz

#ifdef TUMBLE_LIBFUZZER
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    tumble::fuzz::particle_csv(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const tumble::core::Error& e) {
    // Rejected input: the expected outcome for most inputs. TUMBLE_FUZZ_VERBOSE=1 shows why.
    static const bool verbose = std::getenv("TUMBLE_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "rejected: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_particle_csv: finding: exception other than core::Error: %s\n",
                 e.what());
    std::abort();
  }
  return 0;
}
#endif
