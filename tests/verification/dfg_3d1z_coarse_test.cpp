/// DFG 3D-1Z on the coarsest mesh (level 0 of mesh::make_dfg_channel, 560 hexahedra, 1,944
/// faces; cell Reynolds numbers |u| h / nu up to ~50) with the skew-symmetric convection
/// (fem/convection.hpp, ConvectionOptions::Form): streamline diffusion with delta* = 0.1
/// (FEATFLOW's value) and plain Galerkin reach the steady state. With the advective form both
/// diverge on this mesh (cases/dfg_3d1z/README.md, "Coarse-level stability": a perturbation
/// mode at the cylinder grows from t ~ 3 s, the kinetic energy explodes at t = 6.75 s with SD
/// and t = 16.25 s with Galerkin), because the advective Galerkin term of the nonconforming Q1~
/// feeds energy into perturbations through its element-boundary (jump and Dirichlet-face)
/// terms; the skew form is energy-neutral up to the outflow flux. Set-up as
/// cases/dfg_3d1z/case_ci.toml: rho = 1, nu = 1e-3, U_m = 0.45 with the 1 s smooth start,
/// fractional-step theta, dt = 0.25, do-nothing outflow.
/// Asserted: every step's solves converge, the relative velocity change per step falls below
/// 1e-4 within 40 s of simulated time, no backflow through the outflow,
/// and c_D (volume integral) within 1 % of the level-0 values measured with nonlinear rel_tol
/// 1e-5 and steady tolerance 1e-6 (`tumble run` of case_ci.toml with these keys and the
/// stabilisation; SD 5.64060 after 79 steps, Galerkin 5.44687 after 86). The half-width is
/// wide against the looser tolerances used here (nonlinear rel_tol 1e-2, steady 1e-4) and
/// round-off, and narrow against the upwind value on the same mesh (5.31998: 2.4 % below
/// Galerkin, 5.7 % below SD) and the level-0 -> level-1 step (Galerkin +9 %), so a change of
/// the discretisation of the convection on this mesh fails unless the values are re-measured.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fluid/inflow_profiles.hpp"
#include "fluid/velocity_change.hpp"
#include "fluid/wall_forces.hpp"
#include "linalg/vector_ops.hpp"
#include "mesh/dfg_channel_generator.hpp"

namespace fl = tumble::fluid;
namespace mesh = tumble::mesh;
namespace la = tumble::linalg;
using Opt = tumble::fem::ConvectionOptions;

namespace {

constexpr double kUm = 0.45, kD = 0.1, kH = mesh::kDfgHeight, kU = 4.0 * kUm / 9.0;

struct Outcome {
  bool steady = false;
  int steps = 0;
  double c_d = 0.0;
  double min_outflow_un = 0.0;  ///< min over outflow faces of u . n at the end
};

Outcome run_level0(Opt::Stabilisation kind, double delta_star) {
  mesh::GeneratedMesh g = mesh::make_dfg_channel({});
  const mesh::MeshHierarchy h(std::move(g.coarse), 0, std::move(g.projections));
  const mesh::MeshLevel& m = h.finest();
  EXPECT_EQ(m.num_elements(), 560);
  fl::FluidSetup s;
  s.density = 1.0;
  s.viscosity = 1e-3;
  s.scheme = fl::TimeScheme::fractional_step_theta;
  s.convection.kind = kind;
  s.convection.delta_star = delta_star;
  s.convection.form = Opt::Form::skew_symmetric;
  s.nonlinear.rel_tol = 1e-2;
  const mesh::Index out = m.boundary_id("outflow");
  s.boundaries = {{m.boundary_id("inflow"), fl::VelocityBoundary::Kind::dirichlet,
                   fl::ramped(fl::dfg_inflow(kUm, kH), 1.0), true},
                  {out, fl::VelocityBoundary::Kind::outflow, {}}};
  fl::NavierStokes ns(h, s);
  Outcome o;
  fl::VelocityChange velocity_change(ns.velocity());
  while (ns.time() < 40.0 && !o.steady) {
    const fl::StepReport rep = ns.step(0.25);
    ++o.steps;
    EXPECT_TRUE(rep.ok()) << "step " << o.steps;
    if (!rep.ok()) break;
    o.steady = ns.time() > 1.0 && velocity_change.update(ns.velocity()) < 1e-4;
  }
  o.c_d = 2.0 / (kU * kU * kD * kH) * fl::volume_force(ns, m.boundary_id("cylinder")).x;
  o.min_outflow_un = 1e30;
  for (const mesh::Index f : m.boundary_faces)
    if (m.face_boundary[f] == out) {
      const auto& u = ns.velocity();
      const tumble::core::Vec3 uf{u[0][f], u[1][f], u[2][f]};
      o.min_outflow_un = std::min(o.min_outflow_un, dot(uf, m.face_normal[f]));
    }
  std::printf("level 0, delta* %.2f: %d steps, steady %d, c_D %.5f, min u.n at the outflow %.4f\n",
              delta_star, o.steps, o.steady ? 1 : 0, o.c_d, o.min_outflow_un);
  return o;
}

}  // namespace

TEST(Dfg3d1zCoarse, StreamlineDiffusionReachesSteadyState) {
  const Outcome o = run_level0(Opt::Stabilisation::streamline_diffusion, 0.1);
  ASSERT_TRUE(o.steady) << "no steady state after " << o.steps << " steps";
  EXPECT_GT(o.min_outflow_un, 0.0);
  EXPECT_NEAR(o.c_d, 5.64060, 0.01 * 5.64060);
}

TEST(Dfg3d1zCoarse, GalerkinReachesSteadyState) {
  const Outcome o = run_level0(Opt::Stabilisation::none, 0.0);
  ASSERT_TRUE(o.steady) << "no steady state after " << o.steps << " steps";
  EXPECT_GT(o.min_outflow_un, 0.0);
  EXPECT_NEAR(o.c_d, 5.44687, 0.01 * 5.44687);
}
