/// DFG 3D-1Z (shared/reference/dfg3d.md; Schaefer & Turek 1996): steady flow at Re = 20 around
/// the cylinder of mesh::make_dfg_channel (default layout, 560 hexahedra: a ring mirror-symmetric
/// about the cylinder's centre line, five radial layers) refined once (4,480 elements, 14,496
/// faces), rho = 1, nu = 1e-3, U_m = 0.45, no-slip walls and cylinder, do-nothing outflow;
/// Galerkin convection, fractional-step theta scheme with dt = 0.25 from rest until the
/// relative velocity change per step is below 1e-4 (nonlinear rel_tol 1e-2: a steady state is
/// a fixed point of the step for any nonlinear tolerance, see bench/dfg/dfg_steady.cpp, which
/// runs the same set-up per level).
/// Convergence series (bench/dfg/dfg_steady, same settings with tol 1e-5; docs/validation.md):
///   level  elements   c_D       c_L        dp        c_D (surface)
///   1        4,480    5.93623   0.005957   0.184013   5.50426
///   2       35,840    6.14363   0.007913   0.162159   5.93177
///   3      286,720    6.17673   0.009036   0.167516   (docs/validation.md)
///   reference         6.18533   0.009401   0.171007
/// Level 1 is thus 4.0 % below the reference in c_D, its lift 37 % low (the series moves it to
/// -3.9 % on level 3), dp is 7.6 % high on level 1 and then converges from below (Q0 element
/// values at the probe points on the cylinder surface), and the surface integration
/// (element-mean stresses, first order) lags the volume integral.
/// Asserted intervals: the level-1 values of the series with half-widths of 1 % (c_D, dp, the
/// surface c_D) and 0.003 in c_L: wide against the steady-state and solver tolerances (tol
/// 1e-4 instead of 1e-5 moves c_D by 4e-4, i.e. 0.007 %) and round-off, narrow against the
/// level-1 discretisation error (4.0 % in c_D, 7.6 % in dp), so a change of the discretisation
/// that is not an improvement of the magnitude of the L1 -> L2 step fails. Also: the volume
/// and surface c_D agree within 20 % (measured 7 %), and every step's solves converged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "fluid/inflow_profiles.hpp"
#include "fluid/velocity_change.hpp"
#include "fluid/wall_forces.hpp"
#include "mesh/dfg_channel_generator.hpp"

namespace fl = tumble::fluid;
namespace mesh = tumble::mesh;
namespace la = tumble::linalg;

TEST(Dfg3d1z, CoarseLevelWithinTheSeriesInterval) {
  constexpr double kUm = 0.45, kD = 0.1, kH = mesh::kDfgHeight, kU = 4.0 * kUm / 9.0;
  mesh::GeneratedMesh g = mesh::make_dfg_channel({});
  const mesh::MeshHierarchy h(std::move(g.coarse), 1, std::move(g.projections));
  const mesh::MeshLevel& m = h.finest();
  ASSERT_EQ(m.num_elements(), 4480);
  fl::FluidSetup s;
  s.density = 1.0;
  s.viscosity = 1e-3;
  s.scheme = fl::TimeScheme::fractional_step_theta;
  s.convection.kind = tumble::fem::ConvectionOptions::Stabilisation::none;
  s.nonlinear.rel_tol = 1e-2;
  s.boundaries = {
      {m.boundary_id("inflow"), fl::VelocityBoundary::Kind::dirichlet, fl::dfg_inflow(kUm, kH)},
      {m.boundary_id("outflow"), fl::VelocityBoundary::Kind::outflow, {}}};
  fl::NavierStokes ns(h, s);
  const fl::PressureProbes probes(m, {{0.45, 0.20, 0.205}, {0.55, 0.20, 0.205}});

  fl::VelocityChange velocity_change(ns.velocity());
  double change = 1.0;
  int steps = 0;
  while (steps < 200 && change >= 1e-4) {
    const fl::StepReport rep = ns.step(0.25);
    ++steps;
    ASSERT_TRUE(rep.ok()) << "step " << steps;
    change = velocity_change.update(ns.velocity());
  }
  ASSERT_LT(change, 1e-4) << "no steady state after " << steps << " steps";

  const mesh::Index cyl = m.boundary_id("cylinder");
  const fl::WallForce f = fl::wall_force(ns, cyl);
  const double scale = 2.0 / (kU * kU * kD * kH);
  const double cd = scale * f.volume.x, cl = scale * f.volume.y;
  const double cd_s = scale * f.surface.x;
  const std::vector<double> p = probes.values(ns);
  const double dp = p[0] - p[1];
  std::printf("level 1, %d steps: c_D %.6f  c_L %.6f  dp %.6f  c_D(surface) %.6f\n", steps, cd, cl,
              dp, cd_s);
  EXPECT_NEAR(cd, 5.93623, 0.01 * 5.93623);
  EXPECT_NEAR(cl, 0.005957, 0.003);
  EXPECT_NEAR(dp, 0.184013, 0.01 * 0.184013);
  EXPECT_NEAR(cd_s, 5.50426, 0.01 * 5.50426);
  EXPECT_LT(std::abs(cd_s - cd), 0.2 * cd);
}

namespace {

/// The case of the tests above on `refinements` levels, with the given time scheme.
struct DfgRun {
  std::unique_ptr<mesh::MeshHierarchy> h;  // on the heap: the solver refers to it
  std::unique_ptr<fl::NavierStokes> ns;
};

DfgRun dfg_run(int refinements, fl::TimeScheme scheme,
               tumble::fem::ConvectionOptions::Stabilisation stab) {
  constexpr double kUm = 0.45, kH = mesh::kDfgHeight;
  mesh::GeneratedMesh g = mesh::make_dfg_channel({});
  DfgRun r;
  r.h = std::make_unique<mesh::MeshHierarchy>(std::move(g.coarse), refinements,
                                              std::move(g.projections));
  const mesh::MeshLevel& m = r.h->finest();
  fl::FluidSetup s;
  s.density = 1.0;
  s.viscosity = 1e-3;
  s.scheme = scheme;
  s.convection.kind = stab;
  s.nonlinear.rel_tol = 1e-2;
  s.steady.rel_tol = 1e-10;
  s.boundaries = {
      {m.boundary_id("inflow"), fl::VelocityBoundary::Kind::dirichlet, fl::dfg_inflow(kUm, kH)},
      {m.boundary_id("outflow"), fl::VelocityBoundary::Kind::outflow, {}}};
  r.ns = std::make_unique<fl::NavierStokes>(*r.h, s);
  return r;
}

}  // namespace

/// The steady solver (TimeScheme::steady, fluid/steady_solve.hpp) solves the equations whose
/// fixed point time-marching reaches: on the coarse level (560 elements; upwind, as Galerkin
/// time steps are unstable there, bench/dfg/run.sh) the velocity of both
/// agree to 1e-7 relative once the time-marching has run to a velocity change below 1e-10 per
/// step (its distance to the fixed point is then about 1e-10 / (1 - rho), rho < 0.99 the
/// contraction per step), and the Picard iteration converges to rel_tol 1e-10. On level 1 the
/// steady solve gives the time-marched values of cases/dfg_3d1z/README.md (upwind, marched to a
/// velocity change of 1e-6 per step) to 2e-4 relative in c_D and dp, 2e-3 in c_L (the smaller
/// quantity: a difference of terms 600 times larger). Galerkin (no stabilisation) is not used
/// here: its Picard iteration stalls near 1e-4 of the initial defect on level 1 (docs/fluid.md).
TEST(Dfg3d1z, SteadySolveIsTheTimeMarchingFixedPoint) {
  using Stab = tumble::fem::ConvectionOptions::Stabilisation;
  DfgRun marched = dfg_run(0, fl::TimeScheme::fractional_step_theta, Stab::upwind);
  fl::VelocityChange velocity_change(marched.ns->velocity());
  double change = 1.0;
  int steps = 0;
  while (steps < 2000 && change >= 1e-10) {
    ASSERT_TRUE(marched.ns->step(0.25).ok()) << "step " << steps;
    ++steps;
    change = velocity_change.update(marched.ns->velocity());
  }
  ASSERT_LT(change, 1e-10) << "no steady state after " << steps << " steps";

  DfgRun steady = dfg_run(0, fl::TimeScheme::steady, Stab::upwind);
  const fl::StepReport rep = steady.ns->step(1.0);
  ASSERT_EQ(rep.sub_steps.size(), 1u);
  const fl::SubStepReport& sr = rep.sub_steps[0];
  EXPECT_TRUE(sr.nonlinear_converged) << sr.nonlinear_iterations << " Picard iterations, defect "
                                      << sr.nonlinear_initial << " -> " << sr.nonlinear_final;
  EXPECT_LE(sr.nonlinear_final, 1e-10 * sr.nonlinear_initial);
  EXPECT_DOUBLE_EQ(steady.ns->time(), 1.0);
  EXPECT_EQ(steady.ns->last_step_size(), 0.0);  // no time term in momentum_residual()
  double diff = 0.0, norm = 0.0;
  for (int c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < marched.ns->velocity()[c].size(); ++i) {
      const double a = marched.ns->velocity()[c][i], b = steady.ns->velocity()[c][i];
      diff += (a - b) * (a - b);
      norm += a * a;
    }
  EXPECT_LT(std::sqrt(diff / norm), 1e-7);
  std::printf(
      "level 0: %d time steps; steady: %d Picard iterations, %d FGMRES iterations, "
      "velocity difference %.3e\n",
      steps, sr.nonlinear_iterations, sr.pressure.iterations, std::sqrt(diff / norm));
  // A second step changes nothing: the state already solves the equations.
  const fl::StepReport again = steady.ns->step(1.0);
  EXPECT_EQ(again.sub_steps[0].nonlinear_iterations, 0);

  // Level 1, upwind: the time-marched values of the case README.
  constexpr double kUm = 0.45, kD = 0.1, kH = mesh::kDfgHeight, kU = 4.0 * kUm / 9.0;
  DfgRun fine = dfg_run(1, fl::TimeScheme::steady, Stab::upwind);
  const fl::StepReport frep = fine.ns->step(1.0);
  ASSERT_TRUE(frep.sub_steps[0].nonlinear_converged);
  const mesh::MeshLevel& m = fine.h->finest();
  const fl::WallForce f = fl::wall_force(*fine.ns, m.boundary_id("cylinder"));
  const double scale = 2.0 / (kU * kU * kD * kH);
  const fl::PressureProbes probes(m, {{0.45, 0.20, 0.205}, {0.55, 0.20, 0.205}});
  const std::vector<double> p = probes.values(*fine.ns);
  EXPECT_NEAR(scale * f.volume.x, 6.15083, 2e-4 * 6.15083);
  EXPECT_NEAR(scale * f.volume.y, 0.011846, 2e-3 * 0.011846);
  EXPECT_NEAR(p[0] - p[1], 0.13733, 2e-4 * 0.13733);
  std::printf("level 1 steady: c_D %.6f c_L %.6f dp %.6f (%d Picard, %d FGMRES iterations)\n",
              scale * f.volume.x, scale * f.volume.y, p[0] - p[1],
              frep.sub_steps[0].nonlinear_iterations, frep.sub_steps[0].pressure.iterations);
}
