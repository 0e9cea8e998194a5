/// DemSystem as a whole: Newton's third law gives exact linear-momentum conservation for a
/// free cloud of colliding spheres (no walls, no gravity); the contact-force reduction is
/// bitwise independent of the number of OpenMP threads; the Verlet-list machinery with
/// rebuilds finds every contact (the same trajectory with a much larger skin, i.e. far fewer
/// rebuilds, gives the same contact count at every step).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "dem/dem_system.hpp"

using namespace tumble;
using core::Vec3;

namespace {

dem::DemParams cloud_params(double skin) {
  dem::DemParams p;
  dem::MaterialParams m;
  m.name = "grain";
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
  dem::AdhesionParams a;
  a.material_a = a.material_b = "grain";
  a.work_of_adhesion = 0.05;
  p.adhesion.push_back(a);
  p.gravity = {0, 0, 0};
  p.dt = 2e-6;
  p.neighbours.skin = skin;
  p.domain_min = {-1, -1, -1};
  p.domain_max = {1, 1, 1};
  return p;
}

/// A dense random cloud of 400 spheres (R = 1 mm +- 20 %) moving towards its centre, so that
/// many collisions, adhesive bonds and rebuilds happen within a few thousand steps.
dem::ParticleSet converging_cloud() {
  dem::ParticleSet ps;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double spacing = 2.5e-3;
  std::int64_t id = 0;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 7; ++k) {
        const Vec3 x{spacing * (i - 3.5) + 2e-4 * u(rng), spacing * (j - 3.5) + 2e-4 * u(rng),
                     spacing * (k - 3.0) + 2e-4 * u(rng)};
        const Vec3 v = -2.0 * x / 0.01 + Vec3{0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng)};
        const Vec3 w{200 * u(rng), 200 * u(rng), 200 * u(rng)};
        ps.add(id++, x, 1e-3 * (1.0 + 0.2 * u(rng)), 0, 2000.0, v, w);
      }
  return ps;
}

Vec3 momentum(const dem::ParticleSet& ps) {
  Vec3 p{};
  for (std::size_t i = 0; i < ps.size(); ++i) p += ps.mass[i] * ps.velocity[i];
  return p;
}

double momentum_scale(const dem::ParticleSet& ps) {
  double s = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) s += ps.mass[i] * norm(ps.velocity[i]);
  return s;
}

}  // namespace

TEST(DemSystem, FreeCloudConservesLinearMomentum) {
  dem::DemSystem sys(cloud_params(2e-4), converging_cloud());
  const Vec3 p0 = momentum(sys.particles());
  const double scale = momentum_scale(sys.particles());
  std::size_t max_contacts = 0;
  for (int s = 0; s < 4000; ++s) {
    sys.step();
    max_contacts = std::max(max_contacts, sys.statistics().contacts);
  }
  EXPECT_GT(max_contacts, 300u) << "the test must actually produce many collisions";
  EXPECT_GT(sys.statistics().rebuilds, 5u);
  const Vec3 p1 = momentum(sys.particles());
  // Pair forces enter the reduction as +F on i and -F on j exactly, so the total force is
  // zero up to the round-off of summing ~1e3 forces; the integrator is linear in the force.
  // Relative drift 1e-12 over 4000 steps is ~1e3 ulps of the momentum scale.
  EXPECT_LT(norm(p1 - p0), 1e-12 * scale);
}

TEST(DemSystem, BitwiseIndependentOfThreadCount) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    dem::DemSystem sys(cloud_params(2e-4), converging_cloud());
    for (int s = 0; s < 1500; ++s) sys.step();
    return sys.particles();
  };
  const dem::ParticleSet a = run(1), b = run(2);
  omp_set_num_threads(2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    // Exact equality on purpose: the reduction order is fixed by the list, not the threads.
    ASSERT_EQ(a.position[i], b.position[i]) << i;
    ASSERT_EQ(a.velocity[i], b.velocity[i]) << i;
    ASSERT_EQ(a.omega[i], b.omega[i]) << i;
  }
}

TEST(DemSystem, RebuildCriterionMissesNoContact) {
  // Same trajectory with a skin 10x larger: rebuilds are rarer, so any contact missed by an
  // unsafe rebuild criterion would show up as a different contact count or trajectory.
  dem::DemSystem tight(cloud_params(1e-4), converging_cloud());
  dem::DemSystem loose(cloud_params(1e-3), converging_cloud());
  for (int s = 0; s < 3000; ++s) {
    tight.step();
    loose.step();
    ASSERT_EQ(tight.statistics().contacts, loose.statistics().contacts) << "step " << s;
  }
  EXPECT_GT(tight.statistics().rebuilds, 3 * loose.statistics().rebuilds);
  for (std::size_t i = 0; i < tight.particles().size(); ++i)
    EXPECT_EQ(tight.particles().position[i], loose.particles().position[i]);
}
