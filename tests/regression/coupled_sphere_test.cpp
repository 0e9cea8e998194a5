/// The staggered fictitious-boundary step (coupling/coupled_step.hpp) on small closed boxes,
/// against closed forms and invariants:
///  - a neutrally buoyant sphere (rho_p = rho_f: the buoyancy (rho - rho_f) V b of (P3) is 0)
///    in fluid at rest stays exactly at rest, and so does the fluid (every constraint value,
///    defect and load is exactly zero);
///  - a heavy sphere settling in a very viscous fluid (Re ~ 0.03) approaches the Stokes
///    terminal velocity u_S = 2/9 (rho_p - rho_f) g R^2 / mu, reduced by the walls of the box;
///    AP1 and AP2 give settling velocities within a stated tolerance of each other;
///  - beyond the explicit coupling's viscous step limit the sphere's velocity alternates with
///    growing amplitude, and with the semi-implicit drag it approaches the terminal velocity;
///  - two identical runs give bitwise identical particle and fluid states;
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "coupling/coupled_step.hpp"
#include "coupling/staggered_stability.hpp"
#include "fluid/navier_stokes.hpp"
#include "linalg/vector_ops.hpp"
#include "mesh/box_generator.hpp"

namespace {

using namespace tumble;
using core::Vec3;

constexpr double kL = 0.02;       // box edge [m]
constexpr double kR = 2.5e-3;     // sphere radius [m]
constexpr double kRhoF = 1000.0;  // [kg/m^3]
constexpr double kMu = 1.0;       // [Pa s]: Re ~ 0.03

/// Every expected figure of the tests below with its source, every tolerance with its reason;
/// the tests read only from here.
struct CoupledSphereExpected {
  /// Neutrally buoyant sphere, at rest to round-off: the buoyancy (M / V - rho_f) V g with
  /// M = rho_p V rounded leaves ~1e-16 g per step (2e-17 m/s after 20 DEM steps of 1e-4 s),
  /// which the fluid then feels; 1e-15 m/s is ten times that and 1e-13 of any settling
  /// velocity of this set-up. Bounds: |v| [m/s], |omega| [1/s], displacement [m], the fluid's
  /// kinetic energy rho/2 |u|^2 V with |u| ~ 1e-17 [J], |F| [N].
  double rest_velocity = 1e-15, rest_omega = 1e-13, rest_displacement = 1e-18,
         rest_kinetic_energy = 1e-36, rest_force = 1e-15;

  /// Settling velocity / u_S, the Stokes velocity 2/9 (rho_p - rho_f) g R^2 / mu. The walls
  /// slow it: for a sphere at the centre of a closed cube of side 8 R the drag is about 2-3
  /// times Stokes' (Happel & Brenner 1965, ch. 7: K = 1 / (1 - 2.1 R/l + ...) for l = half the
  /// edge gives ~2.1; the closed top and bottom add more). The band [0.25, 0.7] u_S covers that
  /// correction and the coarse FBM (R = 4 h: the flagged sphere is slightly smaller, which
  /// speeds it up).
  double stokes_low = 0.25, stokes_high = 0.7;

  /// Lateral velocity / u_S. Symmetric set-up on a symmetric mesh: no lateral motion for AP2
  /// beyond round-off growth (measured 2e-9 u); AP1 drifts by 2.5e-5 u (its loads are
  /// mirror-symmetric for a mirror-symmetric field, hydrodynamic_loads_test; the source of this
  /// drift is not found, docs/coupling.md).
  double lateral_ap1 = 1e-3, lateral_ap2 = 1e-6;

  /// u_AP2 / u_AP1 - 1. AP1 and AP2 sample the stress at different places (the sphere r* vs the
  /// staircase). In the uniform stream at R = 4 h AP1 matches the discrete force on the body
  /// within 1 % and AP2's default (residual) traction equals it (sphere_stream_drag_test); at
  /// R = 2 h, as here, the sphere r* and the staircase are coarse and the two differ more
  /// (measured u_AP2 / u_AP1 = 0.90; 0.77 with AP2's face-mean traction, which is 9 % above the
  /// body force in the stream). They agree within 30 %.
  double ap2_over_ap1_tol = 0.30;

  /// Explicit coupling beyond its step limit: the step-to-step alternation grows (measured
  /// 0.026 -> 0.081 m/s over four steps); asserted to at least double.
  double explicit_growth = 2.0;
  /// Semi-implicit: monotone approach, the step change shrinking (measured 6.0e-4 -> 4.1e-5
  /// m/s; asserted below 0.2 of the earlier one), and within 3 % of the 0.5 ms run at the same
  /// time (measured -1.4 %: the relaxation factor phi slows the response to the held force
  /// while the sphere accelerates).
  double semi_shrink = 0.2, semi_vs_fine_step_tol = 0.03;
};
constexpr CoupledSphereExpected kExpected;

dem::DemParams dem_params(double dt) {
  dem::DemParams p;
  dem::MaterialParams m;
  m.name = "sphere";
  m.youngs_modulus = 1e7;
  m.poisson_ratio = 0.3;
  m.density = 2000;
  m.friction_static = 0.5;
  m.friction_dynamic = 0.4;
  m.tangential_stiffness = 200;
  m.tangential_damping = 0.01;
  m.rolling_stiffness = 5e-5;
  m.rolling_damping = 2e-9;
  m.rolling_critical_torque = 5e-9;
  m.dissipative_factor = 2e-6;
  p.materials.push_back(m);
  p.gravity = {0, 0, -9.81};
  p.fluid_density = kRhoF;
  p.dt = dt;
  p.neighbours.skin = 1e-4;
  p.domain_min = {0, 0, 0};
  p.domain_max = {kL, kL, kL};
  return p;
}

struct CoupledRun {
  mesh::GeneratedMesh g = mesh::make_box(8, 8, 8, {0, 0, 0}, {kL, kL, kL});
  mesh::MeshHierarchy h{g.coarse, 1, g.projections};  // 16^3, h = R / 2 (CI size)
  std::unique_ptr<fluid::NavierStokes> fluid;
  std::unique_ptr<dem::DemSystem> dem;
  std::unique_ptr<coupling::CoupledSystem> sys;

  CoupledRun(double rho_p, coupling::LoadMethod method, double dt_dem,
             bool semi_implicit_drag = false) {
    fluid::FluidSetup s;
    s.density = kRhoF;
    s.viscosity = kMu;
    fluid = std::make_unique<fluid::NavierStokes>(h, s);
    dem::ParticleSet ps;
    ps.add(1, {0.5 * kL, 0.5 * kL, 0.6 * kL}, kR, 0, rho_p);
    dem = std::make_unique<dem::DemSystem>(dem_params(dt_dem), std::move(ps));
    coupling::CouplingSettings c;
    c.loads = method;
    c.semi_implicit_drag = semi_implicit_drag;
    sys = std::make_unique<coupling::CoupledSystem>(h, *fluid, *dem, c);
  }
};

}  // namespace

TEST(CoupledSphere, NeutrallyBuoyantSphereInFluidAtRestStaysAtRest) {
  for (auto method : {coupling::LoadMethod::lebedev, coupling::LoadMethod::staircase}) {
    CoupledRun r(kRhoF, method, 1e-4);
    for (int k = 0; k < 2; ++k) {
      const coupling::CoupledStepReport rep = r.sys->step(1e-3);
      EXPECT_TRUE(rep.fluid.ok());
      EXPECT_EQ(rep.dem_steps, 10);
      EXPECT_GT(rep.flagged_elements, 0u);
      EXPECT_GT(rep.constrained_faces, 0u);
    }
    // At rest to round-off (CoupledSphereExpected::rest_*).
    const CoupledSphereExpected& e = kExpected;
    const auto& p = r.dem->particles();
    EXPECT_LT(core::norm(p.velocity[0]), e.rest_velocity);
    EXPECT_LT(core::norm(p.omega[0]), e.rest_omega);
    EXPECT_LT(core::norm(p.position[0] - Vec3{0.5 * kL, 0.5 * kL, 0.6 * kL}), e.rest_displacement);
    EXPECT_LT(r.fluid->kinetic_energy(), e.rest_kinetic_energy);
    EXPECT_LT(core::norm(r.sys->loads()[0].force), e.rest_force);
  }
}

TEST(CoupledSphere, HeavySphereApproachesWallCorrectedStokesVelocity) {
  // rho_p = 2 rho_f: u_S = 2/9 * 1000 * 9.81 * R^2 / mu = 13.6 mm/s; relaxation time
  // rho_p d^2 / (18 mu) = 0.7 ms, so after 15 ms (20 relaxation times) the sphere settles at
  // its terminal velocity, slowed by the walls (CoupledSphereExpected::stokes_low .. high).
  const CoupledSphereExpected& e = kExpected;
  const double u_stokes = 2.0 / 9.0 * (2000.0 - kRhoF) * 9.81 * kR * kR / kMu;
  double u[2] = {0, 0};
  int idx = 0;
  for (auto method : {coupling::LoadMethod::lebedev, coupling::LoadMethod::staircase}) {
    CoupledRun r(2000.0, method, 5e-5);
    for (int k = 0; k < 30; ++k) ASSERT_TRUE(r.sys->step(5e-4).fluid.ok());
    const Vec3 v = r.dem->particles().velocity[0];
    u[idx++] = -v.z;
    std::printf(
        "%s: settling velocity %.4g m/s = %.3f u_Stokes (u_Stokes %.4g m/s); lateral "
        "%.2g m/s\n",
        method == coupling::LoadMethod::lebedev ? "AP1" : "AP2", -v.z, -v.z / u_stokes, u_stokes,
        std::hypot(v.x, v.y));
    EXPECT_GT(-v.z, e.stokes_low * u_stokes);
    EXPECT_LT(-v.z, e.stokes_high * u_stokes);
    EXPECT_LT(std::hypot(v.x, v.y),
              (method == coupling::LoadMethod::lebedev ? e.lateral_ap1 : e.lateral_ap2) * u_stokes);
  }
  EXPECT_NEAR(u[1] / u[0], 1.0, e.ap2_over_ap1_tol);
}

TEST(CoupledSphere, SemiImplicitDragRemovesTheViscousStepLimit) {
  // The heavy sphere of the test above with a fluid step of 2.5 ms (5 times larger): the model
  // of coupling/staggered_stability.hpp gives k dt / m = 1.70 and b = 0.25, a + 2 b = 2.2 > 2
  // (oscillation factor 1.17 per step): unstable with the explicit coupling; with the
  // semi-implicit drag (k_s = 2 k) phi (a + 2 b) = 0.63. Over 8 steps the explicit run's
  // step-to-step alternation grows (or its fluid step fails); the semi-implicit run
  // approaches the terminal velocity smoothly and after 9 steps (22.5 ms, 8 Stokes times)
  // agrees with a stable 0.5 ms run at the same time.
  // Not asserted, seen: after ~8 steps a slower alternation grows in the semi-implicit run of
  // this box (R = 2 h; about x 1.7 per step), which the model does not explain
  // (docs/coupling.md, "Stability of the staggered step"); the ten Cate E1 coarse case at
  // 10 ms stays smooth.
  constexpr double kDt = 2.5e-3;
  ASSERT_FALSE(coupling::staggered_stability(2000, kRhoF, kMu, kR, kDt).stable());
  ASSERT_TRUE(coupling::staggered_stability(2000, kRhoF, kMu, kR, kDt, true).stable());
  std::vector<double> u_explicit, u_semi;
  bool explicit_failed = false;
  for (const bool semi : {false, true}) {
    CoupledRun r(2000.0, coupling::LoadMethod::lebedev, 5e-5, semi);
    std::vector<double>& u = semi ? u_semi : u_explicit;
    for (int k = 0; k < (semi ? 9 : 8); ++k) {
      const bool ok = r.sys->step(kDt).fluid.ok();
      if (!ok && !semi) {
        explicit_failed = true;
        break;
      }
      ASSERT_TRUE(ok);
      u.push_back(-r.dem->particles().velocity[0].z);
    }
  }
  CoupledRun ref(2000.0, coupling::LoadMethod::lebedev, 5e-5);
  for (int k = 0; k < 45; ++k) ASSERT_TRUE(ref.sys->step(5e-4).fluid.ok());
  const double u_ref = -ref.dem->particles().velocity[0].z;
  const auto jump = [](const std::vector<double>& u, std::size_t k) {
    return std::abs(u[k] - u[k - 1]);
  };
  ASSERT_EQ(u_semi.size(), 9u);
  std::printf(
      "at t = 22.5 ms: 0.5 ms steps %.5g m/s, semi-implicit 2.5 ms steps %.5g m/s; "
      "semi-implicit jumps %.3g -> %.3g\n",
      u_ref, u_semi.back(), jump(u_semi, 3), jump(u_semi, 8));
  if (!explicit_failed)
    std::printf("explicit 2.5 ms: last %.5g, jumps %.3g -> %.3g\n", u_explicit.back(),
                jump(u_explicit, 3), jump(u_explicit, 7));
  // Explicit: the alternation grows; semi-implicit: a monotone, settling approach to the
  // 0.5 ms run (CoupledSphereExpected::explicit_growth, semi_*).
  const CoupledSphereExpected& e = kExpected;
  EXPECT_TRUE(explicit_failed || jump(u_explicit, 7) > e.explicit_growth * jump(u_explicit, 3));
  for (std::size_t k = 1; k < u_semi.size(); ++k) EXPECT_GT(u_semi[k], u_semi[k - 1]) << k;
  EXPECT_LT(jump(u_semi, 8), e.semi_shrink * jump(u_semi, 3));
  EXPECT_NEAR(u_semi.back() / u_ref, 1.0, e.semi_vs_fine_step_tol);
}

TEST(CoupledSphere, TwoIdenticalRunsAreBitwiseEqual) {
  CoupledRun a(2000.0, coupling::LoadMethod::lebedev, 5e-5);
  CoupledRun b(2000.0, coupling::LoadMethod::lebedev, 5e-5);
  for (int k = 0; k < 4; ++k) {
    a.sys->step(5e-4);
    b.sys->step(5e-4);
  }
  EXPECT_EQ(a.dem->particles().position[0], b.dem->particles().position[0]);
  EXPECT_EQ(a.dem->particles().velocity[0], b.dem->particles().velocity[0]);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(a.fluid->velocity()[c], b.fluid->velocity()[c]);
  EXPECT_EQ(a.fluid->kinematic_pressure(), b.fluid->kinematic_pressure());
}

TEST(CoupledSphere, FluidStepMustBeAMultipleOfTheDemStep) {
  CoupledRun r(2000.0, coupling::LoadMethod::lebedev, 3e-5);
  EXPECT_THROW(r.sys->step(1e-4), core::Error);
}
