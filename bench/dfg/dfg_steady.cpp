/// DFG 3D-1Z driver (shared/reference/dfg3d.md; Schaefer & Turek 1996): the steady flow around
/// the cylinder in the channel of mesh::make_dfg_channel (default coarse layout, 560
/// hexahedra, refined --level times), rho = 1, nu = 1e-3, inflow
/// u = 16 U_m y z (H - y)(H - z) / H^4 with U_m = 0.45 (Re = U D / nu = 20, U = 4 U_m / 9),
/// no-slip walls and cylinder, do-nothing outflow. Time steps (backward Euler by default)
/// from rest until the relative change of the velocity per step,
/// ||u^{n+1} - u^n|| / ||u^{n+1}|| (Euclidean over all face values), is below --tol after a
/// step whose nonlinear and linear solves all converged (StepReport::ok()). Reports
/// c_D = 2 F_x / (rho U^2 D H), c_L = 2 F_y / (rho U^2 D H) of both force evaluations of
/// fluid/wall_forces.hpp (volume integral, surface integral) and
/// dp = p(0.45, 0.20, 0.205) - p(0.55, 0.20, 0.205) (PressureProbes: the element values).
/// Used by bench/dfg/run.sh (time to the steady state per level) and for the convergence
/// series of docs/validation.md. Prints a progress line every --every steps and one final
///   RESULT key=value ...
/// line. Threads: OMP_NUM_THREADS.
///
///   dfg_steady [--level L] [--dt DT] [--scheme be|fs|cn|steady] [--stab none|sd|upwind]
///              [--delta D] [--tol T] [--max-steps N] [--every K] [--nl-tol T] [--nl-max N]
///              [--picard-tol T] [--lin-tol T] [--restart M] [--pseudo-dt K] [--schur-dt K]
///              [--momentum-cycles N] [--schur-its N]
///              [--ring N] [--radial N] [--upstream N] [--downstream N] [--nz N]
/// The last five set the coarse layout (mesh::DfgSpec; defaults 4, 5, 3, 12, 4).
/// --scheme steady solves the steady equations directly (fluid/steady_solve.hpp; its
/// [fluid.steady] settings: --picard-tol = rel_tol, --lin-tol = linear_rel_tol, --restart,
/// --pseudo-dt, --schur-dt, --momentum-cycles, --schur-its = schur_iterations): the first step
/// solves, the second confirms
/// (velocity change 0).
/// Defaults: level 1, dt 0.25, backward Euler, upwind, delta 0.25 (sd only), tol 1e-6, 1000
/// steps, every 10, nonlinear rel_tol 1e-5 and at most 10 iterations per sub-step. A steady
/// state u = u^n is a fixed point of every step whatever the nonlinear tolerance (the Burgers
/// defect at u^n is then k (N(u) u + B p) = 0), so --nl-tol only changes the path to it.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "fluid/inflow_profiles.hpp"
#include "fluid/velocity_change.hpp"
#include "fluid/wall_forces.hpp"
#include "mesh/dfg_channel_generator.hpp"

namespace fem = tumble::fem;
namespace fl = tumble::fluid;
namespace mesh = tumble::mesh;
namespace la = tumble::linalg;
using Stab = tumble::fem::ConvectionOptions::Stabilisation;

namespace {

constexpr double kUm = 0.45, kNu = 1e-3, kD = 0.1, kH = mesh::kDfgHeight;
constexpr double kU = 4.0 * kUm / 9.0;

struct Options {
  int level = 1;
  double dt = 0.25;
  fl::TimeScheme scheme = fl::TimeScheme::backward_euler;
  Stab stab = Stab::upwind;
  double delta = 0.25;
  double tol = 1e-6;
  int max_steps = 1000;
  int every = 10;
  double nl_tol = 1e-5;  ///< NonlinearControl::rel_tol (the steady state does not depend on it)
  int nl_max = 10;
  fl::SteadyControl steady;  ///< --scheme steady: the Picard iteration and its Oseen solves
  mesh::DfgSpec spec;        ///< the coarse layout (--ring, --radial, --upstream, ...)
};

[[noreturn]] void usage(const char* what) {
  std::fprintf(stderr,
               "dfg_steady: %s\nusage: dfg_steady [--level L] [--dt DT] "
               "[--scheme be|fs|cn|steady] [--stab none|sd|upwind] [--delta D] [--tol T] "
               "[--max-steps N] [--every K] [--nl-tol T] [--nl-max N] [--picard-tol T] "
               "[--lin-tol T] [--restart M] [--pseudo-dt K] [--schur-dt K] "
               "[--momentum-cycles N] [--schur-its N] [--ring N] [--radial N] [--upstream N] "
               "[--downstream N] [--nz N]\n",
               what);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage(("missing value after " + a).c_str());
    const char* v = argv[++i];
    if (a == "--level")
      o.level = std::atoi(v);
    else if (a == "--dt")
      o.dt = std::atof(v);
    else if (a == "--delta")
      o.delta = std::atof(v);
    else if (a == "--tol")
      o.tol = std::atof(v);
    else if (a == "--max-steps")
      o.max_steps = std::atoi(v);
    else if (a == "--every")
      o.every = std::atoi(v);
    else if (a == "--nl-tol")
      o.nl_tol = std::atof(v);
    else if (a == "--nl-max")
      o.nl_max = std::atoi(v);
    else if (a == "--picard-tol")
      o.steady.rel_tol = std::atof(v);
    else if (a == "--lin-tol")
      o.steady.linear_rel_tol = std::atof(v);
    else if (a == "--restart")
      o.steady.restart = std::atoi(v);
    else if (a == "--pseudo-dt")
      o.steady.pseudo_dt = std::atof(v);
    else if (a == "--schur-dt")
      o.steady.schur_dt = std::atof(v);
    else if (a == "--momentum-cycles")
      o.steady.momentum_cycles = std::atoi(v);
    else if (a == "--schur-its")
      o.steady.schur_iterations = std::atoi(v);
    else if (a == "--ring")
      o.spec.n_ring = std::atoi(v);
    else if (a == "--radial")
      o.spec.n_radial = std::atoi(v);
    else if (a == "--upstream")
      o.spec.n_upstream = std::atoi(v);
    else if (a == "--downstream")
      o.spec.n_downstream = std::atoi(v);
    else if (a == "--nz")
      o.spec.n_z = std::atoi(v);
    else if (a == "--scheme") {
      const std::string s = v;
      if (s == "be")
        o.scheme = fl::TimeScheme::backward_euler;
      else if (s == "fs")
        o.scheme = fl::TimeScheme::fractional_step_theta;
      else if (s == "cn")
        o.scheme = fl::TimeScheme::crank_nicolson;
      else if (s == "steady")
        o.scheme = fl::TimeScheme::steady;
      else
        usage("--scheme must be be, fs, cn or steady");
    } else if (a == "--stab") {
      const std::string s = v;
      if (s == "none")
        o.stab = Stab::none;
      else if (s == "sd")
        o.stab = Stab::streamline_diffusion;
      else if (s == "upwind")
        o.stab = Stab::upwind;
      else
        usage("--stab must be none, sd or upwind");
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  if (o.level < 0 || !(o.dt > 0.0) || !(o.tol > 0.0) || o.max_steps < 1 || o.every < 1 ||
      !(o.nl_tol > 0.0) || o.nl_max < 1)
    usage("invalid value");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  auto seconds = [](Clock::time_point a) {
    return std::chrono::duration<double>(Clock::now() - a).count();
  };

  mesh::GeneratedMesh g = mesh::make_dfg_channel(o.spec);
  const mesh::MeshHierarchy h(std::move(g.coarse), o.level, std::move(g.projections));
  const mesh::MeshLevel& m = h.finest();
  fl::FluidSetup s;
  s.density = 1.0;
  s.viscosity = kNu;
  s.scheme = o.scheme;
  s.convection.kind = o.stab;
  s.convection.delta_star = o.stab == Stab::streamline_diffusion ? o.delta : 0.0;
  s.nonlinear.rel_tol = o.nl_tol;
  s.nonlinear.max_iter = o.nl_max;
  s.steady = o.steady;
  s.boundaries = {
      {m.boundary_id("inflow"), fl::VelocityBoundary::Kind::dirichlet, fl::dfg_inflow(kUm, kH)},
      {m.boundary_id("outflow"), fl::VelocityBoundary::Kind::outflow, {}}};
  fl::NavierStokes ns(h, s);
  const fl::PressureProbes probes(m, {{0.45, 0.20, 0.205}, {0.55, 0.20, 0.205}});
  const mesh::Index cylinder = m.boundary_id("cylinder");
  const double setup_s = seconds(t_start);
  std::printf(
      "DFG 3D-1Z: level %d, %d elements, %d faces, %d unknowns (3 x faces + elements), "
      "%d threads; scheme %s, dt %g, stabilisation %s, tol %g, nonlinear tol %g; "
      "set-up %.1f s\n",
      o.level, m.num_elements(), m.num_faces(), 3 * m.num_faces() + m.num_elements(),
      omp_get_max_threads(), fl::to_string(o.scheme), o.dt, fem::to_string(o.stab), o.tol, o.nl_tol,
      setup_s);
  std::printf("%s", ns.describe().c_str());
  std::fflush(stdout);

  const double scale = 2.0 / (kU * kU * kD * kH);  // rho = 1
  fl::VelocityChange velocity_change(ns.velocity());
  const auto t_loop = Clock::now();
  double change = 1.0;
  int steps = 0, failed_steps = 0, failed_in_row = 0;
  long nl_its = 0, mg_its = 0, p_its = 0;
  while (steps < o.max_steps && change >= o.tol) {
    const fl::StepReport rep = ns.step(o.dt);
    ++steps;
    if (!rep.ok()) ++failed_steps;
    failed_in_row = rep.ok() ? 0 : failed_in_row + 1;
    nl_its += rep.nonlinear_iterations();
    mg_its += rep.momentum_iterations();
    p_its += rep.pressure_iterations();
    change = velocity_change.update(ns.velocity());
    // A failed step (nonlinear iteration or a linear solve not converged) may leave u nearly
    // unchanged: it never counts as steady, and five failed steps in a row end the run.
    if (!std::isfinite(change) || failed_in_row >= 5) break;
    if (failed_in_row > 0) change = std::max(change, o.tol);
    if (steps % o.every == 0 || change < o.tol) {
      const tumble::core::Vec3 f = fl::volume_force(ns, cylinder);
      const std::vector<double> p = probes.values(ns);
      std::printf(
          "step %5d  t %8.3f  change %.3e  c_D %.6f  c_L %.6f  dp %.6f  "
          "(nl %d, mg %d, p %d, ok %d)  %.1f s\n",
          steps, ns.time(), change, scale * f.x, scale * f.y, p[0] - p[1],
          rep.nonlinear_iterations(), rep.momentum_iterations(), rep.pressure_iterations(),
          rep.ok() ? 1 : 0, seconds(t_loop));
      std::fflush(stdout);
    }
  }
  const double loop_s = seconds(t_loop);
  const fl::WallForce f = fl::wall_force(ns, cylinder);
  const std::vector<double> p = probes.values(ns);
  const bool converged = change < o.tol && failed_in_row == 0;
  std::printf(
      "RESULT level=%d elements=%d faces=%d threads=%d scheme=%s dt=%g stab=%s tol=%g "
      "converged=%d steps=%d failed_steps=%d change=%.3e setup_s=%.2f steady_s=%.2f "
      "nl_its=%ld mg_its=%ld p_its=%ld cD=%.6f cL=%.6f dp=%.6f cD_surf=%.6f "
      "cL_surf=%.6f\n",
      o.level, m.num_elements(), m.num_faces(), omp_get_max_threads(), fl::to_string(o.scheme),
      o.dt, fem::to_string(o.stab), o.tol, converged ? 1 : 0, steps, failed_steps, change, setup_s,
      loop_s, nl_its, mg_its, p_its, scale * f.volume.x, scale * f.volume.y, p[0] - p[1],
      scale * f.surface.x, scale * f.surface.y);
  return converged ? 0 : 1;
}
