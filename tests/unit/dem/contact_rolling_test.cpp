/// Rolling resistance (P17)-(P21): the Kuhn-Bagi rolling velocity (P19), the torque sign
/// (opposes the relative rolling, reproduces (P17) M = -(c^phi phi + d^phi phi')), the slider
/// limit |M| = M_c^r, the projection of the spring onto the plane and the rolling direction,
/// and M_i = -M_j through the contact model.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem/contact/contact_model.hpp"
#include "dem/contact/rolling_resistance.hpp"

namespace tc = tumble::dem::contact;
using tumble::core::Vec3;

namespace {

constexpr double kDt = 1e-6;

// Sphere of radius 0.01 m on a floor (wall j, n = +z), R = R_i.
tc::ContactGeometry on_floor(const Vec3& omega, const Vec3& slip = {}) {
  tc::ContactGeometry g;
  g.normal = {0, 0, 1};
  g.overlap = 1e-7;
  g.radius_i = 0.01;
  g.inv_radius_j = 0.0;
  g.radius_eff = 0.01;
  g.omega_rel = omega;
  g.velocity_slip = slip;
  g.complete();
  return g;
}

// c^phi = 2e-3 N m/rad, d^phi = 1e-5 N m s/rad, M_c^r = 1e-3 N m.
tc::PairProperties rolling_pair() {
  tc::PairProperties p;
  p.youngs_modulus = 1e9;
  p.rolling_stiffness = 2e-3;
  p.rolling_damping = 1e-5;
  p.rolling_critical_torque = 1e-3;
  return p;
}

void expect_vec(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

TEST(ContactRolling, RollingVelocityKuhnBagi) {
  // Rolling on a floor with w = (0, 3, 0): v^r = -R w x n = -0.01 * (3, 0, 0) = -0.03 e_x.
  const tc::ContactGeometry g = on_floor({0, 3, 0});
  expect_vec(tc::rolling_velocity(g, {}), {-0.03, 0, 0}, 1e-17);
  // Pure sliding without spin, v^t = 0.2 e_x: v^r = R/2 (1/R_j - 1/R_i) v^t = -0.1 e_x, the
  // mean of the material velocities of sphere (0) and wall (-0.2 e_x) relative to the contact.
  expect_vec(tc::rolling_velocity(on_floor({}), {0.2, 0, 0}), {-0.1, 0, 0}, 1e-17);
  // Equal spheres: the v^t term vanishes.
  tc::ContactGeometry pair = on_floor({0, 3, 0});
  pair.inv_radius_j = 100.0;
  pair.radius_eff = 0.005;
  pair.complete();
  expect_vec(tc::rolling_velocity(pair, {0.2, 0, 0}), {-0.015, 0, 0}, 1e-17);
}

TEST(ContactRolling, DashpotTorqueOpposesRolling) {
  // Fresh spring, w = (0, 3, 0), v^r = -0.03 e_x: predictor g^r = v^r dt = -3e-8 e_x;
  // F0 = -(c^xi g^r + d^xi v^r) = (20 * 3e-8 + 0.1 * 0.03) e_x = 3.0006e-3 e_x < F_c = 0.1 N;
  // M_i = -R n x F0 = -3.0006e-5 e_y = -(c^phi w dt + d^phi w) e_y: it reduces w.
  const tc::PairProperties p = rolling_pair();
  tc::ContactHistory h;
  const Vec3 m = tc::rolling_resistance(on_floor({0, 3, 0}), {}, p, kDt, h);
  expect_vec(m, {0, -3.0006e-5, 0}, 1e-19);
  EXPECT_FALSE(h.has(tc::HistoryFlag::rolling_slip));
  expect_vec(h.rolling_spring, {-0.03e-6, 0, 0}, 1e-22);
}

TEST(ContactRolling, SpringTorqueIsStiffnessTimesRollingAngle) {
  // Roll at constant w = 3 rad/s for N = 1000 steps of 1 us: phi = N w dt = 3e-3 rad and
  // (P17) M = -(c^phi phi + d^phi w) e_y = -(6e-6 + 3e-5) e_y.
  const tc::PairProperties p = rolling_pair();
  tc::ContactHistory h;
  Vec3 m;
  const int n = 1000;
  for (int k = 0; k < n; ++k) m = tc::rolling_resistance(on_floor({0, 3, 0}), {}, p, kDt, h);
  const double phi = n * 3.0 * kDt;
  EXPECT_NEAR(m.y, -(2e-3 * phi + 1e-5 * 3.0), 1e-15);
  EXPECT_NEAR(m.x, 0.0, 1e-20);
  EXPECT_NEAR(m.z, 0.0, 1e-20);
}

TEST(ContactRolling, SliderLimitsTheTorque) {
  // w = (0, 2000, 0): F0 = d^xi R w = 0.1 * 20 = 2 N > F_c = 0.1 N: slip, |M| = R F_c = M_c.
  const tc::PairProperties p = rolling_pair();
  tc::ContactHistory h;
  const Vec3 m = tc::rolling_resistance(on_floor({0, 2000, 0}), {}, p, kDt, h);
  expect_vec(m, {0, -1e-3, 0}, 1e-17);
  EXPECT_TRUE(h.has(tc::HistoryFlag::rolling_slip));
  // (P21): g^r = -(F_c t^r + d^xi v^r)/c^xi with t^r = e_x, v^r = -20 e_x, c^xi = 20,
  // d^xi = 0.1: g^r = -(0.1 - 2)/20 e_x = 0.095 e_x; next step at the same w the trial force
  // is the limit plus the predictor c^xi |v^r| dt = 4e-4 N: still slipping.
  expect_vec(h.rolling_spring, {0.095, 0, 0}, 1e-15);
  const Vec3 m2 = tc::rolling_resistance(on_floor({0, 2000, 0}), {}, p, kDt, h);
  expect_vec(m2, {0, -1e-3, 0}, 1e-15);
  EXPECT_TRUE(h.has(tc::HistoryFlag::rolling_slip));
}

TEST(ContactRolling, SliderFollowsAReversalOfTheRolling) {
  // No dashpot: roll at w = 200 rad/s (v^r = -2 e_x) until the slider slips at -M_c e_y, then
  // reverse to w = -200. The spring unloads by c^xi |v^r| dt = 4e-5 N per step, from +F_c to
  // -F_c (0.2 N) in 5000 steps; afterwards the torque is +M_c, opposing the new rolling.
  tc::PairProperties p = rolling_pair();
  p.rolling_damping = 0.0;
  tc::ContactHistory h;
  Vec3 m;
  for (int k = 0; k < 6000; ++k) m = tc::rolling_resistance(on_floor({0, 200, 0}), {}, p, kDt, h);
  expect_vec(m, {0, -1e-3, 0}, 1e-15);
  for (int k = 0; k < 5100; ++k) m = tc::rolling_resistance(on_floor({0, -200, 0}), {}, p, kDt, h);
  expect_vec(m, {0, 1e-3, 0}, 1e-15);
  EXPECT_TRUE(h.has(tc::HistoryFlag::rolling_slip));
}

TEST(ContactRolling, SpringProjection) {
  const tc::PairProperties p = rolling_pair();
  // Spring with out-of-plane and cross-rolling parts; rolling along -e_x (w = (0, 3, 0)):
  // first g - (g.n) n = (1e-4, 2e-4, 0), then onto t~ = -e_x: (1e-4, 0, 0), then += v^r dt.
  tc::ContactHistory h;
  h.rolling_spring = {1e-4, 2e-4, 5e-5};
  tc::rolling_resistance(on_floor({0, 3, 0}), {}, p, kDt, h);
  expect_vec(h.rolling_spring, {1e-4 - 0.03e-6, 0, 0}, 1e-20);
  // At rest (v^r = 0) the spring is only put into the plane: a particle held on a slope
  // keeps its spring.
  tc::ContactHistory rest;
  rest.rolling_spring = {1e-4, 2e-4, 5e-5};
  tc::rolling_resistance(on_floor({}), {}, p, kDt, rest);
  expect_vec(rest.rolling_spring, {1e-4, 2e-4, 0}, 1e-20);
  // Nearly at rest, w = (1e-6, 0, 0): v^r = 1e-8 e_y, |v^r| dt = 1e-14 is below
  // kRollingProjectionFraction |g^r| = 2.2e-10, so the spring is not turned onto e_y.
  tc::ContactHistory creep;
  creep.rolling_spring = {1e-4, 2e-4, 0};
  tc::rolling_resistance(on_floor({1e-6, 0, 0}), {}, p, kDt, creep);
  expect_vec(creep.rolling_spring, {1e-4, 2e-4 + 1e-14, 0}, 1e-20);
}

TEST(ContactRolling, PairTorquesCancelAndNeverDoPositiveWork) {
  // Rolling only (no tangential law): torque_i + torque_j = 0 exactly, and the rolling
  // dashpot never feeds energy into the relative rotation: M_i . (w_i - w_j) <= 0 for a
  // fresh spring, for random directions of n and w.
  tumble::dem::ContactModelParams mp;
  mp.tangential = tumble::dem::TangentialLaw::none;
  const tc::ContactModel model(mp);
  tc::PairProperties p = rolling_pair();
  std::mt19937 rng(7);
  std::normal_distribution<double> nd;
  for (int k = 0; k < 200; ++k) {
    Vec3 n{nd(rng), nd(rng), nd(rng)};
    n /= norm(n);
    tc::ContactGeometry g;
    g.normal = n;
    g.overlap = 1e-7;
    g.radius_i = 0.01;
    g.inv_radius_j = 1.0 / 0.02;
    g.radius_eff = 0.01 * 0.02 / 0.03;
    g.omega_rel = {nd(rng), nd(rng), nd(rng)};
    g.velocity_slip = {};
    g.complete();
    tc::ContactHistory h;
    const tc::ContactResult r = model.evaluate(g, p, h, kDt);
    ASSERT_TRUE(r.active);
    expect_vec(r.torque_i + r.torque_j, {}, 0.0);
    EXPECT_LE(dot(r.torque_i, g.omega_rel), 0.0);
    // and it is exactly -(c^phi dt + d^phi) times the tangential part of w_rel (one step of
    // spring and the dashpot, well below the slider)
    const Vec3 w_t = tumble::core::reject(g.omega_rel, n);
    expect_vec(r.torque_i, -(p.rolling_stiffness * kDt + p.rolling_damping) * w_t, 1e-19);
  }
}
