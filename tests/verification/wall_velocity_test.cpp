/// A wall's surface velocity enters the contact kinematics: a sphere set down at rest on a
/// belt (a plane moving tangentially at speed V) is dragged by Coulomb friction until it
/// rolls without slipping on the belt. Angular momentum about the contact line is conserved
/// (friction acts through it, weight and normal force cancel), m R v + I w = 0, and rolling
/// on the belt means v - w R = V, hence the rigid-body result v = 2 V / 7 for a solid sphere
/// (I = 2/5 m R^2), independent of the friction coefficient.
#include <gtest/gtest.h>
#include <omp.h>

#include "dem/dem_system.hpp"

using namespace tumble;

TEST(WallVelocity, SphereOnABeltEndsRollingAtTwoSeventhsOfTheBeltSpeed) {
  omp_set_num_threads(1);
  dem::DemParams p;
  dem::MaterialParams m;
  m.name = "glass";
  m.youngs_modulus = 1e7;
  m.poisson_ratio = 0.3;
  m.density = 2500;
  m.friction_static = 0.5;
  m.friction_dynamic = 0.5;
  m.tangential_stiffness = 500;
  m.tangential_damping = 0.01;
  m.dissipative_factor = 1e-5;
  p.materials.push_back(m);
  p.contact.rolling = dem::RollingLaw::none;  // the rigid-body limit has no rolling resistance
  dem::WallParams belt;
  belt.name = "belt";
  belt.kind = dem::WallKind::plane;
  belt.material = "glass";
  belt.point = {0, 0, 0};
  belt.normal = {0, 0, 1};
  const double V = 0.1;
  belt.velocity = {V, 0, 0};
  p.walls.push_back(belt);
  p.gravity = {0, 0, -9.81};
  p.dt = 1e-6;  // ~ 1/50 of the Hertz contact time of a resting 1 mm sphere on this plane
  p.domain_min = {-1, -1, -1};
  p.domain_max = {1, 1, 1};
  dem::ParticleSet ps;
  const double R = 1e-3;
  ps.add(0, {0, 0, R}, R, 0, 2500.0);
  dem::DemSystem sys(p, std::move(ps));
  // Slip lasts about (2V/7) / (mu g) = 5.8 ms; run 25 ms.
  sys.run_until(0.025);
  const auto& s = sys.particles();
  const double v = s.velocity[0].x, w = s.omega[0].y;
  // The settled state: contact point moving with the belt, v - w R = V (here w_y < 0).
  EXPECT_NEAR(v - w * R, V, 1e-3 * V) << "not rolling on the belt";
  // 1 %: the elastic tangential spring stores a little momentum exchange at the transition.
  EXPECT_NEAR(v, 2.0 * V / 7.0, 0.01 * 2.0 * V / 7.0);
}
