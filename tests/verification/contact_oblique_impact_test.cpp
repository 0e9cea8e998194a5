/// Oblique impact of a non-spinning sphere on a plane wall through the real DemSystem, against
/// the rigid-body limits of shared/reference/contact_theory.md (Coulomb friction mu = mu_s =
/// mu_d, normal restitution e_n measured in the same run):
///   tan(theta) >= 3.5 mu (1 + e_n): gross sliding, e_t = 1 - mu (1 + e_n)/tan(theta),
///                                   |w| R = 2.5 mu (1 + e_n) v_n;
///   otherwise the contact ends rolling: e_t = 5/7, w R = e_t v_t.
/// e_t is the ratio of the tangential centre velocities after and before the impact.
///
/// Parameters: R = 1 mm, E = 1e8 Pa; tangential spring c^t = 1e5 N/m, critically damped for the
/// contact-point mass (2/7) m, so that its period (17 us) is short against the contact time
/// t_c = 94 us and the stick phase is nearly rigid. Time step dt = t_c/1000, which also
/// resolves the tangential oscillation (omega_t dt = 0.017). Measured: gross sliding matches
/// the rigid-body limit to round-off (A = 0) and to 1.5e-4 with damping; the rolling end is
/// within 1.5e-4 of 5/7 at tan(theta) <= 1.5 and 1.3e-3 at tan(theta) = 2.0, next to the
/// transition at 2.1, where the finite tangential compliance matters most.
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
constexpr double kRadius = 1e-3, kDensity = 2500, kE = 1e8, kNu = 0.3, kMu = 0.3;
constexpr double kVn = 1.0;  // normal impact speed

double sphere_mass() { return kDensity * 4.0 / 3.0 * kPi * std::pow(kRadius, 3); }
double effective_modulus() { return 1.0 / (2.0 * (1.0 - kNu * kNu) / kE); }
double contact_time() {
  const double m = sphere_mass(), E = effective_modulus();
  return 2.8683 * std::pow(m * m / (kRadius * E * E * kVn), 0.2);
}

struct Rebound {
  double e_n = 0, e_t = 0, spin = 0;  // spin = w_y R / v_n
};

Rebound impact(double tan_theta, double dissipative_factor) {
  dem::DemParams p;
  dem::MaterialParams m;
  m.name = "grain";
  m.youngs_modulus = kE;
  m.poisson_ratio = kNu;
  m.density = kDensity;
  m.friction_static = kMu;
  m.friction_dynamic = kMu;
  m.tangential_stiffness = 1e5;
  m.tangential_damping = 2.0 * std::sqrt(m.tangential_stiffness * 2.0 / 7.0 * sphere_mass());
  m.dissipative_factor = dissipative_factor;
  p.materials = {m};
  p.contact.rolling = dem::RollingLaw::none;
  dem::WallParams floor;
  floor.name = "floor";
  floor.kind = dem::WallKind::plane;
  floor.material = "grain";
  floor.point = {0, 0, 0};
  floor.normal = {0, 0, 1};
  p.walls = {floor};
  p.gravity = {0, 0, 0};
  p.domain_min = {-1, -1, -1};
  p.domain_max = {1, 1, 1};
  p.dt = contact_time() / 1000.0;
  const double vt = kVn * tan_theta;
  ParticleSet ps;
  ps.add(1, {0, 0, kRadius + 3.0 * kVn * p.dt}, kRadius, 0, kDensity, {vt, 0, -kVn});
  DemSystem dem(p, std::move(ps));
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    dem.step();
    if (dem.statistics().contacts > 0) {
      touched = true;
    } else if (touched) {
      break;
    }
  }
  EXPECT_TRUE(touched);
  const ParticleSet& s = dem.particles();
  return {s.velocity[0].z / kVn, s.velocity[0].x / vt, s.omega[0].y * kRadius / kVn};
}

}  // namespace

TEST(ContactObliqueImpact, GrossSlidingMatchesRigidBodyLimit) {
  omp_set_num_threads(1);  // one sphere: threads would only add barrier overhead
  for (double A : {0.0, 1e-6}) {
    for (double tan_theta : {2.2, 3.0, 5.0}) {
      const Rebound r = impact(tan_theta, A);
      ASSERT_GE(tan_theta, 3.5 * kMu * (1 + r.e_n));  // regime check
      std::printf("sliding tan %.1f A %g: e_n %.6f e_t %.6f (rigid %.6f) spin %.6f (%.6f)\n",
                  tan_theta, A, r.e_n, r.e_t, 1 - kMu * (1 + r.e_n) / tan_theta, r.spin,
                  2.5 * kMu * (1 + r.e_n));
      if (A == 0.0) {
        EXPECT_NEAR(r.e_n, 1.0, 1e-6);
      } else {
        EXPECT_LT(r.e_n, 0.99);
      }
      // Required 1 %; measured 1.5e-4 at most.
      EXPECT_NEAR(r.e_t / (1 - kMu * (1 + r.e_n) / tan_theta), 1.0, 0.01)
          << "tan " << tan_theta << " A " << A;
      EXPECT_NEAR(r.spin / (2.5 * kMu * (1 + r.e_n)), 1.0, 0.01)
          << "tan " << tan_theta << " A " << A;
    }
  }
}

TEST(ContactObliqueImpact, SmallAnglesEndRolling) {
  omp_set_num_threads(1);
  for (double tan_theta : {0.5, 1.0, 1.5, 2.0}) {
    const Rebound r = impact(tan_theta, 0.0);
    ASSERT_LT(tan_theta, 3.5 * kMu * (1 + r.e_n));
    std::printf("rolling tan %.1f: e_t %.6f (rigid %.6f) spin %.6f (e_t tan %.6f)\n", tan_theta,
                r.e_t, 5.0 / 7.0, r.spin, r.e_t * tan_theta);
    // Rigid-body limit 5/7; with the stiff damped spring measured within 1.3e-3; 1 % required.
    EXPECT_NEAR(r.e_t / (5.0 / 7.0), 1.0, 0.01) << "tan " << tan_theta;
    // Rolling at lift-off: w R = v_t' (contact point at rest).
    EXPECT_NEAR(r.spin / (r.e_t * tan_theta), 1.0, 0.01) << "tan " << tan_theta;
  }
}
