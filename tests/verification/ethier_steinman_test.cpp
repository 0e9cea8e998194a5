/// Ethier-Steinman exact unsteady 3D Navier-Stokes solution (C.R. Ethier, D.A. Steinman,
/// "Exact fully 3D Navier-Stokes solutions for benchmarking", Int. J. Numer. Meth. Fluids 19
/// (1994) 369-375) with the paper's a = pi/4, d = pi/2 on the paper's box [-1,1]^3, rho = 1
/// (kinematic pressure), no body force:
///   u = -a [e^{ax} sin(ay + dz) + e^{az} cos(ax + dy)] e^{-nu d^2 t}   (v, w cyclic)
///   p = -(a^2/2) [e^{2ax} + e^{2ay} + e^{2az} + 2 sin(ax + dy) cos(az + dx) e^{a(y+z)}
///       + 2 sin(ay + dz) cos(ax + dy) e^{a(z+x)} + 2 sin(az + dx) cos(ay + dz) e^{a(x+y)}]
///       e^{-2 nu d^2 t}.
/// A Beltrami flow: div u = 0, u_t = nu Laplace u, (u . grad) u = -grad p. The first test checks
/// these formulas by central differences (a typo would make the convergence tests meaningless).
/// Time-dependent Dirichlet data (face means of the exact u) on all six sides: a closed domain,
/// the pressure is compared after subtracting its mean. Every run starts from the exact state at
/// t = 0: the Q1~ interpolant of u and the mean-free Q0 interpolant of p (set_state; starting
/// from p = 0 instead makes the first projection produce the whole pressure at once, a start-up
/// error of its own).
///
/// (a) Space: nu = 1, hierarchies with finest 4^3, 8^3, 16^3 elements (coarse 2^3),
///     fractional-step theta with K = 0.0125 to T = 0.1, the default (consistent) mass. Theory
///     (Rannacher & Turek 1992): ||u - u_h||_L2 = O(h^2), the Q0 pressure O(h). The time error
///     at this K on 16^3 is about 6e-4 (the difference to the run with K/2 is 4.4e-4, measured
///     once, not repeated here), 5 % of the spatial error 1.1e-2: it moves the measured order
///     by less than 0.05.
/// (b) Time, by differences of successive step sizes on a fixed mesh (self-convergence): with
///     e(K) = C K^q + (spatial error, the same for every K), d_i = ||u_{K_i} - u_{K_i/2}||_L2 =
///     C (1 - 2^-q) K_i^q + ..., so log2(d_i / d_{i+1}) -> q and the spatial error cancels.
///     nu = 0.1 (Re = U L / nu ~ 30: convection matters), T = 0.5, four step sizes halving.
///     - fractional-step theta on 8^3, K = 0.1 .. 0.0125, and Crank-Nicolson on 8^3,
///       K = 0.05 .. 0.00625 (one FS macro step has three implicit sub-steps, so this compares
///       at similar cost; CN at K = 0.1 is still pre-asymptotic: 1.53 for the first ratio,
///       since it does not damp the stiff modes);
///     - backward Euler on 4^3, K = 0.0125 .. 0.0015625: for this flow BE's own O(K) term is
///       small and an O(K^2) splitting term of the discrete projection dominates above
///       K ~ 1e-2 (measured ratios 1.7, 1.2, 1.1 from K = 0.1 down), so BE needs small steps,
///       and the coarse mesh keeps them cheap.
///     All three use the lumped mass in the Burgers step (FluidSetup::lumped_mass): with the
///     consistent mass M the projection u = u~ - k M_L^-1 B q leaves the splitting term
///     k (I - M M_L^-1) B q with q = O(k), i.e. a global O(K h^2) error, first order in K; on 8^3
///     it cancels against the O(K^2) term in this range (FS ratios 2.65, 3.52; CN 2.51, 2.96)
///     and on 4^3 with nu = 1 it stalls the FS differences at 2.5e-5 (docs/fluid.md).
///     Asserted: FS and CN orders in [1.8, 2.3], BE in [0.85, 1.2] for both ratios (the
///     measured values, printed, are within 0.1 of 2 resp. 1 except CN's first, 2.28, where
///     the stiff modes still decay).
///     - FS and CN again with Linearisation::extrapolated (one linear solve per sub-step about
///       the velocity extrapolated linearly in time, no nonlinear loop): the extrapolation
///       error is O(K^2) per unit time, so the order must stay 2 (same interval). Measured: FS
///       2.08, 2.03 (the differences within 12 % of the defect correction's) at a third of its
///       momentum solves; CN from K = 0.025, since at 0.05 its first ratio is pre-asymptotic as
///       with the defect correction (2.30).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "fem/interpolation.hpp"
#include "fluid/navier_stokes.hpp"
#include "linalg/vector_ops.hpp"
#include "mesh/box_generator.hpp"

namespace fl = tumble::fluid;
namespace fem = tumble::fem;
namespace mesh = tumble::mesh;
namespace la = tumble::linalg;
using tumble::core::Vec3;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kA = kPi / 4, kD = kPi / 2;

struct ExactSolution {
  double nu = 1.0;
  Vec3 u(const Vec3& x, double t) const {
    const double ex = std::exp(kA * x.x), ey = std::exp(kA * x.y), ez = std::exp(kA * x.z);
    const double g = -kA * std::exp(-nu * kD * kD * t);
    return {g * (ex * std::sin(kA * x.y + kD * x.z) + ez * std::cos(kA * x.x + kD * x.y)),
            g * (ey * std::sin(kA * x.z + kD * x.x) + ex * std::cos(kA * x.y + kD * x.z)),
            g * (ez * std::sin(kA * x.x + kD * x.y) + ey * std::cos(kA * x.z + kD * x.x))};
  }
  double p(const Vec3& x, double t) const {
    const double a = kA, d = kD;
    const double s =
        std::exp(2 * a * x.x) + std::exp(2 * a * x.y) + std::exp(2 * a * x.z) +
        2 * std::sin(a * x.x + d * x.y) * std::cos(a * x.z + d * x.x) * std::exp(a * (x.y + x.z)) +
        2 * std::sin(a * x.y + d * x.z) * std::cos(a * x.x + d * x.y) * std::exp(a * (x.z + x.x)) +
        2 * std::sin(a * x.z + d * x.x) * std::cos(a * x.y + d * x.z) * std::exp(a * (x.x + x.y));
    return -0.5 * a * a * s * std::exp(-2 * nu * d * d * t);
  }
};

struct RunResult {
  std::array<la::Vector, 3> u;
  la::Vector p;
  int nonlinear = 0, momentum = 0, pressure = 0;
  double max_div = 0.0;
  bool ok = true;
};

double mean(const mesh::MeshLevel& m, const la::Vector& p) {
  double s = 0.0, v = 0.0;
  for (std::size_t e = 0; e < p.size(); ++e) {
    s += p[e] * m.elem_volume[e];
    v += m.elem_volume[e];
  }
  return s / v;
}

/// `steps` steps of size dt from the exact state at t = 0 on hierarchy h.
RunResult run(const mesh::MeshHierarchy& h, const ExactSolution& ex, fl::TimeScheme scheme,
              bool lumped, double dt, int steps,
              fl::Linearisation method = fl::Linearisation::defect_correction) {
  fl::FluidSetup s;
  s.viscosity = ex.nu;
  s.scheme = scheme;
  s.lumped_mass = lumped;
  s.nonlinear.method = method;
  // Nonlinear tolerance: 1e-7 and 1e-9 give the same printed digits of every table below.
  s.nonlinear.rel_tol = 1e-7;
  s.nonlinear.abs_tol = 1e-14;
  s.nonlinear.max_iter = 20;
  const fl::VelocityField exact_u = [ex](const Vec3& x, double t) { return ex.u(x, t); };
  for (mesh::Index part = 0; part < 6; ++part)
    s.boundaries.push_back({part, fl::VelocityBoundary::Kind::dirichlet, exact_u, true});
  fl::NavierStokes ns(h, s);
  const mesh::MeshLevel& m = h.finest();
  la::Vector p0 = fem::interpolate_q0(m, [&](const Vec3& x) { return ex.p(x, 0.0); });
  const double pm = mean(m, p0);
  for (double& v : p0) v -= pm;
  ns.set_state(fl::interpolate_velocity(m, exact_u, 0.0), p0, 0.0);
  RunResult r;
  for (int k = 0; k < steps; ++k) {
    const fl::StepReport rep = ns.step(dt);
    r.ok = r.ok && rep.ok();
    r.nonlinear += rep.nonlinear_iterations();
    r.momentum += rep.momentum_iterations();
    r.pressure += rep.pressure_iterations();
    r.max_div = std::max(r.max_div, rep.max_divergence());
  }
  r.u = ns.velocity();
  r.p = ns.kinematic_pressure();
  return r;
}

double velocity_error(const mesh::MeshLevel& m, const std::array<la::Vector, 3>& u,
                      const ExactSolution& ex, double t) {
  double e2 = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double e = fem::l2_error_q1t(m, u[c], [&](const Vec3& x) { return ex.u(x, t)[c]; });
    e2 += e * e;
  }
  return std::sqrt(e2);
}

/// L2 norm of the difference of two Q1~ velocities (the Q1~ error of one against the other).
double velocity_difference(const mesh::MeshLevel& m, const std::array<la::Vector, 3>& a,
                           const std::array<la::Vector, 3>& b) {
  double e2 = 0.0;
  for (int c = 0; c < 3; ++c) {
    la::Vector d = a[c];
    la::axpy(-1.0, b[c], d);
    const double e = fem::l2_error_q1t(m, d, [](const Vec3&) { return 0.0; });
    e2 += e * e;
  }
  return std::sqrt(e2);
}

mesh::MeshHierarchy box(int refinements) {
  const mesh::GeneratedMesh g = mesh::make_box(2, 2, 2, {-1, -1, -1}, {1, 1, 1});
  return mesh::MeshHierarchy(g.coarse, refinements, g.projections);
}

}  // namespace

TEST(EthierSteinman, ExactSolutionSatisfiesNavierStokes) {
  // Central differences of step eps: truncation O(eps^2) ~ 1e-8 relative, round-off
  // ~ 1e-16 / eps^2 ~ 1e-8 for the second derivatives: residuals below 1e-5 relative to the
  // size of the terms (|u_t| ~ nu d^2 |u| ~ 2.5 |u|, |u| ~ 1).
  const ExactSolution ex{0.7};
  const double eps = 1e-4;
  for (const Vec3 x : {Vec3{0.1, -0.3, 0.5}, Vec3{-0.8, 0.6, -0.2}, Vec3{0.9, 0.9, -0.95}}) {
    const double t = 0.3;
    const Vec3 e[3] = {{eps, 0, 0}, {0, eps, 0}, {0, 0, eps}};
    double div = 0.0;
    Vec3 lap, conv, gradp;
    const Vec3 u0 = ex.u(x, t);
    for (int k = 0; k < 3; ++k) {
      const Vec3 up = ex.u(x + e[k], t), um = ex.u(x - e[k], t);
      div += (up[k] - um[k]) / (2 * eps);
      lap += (up - 2.0 * u0 + um) / (eps * eps);
      conv += u0[k] * (up - um) / (2 * eps);
      gradp[k] = (ex.p(x + e[k], t) - ex.p(x - e[k], t)) / (2 * eps);
    }
    const Vec3 ut = (ex.u(x, t + eps) - ex.u(x, t - eps)) / (2 * eps);
    const Vec3 res = ut + conv - ex.nu * lap + gradp;
    EXPECT_LT(std::abs(div), 1e-6);
    EXPECT_LT(tumble::core::norm(res), 1e-5);
  }
}

TEST(EthierSteinman, SpatialOrderTwo) {
  const ExactSolution ex{1.0};
  const double dt = 0.0125, t_end = 0.1;
  std::printf("Ethier-Steinman nu = %.2f, fractional-step theta, K = %g, T = %g\n", ex.nu, dt,
              t_end);
  std::printf(
      "  elements  h       |u-u_h|_L2  order  |p-p_h|_L2  order  NL its  MG its  "
      "CG its  max div\n");
  double prev_u = 0.0, prev_p = 0.0;
  for (int r = 1; r <= 3; ++r) {
    const mesh::MeshHierarchy h = box(r);
    const mesh::MeshLevel& m = h.finest();
    const RunResult res = run(h, ex, fl::TimeScheme::fractional_step_theta, false, dt,
                              static_cast<int>(t_end / dt + 0.5));
    const double eu = velocity_error(m, res.u, ex, t_end);
    la::Vector p = res.p;
    const double pm = mean(m, p);
    for (double& v : p) v -= pm;
    const la::Vector pex = fem::interpolate_q0(m, [&](const Vec3& x) { return ex.p(x, t_end); });
    const double pex_mean = mean(m, pex);
    const double ep =
        fem::l2_error_q0(m, p, [&](const Vec3& x) { return ex.p(x, t_end) - pex_mean; });
    const double hh = 2.0 / (2 << r);
    const double ou = r > 1 ? std::log2(prev_u / eu) : 0.0;
    const double op = r > 1 ? std::log2(prev_p / ep) : 0.0;
    std::printf("  %6d    %.4f  %.4e  %5.2f  %.4e  %5.2f  %6d  %6d  %6d  %.1e\n", m.num_elements(),
                hh, eu, ou, ep, op, res.nonlinear, res.momentum, res.pressure, res.max_div);
    EXPECT_TRUE(res.ok) << "level " << r;
    if (r > 1) {
      // Measured 1.94 and 1.99 (velocity), 1.0 (pressure): O(h^2) and O(h) with a margin for
      // the pre-asymptotic first ratio.
      EXPECT_GT(ou, 1.8) << "level " << r;
      EXPECT_GT(op, 0.85) << "level " << r;
    }
    prev_u = eu;
    prev_p = ep;
  }
}

namespace {

struct OrderCase {
  fl::TimeScheme scheme;
  int refinements;  ///< 2: 8^3, 1: 4^3
  double k0;        ///< largest step; four steps halving
  double lo, hi;    ///< asserted interval of the orders
  fl::Linearisation method = fl::Linearisation::defect_correction;
};

}  // namespace

TEST(EthierSteinman, TemporalOrders) {
  const ExactSolution ex{0.1};
  const double t_end = 0.5;
  const OrderCase cases[] = {
      {fl::TimeScheme::fractional_step_theta, 2, 0.1, 1.8, 2.3},
      {fl::TimeScheme::crank_nicolson, 2, 0.05, 1.8, 2.3},
      {fl::TimeScheme::backward_euler, 1, 0.0125, 0.85, 1.2},
      {fl::TimeScheme::fractional_step_theta, 2, 0.1, 1.8, 2.3, fl::Linearisation::extrapolated},
      {fl::TimeScheme::crank_nicolson, 2, 0.025, 1.8, 2.3, fl::Linearisation::extrapolated}};
  for (const OrderCase& c : cases) {
    const mesh::MeshHierarchy h = box(c.refinements);
    const mesh::MeshLevel& m = h.finest();
    std::printf("%s (%s), %d^3 elements, nu = %g, T = %g: differences of successive step sizes\n",
                fl::to_string(c.scheme), tumble::core::to_string(c.method).data(),
                2 << c.refinements, ex.nu, t_end);
    std::printf("  K          |u_K - u_K/2|_L2  order  |u_K - u|_L2  NL its  MG its  CG its\n");
    std::array<la::Vector, 3> prev_u;
    double prev_d = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double k = c.k0 / (1 << i);
      const RunResult r =
          run(h, ex, c.scheme, true, k, static_cast<int>(t_end / k + 0.5), c.method);
      EXPECT_TRUE(r.ok) << fl::to_string(c.scheme) << " K = " << k;
      const double e = velocity_error(m, r.u, ex, t_end);
      if (i == 0) {
        std::printf("  %-9g  %-16s  %5s  %.4e    %6d  %6d  %6d\n", k, "", "", e, r.nonlinear,
                    r.momentum, r.pressure);
      } else {
        const double d = velocity_difference(m, r.u, prev_u);
        const double q = i > 1 ? std::log2(prev_d / d) : 0.0;
        const std::string qs = i > 1 ? std::to_string(q).substr(0, 4) : "-";
        std::printf("  %-9g  %.4e        %5s  %.4e    %6d  %6d  %6d\n", k, d, qs.c_str(), e,
                    r.nonlinear, r.momentum, r.pressure);
        if (i > 1) {
          EXPECT_GE(q, c.lo) << fl::to_string(c.scheme) << " K = " << k;
          EXPECT_LE(q, c.hi) << fl::to_string(c.scheme) << " K = " << k;
        }
        prev_d = d;
      }
      prev_u = r.u;
    }
  }
}
