/// Regression: cases/dem_pile/case_ci.toml (300 adhesive frictional spheres poured into a
/// box) run through the case-file path to rest. Asserted figures come from mechanics, not
/// from an earlier run: static equilibrium (the contact forces carry the total weight), the
/// kinetic energy at rest is a negligible fraction of the potential energy released, no
/// sphere leaves the box, and the largest overlap is below the Hertz overlap that the whole
/// weight of the pile would produce on a single contact.
#include <gtest/gtest.h>

#include <cmath>

#include "config/case_schema.hpp"
#include "dem/dem_system.hpp"
#include "dem/particle_init.hpp"

using namespace tumble;
using core::Vec3;

namespace {

/// Every expected figure of the test with its source (mechanics), every tolerance with its
/// reason; the test reads only from here.
struct PileExpected {
  /// The column must actually fall freely first: the kinetic energy reaches at least 0.3 of the
  /// potential energy released by the whole fall.
  double free_fall_fraction = 0.3;
  /// At rest: kinetic energy below 1e-4 of the energy released by the fall (a pile still
  /// sliding or bouncing keeps percent-level fractions).
  double rest_fraction = 1e-4;
  /// Static equilibrium, Newton: the sum of contact forces (pair forces cancel, so this is the
  /// wall reaction) equals the total weight M g; 1 % of M g allows for the residual motion
  /// above (for the vertical sum and the horizontal ones alike).
  double weight_tol = 0.01;
  /// Every sphere inside the box up to a wall overlap of 5 % of its radius: the centre at least
  /// 0.95 radii from each wall.
  double wall_clearance = 0.95;
  /// g [m/s^2] of the case (cases/dem_pile/case_ci.toml).
  double g = 9.81;
};
constexpr PileExpected kExpected;

}  // namespace

TEST(DemPileRegression, SettlesIntoStaticEquilibrium) {
  const config::CaseParams params =
      config::load_case(std::string(TUMBLE_SOURCE_DIR) + "/cases/dem_pile/case_ci.toml");
  dem::DemSystem sys(params.dem, dem::make_initial_particles(params.dem, params));
  const double pe0 = sys.potential_energy();
  double ke_max = 0;
  while (sys.time() < params.run.t_end) {
    sys.step();
    if (sys.step_count() % 100 == 0) {
      const auto& ps = sys.particles();
      ke_max = std::max(ke_max, ps.kinetic_energy_translational() + ps.kinetic_energy_rotational());
    }
  }
  const dem::ParticleSet& ps = sys.particles();
  const double released = pe0 - sys.potential_energy();
  ASSERT_GT(released, 0.0);
  const PileExpected& e = kExpected;
  EXPECT_GT(ke_max, e.free_fall_fraction * released)
      << "the column must actually fall freely first";

  // At rest.
  const double ke = ps.kinetic_energy_translational() + ps.kinetic_energy_rotational();
  EXPECT_LT(ke, e.rest_fraction * released);

  // Static equilibrium: the contact forces carry the total weight.
  double weight = 0;
  Vec3 f{};
  for (std::size_t i = 0; i < ps.size(); ++i) {
    weight += ps.mass[i] * e.g;
    f += ps.force[i];
  }
  EXPECT_NEAR(f.z, weight, e.weight_tol * weight);
  EXPECT_NEAR(f.x, 0.0, e.weight_tol * weight);
  EXPECT_NEAR(f.y, 0.0, e.weight_tol * weight);

  // Every sphere inside the box (up to the overlap bound below).
  const Vec3 lo = params.dem.walls[0].box_min, hi = params.dem.walls[0].box_max;
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      EXPECT_GT(ps.position[i][c] - lo[c], e.wall_clearance * ps.radius[i]) << i;
      EXPECT_GT(hi[c] - ps.position[i][c], e.wall_clearance * ps.radius[i]) << i;
    }

  // Upper bound: the whole weight on one sphere-sphere contact of the largest spheres,
  // Hertz delta = (3 F / (4 E sqrt(R)))^(2/3), plus the JKR equilibrium overlap delta0
  // (a0^2 / 3R, seed (P10)), which adds to it under adhesion.
  const auto& m = params.dem.materials[0];
  const double e_eff = m.youngs_modulus / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
  const double r_eff = 0.5 * ps.max_radius();
  const double w = params.dem.adhesion[0].work_of_adhesion;
  const double a0 = std::cbrt(9.0 * M_PI * w * r_eff * r_eff / (2.0 * e_eff));
  const double delta_bound =
      std::pow(3.0 * weight / (4.0 * e_eff * std::sqrt(r_eff)), 2.0 / 3.0) + a0 * a0 / (3 * r_eff);
  EXPECT_LT(sys.statistics().max_overlap_ratio * 2.0 * ps.max_radius(), delta_bound);
  EXPECT_GT(sys.statistics().contacts, ps.size()) << "a pile has several contacts per sphere";
}
