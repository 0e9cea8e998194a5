/// Rolling resistance (P17)-(P21) in the real DemSystem: a sphere rolling without slipping on
/// a horizontal plane under gravity decelerates under the constant slider torque M_c^r,
/// comes to rest and stays there, and its mechanical energy never grows.
///
/// Closed form: with the rolling torque M_c^r opposing w and static friction f at the contact,
/// m dU/dt = f, (2/5) m R^2 dw/dt = -R f - M_c^r, U = w R  =>  dU/dt = -5 M_c^r / (7 m R),
/// so a sphere started at U0 stops after t_stop = 7 m R U0 / (5 M_c^r).
/// Sphere R = 5 mm, E = 1e8 Pa, U0 = 0.1 m/s, M_c^r chosen for 0.5 m/s^2 (t_stop = 0.2 s).
/// Time step dt = T_n/100, T_n the period of the normal contact oscillation at rest (the
/// resting analogue of the Hertz contact time); c^t = k_n and c^phi = k_n R^2 give tangential
/// and rolling periods of the same order.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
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
constexpr double kMuS = 0.2, kU0 = 0.1, kDecel = 0.5;

double sphere_mass() { return kDensity * 4.0 / 3.0 * kPi * std::pow(kRadius, 3); }
double effective_modulus() { return 1.0 / (2.0 * (1.0 - kNu * kNu) / kE); }
double rho_hertz() { return 4.0 / 3.0 * effective_modulus() * std::sqrt(kRadius); }

struct RollingCase {
  double delta_eq, k_n, omega_n, critical_torque;
  RollingCase() {
    const double fn = sphere_mass() * kG;
    delta_eq = std::pow(fn / rho_hertz(), 2.0 / 3.0);
    k_n = 1.5 * fn / delta_eq;
    omega_n = std::sqrt(k_n / sphere_mass());
    critical_torque = 7.0 / 5.0 * sphere_mass() * kRadius * kDecel;
  }
};

/// damping_fraction: d^phi as a fraction of critical damping of the rolling spring.
DemSystem make_system(const RollingCase& su, double damping_fraction) {
  dem::DemParams p;
  dem::MaterialParams m;
  m.name = "ball";
  m.youngs_modulus = kE;
  m.poisson_ratio = kNu;
  m.density = kDensity;
  m.friction_static = kMuS;
  m.friction_dynamic = 0.15;
  m.tangential_stiffness = su.k_n;
  m.tangential_damping = std::sqrt(su.k_n * 2.0 / 7.0 * sphere_mass());  // half critical
  m.dissipative_factor = 0.05 / su.omega_n;
  const double inertia_contact = 1.4 * sphere_mass() * kRadius * kRadius;
  m.rolling_stiffness = su.k_n * kRadius * kRadius;
  m.rolling_damping = damping_fraction * 2.0 * std::sqrt(m.rolling_stiffness * inertia_contact);
  m.rolling_critical_torque = su.critical_torque;
  p.materials = {m};
  dem::WallParams plane;
  plane.name = "floor";
  plane.kind = dem::WallKind::plane;
  plane.material = "ball";
  plane.point = {0, 0, 0};
  plane.normal = {0, 0, 1};
  p.walls = {plane};
  p.gravity = {0, 0, -kG};
  p.domain_min = {-1, -1, -1};
  p.domain_max = {1, 1, 1};
  p.dt = 2 * kPi / su.omega_n / 100.0;
  ParticleSet ps;
  ps.add(1, {0, 0, kRadius - su.delta_eq}, kRadius, 0, kDensity, {kU0, 0, 0},
         {0, kU0 / kRadius, 0});
  return DemSystem(p, std::move(ps));
}

/// Kinetic + gravitational + Hertz elastic energy [J] (the springs are not visible here).
double mechanical_energy(const DemSystem& dem) {
  const ParticleSet& s = dem.particles();
  const double delta = std::max(0.0, kRadius - s.position[0].z);
  return s.kinetic_energy_translational() + s.kinetic_energy_rotational() + dem.potential_energy() +
         8.0 / 15.0 * effective_modulus() * std::sqrt(kRadius) * std::pow(delta, 2.5);
}

}  // namespace

TEST(ContactRollingResistance, DeceleratesStopsAndNeverGainsEnergy) {
  omp_set_num_threads(1);  // one sphere: threads would only add barrier overhead
  const RollingCase su;
  DemSystem dem = make_system(su, 0.5);
  const ParticleSet& s = dem.particles();
  const double t_stop = 7.0 * sphere_mass() * kRadius * kU0 / (5.0 * su.critical_torque);
  // Energy that the elastic elements can hold and give back (not visible in
  // mechanical_energy): tangential spring at most at the static limit, (mu_s m g)^2/(2 c^t);
  // rolling spring when the slider re-sticks, |c^xi g^r| <= 2 F_c^r, i.e. 2 M_c^2 / c^phi.
  const double c_phi = su.k_n * kRadius * kRadius;
  const double spring_energy = std::pow(kMuS * sphere_mass() * kG, 2) / (2 * su.k_n) +
                               2 * su.critical_torque * su.critical_torque / c_phi;
  double e_min = mechanical_energy(dem), max_rise = 0.0;
  const double e0 = e_min;
  double u_a = 0, t_a = 0, u_b = 0, t_b = 0, max_slip = 0;
  while (dem.time() < t_stop + 0.1) {
    dem.step();
    const double e = mechanical_energy(dem);
    max_rise = std::max(max_rise, e - e_min);
    e_min = std::min(e_min, e);
    if (dem.time() > 0.1 * t_stop && dem.time() < 0.8 * t_stop) {
      max_slip = std::max(max_slip, std::abs(s.velocity[0].x - s.omega[0].y * kRadius));
    }
    if (u_a == 0 && dem.time() >= 0.1 * t_stop) u_a = s.velocity[0].x, t_a = dem.time();
    if (u_b == 0 && dem.time() >= 0.8 * t_stop) u_b = s.velocity[0].x, t_b = dem.time();
  }
  const double decel = (u_a - u_b) / (t_b - t_a);
  const double kinetic0 = 0.7 * sphere_mass() * kU0 * kU0;
  std::printf(
      "decel %.6f expected %.6f (%.2e); final U %.2e m/s; max slip %.2e m/s; energy "
      "rise %.2e J (allowance %.2e J, initial kinetic %.2e J); lost %.4f of E_kin\n",
      decel, kDecel, decel / kDecel - 1, s.velocity[0].x, max_slip, max_rise, spring_energy,
      kinetic0, (e0 - mechanical_energy(dem)) / kinetic0);
  // Required 1 %.
  EXPECT_NEAR(decel / kDecel, 1.0, 0.01);
  // Rolling without slip once the tangential spring has taken up the static friction
  // 6.5e-4 N (far below mu_s m g = 2.6e-3 N).
  EXPECT_LT(max_slip, 1e-3 * kU0);
  // At rest 0.1 s after t_stop (it would still roll at 0.05 m/s without the slider).
  EXPECT_LT(std::abs(s.velocity[0].x), 1e-4 * kU0);
  EXPECT_LT(std::abs(s.omega[0].y) * kRadius, 1e-4 * kU0);
  // Energy never grows beyond what the springs can give back (4e-5 of the initial kinetic
  // energy); a torque of the wrong sign would add O(kinetic0).
  EXPECT_LT(max_rise, spring_energy);
  // and the whole kinetic energy is gone.
  EXPECT_GT(e0 - mechanical_energy(dem), 0.999 * kinetic0);
}

TEST(ContactRollingResistance, WithoutRollingDashpotTheSliderStillOpposesTheMotion) {
  // d^phi = 0: after the stop only the rolling spring acts. The slider must not keep pushing
  // in its old direction (which would roll the sphere backwards and feed it energy): the
  // sphere only rocks on the springs, with a speed bounded by the energy they can hold,
  // (1/2) I_c w^2 <= 2 M_c^2/c^phi  =>  w R <= 2 R M_c / sqrt(c^phi I_c) = 4.2e-4 m/s.
  omp_set_num_threads(1);
  const RollingCase su;
  DemSystem dem = make_system(su, 0.0);
  const ParticleSet& s = dem.particles();
  const double t_stop = 7.0 * sphere_mass() * kRadius * kU0 / (5.0 * su.critical_torque);
  const double c_phi = su.k_n * kRadius * kRadius;
  const double inertia_contact = 1.4 * sphere_mass() * kRadius * kRadius;
  const double rocking = 2 * kRadius * su.critical_torque / std::sqrt(c_phi * inertia_contact);
  const double spring_energy = std::pow(kMuS * sphere_mass() * kG, 2) / (2 * su.k_n) +
                               2 * su.critical_torque * su.critical_torque / c_phi;
  double e_min = mechanical_energy(dem), max_rise = 0.0, max_speed_after = 0.0;
  double u_a = 0, t_a = 0, u_b = 0, t_b = 0;
  while (dem.time() < t_stop + 0.1) {
    dem.step();
    const double e = mechanical_energy(dem);
    max_rise = std::max(max_rise, e - e_min);
    e_min = std::min(e_min, e);
    if (u_a == 0 && dem.time() >= 0.1 * t_stop) u_a = s.velocity[0].x, t_a = dem.time();
    if (u_b == 0 && dem.time() >= 0.8 * t_stop) u_b = s.velocity[0].x, t_b = dem.time();
    if (dem.time() > t_stop + 0.01) {
      max_speed_after = std::max(max_speed_after, std::abs(s.velocity[0].x));
    }
  }
  const double decel = (u_a - u_b) / (t_b - t_a);
  std::printf(
      "no dashpot: decel %.6f (%.2e); max |U| after stop %.2e m/s (bound %.2e); "
      "energy rise %.2e J (allowance %.2e J)\n",
      decel, decel / kDecel - 1, max_speed_after, rocking, max_rise, spring_energy);
  EXPECT_NEAR(decel / kDecel, 1.0, 0.01);
  EXPECT_LT(max_speed_after, rocking);
  EXPECT_LT(max_rise, spring_energy);
}
