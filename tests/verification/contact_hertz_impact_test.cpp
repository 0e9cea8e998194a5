/// Head-on impacts of two spheres through the real DemSystem (Gear 5/4-value, Verlet lists):
/// elastic Hertz (W = 0, A = 0) against the closed forms of shared/reference/contact_theory.md
/// (maximum overlap, maximum force, contact duration, energy conservation), and viscoelastic
/// restitution against the Brilliantov series (Ramirez et al. 1999) at four impact speeds.
///
/// The systems hold one or two spheres, so the tests run single-threaded: OpenMP barriers only
/// add overhead (milliseconds per step on a loaded 2-core machine).
/// Time step: dt = t_c / 1000 (Hertz contact time t_c at the impact speed). Measured with this
/// set-up: the contact duration is resolved to one step (0.1 %), the sampled maximum overlap
/// and force are within 2e-6 of their true maxima, and the energy error of the Gear scheme,
/// which is dominated by the delta^(3/2) kink at touch-down and lift-off, is 7e-8 relative
/// (it scales like dt^2.5: 4e-7 at t_c/500), well inside the required 1e-6.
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
constexpr double kRadius = 1e-3;   // two equal spheres, R = R_i/2 = 0.5 mm
constexpr double kDensity = 2500;  // m_i = 1.047e-5 kg, m = m_i / 2
constexpr double kE = 1e8, kNu = 0.3;

double effective_modulus() { return 1.0 / (2.0 * (1.0 - kNu * kNu) / kE); }
double sphere_mass() { return kDensity * 4.0 / 3.0 * kPi * std::pow(kRadius, 3); }

dem::DemParams params(double dissipative_factor, double dt) {
  dem::DemParams p;
  dem::MaterialParams m;
  m.name = "glassy";
  m.youngs_modulus = kE;
  m.poisson_ratio = kNu;
  m.density = kDensity;
  m.dissipative_factor = dissipative_factor;
  p.materials = {m};
  p.contact.tangential = dem::TangentialLaw::none;
  p.contact.rolling = dem::RollingLaw::none;
  if (dissipative_factor == 0) p.contact.damping = dem::NormalDamping::none;
  p.integrator.kind = dem::IntegratorKind::gear;
  p.gravity = {0, 0, 0};
  p.domain_min = {-1, -1, -1};
  p.domain_max = {1, 1, 1};
  p.dt = dt;
  return p;
}

/// Hertz contact duration at relative speed v, t_c = 2.8683 (m^2/(R E^2 v))^(1/5).
double hertz_contact_time(double v) {
  const double m = 0.5 * sphere_mass(), R = 0.5 * kRadius, E = effective_modulus();
  return 2.8683 * std::pow(m * m / (R * E * E * v), 0.2);
}

struct ImpactRecord {
  double max_overlap = 0, max_force = 0, duration = 0, rebound_speed = 0;
  double max_energy_error = 0;  // |E(t) - E(0)| / E(0), E = kinetic + Hertz elastic energy
};

/// Spheres at x = -/+ (R_i + gap/2) approaching at relative speed v along x; runs until the
/// contact has ended.
ImpactRecord head_on(double v, double dissipative_factor) {
  const double dt = hertz_contact_time(v) / 1000.0;
  const double gap = 4.0 * v * dt;
  ParticleSet ps;
  ps.add(1, {-(kRadius + 0.5 * gap), 0, 0}, kRadius, 0, kDensity, {0.5 * v, 0, 0});
  ps.add(2, {kRadius + 0.5 * gap, 0, 0}, kRadius, 0, kDensity, {-0.5 * v, 0, 0});
  DemSystem dem(params(dissipative_factor, dt), std::move(ps));
  const double E = effective_modulus(), R = 0.5 * kRadius;
  const auto energy = [&] {
    const ParticleSet& s = dem.particles();
    const double delta = 2 * kRadius - norm(s.position[1] - s.position[0]);
    const double elastic = delta > 0 ? 8.0 / 15.0 * E * std::sqrt(R) * std::pow(delta, 2.5) : 0.0;
    return s.kinetic_energy_translational() + s.kinetic_energy_rotational() + elastic;
  };
  const double e0 = energy();
  ImpactRecord rec;
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    dem.step();
    const ParticleSet& s = dem.particles();
    const bool in_contact = dem.statistics().contacts > 0;
    rec.max_energy_error = std::max(rec.max_energy_error, std::abs(energy() - e0) / e0);
    if (in_contact) {
      touched = true;
      rec.duration += dt;
      const double overlap = 2 * kRadius - (s.position[1].x - s.position[0].x);
      rec.max_overlap = std::max(rec.max_overlap, overlap);
      rec.max_force = std::max(rec.max_force, std::abs(s.force[0].x));
    } else if (touched) {
      rec.rebound_speed = s.velocity[1].x - s.velocity[0].x;
      break;
    }
  }
  EXPECT_TRUE(touched);
  return rec;
}

}  // namespace

TEST(ContactHertzImpact, MaximumOverlapForceAndDurationMatchHertz) {
  omp_set_num_threads(1);  // two spheres: threads would only add barrier overhead
  const double m = 0.5 * sphere_mass(), R = 0.5 * kRadius, E = effective_modulus();
  for (double v : {0.3, 3.0}) {
    const ImpactRecord rec = head_on(v, 0.0);
    const double delta_max = std::pow(15.0 * m * v * v / (16.0 * E * std::sqrt(R)), 0.4);
    const double f_max = 4.0 / 3.0 * E * std::sqrt(R) * std::pow(delta_max, 1.5);
    const double t_c = hertz_contact_time(v);
    std::printf("v %.1f: delta_max %.3e (%.2e) F_max %.2e (%.2e) t_c %.3e (%.2e) dE %.1e\n", v,
                rec.max_overlap, rec.max_overlap / delta_max - 1, rec.max_force,
                rec.max_force / f_max - 1, rec.duration, rec.duration / t_c - 1,
                rec.max_energy_error);
    // Required 1 %; measured deviations are ~1e-6 (overlap, force) and one step (duration).
    EXPECT_NEAR(rec.max_overlap / delta_max, 1.0, 0.01) << "v = " << v;
    EXPECT_NEAR(rec.max_force / f_max, 1.0, 0.01) << "v = " << v;
    EXPECT_NEAR(rec.duration / t_c, 1.0, 0.01) << "v = " << v;
    // Consistency of the reference itself: t_c = 2.943 delta_max / v (4 digits).
    EXPECT_NEAR(t_c / (2.943 * delta_max / v), 1.0, 2e-4);
    // Elastic: the spheres separate with the impact speed, energy conserved to 1e-6.
    EXPECT_NEAR(rec.rebound_speed / v, 1.0, 1e-6) << "v = " << v;
    EXPECT_LT(rec.max_energy_error, 1e-6) << "v = " << v;
  }
}

TEST(ContactHertzImpact, ViscoelasticRestitutionFollowsBrilliantovSeries) {
  // e(v) = 1 - C1 eps + C2 eps^2 - ..., eps = (3A/2) alpha^(2/5) v^(1/5), alpha = rho_H/m,
  // rho_H = (4/3) E sqrt(R). With A = 1e-6 s, eps = 0.024..0.094 over v = 0.01..10 m/s. The
  // omitted third-order term is ~0.5 eps^3 <= 4.5e-4 (measured in a stand-alone run: the
  // deviation scales as eps^3 with coefficient 0.53), so 1e-3 relative is inside the required
  // 0.5 % with margin, and the integration error at t_c/1000 is below 1e-5.
  omp_set_num_threads(1);
  const double A = 1e-6;
  const double m = 0.5 * sphere_mass(), R = 0.5 * kRadius, E = effective_modulus();
  const double alpha = 4.0 / 3.0 * E * std::sqrt(R) / m;
  double previous = 1.0;
  for (double v : {0.01, 0.1, 1.0, 10.0}) {
    const ImpactRecord rec = head_on(v, A);
    const double e = rec.rebound_speed / v;  // separation speed / approach speed
    const double eps = 1.5 * A * std::pow(alpha, 0.4) * std::pow(v, 0.2);
    const double series = 1.0 - 1.15344 * eps + 0.79826 * eps * eps;
    std::printf("v %5.2f: eps %.4f e %.6f series %.6f (%.2e)\n", v, eps, e, series, e / series - 1);
    EXPECT_NEAR(e / series, 1.0, 1e-3) << "v = " << v << " eps = " << eps;
    EXPECT_LT(e, previous) << "restitution must decrease with impact speed";
    previous = e;
  }
}
