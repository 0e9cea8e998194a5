/// Steps of the fictitious-boundary coupling in the ten Cate box (issue 5 performance;
/// shared/reference/ten_cate.md): 100 x 100 x 160 mm, closed, no-slip, fluid E4 (rho 960,
/// mu 0.058), one nylon sphere (d = 15 mm, rho 1120) released at rest at z = 127.5 mm; mesh
/// NX x NY x NZ from a coarse box refined R times (default 80 x 80 x 128, 4 levels). Runs W
/// warm-up and N timed coupled steps of dt (default 5 ms, DEM step dt / 50) with AP1 or AP2 and
/// prints the wall time per phase of CoupledSystem (flags, constraints, fluid, loads, DEM), the
/// coupling overhead (everything but the fluid step) as a share of a step, and the settling
/// velocity reached.
///
///   coupled_step [--size NXxNYxNZ] [--refinements R] [--steps N] [--warmup W] [--dt DT]
///                [--loads lebedev|staircase]
/// Threads: OMP_NUM_THREADS.
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "coupling/coupled_step.hpp"
#include "coupling/staggered_stability.hpp"
#include "fluid/navier_stokes.hpp"
#include "mesh/box_generator.hpp"
#include "mesh/mesh_hierarchy.hpp"

using tumble::core::Vec3;
namespace tc = tumble::coupling;

int main(int argc, char** argv) {
  int nx = 80, ny = 80, nz = 128, refinements = 3, steps = 2, warmup = 1;
  double dt = 5e-3;
  tc::LoadMethod method = tc::LoadMethod::lebedev;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--size")
      std::sscanf(v.c_str(), "%dx%dx%d", &nx, &ny, &nz);
    else if (k == "--refinements")
      refinements = std::atoi(v.c_str());
    else if (k == "--steps")
      steps = std::atoi(v.c_str());
    else if (k == "--warmup")
      warmup = std::atoi(v.c_str());
    else if (k == "--dt")
      dt = std::atof(v.c_str());
    else if (k == "--loads")
      method = v == "staircase" ? tc::LoadMethod::staircase : tc::LoadMethod::lebedev;
    else {
      std::fprintf(stderr, "coupled_step: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  const int div = 1 << refinements;
  if (nx % div || ny % div || nz % div) {
    std::fprintf(stderr, "coupled_step: size not divisible by 2^%d\n", refinements);
    return 2;
  }
  const Vec3 box{0.1, 0.1, 0.16};
  const auto g = tumble::mesh::make_box(nx / div, ny / div, nz / div, {0, 0, 0}, box);
  const tumble::mesh::MeshHierarchy h(g.coarse, refinements, g.projections);
  tumble::fluid::FluidSetup fs;
  fs.density = 960.0;
  fs.viscosity = 0.058;
  fs.convection.kind = tumble::fem::ConvectionOptions::Stabilisation::streamline_diffusion;
  fs.convection.delta_star = 0.1;
  tumble::fluid::NavierStokes fluid(h, fs);

  tumble::dem::DemParams dp;
  tumble::dem::MaterialParams m;
  m.name = "nylon";
  m.youngs_modulus = 1e7;
  m.poisson_ratio = 0.3;
  m.density = 1120;
  m.friction_static = 0.3;
  m.friction_dynamic = 0.3;
  m.tangential_stiffness = 200;
  m.tangential_damping = 0.01;
  m.rolling_stiffness = 5e-5;
  m.rolling_damping = 2e-9;
  m.rolling_critical_torque = 5e-9;
  m.dissipative_factor = 2e-6;
  dp.materials.push_back(m);
  dp.gravity = {0, 0, -9.81};
  dp.fluid_density = 960.0;
  dp.dt = dt / 50;
  dp.neighbours.skin = 1e-3;
  dp.domain_min = {0, 0, 0};
  dp.domain_max = box;
  tumble::dem::ParticleSet ps;
  ps.add(1, {0.05, 0.05, 0.1275}, 0.0075, 0, 1120.0);
  tumble::dem::DemSystem dem(dp, std::move(ps));
  tc::CouplingSettings cs;
  cs.loads = method;
  tc::CoupledSystem sys(h, fluid, dem, cs);
  std::printf(
      "coupled_step: box %dx%dx%d (%d elements, %d faces, %d levels), %d thread(s), "
      "dt %g s, DEM dt %g s, loads %s\n",
      nx, ny, nz, h.finest().num_elements(), h.finest().num_faces(), h.num_levels(),
      omp_get_max_threads(), dt, dp.dt,
      method == tc::LoadMethod::lebedev ? "AP1 (Lebedev)" : "AP2 (staircase)");
  const std::string warn = tc::staggered_stability_warning(1120.0, 960.0, 0.058, 0.0075, dt);
  if (!warn.empty()) std::printf("warning: %s\n", warn.c_str());
  for (int k = 0; k < warmup; ++k) sys.step(dt);
  const tc::CouplingTimings t0 = sys.timings();
  tc::CoupledStepReport rep;
  for (int k = 0; k < steps; ++k) rep = sys.step(dt);
  const tc::CouplingTimings& t1 = sys.timings();
  const double n = steps;
  const double fl = (t1.flags - t0.flags) / n, co = (t1.constraints - t0.constraints) / n,
               fu = (t1.fluid - t0.fluid) / n, lo = (t1.loads - t0.loads) / n,
               de = (t1.dem - t0.dem) / n;
  const double total = fl + co + fu + lo + de;
  std::printf("| phase | s per step | share |\n|---|---|---|\n");
  std::printf("| flags (all levels) | %.4f | %.1f %% |\n", fl, 100 * fl / total);
  std::printf("| constraints (all levels, S rows, pressure solver set-up) | %.4f | %.1f %% |\n", co,
              100 * co / total);
  std::printf("| fluid step | %.3f | %.1f %% |\n", fu, 100 * fu / total);
  std::printf("| loads | %.4f | %.1f %% |\n", lo, 100 * lo / total);
  std::printf("| DEM (%ld sub-steps) | %.4f | %.1f %% |\n", rep.dem_steps, de, 100 * de / total);
  std::printf("| total | %.3f | |\n", total);
  std::printf(
      "coupling overhead (all but the fluid step): %.1f %% of a step; flagged elements "
      "%zu, constrained faces %zu\n",
      100 * (total - fu) / total, rep.flagged_elements, rep.constrained_faces);
  std::printf("settling velocity after %g s: %.5f m/s\n", (warmup + steps) * dt,
              -dem.particles().velocity[0].z);
  return 0;
}
