/// Normal contact law (P7)-(P13): W = 0 is exactly viscoelastic Hertz; JKR equilibrium,
/// first touch, pull-off and detachment against the closed forms of
/// shared/reference/contact_theory.md (Chokshi et al. 1993); hysteresis of the bonded flag;
/// the Brilliantov term against A a' dF/da by finite differences of the forward law (P8)-(P9).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem/contact/contact_model.hpp"
#include "dem/contact/normal_jkr.hpp"
#include "dem/dem_settings.hpp"

namespace tc = tumble::dem::contact;
using tumble::core::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;

// Two equal spheres R_i = R_j = 1 mm (R = 0.5 mm), effective E = 5e7 Pa, W = 0.1 J/m^2:
// a0 = 18.9 um, delta_c = 0.196 um, F_c = 0.236 mN.
constexpr double kR = 0.5e-3;

tc::PairProperties adhesive_pair(double work = 0.1, double a = 0.0) {
  tc::PairProperties p;
  p.youngs_modulus = 5e7;
  p.work_of_adhesion = work;
  p.dissipative_factor = a;
  return p;
}

tc::ContactGeometry head_on(double delta, double rate = 0.0) {
  tc::ContactGeometry g;
  g.normal = {0, 0, 1};
  g.overlap = delta;
  g.overlap_rate = rate;
  g.radius_i = 1e-3;
  g.inv_radius_j = 1e3;
  g.radius_eff = kR;
  g.complete();
  return g;
}

tumble::dem::ContactModelParams normal_only() {
  tumble::dem::ContactModelParams m;
  m.tangential = tumble::dem::TangentialLaw::none;
  m.rolling = tumble::dem::RollingLaw::none;
  return m;
}

}  // namespace

TEST(ContactNormal, ZeroAdhesionIsExactlyViscoelasticHertz) {
  // Expected value from the closed form written with std::pow, independently of the code
  // path; the two differ only by rounding of a few operations (tolerance 8 ulp-scale, 1e-14).
  const double E = 7.3e9, A = 2.5e-6;
  tc::PairProperties p = adhesive_pair(0.0, A);
  p.youngs_modulus = E;
  for (double delta : {1e-9, 3.7e-7, 2e-5}) {
    for (double rate : {-0.8, 0.0, 1.3}) {
      const tc::NormalForce f = tc::normal_hertz_jkr(delta, rate, kR, p, true);
      const double hertz = 4.0 / 3.0 * E * std::sqrt(kR) *
                           (std::pow(delta, 1.5) + 1.5 * A * std::pow(delta, 0.5) * rate);
      EXPECT_NEAR(f.force, hertz, 1e-14 * std::abs(hertz) + 1e-300);
      EXPECT_NEAR(f.contact_radius, std::sqrt(kR * delta), 1e-15 * std::sqrt(kR * delta));
      const tc::NormalForce u = tc::normal_hertz_jkr(delta, rate, kR, p, false);
      EXPECT_NEAR(u.force, 4.0 / 3.0 * E * std::sqrt(kR) * std::pow(delta, 1.5), 1e-14 * u.force);
    }
  }
  // No adhesion: no force at or beyond first touch, and no detachment distance.
  EXPECT_EQ(tc::normal_hertz_jkr(0.0, -1.0, kR, p, true).force, 0.0);
  EXPECT_EQ(tc::ContactModel::detachment_distance(kR, p), 0.0);
}

TEST(ContactNormal, ZeroAdhesionThroughTheModelNeverAttracts) {
  const tc::ContactModel model(normal_only());
  const tc::PairProperties p = adhesive_pair(0.0, 1e-6);
  tc::ContactHistory h;
  const tc::ContactResult touch = model.evaluate(head_on(1e-7, 0.1), p, h, 1e-7);
  ASSERT_TRUE(touch.active);
  // delta < 0 with W = 0: delta_c = 0, so even a bonded contact is gone.
  const tc::ContactResult apart = model.evaluate(head_on(-1e-12, -0.1), p, h, 1e-7);
  EXPECT_FALSE(apart.active);
  EXPECT_EQ(h.flags, 0);
}

TEST(ContactNormal, JkrScalesMatchClosedForms) {
  const tc::PairProperties p = adhesive_pair();
  const tc::JkrScales s = tc::jkr_scales(kR, p.youngs_modulus, p.work_of_adhesion);
  const double E = p.youngs_modulus, W = p.work_of_adhesion;
  EXPECT_NEAR(s.a0, std::pow(9 * kPi * W * kR * kR / (2 * E), 1.0 / 3.0), 1e-14 * s.a0);
  // (P10): delta0 = (3R/4 (pi W/E)^2)^(1/3) must equal a0^2/(3R) (contact_theory.md).
  const double delta0 = std::pow(0.75 * kR * std::pow(kPi * W / E, 2), 1.0 / 3.0);
  EXPECT_NEAR(delta0, s.a0 * s.a0 / (3 * kR), 1e-13 * delta0);
  // delta_c = 0.8255 delta0 (contact_theory.md gives 4 digits).
  EXPECT_NEAR(s.delta_c / delta0, 0.8255, 5e-5);
  EXPECT_NEAR(s.force_c, 1.5 * kPi * W * kR, 1e-15 * s.force_c);
  EXPECT_DOUBLE_EQ(tc::ContactModel::detachment_distance(kR, p), s.delta_c);
}

TEST(ContactNormal, StableRootSolvesTheQuarticOnItsStableBranch) {
  // Residual of s^4 - 2s/3 = c relative to the size of the terms, over 30 decades of c and
  // right next to the detachment point c_min = -6^(-1/3)/2 where f'(s) -> 0.
  const double c_min = -0.5 * tc::kJkrRootMin;
  for (double c : {c_min, c_min + 1e-14, c_min + 1e-8, c_min + 1e-3, -0.1, 0.0, 0.2, 1.0, 37.0, 1e6,
                   1e15, 1e30}) {
    const double s = tc::jkr_stable_root(c);
    EXPECT_GE(s, tc::kJkrRootMin);
    const double scale = s * s * s * s + 2.0 / 3.0 * s + std::abs(c);
    EXPECT_LE(std::abs(s * s * s * s - 2.0 / 3.0 * s - c), 4e-16 * scale) << "c = " << c;
  }
  // Round trip through the forward relation (P8): a(delta) then delta(a).
  const tc::PairProperties p = adhesive_pair();
  const tc::JkrScales js = tc::jkr_scales(kR, p.youngs_modulus, p.work_of_adhesion);
  for (double d : {-0.999, -0.5, 0.0, 1.0, 10.0, 1e4}) {
    const double delta = d * js.delta_c;
    const double a = tc::normal_hertz_jkr(delta, 0.0, kR, p, false).contact_radius;
    EXPECT_NEAR(tc::jkr_overlap(a, kR, p.youngs_modulus, p.work_of_adhesion), delta,
                1e-12 * js.delta_c * (1 + std::abs(d)));
  }
}

TEST(ContactNormal, JkrEquilibriumAtRest) {
  const tc::PairProperties p = adhesive_pair();
  const tc::JkrScales js = tc::jkr_scales(kR, p.youngs_modulus, p.work_of_adhesion);
  const double delta0 = js.a0 * js.a0 / (3 * kR);
  const tc::NormalForce f = tc::normal_hertz_jkr(delta0, 0.0, kR, p, true);
  // F(delta0) = 0 and a = a0, to round-off of the root (1e-12 relative to F_c and a0).
  EXPECT_NEAR(f.force, 0.0, 1e-12 * js.force_c);
  EXPECT_NEAR(f.contact_radius, js.a0, 1e-12 * js.a0);
}

TEST(ContactNormal, JkrFirstTouch) {
  const tc::PairProperties p = adhesive_pair();
  const tc::JkrScales js = tc::jkr_scales(kR, p.youngs_modulus, p.work_of_adhesion);
  const tc::NormalForce f = tc::normal_hertz_jkr(0.0, 0.0, kR, p, true);
  EXPECT_NEAR(f.force, -8.0 / 9.0 * js.force_c, 1e-12 * js.force_c);
  EXPECT_NEAR(f.contact_radius, std::pow(2.0 / 3.0, 2.0 / 3.0) * js.a0, 1e-12 * js.a0);
  // The forward law (P9) at that radius gives the same force (dimensional vs (P12)).
  EXPECT_NEAR(tc::jkr_elastic_force(f.contact_radius, kR, p.youngs_modulus, 0.1), f.force,
              1e-12 * js.force_c);
}

TEST(ContactNormal, QuasiStaticPullOffAndDetachment) {
  // Displacement-controlled separation from delta0 with overlap_rate = 0: the force along
  // the stable branch has its minimum -F_c at a = 0.630 a0 (contact_theory.md), the contact
  // survives down to -delta_c, where F = -(5/9) F_c, and breaks just below.
  const tc::ContactModel model(normal_only());
  const tc::PairProperties p = adhesive_pair(0.1, 1e-6);
  const tc::JkrScales js = tc::jkr_scales(kR, p.youngs_modulus, p.work_of_adhesion);
  const double delta0 = js.a0 * js.a0 / (3 * kR);
  tc::ContactHistory h;
  ASSERT_TRUE(model.evaluate(head_on(delta0), p, h, 1e-7).active);
  const int n = 20000;
  double f_min = 0.0, delta_at_min = 0.0, last_force = 0.0, last_delta = 0.0;
  double first_inactive = 0.0;
  for (int k = 1; k <= n; ++k) {
    const double delta = delta0 - (delta0 + 1.01 * js.delta_c) * k / n;
    const tc::ContactResult r = model.evaluate(head_on(delta), p, h, 1e-7);
    if (!r.active) {
      first_inactive = delta;
      break;
    }
    last_force = r.normal_force;
    last_delta = delta;
    if (r.normal_force < f_min) {
      f_min = r.normal_force;
      delta_at_min = delta;
    }
  }
  // Grid spacing 1.8e-4 delta_c; near its minimum F deviates quadratically, so the sampled
  // minimum is -F_c to ~1e-7; 1e-4 leaves room and is far inside the required 1 %.
  EXPECT_NEAR(f_min, -js.force_c, 1e-4 * js.force_c);
  const double a_min = tc::normal_hertz_jkr(delta_at_min, 0, kR, p, false).contact_radius;
  EXPECT_NEAR(a_min / js.a0, std::pow(0.5, 2.0 / 3.0), 2e-3);  // 0.630 a0
  // Detachment exactly at -delta_c: last active sample >= -delta_c > first inactive one.
  EXPECT_GE(last_delta, -js.delta_c);
  EXPECT_LT(first_inactive, -js.delta_c);
  EXPECT_EQ(h.flags, 0);
  // Near -delta_c, F - F(-delta_c) ~ sqrt(delta + delta_c); the last sample is within one
  // grid step (1.8e-4 delta_c), so F is within ~sqrt(1.8e-4)*|dF/dx| ~ 0.03 F_c of -(5/9) F_c.
  EXPECT_NEAR(last_force, -5.0 / 9.0 * js.force_c, 0.03 * js.force_c);
  // And at the detachment point F = -(5/9) F_c: 1e-12 relative inside it (not exactly at
  // it: the compiler may fold cbrt in a0 to the correctly rounded value while libm's cbrt is
  // within 1 ulp, so the very boundary is ulp-ambiguous). There a/a0 - 6^(-2/3) ~ 1e-6, and
  // so is the force deviation; tolerance 1e-5 F_c.
  tc::ContactHistory hb;
  hb.set(tc::HistoryFlag::bonded, true);
  const tc::ContactResult at_c = model.evaluate(head_on(-js.delta_c * (1 - 1e-12)), p, hb, 1e-7);
  ASSERT_TRUE(at_c.active);
  EXPECT_NEAR(at_c.normal_force, -5.0 / 9.0 * js.force_c, 1e-5 * js.force_c);
  EXPECT_FALSE(model.evaluate(head_on(-js.delta_c * (1 + 1e-12)), p, hb, 1e-7).active);
}

TEST(ContactNormal, JkrHysteresis) {
  const tc::ContactModel model(normal_only());
  const tc::PairProperties p = adhesive_pair();
  const tc::JkrScales js = tc::jkr_scales(kR, p.youngs_modulus, p.work_of_adhesion);
  tc::ContactHistory h;
  // Approaching, never touched: no attraction at -delta_c/2.
  tc::ContactResult r = model.evaluate(head_on(-0.5 * js.delta_c), p, h, 1e-7);
  EXPECT_FALSE(r.active);
  EXPECT_EQ(r.normal_force, 0.0);
  EXPECT_EQ(h.flags, 0);
  // First touch: bonded, attractive -(8/9) F_c.
  r = model.evaluate(head_on(0.0), p, h, 1e-7);
  EXPECT_TRUE(r.active);
  EXPECT_TRUE(h.has(tc::HistoryFlag::bonded));
  EXPECT_NEAR(r.normal_force, -8.0 / 9.0 * js.force_c, 1e-12 * js.force_c);
  EXPECT_NEAR(r.force_i.z, r.normal_force, 1e-20);
  // Receding to the same separation: now attractive (the neck).
  r = model.evaluate(head_on(-0.5 * js.delta_c), p, h, 1e-7);
  EXPECT_TRUE(r.active);
  EXPECT_LT(r.normal_force, -0.5 * js.force_c);
  // Beyond -delta_c: broken, history emptied, and it stays broken at -delta_c/2.
  r = model.evaluate(head_on(-1.01 * js.delta_c), p, h, 1e-7);
  EXPECT_FALSE(r.active);
  EXPECT_EQ(h.flags, 0);
  EXPECT_FALSE(model.evaluate(head_on(-0.5 * js.delta_c), p, h, 1e-7).active);
}

TEST(ContactNormal, BrilliantovTermIsADotTimesDfDa) {
  // (P13): F_d = A a' dF_ea/da with a' = delta'/(d delta/d a). Reference by central finite
  // differences of the forward relations (P8), (P9) in a (step 1e-6 a: truncation ~1e-12,
  // rounding ~1e-10 relative), independent of the simplified form used by the code.
  const double A = 3e-6, rate = -0.4;
  const tc::PairProperties p = adhesive_pair(0.1, A);
  const double E = p.youngs_modulus, W = p.work_of_adhesion;
  const tc::JkrScales js = tc::jkr_scales(kR, E, W);
  for (double d : {-0.9, -0.3, 0.0, 1.0, 5.0, 100.0}) {
    const double delta = d * js.delta_c;
    const tc::NormalForce f = tc::normal_hertz_jkr(delta, rate, kR, p, true);
    const double a = f.contact_radius, h = 1e-6 * a;
    const double dfda =
        (tc::jkr_elastic_force(a + h, kR, E, W) - tc::jkr_elastic_force(a - h, kR, E, W)) / (2 * h);
    const double ddda =
        (tc::jkr_overlap(a + h, kR, E, W) - tc::jkr_overlap(a - h, kR, E, W)) / (2 * h);
    const double expected = A * (rate / ddda) * dfda;
    EXPECT_NEAR(f.dissipative, expected, 1e-7 * std::abs(expected)) << "delta/delta_c " << d;
    EXPECT_NEAR(f.force, f.elastic + f.dissipative, 1e-15 * std::abs(f.force) + 1e-300);
  }
  // Damping slot off: no dissipative part.
  EXPECT_EQ(tc::normal_hertz_jkr(js.delta_c, rate, kR, p, false).dissipative, 0.0);
}

TEST(ContactNormal, VanishingAdhesionTendsToHertz) {
  // JKR with W -> 0 at a fixed overlap: F -> Hertz with a relative correction of order
  // (delta_c/delta)^(1/2)-ish; at W = 1e-12 J/m^2 and delta = 1 um that is below 1e-5.
  tc::PairProperties p = adhesive_pair(1e-12);
  const double delta = 1e-6;
  const double jkr = tc::normal_hertz_jkr(delta, 0.0, kR, p, false).force;
  p.work_of_adhesion = 0.0;
  const double hertz = tc::normal_hertz_jkr(delta, 0.0, kR, p, false).force;
  EXPECT_LT(jkr, hertz);  // adhesion only reduces the repulsion
  EXPECT_NEAR(jkr / hertz, 1.0, 1e-5);
}

// The warm-started root (used in the force loop with the previous step's root) equals the
// cold-start root to round-off for guesses on either side of the root, near and far, and
// the cached-a0 force path equals the uncached one.
TEST(ContactNormal, WarmStartedRootEqualsColdStart) {
  for (double c = -0.5 / tc::kCbrt6 + 1e-9; c < 1e6; c = c < 0 ? c + 0.05 : c * 1.7 + 1e-3) {
    const double cold = tc::jkr_stable_root(c);
    for (double factor : {0.5, 0.9, 0.999, 1.0, 1.001, 1.3, 4.0}) {
      const double warm = tc::jkr_stable_root(c, cold * factor);
      // f(s) = s^4 - 2s/3 = c solved to round-off: the residual is a few ulps of the terms.
      const double f = warm * warm * warm * warm - 2.0 / 3.0 * warm - c;
      const double scale = warm * warm * warm * warm + 2.0 / 3.0 * warm + std::abs(c);
      EXPECT_LE(std::abs(f), 8e-16 * scale) << "c " << c << " factor " << factor;
      // Away from the branch point (f' > 1) the root itself agrees to a few ulps; next to
      // it the root is ill-conditioned (f' -> 0) and only the residual is meaningful.
      if (4.0 * cold * cold * cold - 2.0 / 3.0 > 1.0)
        EXPECT_NEAR(warm, cold, 8e-16 * cold) << "c " << c << " factor " << factor;
    }
  }
}

TEST(ContactNormal, CachedScalesGiveTheSameForce) {
  tc::PairProperties p;
  p.youngs_modulus = 1e7;
  p.work_of_adhesion = 0.05;
  p.dissipative_factor = 1e-5;
  const double r = 5e-4;
  const tc::JkrScales js = tc::jkr_scales(r, p.youngs_modulus, p.work_of_adhesion);
  tc::ContactHistory h;
  for (double delta = -0.99 * js.delta_c; delta < 20 * js.delta_c; delta += 0.37 * js.delta_c) {
    const tc::NormalForce ref = tc::normal_hertz_jkr(delta, 0.1, r, p, true);
    const tc::NormalForce got = tc::normal_hertz_jkr(delta, 0.1, r, p, true, &h);
    // a0 cached once, identical formula otherwise; the root agrees to round-off.
    EXPECT_NEAR(got.force, ref.force, 1e-12 * js.force_c) << delta;
  }
  EXPECT_DOUBLE_EQ(h.jkr_a0, js.a0);
}
