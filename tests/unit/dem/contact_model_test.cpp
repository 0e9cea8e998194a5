/// ContactModel slots and PairTable combination rules: invalid slot combinations rejected,
/// slots switch off, a lost contact clears its history, describe() names every slot; the
/// effective modulus, means and the adhesion lookup of PairTable against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "dem/contact/contact_model.hpp"
#include "dem/contact/pair_table.hpp"

namespace tc = tumble::dem::contact;
namespace dem = tumble::dem;
using tumble::core::Vec3;

namespace {

dem::ContactModelParams slots(dem::NormalLaw n, dem::NormalDamping d, dem::TangentialLaw t,
                              dem::RollingLaw r) {
  dem::ContactModelParams p;
  p.normal = n;
  p.damping = d;
  p.tangential = t;
  p.rolling = r;
  return p;
}

tc::PairProperties full_pair() {
  tc::PairProperties p;
  p.youngs_modulus = 1e8;
  p.dissipative_factor = 1e-6;
  p.friction_static = 0.5;
  p.friction_dynamic = 0.4;
  p.tangential_stiffness = 1e3;
  p.tangential_damping = 0.1;
  p.rolling_stiffness = 1e-4;
  p.rolling_damping = 1e-6;
  p.rolling_critical_torque = 1e-4;
  return p;
}

tc::ContactGeometry sliding_rolling(double delta) {
  tc::ContactGeometry g;
  g.normal = {0, 0, 1};
  g.overlap = delta;
  g.overlap_rate = 0.01;
  g.radius_i = 1e-3;
  g.inv_radius_j = 1e3;
  g.radius_eff = 0.5e-3;
  g.velocity_slip = {0.1, 0, 0};
  g.omega_rel = {0, 50, 0};
  g.complete();
  return g;
}

dem::MaterialParams material(const std::string& name, double e, double nu, double scale) {
  dem::MaterialParams m;
  m.name = name;
  m.youngs_modulus = e;
  m.poisson_ratio = nu;
  m.density = 2500;
  m.friction_static = 0.6 * scale;
  m.friction_dynamic = 0.5 * scale;
  m.tangential_stiffness = 1e4 * scale;
  m.tangential_damping = 1 * scale;
  m.rolling_stiffness = 1e-3 * scale;
  m.rolling_damping = 1e-6 * scale;
  m.rolling_critical_torque = 1e-5 * scale;
  m.dissipative_factor = 1e-7 * scale;
  return m;
}

}  // namespace

TEST(ContactModel, RejectsSlotsWithoutANormalLaw) {
  using dem::NormalLaw, dem::NormalDamping, dem::TangentialLaw, dem::RollingLaw;
  EXPECT_THROW(tc::ContactModel(slots(NormalLaw::none, NormalDamping::none,
                                      TangentialLaw::spring_coulomb, RollingLaw::none)),
               tumble::core::Error);
  EXPECT_THROW(tc::ContactModel(slots(NormalLaw::none, NormalDamping::none, TangentialLaw::none,
                                      RollingLaw::spring_slider)),
               tumble::core::Error);
  EXPECT_THROW(tc::ContactModel(slots(NormalLaw::none, NormalDamping::brilliantov,
                                      TangentialLaw::none, RollingLaw::none)),
               tumble::core::Error);
  EXPECT_NO_THROW(tc::ContactModel(
      slots(NormalLaw::none, NormalDamping::none, TangentialLaw::none, RollingLaw::none)));
  EXPECT_NO_THROW(tc::ContactModel(dem::ContactModelParams{}));
}

TEST(ContactModel, SlotsSwitchOff) {
  using dem::NormalLaw, dem::NormalDamping, dem::TangentialLaw, dem::RollingLaw;
  const tc::PairProperties p = full_pair();
  const tc::ContactGeometry g = sliding_rolling(1e-6);
  tc::ContactHistory h1, h2, h3, h4;
  const auto all = tc::ContactModel(dem::ContactModelParams{}).evaluate(g, p, h1, 1e-6);
  const auto no_roll = tc::ContactModel(slots(NormalLaw::hertz_jkr, NormalDamping::brilliantov,
                                              TangentialLaw::spring_coulomb, RollingLaw::none))
                           .evaluate(g, p, h2, 1e-6);
  const auto elastic = tc::ContactModel(slots(NormalLaw::hertz_jkr, NormalDamping::none,
                                              TangentialLaw::none, RollingLaw::none))
                           .evaluate(g, p, h3, 1e-6);
  const auto nothing = tc::ContactModel(slots(NormalLaw::none, NormalDamping::none,
                                              TangentialLaw::none, RollingLaw::none))
                           .evaluate(g, p, h4, 1e-6);
  // Hertz elastic: (4/3) E sqrt(R) delta^(3/2) = 2.981e-3 N; the dashpot adds to it.
  const double hertz = 4.0 / 3.0 * 1e8 * std::sqrt(0.5e-3) * std::pow(1e-6, 1.5);
  EXPECT_NEAR(elastic.normal_force, hertz, 1e-14 * hertz);
  EXPECT_GT(all.normal_force, hertz);
  EXPECT_EQ(elastic.force_i.x, 0.0);
  EXPECT_EQ(elastic.torque_i, Vec3{});
  // Friction on: force in -x; rolling on: extra torque, which is all that distinguishes them.
  EXPECT_LT(no_roll.force_i.x, 0.0);
  EXPECT_EQ(all.force_i, no_roll.force_i);
  EXPECT_NE(all.torque_i, no_roll.torque_i);
  EXPECT_EQ(h2.rolling_spring, Vec3{});
  EXPECT_FALSE(nothing.active);
  // describe() lists every slot with its state.
  const std::string d = tc::ContactModel(dem::ContactModelParams{}).describe();
  for (const char* key : {"hertz_jkr", "brilliantov", "spring_coulomb", "spring_slider"}) {
    EXPECT_NE(d.find(key), std::string::npos) << key;
  }
}

TEST(ContactModel, LostContactClearsHistory) {
  const tc::ContactModel model{dem::ContactModelParams{}};
  const tc::PairProperties p = full_pair();  // W = 0: the contact ends at delta < 0
  tc::ContactHistory h;
  for (int k = 0; k < 10; ++k) model.evaluate(sliding_rolling(1e-6), p, h, 1e-6);
  EXPECT_NE(h.tangential_spring, Vec3{});
  EXPECT_NE(h.rolling_spring, Vec3{});
  EXPECT_TRUE(h.has(tc::HistoryFlag::bonded));
  const tc::ContactResult r = model.evaluate(sliding_rolling(-1e-9), p, h, 1e-6);
  EXPECT_FALSE(r.active);
  EXPECT_EQ(r.force_i, Vec3{});
  EXPECT_EQ(r.torque_i, Vec3{});
  EXPECT_EQ(r.torque_j, Vec3{});
  EXPECT_EQ(h.tangential_spring, Vec3{});
  EXPECT_EQ(h.rolling_spring, Vec3{});
  EXPECT_EQ(h.flags, 0);
}

TEST(PairTable, CombinationRules) {
  // E_a = 1e9, nu_a = 0.25; E_b = 2e9, nu_b = 0.5 - 0.2 = 0.3:
  // 1/E = 0.9375e-9 + 0.455e-9 = 1.3925e-9 -> E = 7.18132854578e8 Pa.
  const std::vector<dem::MaterialParams> mats{material("glass", 1e9, 0.25, 1.0),
                                              material("steel", 2e9, 0.3, 3.0)};
  const tc::PairTable table(mats, {});
  const tc::PairProperties& ab = table.particle_pair(0, 1);
  EXPECT_NEAR(ab.youngs_modulus, 1.0 / 1.3925e-9, 1e-6);
  // Means of the two materials: scale 1 and 3 -> mean scale 2.
  EXPECT_DOUBLE_EQ(ab.friction_static, 1.2);
  EXPECT_DOUBLE_EQ(ab.friction_dynamic, 1.0);
  EXPECT_DOUBLE_EQ(ab.tangential_stiffness, 2e4);
  EXPECT_DOUBLE_EQ(ab.tangential_damping, 2.0);
  EXPECT_DOUBLE_EQ(ab.rolling_stiffness, 2e-3);
  EXPECT_DOUBLE_EQ(ab.rolling_damping, 2e-6);
  EXPECT_DOUBLE_EQ(ab.rolling_critical_torque, 2e-5);
  EXPECT_DOUBLE_EQ(ab.dissipative_factor, 2e-7);
  EXPECT_EQ(ab.work_of_adhesion, 0.0);
  // Symmetric; a material with itself keeps its own values, E = E_a / (2 (1 - nu_a^2)).
  EXPECT_EQ(table.particle_pair(1, 0).youngs_modulus, ab.youngs_modulus);
  EXPECT_NEAR(table.particle_pair(0, 0).youngs_modulus, 1e9 / 1.875, 1e-6);
  EXPECT_DOUBLE_EQ(table.particle_pair(0, 0).friction_static, 0.6);
  // Wall pairs use the same rule plus the wall's W.
  const tc::PairProperties w = table.wall_pair(0, 1, 0.25);
  EXPECT_EQ(w.youngs_modulus, ab.youngs_modulus);
  EXPECT_EQ(w.friction_static, ab.friction_static);
  EXPECT_EQ(w.work_of_adhesion, 0.25);
}

TEST(PairTable, AdhesionByNameSymmetric) {
  const std::vector<dem::MaterialParams> mats{
      material("a", 1e9, 0.3, 1.0), material("b", 1e9, 0.3, 1.0), material("c", 1e9, 0.3, 1.0)};
  std::vector<dem::AdhesionParams> ad(2);
  ad[0] = {"b", "a", 0.05};
  ad[1] = {"c", "c", 0.2};
  const tc::PairTable table(mats, ad);
  EXPECT_EQ(table.particle_pair(0, 1).work_of_adhesion, 0.05);
  EXPECT_EQ(table.particle_pair(1, 0).work_of_adhesion, 0.05);
  EXPECT_EQ(table.particle_pair(2, 2).work_of_adhesion, 0.2);
  EXPECT_EQ(table.particle_pair(0, 0).work_of_adhesion, 0.0);  // absent -> 0
  EXPECT_EQ(table.particle_pair(0, 2).work_of_adhesion, 0.0);
  EXPECT_EQ(table.material_index("c"), 2);
  EXPECT_EQ(table.material_index("d"), -1);
  // Unknown name, negative W, conflicting duplicates, bad modulus: errors.
  EXPECT_THROW(tc::PairTable(mats, {{"a", "z", 0.1}}), tumble::core::Error);
  EXPECT_THROW(tc::PairTable(mats, {{"a", "b", -0.1}}), tumble::core::Error);
  EXPECT_THROW(tc::PairTable(mats, {{"a", "b", 0.1}, {"b", "a", 0.2}}), tumble::core::Error);
  EXPECT_NO_THROW(tc::PairTable(mats, {{"a", "b", 0.1}, {"b", "a", 0.1}}));
  std::vector<dem::MaterialParams> bad = mats;
  bad[1].youngs_modulus = 0.0;
  EXPECT_THROW(tc::PairTable(bad, {}), tumble::core::Error);
}
