/// tumble command-line entry point (CLI11; DESIGN.md section 6):
///   tumble run CASE [-o DIR] [--overwrite] [--threads N] [--restart FILE] [--quiet]
///                                                      run a case (or continue it from a
///                                                      checkpoint FILE): app/simulation.hpp
///   tumble check CASE                                  validate a case, print a summary
///                                                      (and, with a [mesh], the per-level
///                                                      mesh report of app/mesh_setup.hpp;
///                                                      with a [fluid], the fluid report and
///                                                      solver trees of app/fluid_setup.hpp)
///   tumble info                                        version, build type, threads, features
/// Exit statuses (app/exit_status.hpp, docs/run-loop.md "Exit statuses"): 0 success, 2 invalid
/// input (case, particle or mesh file, command line, checkpoint, output folder; the message on
/// stderr names file, line and key; nothing is written), 3 the run stopped itself (diverged,
/// too many steps not converged, a particle left the domain), 4 an I/O or internal failure
/// (out of memory, disk full), 130 stopped by a signal.
#include <fmt/format.h>
#include <omp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include "app/build_info.hpp"
#include "app/dem_step_check.hpp"
#include "app/exit_status.hpp"
#include "app/fluid_setup.hpp"
#include "app/memory_estimate.hpp"
#include "app/mesh_setup.hpp"
#include "app/simulation.hpp"
#include "config/case_schema.hpp"
#include "core/enum_names.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "dem/particle_init.hpp"

namespace {

using namespace tumble;
using app::kExitFailure;
using app::kExitInput;

/// The thread count to use: `requested` (0: OpenMP's default), capped at the machine's cores
/// with a warning (an oversubscribed run is slower, and a huge count exhausts the OpenMP
/// runtime).
int thread_count(int requested) {
  const int cores = std::max(1, omp_get_num_procs());
  const int wanted = requested > 0 ? requested : omp_get_max_threads();
  if (wanted <= cores) return wanted;
  core::log_warning("{} threads asked for ({}), the machine has {} cores: using {}", wanted,
                    requested > 0 ? "--threads" : "OMP_NUM_THREADS", cores, cores);
  return cores;
}

/// Number of DEM steps of a run: steps k with k dt < t_end - dt/2 (DemSystem::run_until).
long long step_count(const config::CaseParams& p) {
  return static_cast<long long>(std::ceil(p.run.t_end / p.dem.dt - 0.5));
}

/// The DEM part of `tumble check` beyond the settings: the initial particles and the steps.
std::string dem_summary(const config::CaseParams& p) {
  const dem::ParticleSet particles = dem::make_initial_particles(p.dem, p);
  const dem::DemParams& d = p.dem;
  double r_min = particles.size() ? particles.radius[0] : 0.0, r_max = 0.0, mass = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    r_min = std::min(r_min, particles.radius[i]);
    r_max = std::max(r_max, particles.radius[i]);
    mass += particles.mass[i];
  }
  std::string out = fmt::format("  particles: {} (radius {:g} .. {:g} m, total mass {:g} kg)\n",
                                particles.size(), r_min, r_max, mass);
  out += fmt::format("  DEM time: {} steps of {:g} s to t_end = {:g} s\n", step_count(p), d.dt,
                     p.run.t_end);
  return out;
}

/// The coupling part of `tumble check` beyond the settings: the load method and the
/// sub-cycling.
std::string coupling_summary(const config::CaseParams& p) {
  const config::CouplingParams& c = p.coupling;
  const config::FluidParams& f = *p.fluid;
  std::string out = fmt::format(
      "  coupling: loads {} ({})\n", core::to_string(c.loads),
      c.loads == coupling::LoadMethod::lebedev
          ? std::string("AP1, Lebedev 302 points on a sphere just outside the flagged elements")
          : fmt::format("AP2, staircase of element faces, {} traction",
                        core::to_string(c.staircase_traction)));
  out += fmt::format(
      "  time: fluid dt = {:g} s = {} DEM steps of {:g} s; buoyancy with "
      "rho_f = {:g} kg/m^3\n",
      f.time.dt, std::lround(f.time.dt / p.dem.dt), p.dem.dt, p.dem.fluid_density);
  return out;
}

/// Everything is validated (particles, mesh) before anything is printed: an invalid case
/// leaves stdout empty.
int check_case(const std::string& path) {
  const config::CaseParams p = config::load_case(path);
  std::string out = fmt::format("{}: case '{}' is valid\n", path, p.run.name);
  out += "  settings (keys not at their default; case.effective.toml of a run lists every key):\n";
  out += config::settings_summary(p);
  if (p.has_dem)
    out += dem_summary(p) + app::check_dem_step(p).report;
  else if (p.fluid)
    out += "  dem: none (fluid-only case)\n";
  else
    out += "  dem: none, fluid: none (mesh-only case: `tumble run` has nothing to run)\n";
  // Before the hierarchy is built: a case that cannot fit is refused before anything large is
  // allocated.
  const app::MemoryEstimate memory = app::check_case_memory(p);
  if (p.mesh) {
    const mesh::MeshHierarchy h = app::build_mesh_hierarchy(p);
    out += app::mesh_report(*p.mesh, h);
    if (p.fluid) out += app::fluid_report(p, app::make_fluid_case(p, h), h);
    if (p.coupled()) out += coupling_summary(p);
  }
  out += "  memory: " + memory.describe(app::machine_memory()) + "\n";
  std::fputs(out.c_str(), stdout);
  return 0;
}

/// `tumble run`: a case with [mesh] and [fluid] but no [dem] is a fluid-only run, one with
/// [dem], [mesh] and [fluid] a coupled run (both set up by run_case); a [mesh] alone has nothing
/// to run; a [mesh] next to [dem] without [fluid] is built (so that its errors stop the run
/// before any output) but not used by the DEM-only time loop.
void prepare_run(const config::CaseParams& p) {
  if (!p.has_dem && !p.fluid)
    throw core::InputError(p.source_file, p.line_of("mesh"), "",
                           "the case has a [mesh] but neither a [dem] nor a [fluid] table: "
                           "nothing to run (add [fluid] for a fluid-only run; `tumble check` "
                           "reports the mesh)");
  if (p.has_dem) core::log_info("{}", app::check_dem_step(p).summary);
  if (!p.has_dem || p.coupled()) return;  // run_case builds the mesh and the solver
  app::check_case_memory(p);              // before the mesh is built
  if (p.mesh) {
    const mesh::MeshHierarchy h = app::build_mesh_hierarchy(p);
    core::log_warning(
        "the [mesh] ({} levels, {} elements on the finest) is checked but not "
        "used: a case without [fluid] is DEM-only",
        h.num_levels(), h.finest().num_elements());
  }
}

int info() {
  std::string out = fmt::format("tumble {}\n", app::version());
  out += fmt::format("build type: {}\n", app::build_type());
  out += fmt::format("threads: {} (OpenMP maximum; set with --threads or OMP_NUM_THREADS)\n",
                     app::max_threads());
  out += "features:\n";
  const std::string features = app::features();
  std::size_t start = 0;
  while (start < features.size()) {
    const std::size_t end = features.find('\n', start);
    out += "  " + features.substr(start, end == std::string::npos ? end : end - start) + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
  std::fputs(out.c_str(), stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"tumble: particle-resolved DNS of particulate flows (FEM fluid + DEM particles)"};
  cli.require_subcommand(1);

  std::string case_file, output_dir, restart_file;
  int threads = 0;
  bool quiet = false, overwrite = false;
  CLI::App* run = cli.add_subcommand("run", "Run a case");
  run->add_option("CASE", case_file, "Case file (TOML)")->required();
  CLI::Option* output_opt =
      run->add_option("-o,--output", output_dir, "Output folder (overrides output.directory)");
  run->add_flag("--overwrite", overwrite,
                "Replace the run already in the output folder (its files are removed first)");
  CLI::Option* threads_opt =
      run->add_option("--threads", threads, "Number of OpenMP threads (>= 1)");
  run->add_option("--restart", restart_file,
                  "Continue from a checkpoint (e.g. OUTDIR/checkpoint_latest.h5) to run.t_end");
  run->add_flag("-q,--quiet", quiet, "No progress line");

  CLI::App* check = cli.add_subcommand("check", "Validate a case (incl. initial particles)");
  check->add_option("CASE", case_file, "Case file (TOML)")->required();

  CLI::App* info_cmd = cli.add_subcommand("info", "Version, build type, threads, features");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = cli.exit(e);  // prints help or the usage error
    return status == 0 ? 0 : kExitInput;
  }

  try {
    if (*info_cmd) return info();
    if (*check) return check_case(case_file);
    if (*run) {
      if (threads_opt->count() > 0 && threads < 1) {
        std::fprintf(stderr, "tumble: error: --threads must be >= 1 (got %d)\n", threads);
        return kExitInput;
      }
      if (output_opt->count() > 0 && output_dir.empty())
        throw core::InputError("command line", 0, "-o", "the output folder is empty; name one");
      const config::CaseParams params = config::load_case(case_file);
      prepare_run(params);
      app::RunOptions options;
      options.output_dir = output_dir;
      options.threads = thread_count(threads);
      omp_set_num_threads(options.threads);
      options.quiet = quiet;
      options.restart_file = restart_file;
      options.overwrite = overwrite;
      return app::run_case(params, options);
    }
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "tumble: error: %s\n", e.what());
    return kExitInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "tumble: failed: out of memory (the case needs more memory than this machine "
                 "has: a coarser mesh or fewer refinement levels need less)\n");
    return kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tumble: failed: %s\n", e.what());
    return kExitFailure;
  }
  return 0;
}
