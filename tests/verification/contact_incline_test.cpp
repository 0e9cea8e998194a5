/// A sphere released from rest on an inclined plane, through the real DemSystem. The plane is
/// z = 0 and gravity is tilted by alpha, b = g (sin(alpha), 0, -cos(alpha)). Rigid-body
/// results for a solid sphere (no rolling resistance):
///   tan(alpha) <= 3.5 mu_s: rolls without slipping, a = (5/7) g sin(alpha);
///   tan(alpha) >  3.5 mu_s: slides, a = g (sin(alpha) - mu_d cos(alpha)) and
///                           R dw/dt = (5/2) mu_d g cos(alpha);
/// with a large critical rolling torque (M_c^r > m g R sin(alpha)) and tan(alpha) < mu_s it
/// stays at rest.
///
/// Sphere R = 5 mm, E = 1e8 Pa, released at its equilibrium overlap delta_eq under
/// m g cos(alpha). Time step dt = T_n/100 with T_n = 2 pi sqrt(m/k_n), k_n = (3/2) F^n/delta_eq,
/// the period of the normal contact oscillation (the resting analogue of the Hertz contact
/// time, t_c ~ T_n/2); c^t = k_n, so the tangential period is of the same order. Measured
/// accelerations agree with the closed forms to 1e-4 at dt = T_n/100 and T_n/200 (1 % required).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem/dem_settings.hpp"
#include "dem/dem_system.hpp"

namespace dem = tumble::dem;
using tumble::core::Vec3;
using tumble::dem::DemSystem;
using tumble::dem::ParticleSet;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadius = 5e-3, kDensity = 2500, kE = 1e8, kNu = 0.3, kG = 9.81;
constexpr double kMuS = 0.2, kMuD = 0.15;

double sphere_mass() { return kDensity * 4.0 / 3.0 * kPi * std::pow(kRadius, 3); }
double effective_modulus() { return 1.0 / (2.0 * (1.0 - kNu * kNu) / kE); }

struct Incline {
  double alpha;
  double delta_eq, k_n, omega_n;
  explicit Incline(double alpha_deg) : alpha(alpha_deg * kPi / 180.0) {
    const double fn = sphere_mass() * kG * std::cos(alpha);
    const double rho_h = 4.0 / 3.0 * effective_modulus() * std::sqrt(kRadius);
    delta_eq = std::pow(fn / rho_h, 2.0 / 3.0);
    k_n = 1.5 * fn / delta_eq;
    omega_n = std::sqrt(k_n / sphere_mass());
  }
  double dt() const { return 2 * kPi / omega_n / 100.0; }
};

/// rolling_torque > 0 switches the rolling law on with that M_c^r.
DemSystem make_system(const Incline& inc, double rolling_torque) {
  dem::DemParams p;
  dem::MaterialParams m;
  m.name = "ball";
  m.youngs_modulus = kE;
  m.poisson_ratio = kNu;
  m.density = kDensity;
  m.friction_static = kMuS;
  m.friction_dynamic = kMuD;
  m.tangential_stiffness = inc.k_n;
  // half of critical damping for the contact-point mass (2/7) m
  m.tangential_damping = std::sqrt(m.tangential_stiffness * 2.0 / 7.0 * sphere_mass());
  // normal damping ratio A omega_n / 2 = 0.025
  m.dissipative_factor = 0.05 / inc.omega_n;
  if (rolling_torque > 0) {
    // rolling spring of the same period as the tangential one (inertia about the contact
    // point (7/5) m R^2), half-critically damped
    const double inertia = 1.4 * sphere_mass() * kRadius * kRadius;
    m.rolling_stiffness = inc.k_n * kRadius * kRadius;
    m.rolling_damping = std::sqrt(m.rolling_stiffness * inertia);
    m.rolling_critical_torque = rolling_torque;
  } else {
    // no rolling resistance
  }
  p.materials = {m};
  if (rolling_torque <= 0) p.contact.rolling = dem::RollingLaw::none;
  dem::WallParams plane;
  plane.name = "incline";
  plane.kind = dem::WallKind::plane;
  plane.material = "ball";
  plane.point = {0, 0, 0};
  plane.normal = {0, 0, 1};
  p.walls = {plane};
  p.gravity = {kG * std::sin(inc.alpha), 0, -kG * std::cos(inc.alpha)};
  p.domain_min = {-10, -1, -1};
  p.domain_max = {10, 1, 1};
  p.dt = inc.dt();
  ParticleSet ps;
  ps.add(1, {0, 0, kRadius - inc.delta_eq}, kRadius, 0, kDensity);
  return DemSystem(p, std::move(ps));
}

struct Motion {
  double accel = 0;       ///< dU_x/dt between t1 and t2
  double spin_accel = 0;  ///< R dw_y/dt between t1 and t2
  double max_slip = 0;    ///< max |U_x - w_y R| after t1
};

Motion measure(DemSystem& dem, double t1, double t2) {
  dem.run_until(t1);
  const ParticleSet& s = dem.particles();
  const double u1 = s.velocity[0].x, w1 = s.omega[0].y, time1 = dem.time();
  Motion mo;
  while (dem.time() < t2 - 0.5 * dem.dt()) {
    dem.step();
    mo.max_slip = std::max(mo.max_slip, std::abs(s.velocity[0].x - s.omega[0].y * kRadius));
  }
  const double span = dem.time() - time1;
  mo.accel = (s.velocity[0].x - u1) / span;
  mo.spin_accel = (s.omega[0].y - w1) * kRadius / span;
  return mo;
}

}  // namespace

TEST(ContactIncline, RollsWithoutSlipBelowTheFrictionLimit) {
  omp_set_num_threads(1);  // one sphere: threads would only add barrier overhead
  const Incline inc(20.0);
  ASSERT_LE(std::tan(inc.alpha), 3.5 * kMuS);
  DemSystem dem = make_system(inc, 0.0);
  const Motion mo = measure(dem, 0.05, 0.15);
  const double expected = 5.0 / 7.0 * kG * std::sin(inc.alpha);
  std::printf("rolling: a %.6f expected %.6f (%.2e), max slip %.2e m/s\n", mo.accel, expected,
              mo.accel / expected - 1, mo.max_slip);
  EXPECT_NEAR(mo.accel / expected, 1.0, 0.01);
  EXPECT_NEAR(mo.spin_accel / expected, 1.0, 0.01);
  // No slip: the contact point moves only by the tangential spring's vibration, far below the
  // centre speed (~0.24 m/s at the end).
  EXPECT_LT(mo.max_slip, 1e-3 * expected * 0.15);
}

TEST(ContactIncline, SlidesAboveTheFrictionLimit) {
  omp_set_num_threads(1);
  const Incline inc(40.0);
  ASSERT_GT(std::tan(inc.alpha), 3.5 * kMuS);
  DemSystem dem = make_system(inc, 0.0);
  const Motion mo = measure(dem, 0.05, 0.15);
  const double expected = kG * (std::sin(inc.alpha) - kMuD * std::cos(inc.alpha));
  const double expected_spin = 2.5 * kMuD * kG * std::cos(inc.alpha);
  std::printf("sliding: a %.6f expected %.6f (%.2e), R dw/dt %.6f expected %.6f (%.2e)\n", mo.accel,
              expected, mo.accel / expected - 1, mo.spin_accel, expected_spin,
              mo.spin_accel / expected_spin - 1);
  EXPECT_NEAR(mo.accel / expected, 1.0, 0.01);
  // The spin-up is set by mu_d as well (not by mu_s: the sliding state persists).
  EXPECT_NEAR(mo.spin_accel / expected_spin, 1.0, 0.01);
}

TEST(ContactIncline, StaysAtRestWithRollingResistance) {
  omp_set_num_threads(1);
  const Incline inc(8.0);
  ASSERT_LT(std::tan(inc.alpha), kMuS);
  // Holding the sphere needs friction m g sin(alpha) and a rolling torque m g R sin(alpha).
  const double needed = sphere_mass() * kG * kRadius * std::sin(inc.alpha);
  DemSystem dem = make_system(inc, 3.0 * needed);
  dem.run_until(0.2);
  const ParticleSet& s = dem.particles();
  // Bound on the creep: the elastic deflections of the springs that hold the sphere, the
  // tangential one f/c^t and the rolling one R M/c^phi, each at most twice their static value
  // under the release transient: 2 (m g sin(alpha)/k_n) (1 + 1) = 4 m g sin(alpha)/k_n.
  const double bound = 4.0 * sphere_mass() * kG * std::sin(inc.alpha) / inc.k_n;
  std::printf("at rest: x %.3e m (bound %.3e), U %.3e m/s, w %.3e rad/s\n", s.position[0].x, bound,
              s.velocity[0].x, s.omega[0].y);
  EXPECT_LT(std::abs(s.position[0].x), bound);
  // Without rolling resistance it would move by (5/14) g sin(alpha) t^2 = 0.02 m by now, and
  // be at 0.27 m/s; at rest the residual vibration is damped to well below 1e-4 m/s.
  EXPECT_LT(std::abs(s.velocity[0].x), 1e-4);
  EXPECT_LT(std::abs(s.omega[0].y) * kRadius, 1e-4);
}
