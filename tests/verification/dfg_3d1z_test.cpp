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
