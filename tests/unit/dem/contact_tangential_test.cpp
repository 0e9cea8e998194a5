/// Tangential law (P14)-(P16): stick, slip and return mapping against hand-computed numbers,
/// the static/dynamic state machine (HistoryFlag::sliding), the projection of the spring onto
/// the current contact plane (Luding), and the contact-point torques r x F^t, r_i = -R_i n.
/// All inputs are small binary-friendly numbers; expected values are worked out in comments.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/contact/contact_model.hpp"
#include "dem/contact/tangential_coulomb.hpp"

namespace tc = tumble::dem::contact;
using tumble::core::Vec3;

namespace {

// c^t = 1e4 N/m, d^t = 2 N s/m, mu_s = 0.5, mu_d = 0.4; with |F^n| = 10 N the static limit
// is 5 N and the dynamic one 4 N.
tc::PairProperties friction_pair() {
  tc::PairProperties p;
  p.youngs_modulus = 1e9;
  p.friction_static = 0.5;
  p.friction_dynamic = 0.4;
  p.tangential_stiffness = 1e4;
  p.tangential_damping = 2.0;
  return p;
}

constexpr double kDt = 1e-6;
const Vec3 kZ{0, 0, 1};

// Absolute tolerance for forces of order 10 N computed with a handful of flops: 1e-13 N.
constexpr double kTol = 1e-13;

void expect_vec(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

TEST(ContactTangential, StickIsSpringPlusDashpotAndIntegratesTheSpring) {
  const tc::PairProperties p = friction_pair();
  tc::ContactHistory h;
  h.tangential_spring = {1e-4, 0, 0};
  const Vec3 vs{0.25, -0.5, 3.0};  // normal part 3.0 must be ignored
  // Predictor g = (1e-4, 0, 0) + v^t dt = (1e-4 + 0.25e-6, -0.5e-6, 0);
  // F0 = -(1e4 g + 2 v^t) = (-1.0025 - 0.5, 0.005 + 1, 0) = (-1.5025, 1.005, 0);
  // |F0| = 1.81 < mu_s |F^n| = 5: stick, the spring keeps the predicted value.
  const Vec3 ft = tc::tangential_coulomb(kZ, vs, 10.0, p, kDt, h);
  expect_vec(ft, {-1.5025, 1.005, 0.0}, kTol);
  EXPECT_FALSE(h.has(tc::HistoryFlag::sliding));
  expect_vec(h.tangential_spring, {1e-4 + 0.25e-6, -0.5e-6, 0.0}, 1e-20);
}

TEST(ContactTangential, SlipReturnsToTheDynamicCone) {
  const tc::PairProperties p = friction_pair();
  tc::ContactHistory h;
  h.tangential_spring = {6e-4, 0, 0};
  const Vec3 vs{0.5, 0, 0};
  // Predictor g = 6e-4 + 0.5e-6; F0 = -(6.005 + 1, 0, 0) = (-7.005, 0, 0); |F0| > 5: slip
  // with t = -e_x, F^t = mu_d |F^n| t = (-4, 0, 0), g = -(F^t + d^t v^t)/c^t
  // = -(-4 + 1)/1e4 = 3e-4 e_x (P16).
  const Vec3 ft = tc::tangential_coulomb(kZ, vs, 10.0, p, kDt, h);
  expect_vec(ft, {-4.0, 0, 0}, kTol);
  EXPECT_TRUE(h.has(tc::HistoryFlag::sliding));
  expect_vec(h.tangential_spring, {3e-4, 0, 0}, 1e-18);
  // Same velocity next step: the trial force is the dynamic limit plus the elastic predictor
  // c^t |v^t| dt = 5e-3 N, |F0| = 4.005 >= mu_d |F^n|: still sliding at |F^t| = 4.
  const Vec3 ft2 = tc::tangential_coulomb(kZ, vs, 10.0, p, kDt, h);
  expect_vec(ft2, {-4.0, 0, 0}, kTol);
  EXPECT_TRUE(h.has(tc::HistoryFlag::sliding));
}

TEST(ContactTangential, DeceleratingSlideKeepsSliding) {
  // A slide whose speed drops by 1e-4 m/s per step (d^t |dv| = 2e-4 N per step): the trial
  // force stays above the dynamic cone by c^t |v^t| dt - d^t |dv| > 0, so the contact slides
  // at exactly mu_d |F^n| = 4 N on every step (no spurious sticking, no friction deficit).
  const tc::PairProperties p = friction_pair();
  tc::ContactHistory h;
  h.set(tc::HistoryFlag::sliding, true);
  h.tangential_spring = {3e-4, 0, 0};
  for (int k = 0; k < 4000; ++k) {
    const double v = 0.5 - 1e-4 * k;  // down to 0.1 m/s
    const Vec3 ft = tc::tangential_coulomb(kZ, {v, 0, 0}, 10.0, p, kDt, h);
    ASSERT_TRUE(h.has(tc::HistoryFlag::sliding)) << "step " << k;
    ASSERT_NEAR(ft.x, -4.0, kTol) << "step " << k;
  }
}

TEST(ContactTangential, FrictionFollowsAReversalOfTheSlip) {
  // No dashpot (d^t = 0), slip at 0.5 m/s: the spring grows by c^t |v| dt = 5e-3 N per step
  // and slips after 1000 steps (5 N); then the slip reverses to -x. The spring unloads
  // elastically at 5e-3 N per step: the force passes zero after 800 steps, reaches the static
  // limit +5 N after 1800 and then slides at +4 N, opposing the new motion. (A slider that kept
  // its old direction would push along the motion forever.)
  tc::PairProperties p = friction_pair();
  p.tangential_damping = 0.0;
  tc::ContactHistory h;
  for (int k = 0; k < 1010; ++k) tc::tangential_coulomb(kZ, {0.5, 0, 0}, 10.0, p, kDt, h);
  ASSERT_TRUE(h.has(tc::HistoryFlag::sliding));
  Vec3 ft;
  for (int k = 1; k <= 1850; ++k) {
    ft = tc::tangential_coulomb(kZ, {-0.5, 0, 0}, 10.0, p, kDt, h);
    if (k == 800) EXPECT_NEAR(ft.x, 0.0, 1e-9);
    if (k == 1700) EXPECT_FALSE(h.has(tc::HistoryFlag::sliding));
  }
  expect_vec(ft, {4.0, 0, 0}, kTol);
  EXPECT_TRUE(h.has(tc::HistoryFlag::sliding));
}

TEST(ContactTangential, StaticDynamicStateMachine) {
  const tc::PairProperties p = friction_pair();
  // |F0| = 4.5 N lies between mu_d |F^n| = 4 and mu_s |F^n| = 5.
  const Vec3 g45{4.5e-4, 0, 0};
  // A sticking contact stays stuck: F^t = F0.
  tc::ContactHistory stuck;
  stuck.tangential_spring = g45;
  expect_vec(tc::tangential_coulomb(kZ, {}, 10.0, p, kDt, stuck), {-4.5, 0, 0}, kTol);
  EXPECT_FALSE(stuck.has(tc::HistoryFlag::sliding));
  // A sliding contact keeps sliding at mu_d: F^t = -4 e_x.
  tc::ContactHistory sliding;
  sliding.tangential_spring = g45;
  sliding.set(tc::HistoryFlag::sliding, true);
  expect_vec(tc::tangential_coulomb(kZ, {}, 10.0, p, kDt, sliding), {-4.0, 0, 0}, kTol);
  EXPECT_TRUE(sliding.has(tc::HistoryFlag::sliding));
  // Below the dynamic limit (|F0| = 3 N) the sliding contact sticks again.
  sliding.tangential_spring = {3e-4, 0, 0};
  expect_vec(tc::tangential_coulomb(kZ, {}, 10.0, p, kDt, sliding), {-3.0, 0, 0}, kTol);
  EXPECT_FALSE(sliding.has(tc::HistoryFlag::sliding));
  // A tensile normal force (JKR, F^n = -10 N) uses |F^n|: same 5 N static limit.
  tc::ContactHistory tensile;
  tensile.tangential_spring = {4.9e-4, 0, 0};
  expect_vec(tc::tangential_coulomb(kZ, {}, -10.0, p, kDt, tensile), {-4.9, 0, 0}, kTol);
  EXPECT_FALSE(tensile.has(tc::HistoryFlag::sliding));
}

TEST(ContactTangential, SpringIsProjectedOntoTheCurrentContactPlane) {
  const tc::PairProperties p = friction_pair();
  // The plane rotated: n = (3, 0, 4)/5, spring (5e-4, 0, 0) from the previous plane z = 0.
  // g - (g.n) n = (5e-4, 0, 0) - 3e-4 (0.6, 0, 0.8) = (3.2e-4, 0, -2.4e-4); F0 = -c^t g
  // = (-3.2, 0, 2.4), |F0| = 4 < 5: stick. F^t lies in the plane (F^t.n = 0).
  const Vec3 n{0.6, 0, 0.8};
  tc::ContactHistory h;
  h.tangential_spring = {5e-4, 0, 0};
  const Vec3 ft = tc::tangential_coulomb(n, {}, 10.0, p, kDt, h);
  expect_vec(ft, {-3.2, 0, 2.4}, kTol);
  EXPECT_NEAR(dot(ft, n), 0.0, kTol);
  EXPECT_NEAR(dot(h.tangential_spring, n), 0.0, 1e-19);
}

TEST(ContactTangential, PureDashpotSlipKeepsSpringZero) {
  tc::PairProperties p = friction_pair();
  p.tangential_stiffness = 0.0;
  tc::ContactHistory h;
  // F0 = -2 * (5, 0, 0) = (-10, 0, 0) > 5: slip at 4 N, spring stays 0 (no division by c^t).
  const Vec3 ft = tc::tangential_coulomb(kZ, {5, 0, 0}, 10.0, p, kDt, h);
  expect_vec(ft, {-4, 0, 0}, kTol);
  expect_vec(h.tangential_spring, {}, 0.0);
}

TEST(ContactTangential, TorquesActAtTheContactPoint) {
  // Sphere i (R_i = 0.01) on a floor (n = +z) sliding in +x: friction -4 e_x at its lowest
  // point r_i = -R_i n gives T_i = r_i x F = (-0.01 e_z) x (-4 e_x) = +0.04 e_y, the spin
  // that turns sliding into rolling in +x (contact point velocity U + w x r_i -> 0).
  Vec3 ti, tj;
  tc::contact_point_torques(kZ, {-4, 0, 0}, 0.01, 0.0, ti, tj);
  expect_vec(ti, {0, 0.04, 0}, 1e-16);
  expect_vec(tj, {}, 0.0);  // wall: passed as radius_j = 0, no torque on it
  // Particle j of radius 0.02 receives -F at r_j = R_j n: T_j = (0.02 e_z) x (4 e_x) = 0.08 e_y.
  tc::contact_point_torques(kZ, {-4, 0, 0}, 0.01, 0.02, ti, tj);
  expect_vec(tj, {0, 0.08, 0}, 1e-16);
}

TEST(ContactTangential, ModelAddsFrictionToTheNormalForce) {
  // Through ContactModel: Hertz normal force plus a sticking tangential force; the tangential
  // force is in the plane and the torque on i is -R_i n x F^t.
  tumble::dem::ContactModelParams m;
  m.rolling = tumble::dem::RollingLaw::none;
  m.damping = tumble::dem::NormalDamping::none;
  const tc::ContactModel model(m);
  tc::PairProperties p = friction_pair();
  tc::ContactGeometry g;
  g.normal = kZ;
  g.overlap = 1e-6;
  g.radius_i = 0.01;
  g.inv_radius_j = 0.0;
  g.radius_eff = 0.01;
  g.velocity_slip = {1e-3, 0, -0.1};
  g.complete();
  tc::ContactHistory h;
  const tc::ContactResult r = model.evaluate(g, p, h, kDt);
  ASSERT_TRUE(r.active);
  const double fn = 4.0 / 3.0 * 1e9 * std::sqrt(0.01) * std::pow(1e-6, 1.5);  // 0.1333 N
  EXPECT_NEAR(r.normal_force, fn, 1e-14 * fn);
  // F^t = -(c^t v^t dt + d^t v^t) = -(1e-5 + 2e-3) e_x (2 mN < mu_s F^n = 67 mN: stick)
  expect_vec(r.force_i, {-2.01e-3, 0, fn}, 1e-15);
  expect_vec(r.torque_i, {0, 2.01e-5, 0}, 1e-19);
  expect_vec(h.tangential_spring, {1e-9, 0, 0}, 1e-24);
}
