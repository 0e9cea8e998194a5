// Unit tests of the integrators' contracts: factory validation, exactness of the Gear predictor
// for polynomial trajectories (Pascal triangle and derivative scaling), the Nordsieck step-size
// change, resize(), the exact-start setter, and the velocity Verlet kick-drift-kick sequence.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <span>
#include <vector>

#include "core/error.hpp"
#include "dem/gear_integrator.hpp"
#include "dem/integrator.hpp"
#include "dem/particle_set.hpp"
#include "dem/velocity_verlet.hpp"

namespace tumble::dem {
namespace {

TEST(IntegratorFactory, ValidatesGearOrders) {
  dem::IntegratorParams p;  // defaults: gear, 4 / 3
  auto def = make_integrator(p);
  auto* gear = dynamic_cast<GearIntegrator*>(def.get());
  ASSERT_NE(gear, nullptr);
  EXPECT_EQ(gear->order_translation(), 4);
  EXPECT_EQ(gear->order_rotation(), 3);
  EXPECT_NE(def->describe().find("translation 5 values (order 4)"), std::string::npos);
  EXPECT_NE(def->describe().find("rotation 4 values (order 3)"), std::string::npos);
  for (int k : {2, 6, 0, -1}) {
    p.gear_order_translation = k;
    p.gear_order_rotation = 3;
    EXPECT_THROW(make_integrator(p), core::Error) << k;
    p.gear_order_translation = 4;
    p.gear_order_rotation = k;
    EXPECT_THROW(make_integrator(p), core::Error) << k;
  }
  for (int k = 3; k <= 5; ++k) {
    p.gear_order_translation = p.gear_order_rotation = k;
    EXPECT_NO_THROW(make_integrator(p));
  }
  p.kind = dem::IntegratorKind::velocity_verlet;
  p.gear_order_translation = 9;  // ignored for Verlet
  auto vv = make_integrator(p);
  EXPECT_NE(dynamic_cast<VelocityVerlet*>(vv.get()), nullptr);
}

TEST(GearCoefficients, ConsistencyConditions) {
  // Independent checks of the tables: c_2 = 1 and l_1 = 1 (the residual defines the new
  // derivative); the second-order c_j (j >= 1) are (2/j) l_{j-1} of the first-order table with
  // one value less (velocity corrected as by Adams-Moulton), Gear 1971 / Allen & Tildesley.
  for (int k = 3; k <= 5; ++k) {
    const auto c = GearIntegrator::translation_coefficients(k);
    const auto l = GearIntegrator::rotation_coefficients(k);
    ASSERT_EQ(c.size(), static_cast<std::size_t>(k + 1));
    ASSERT_EQ(l.size(), static_cast<std::size_t>(k + 1));
    EXPECT_EQ(c[2], 1.0);
    EXPECT_EQ(l[1], 1.0);
    if (k > 3) {
      const auto lm = GearIntegrator::rotation_coefficients(k - 1);
      for (int j = 1; j <= k; ++j) EXPECT_NEAR(c[j], 2.0 / j * lm[j - 1], 1e-15) << k << " " << j;
    }
  }
  EXPECT_THROW(GearIntegrator::translation_coefficients(6), core::Error);
}

/// A sphere of unit mass and radius 1 (theta = 0.4), moving and spinning.
ParticleSet one_particle() {
  ParticleSet ps;
  ps.add(1, {0.5, -0.25, 1.0}, 1.0, 0, 3.0 / (4.0 * std::numbers::pi), {0.3, 0.1, -0.2},
         {1.0, 2.0, -0.5});
  return ps;
}

/// p(t) = sum_j a_j t^j per component with a_j = (j+1) * s / 7; returns d^n p / dt^n at t.
Vec3 poly(int degree, int n, double t, const Vec3& s, const Vec3& p0, const Vec3& p1) {
  Vec3 v{};
  for (int j = std::max(n, 2); j <= degree; ++j) {
    double f = 1.0;
    for (int q = 0; q < n; ++q) f *= (j - q);
    v += f * std::pow(t, j - n) * ((j + 1) / 7.0) * s;
  }
  if (n == 0) v += p0 + t * p1;
  if (n == 1) v += p1;
  return v;
}

/// Runs a Gear integrator on a prescribed polynomial trajectory of the given degree in X and
/// omega, with exact start; returns the max error of X, U, omega after the steps.
double polynomial_error(int k, int degree, const std::vector<double>& dts) {
  GearIntegrator gear(k, k);
  ParticleSet ps = one_particle();
  const Vec3 x0 = ps.position[0], u0 = ps.velocity[0], w0 = ps.omega[0];
  const Vec3 sx{1.0, -2.0, 0.5}, sw{-0.3, 0.7, 1.1};
  const double theta = 1.0 / ps.inv_inertia[0];
  // X(t) = x0 + u0 t + sum_{j>=2} a_j t^j; omega(t) = w0 + sum_{j>=1} b_j t^j (polynomial in
  // the rotation shifted by one derivative: use poly with p1 = omega'(0) coefficient).
  auto X = [&](int n, double t) { return poly(degree, n, t, sx, x0, u0); };
  const Vec3 w1 = 0.2 * sw;
  auto W = [&](int n, double t) { return poly(degree, n, t, sw, w0, w1); };
  auto loads = [&](double t) {
    ps.force[0] = X(2, t) / ps.inv_mass[0];
    ps.torque[0] = theta * W(1, t);
  };
  double t = 0;
  loads(t);
  gear.start(ps, dts[0], BodyForce{});
  std::vector<Vec3> tr, rot;
  for (int n = 2; n <= k; ++n) tr.push_back(X(n, 0));
  for (int n = 1; n <= k; ++n) rot.push_back(W(n, 0));
  gear.set_time_derivatives(0, tr, rot);
  for (double dt : dts) {
    gear.predict(ps, dt);
    t += dt;
    loads(t);
    gear.correct(ps, dt, BodyForce{});
  }
  double e = core::norm(ps.position[0] - X(0, t));
  e = std::max(e, core::norm(ps.velocity[0] - X(1, t)));
  e = std::max(e, core::norm(ps.omega[0] - W(0, t)));
  for (int n = 2; n <= k; ++n) {
    e = std::max(
        e, core::norm(gear.translation_derivative(0, n) - X(n, t)) / (1.0 + core::norm(X(n, t))));
  }
  for (int n = 1; n <= k; ++n) {
    e = std::max(
        e, core::norm(gear.rotation_derivative(0, n) - W(n, t)) / (1.0 + core::norm(W(n, t))));
  }
  return e;
}

TEST(GearIntegrator, ExactForPolynomialsOfDegreeK) {
  // The predictor is the exact Taylor series of a polynomial of degree <= k and then the
  // corrector residual vanishes: only round-off remains. 40 steps of dt = 0.05 up to t = 2,
  // values O(10..100): round-off ~ 40 * 10 * 1e-16 * 100 ~ 1e-11; truncation for degree k+1 is
  // O(1e-3) (checked below), so 1e-9 separates the two by six orders.
  for (int k = 3; k <= 5; ++k) {
    EXPECT_LT(polynomial_error(k, k, std::vector<double>(40, 0.05)), 1e-9) << "k = " << k;
    EXPECT_GT(polynomial_error(k, k + 1, std::vector<double>(40, 0.05)), 1e-6) << "k = " << k;
  }
}

TEST(GearIntegrator, StepSizeChangeRescalesDerivatives) {
  // 20 steps of 0.05, 30 of 0.02, 10 of 0.07: still exact for degree k. Without rescaling,
  // the scaled derivatives would be wrong by factors (0.4)^j and the error O(1).
  std::vector<double> dts(20, 0.05);
  dts.insert(dts.end(), 30, 0.02);
  dts.insert(dts.end(), 10, 0.07);
  for (int k = 3; k <= 5; ++k) EXPECT_LT(polynomial_error(k, k, dts), 1e-9) << "k = " << k;
}

TEST(GearIntegrator, ResizeKeepsExistingAndZeroesAppended) {
  GearIntegrator gear(5, 4);
  ParticleSet ps = one_particle();
  ps.add(2, {3, 0, 0}, 1.0, 0, 1.0);
  ps.force[1] = {1, 2, 3};
  gear.start(ps, 0.1, BodyForce{});
  const std::vector<Vec3> tr{{1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {4, 4, 4}};
  const std::vector<Vec3> rot{{5, 0, 0}, {6, 0, 0}, {7, 0, 0}, {8, 0, 0}};
  gear.set_time_derivatives(0, tr, rot);
  ps.add(3, {6, 0, 0}, 1.0, 0, 1.0);
  EXPECT_THROW(gear.predict(ps, 0.1), core::Error);  // state for 2 particles, ps has 3
  gear.resize(ps.size());
  for (int n = 2; n <= 5; ++n) {
    EXPECT_NEAR(gear.translation_derivative(0, n).y, n - 1.0, 1e-12);
    EXPECT_EQ(gear.translation_derivative(2, n), Vec3{});
  }
  // particle 1: r_2 from the force at start (a = F / M), higher derivatives zero
  EXPECT_NEAR(gear.translation_derivative(1, 2).z, 3.0 * ps.inv_mass[1], 1e-12);
  EXPECT_EQ(gear.translation_derivative(1, 3), Vec3{});
  for (int n = 1; n <= 4; ++n) {
    EXPECT_NEAR(gear.rotation_derivative(0, n).x, n + 4.0, 1e-12);
    EXPECT_EQ(gear.rotation_derivative(2, n), Vec3{});
  }
  EXPECT_THROW(gear.translation_derivative(0, 6), core::Error);
  EXPECT_THROW(gear.rotation_derivative(0, 0), core::Error);
  EXPECT_THROW(gear.set_time_derivatives(0, std::span(tr).first(3), rot), core::Error);
}

TEST(GearIntegrator, MisuseThrows) {
  GearIntegrator gear;
  ParticleSet ps = one_particle();
  EXPECT_THROW(gear.predict(ps, 0.1), core::Error);  // before start()
  const std::vector<Vec3> none;
  EXPECT_THROW(gear.set_time_derivatives(0, none, none), core::Error);
  EXPECT_THROW(gear.start(ps, 0.0, BodyForce{}), core::Error);
  gear.start(ps, 0.1, BodyForce{});
  EXPECT_THROW(gear.set_time_derivatives(0, none, none), core::Error);  // wrong lengths
  gear.predict(ps, 0.1);
  EXPECT_THROW(gear.correct(ps, 0.2, BodyForce{}), core::Error);  // dt differs from predict's
  VelocityVerlet vv;
  EXPECT_THROW(vv.predict(ps, 0.1), core::Error);
}

TEST(VelocityVerlet, KickDriftKickSequence) {
  // predict: U += a dt/2, X += U dt, omega += alpha dt/2 with a, alpha from start();
  // correct: the second half kick with the new accelerations (values computed by hand).
  VelocityVerlet vv;
  ParticleSet ps = one_particle();  // M = 1, theta = 0.4
  ps.force[0] = {1, 0, -2};
  ps.torque[0] = {0.4, 0, 0};
  const BodyForce body{{0, 0, -10}, 0};
  vv.start(ps, 0.1, body);  // a = (1, 0, -12), alpha = (1, 0, 0)
  vv.predict(ps, 0.1);
  EXPECT_NEAR(ps.velocity[0].x, 0.3 + 0.05, 1e-15);
  EXPECT_NEAR(ps.velocity[0].z, -0.2 - 0.6, 1e-15);
  EXPECT_NEAR(ps.position[0].x, 0.5 + 0.1 * 0.35, 1e-15);
  EXPECT_NEAR(ps.position[0].z, 1.0 + 0.1 * -0.8, 1e-15);
  EXPECT_NEAR(ps.omega[0].x, 1.0 + 0.05, 1e-15);
  ps.force[0] = {0, 4, 0};
  ps.torque[0] = {};
  vv.correct(ps, 0.1, body);  // a = (0, 4, -10), alpha = 0
  EXPECT_NEAR(ps.velocity[0].y, 0.1 + 0.2, 1e-15);
  EXPECT_NEAR(ps.velocity[0].z, -0.8 - 0.5, 1e-15);
  EXPECT_NEAR(ps.omega[0].x, 1.05, 1e-15);
  EXPECT_NEAR(vv.acceleration(0).z, -10.0, 1e-15);
}

}  // namespace
}  // namespace tumble::dem
