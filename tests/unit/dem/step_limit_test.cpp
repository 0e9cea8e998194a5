/// The DEM time-step estimate (dem/step_limit.hpp): the Hertz contact time against its closed
/// form and against impacts simulated by the DemSystem itself (two spheres, sphere on a plane),
/// the Rayleigh time against the exact Rayleigh wave speed, the JKR impact radius against the
/// work of the contact law, the stability table against the integrators themselves, and the
/// case estimate (speed bound, pairs, radii, rules).
#include "dem/step_limit.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "dem/contact/normal_jkr.hpp"
#include "dem/contact/pair_table.hpp"
#include "dem/dem_settings.hpp"
#include "dem/dem_system.hpp"
#include "dem/integrator.hpp"

namespace tumble::dem {
namespace {

constexpr double kPi = std::numbers::pi;

dem::MaterialParams material(const std::string& name, double youngs, double nu, double rho,
                             double damping = 0) {
  dem::MaterialParams m;
  m.name = name;
  m.youngs_modulus = youngs;
  m.poisson_ratio = nu;
  m.density = rho;
  m.dissipative_factor = damping;
  return m;
}

/// A DEM-only set-up without gravity, friction or rolling (head-on impacts).
dem::DemParams impact_params(double dt, double damping = 0) {
  dem::DemParams p;
  p.materials = {material("glassy", 1e8, 0.3, 2500, damping)};
  p.contact.tangential = dem::TangentialLaw::none;
  p.contact.rolling = dem::RollingLaw::none;
  if (damping == 0) p.contact.damping = dem::NormalDamping::none;
  p.gravity = {0, 0, 0};
  p.domain_min = {-1, -1, -1};
  p.domain_max = {1, 1, 1};
  p.dt = dt;
  return p;
}

double sphere_mass(double r, double rho) { return rho * 4.0 / 3.0 * kPi * r * r * r; }

/// Duration of the contact [s] and rebound speed ratio of the impact simulated by `dem` (two
/// spheres along x, or sphere 0 on the plane z = 0). The duration is measured between the zero
/// crossings of the overlap, each interpolated linearly between the two steps around it (the
/// overlap is smooth there: the Hertz force and hence the curvature vanish at zero overlap).
struct Impact {
  double duration = 0, restitution = 0;
};
Impact simulate(DemSystem& dem, double v, bool wall) {
  const auto overlap = [&] {
    const ParticleSet& s = dem.particles();
    return wall ? s.radius[0] - s.position[0].z
                : s.radius[0] + s.radius[1] - (s.position[1].x - s.position[0].x);
  };
  Impact out;
  double previous = overlap(), t_in = -1;
  for (int k = 0; k < 1'000'000; ++k) {
    dem.step();
    const double now = overlap();
    const double crossing = dem.time() - dem.dt() * now / (now - previous);
    if (t_in < 0 && now > 0) t_in = crossing;
    if (t_in >= 0 && now <= 0) {
      out.duration = crossing - t_in;
      const ParticleSet& s = dem.particles();
      out.restitution = wall ? s.velocity[0].z / v : (s.velocity[1].x - s.velocity[0].x) / v;
      break;
    }
    previous = now;
  }
  EXPECT_GE(t_in, 0);
  return out;
}

TEST(StepLimitHertz, ConstantIsTheCompressionIntegral) {
  // t_H = 2 (delta_max / v) int_0^1 dx / sqrt(1 - x^(5/2)) with the integral (2/5) B(2/5, 1/2),
  // times (15/16)^(2/5) from delta_max = (15 m v^2 / (16 E sqrt R))^(2/5).
  const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  const double two_integral = 2.0 * 0.4 * beta;
  EXPECT_NEAR(two_integral, 2.9432, 1e-4);  // the 2.94 of Johnson (1985), t = 2.94 delta_max / V
  EXPECT_NEAR(kHertzTimeConstant, two_integral * std::pow(15.0 / 16.0, 0.4), 1e-7);
  // Johnson's and LIGGGHTS' rounded 2.87 (4 digits: 2.868 rounds to 2.87).
  EXPECT_NEAR(kHertzTimeConstant, 2.87, 0.005);
}

TEST(StepLimitHertz, ClosedFormAndItsConsistency) {
  const double m = 5.2e-6, r = 5e-4, e = 5.5e7;
  for (double v : {0.01, 0.3, 3.0}) {
    const double t = hertz_contact_time(m, r, e, v);
    EXPECT_NEAR(t, 2.8682657 * std::pow(m * m / (r * e * e * v), 0.2), 1e-12 * t);
    const double d = hertz_max_overlap(m, r, e, v);
    EXPECT_NEAR(t, 2.9432752 * d / v, 1e-7 * t);  // t_H = 2.943 delta_max / v
    // The tangent stiffness at delta_max, k = 2 E sqrt(R delta_max) = (15/8) m v^2 / delta^2,
    // gives omega t_H = sqrt(15/8) 2.9432752 = 4.0303 (the Hertz spring's frequency at its peak).
    const double a = impact_contact_radius(m, r, e, 0.0, v);
    const double omega = std::sqrt(contact_stiffness(a, r, e, 0.0) / m);
    EXPECT_NEAR(omega * t, std::sqrt(15.0 / 8.0) * 2.9432752, 1e-6);
  }
  EXPECT_TRUE(std::isinf(hertz_contact_time(m, r, e, 0.0)));
}

TEST(StepLimitHertz, MatchesTwoSphereImpactInTheDem) {
  // Two spheres approaching at v (each v/2, no gravity): the estimate's speed bound for the
  // pair is 2 x v/2 = v, the impact speed, so its t_H is the duration the DEM must reproduce.
  // dt = t_H / 200 (0.5 % of the duration per step); with the interpolated crossings the
  // measured duration deviates by 5e-8 here and 1.5e-7 for the sphere on a plane (Gear, 5
  // values). Tolerance 1e-5: the integration error at this step, well below the 1e-3 that would
  // show a wrong constant (2.87 vs 2.8683).
  omp_set_num_threads(1);
  const double r = 1e-3, v = 0.5;
  dem::DemParams p = impact_params(1.0);
  ParticleSet ps;
  ps.add(1, {-r - 1e-6, 0, 0}, r, 0, 2500, {0.5 * v, 0, 0});
  ps.add(2, {r + 1e-6, 0, 0}, r, 0, 2500, {-0.5 * v, 0, 0});
  const StepLimit s = estimate_step_limit(p, ps, 0.0);
  ASSERT_EQ(s.pairs.size(), 1u);  // one material, one radius, no walls
  const PairEstimate& e = s.pairs[0];
  EXPECT_DOUBLE_EQ(e.speed, v);
  EXPECT_NEAR(e.mass_eff, 0.5 * sphere_mass(r, 2500), 1e-15);
  EXPECT_DOUBLE_EQ(e.radius_eff, 0.5 * r);
  EXPECT_NEAR(e.youngs_eff, 1e8 / (2 * (1 - 0.09)), 1e-3);
  p.dt = e.hertz_time / 200;
  DemSystem dem(p, ps);
  const Impact sim = simulate(dem, v, false);
  std::printf("two spheres: t_H %.4e s, simulated %.4e s (%+.2e)\n", e.hertz_time, sim.duration,
              sim.duration / e.hertz_time - 1);
  EXPECT_NEAR(sim.duration / e.hertz_time, 1.0, 1e-5);
  EXPECT_NEAR(sim.restitution, 1.0, 1e-3);  // elastic: rebounds with the impact speed
}

TEST(StepLimitHertz, MatchesSphereWallImpactInTheDem) {
  // A sphere falling on a plane of another material at v: the wall pair's speed bound is v.
  // Same resolution and tolerance as the two-sphere impact (the plane's modulus is 2000 times
  // the sphere's: E* is nearly the sphere's E / (1 - nu^2)).
  omp_set_num_threads(1);
  const double r = 2e-3, v = 1.0;
  dem::DemParams p = impact_params(1.0);
  p.materials.push_back(material("steel", 2e11, 0.29, 7800));
  dem::WallParams floor;
  floor.name = "floor";
  floor.kind = dem::WallKind::plane;
  floor.material = "steel";
  floor.point = {0, 0, 0};
  floor.normal = {0, 0, 1};
  p.walls = {floor};
  ParticleSet ps;
  ps.add(1, {0, 0, r + 1e-6}, r, 0, 2500, {0, 0, -v});
  const StepLimit s = estimate_step_limit(p, ps, 0.0);
  ASSERT_EQ(s.pairs.size(), 1u);  // a single particle: no particle pair
  const PairEstimate& e = s.pairs[0];
  EXPECT_TRUE(e.wall);
  EXPECT_DOUBLE_EQ(e.speed, v);
  EXPECT_NEAR(e.youngs_eff, 1.0 / ((1 - 0.09) / 1e8 + (1 - 0.29 * 0.29) / 2e11), 1e-3);
  p.dt = e.hertz_time / 200;
  DemSystem dem(p, ps);
  const Impact sim = simulate(dem, v, true);
  std::printf("sphere on a wall: t_H %.4e s, simulated %.4e s (%+.2e)\n", e.hertz_time,
              sim.duration, sim.duration / e.hertz_time - 1);
  EXPECT_NEAR(sim.duration / e.hertz_time, 1.0, 1e-5);
  EXPECT_NEAR(sim.restitution, 1.0, 1e-3);
}

/// The exact Rayleigh wave speed ratio xi = c_R / c_S: the root in (0, 1) of the Rayleigh
/// equation xi^6 - 8 xi^4 + (24 - 16 k) xi^2 - 16 (1 - k) = 0, k = c_S^2 / c_P^2 =
/// (1 - 2 nu) / (2 (1 - nu)) (Landau & Lifshitz, Theory of Elasticity, section 24).
double rayleigh_speed_ratio(double nu) {
  const double k = (1 - 2 * nu) / (2 * (1 - nu));
  const auto f = [&](double x) {
    const double x2 = x * x;
    return x2 * x2 * x2 - 8 * x2 * x2 + (24 - 16 * k) * x2 - 16 * (1 - k);
  };
  double lo = 0.5, hi = 1.0;  // f(0.5) < 0 < f(1) = 1 for nu in [0, 0.5)
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return lo;
}

TEST(StepLimitRayleigh, MatchesTheRayleighWaveSpeed) {
  // Published value: for nu = 1/4 the Rayleigh wave runs at 0.9194 c_S (Rayleigh 1885; Landau &
  // Lifshitz section 24), exactly sqrt(2 - 2/sqrt(3)).
  EXPECT_NEAR(rayleigh_speed_ratio(0.25), std::sqrt(2 - 2 / std::sqrt(3.0)), 1e-12);
  EXPECT_NEAR(rayleigh_speed_ratio(0.25), 0.9194, 1e-4);
  // t_R = pi R / c_R with the linear fit c_R / c_S = 0.1631 nu + 0.8766: within 0.5 % of the
  // exact ratio over nu = 0 .. 0.49 (measured: 0.3 % at most).
  const double r = 1e-3, rho = 2500, e = 7e10;
  for (double nu : {0.0, 0.1, 0.2, 0.25, 0.3, 0.4, 0.49}) {
    const double cs = std::sqrt(e / (2 * (1 + nu)) / rho);
    const double t = rayleigh_time(r, rho, e, nu);
    EXPECT_NEAR(t, kPi * r / ((0.1631 * nu + 0.8766) * cs), 1e-12 * t);
    EXPECT_NEAR(kPi * r / (t * cs) / rayleigh_speed_ratio(nu), 1.0, 5e-3) << "nu " << nu;
  }
  // Glass (E = 70 GPa, nu = 0.25, rho = 2500 kg/m^3, R = 1 mm): c_S = 3346.6 m/s, t_R = 1.0233 us
  // (1.0257 us with the exact 0.9194 c_S).
  EXPECT_NEAR(rayleigh_time(1e-3, 2500, 7e10, 0.25), 1.0233e-6, 1e-10);
}

TEST(StepLimitJkr, ImpactRadiusBalancesTheWorkOfTheContactLaw) {
  // The JKR impact radius: the work of the contact law's own force from first touch
  // (delta = 0) to the returned a equals the impact energy (1/2) m v^2. Integrated with the
  // trapezoidal rule over the contact radius (delta(a) from (P8)) with 20000 intervals: error
  // ~1e-6 relative, tolerance 1e-4.
  const double m = 5.2e-6, r = 5e-4, e = 1.1e7, w = 0.05;
  contact::PairProperties pp;
  pp.youngs_modulus = e;
  pp.work_of_adhesion = w;
  const contact::JkrScales js = contact::jkr_scales(r, e, w);
  const double kinetic_c = js.force_c * js.delta_c;  // the adhesion energy scale
  for (double ratio : {0.0, 0.1, 1.0, 10.0, 1e4}) {  // (1/2) m v^2 / (F_c delta_c)
    const double v = std::sqrt(2 * ratio * kinetic_c / m);
    const double a_max = impact_contact_radius(m, r, e, w, v);
    const double a_touch = std::pow(2.0 / 3.0, 2.0 / 3.0) * js.a0;  // delta = 0, stable branch
    double work = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double a0 = a_touch + (a_max - a_touch) * i / n;
      const double a1 = a_touch + (a_max - a_touch) * (i + 1) / n;
      const double d0 = contact::jkr_overlap(a0, r, e, w), d1 = contact::jkr_overlap(a1, r, e, w);
      const double f0 = contact::jkr_elastic_force(a0, r, e, w);
      const double f1 = contact::jkr_elastic_force(a1, r, e, w);
      work += 0.5 * (f0 + f1) * (d1 - d0);
    }
    EXPECT_NEAR(work, 0.5 * m * v * v, 1e-4 * kinetic_c + 1e-4 * 0.5 * m * v * v)
        << "ratio " << ratio;
    // The tangent stiffness dF/d delta of the law, by a central difference in a.
    const double h = 1e-6 * a_max;
    const double k_fd =
        (contact::jkr_elastic_force(a_max + h, r, e, w) -
         contact::jkr_elastic_force(a_max - h, r, e, w)) /
        (contact::jkr_overlap(a_max + h, r, e, w) - contact::jkr_overlap(a_max - h, r, e, w));
    EXPECT_NEAR(contact_stiffness(a_max, r, e, w) / k_fd, 1.0, 1e-6) << "ratio " << ratio;
  }
  // Capture from rest: the contact swings to a = 1.157 a0, beyond the equilibrium a0.
  EXPECT_NEAR(impact_contact_radius(m, r, e, w, 0.0) / js.a0, 1.157, 1e-3);
  // Fast impacts approach Hertz: a / a_Hertz - 1 ~ (1/3) (a/a0)^(-3/2).
  const double v_fast = std::sqrt(2 * 1e8 * kinetic_c / m);
  EXPECT_NEAR(impact_contact_radius(m, r, e, w, v_fast) / impact_contact_radius(m, r, e, 0, v_fast),
              1.0, 0.01);
}

/// Growth rate per step (rho - 1) of the integrator on the linear spring-dashpot
/// x'' = -x - 2 zeta x' (omega = 1, so dt = h), with the load taken at the predicted state as
/// DemSystem does; measured over the second half of n steps, or of the steps before the
/// amplitude passes 1e100 (a fast blow-up).
double measured_growth(const dem::IntegratorParams& ip, double h, double zeta, int n) {
  ParticleSet ps;
  ps.add(0, {1, 0, 0}, 1.0, 0, 3.0 / (4.0 * kPi));  // mass 1
  std::unique_ptr<TimeIntegrator> integ = make_integrator(ip);
  const BodyForce body{};
  const auto load = [&] { ps.force[0] = -1.0 * ps.position[0] - 2.0 * zeta * ps.velocity[0]; };
  load();
  integ->start(ps, h, body);
  std::vector<double> amplitude{1.0};
  for (int k = 1; k <= n && amplitude.back() < 1e100; ++k) {
    integ->predict(ps, h);
    load();
    integ->correct(ps, h, body);
    amplitude.push_back(std::hypot(ps.position[0].x, ps.velocity[0].x));
  }
  const std::size_t end = amplitude.size() - 1, mid = end / 2;
  return std::pow(amplitude[end] / amplitude[mid], 1.0 / static_cast<double>(end - mid)) - 1.0;
}

TEST(StepLimitStability, TableMatchesTheIntegrators) {
  // At the tabulated h_crit every integrator grows by at most 1e-3 per step (the table's
  // definition; values rounded down); 15 % above it the growth exceeds 1e-3 (the table is not
  // more than 15 % conservative: rounding < 1 %, the smaller neighbour just below a grid point,
  // the tail h_crit(1)/zeta within 12 % of the true limit at zeta = 2). Not on (0, 0.05): there
  // the 5- and 6-value Gear limits jump from 0.60 at zeta = 0 to 1.07 and 0.76 at zeta = 0.01,
  // and the lookup keeps 0.60 (conservative).
  // The growth is measured over 2000..4000 steps; transients of the non-normal step matrices
  // decay much faster. 5 % slack on 1e-3.
  omp_set_num_threads(1);
  std::vector<dem::IntegratorParams> kinds(4);
  kinds[0].kind = dem::IntegratorKind::velocity_verlet;
  for (int k = 3; k <= 5; ++k) kinds[k - 2].gear_order_translation = k;
  for (const dem::IntegratorParams& ip : kinds) {
    for (double zeta : {0.0, 0.1 - 1e-9, 0.3 - 1e-9, 0.7 - 1e-9, 1.0, 2.0}) {
      const double h = stable_omega_dt(ip, zeta);
      const double at = measured_growth(ip, h, zeta, 4000);
      const double above = measured_growth(ip, 1.15 * h, zeta, 4000);
      std::printf("%s order %d zeta %.2f: h_crit %.4f growth %.2e, at 1.15 h_crit %.2e\n",
                  ip.kind == dem::IntegratorKind::gear ? "gear" : "verlet",
                  ip.gear_order_translation, zeta, h, at, above);
      EXPECT_LT(at, 1.05e-3) << "order " << ip.gear_order_translation << " zeta " << zeta;
      EXPECT_GT(above, 1e-3) << "order " << ip.gear_order_translation << " zeta " << zeta;
    }
  }
  // Lookup: the smaller neighbour; the tail scales as 1/zeta.
  dem::IntegratorParams gear;  // default: 5 values
  EXPECT_DOUBLE_EQ(stable_omega_dt(gear, 0.0), 0.601);
  EXPECT_DOUBLE_EQ(stable_omega_dt(gear, 0.31), 0.378);
  EXPECT_DOUBLE_EQ(stable_omega_dt(gear, 4.0), 0.147 / 4.0);
}

TEST(StepLimitStability, DampedImpactAtAndAboveTheLimit) {
  // A damped head-on impact (Brilliantov A chosen so that the estimate's zeta = A omega / 2 is
  // 0.5 at the peak) through the DemSystem with the default Gear (5 values): at the stability
  // limit dt_s the rebound matches a fine-step reference (dt_s / 20) within 2 % (measured
  // 0.3 %: the linear criterion is conservative for a single impact, the peak stiffness lasts a
  // few steps); at 2.5 dt_s the integrator creates energy (measured: rebound 5.7 times the
  // reference's), the failure the refusal prevents. docs/integrators.md has the full scan.
  omp_set_num_threads(1);
  const double r = 1e-3, v = 1.0;
  ParticleSet ps;
  ps.add(1, {-r - 1e-6, 0, 0}, r, 0, 2500, {0.5 * v, 0, 0});
  ps.add(2, {r + 1e-6, 0, 0}, r, 0, 2500, {-0.5 * v, 0, 0});
  const PairEstimate hertz = estimate_step_limit(impact_params(1.0), ps, 0.0).pairs.at(0);
  dem::DemParams p = impact_params(1.0, 2.0 * 0.5 / hertz.omega);
  const PairEstimate e = estimate_step_limit(p, ps, 0.0).pairs.at(0);
  ASSERT_NEAR(e.damping_ratio, 0.5, 1e-12);
  const auto restitution = [&](double dt) {
    p.dt = dt;
    DemSystem dem(p, ps);
    return simulate(dem, v, false).restitution;
  };
  const double reference = restitution(e.stable_step / 20);
  const double at_limit = restitution(e.stable_step);
  const double above = restitution(2.5 * e.stable_step);
  std::printf("zeta 0.5: e %.4f (dt_s / 20), %.4f (dt_s), %.4f (2.5 dt_s)\n", reference, at_limit,
              above);
  EXPECT_NEAR(at_limit / reference, 1.0, 0.02);
  EXPECT_GT(above / reference, 1.5);
}

dem::DemParams small_case() {
  dem::DemParams p;
  p.materials = {material("glass", 2e7, 0.3, 2500, 1e-5), material("steel", 2e8, 0.3, 7800, 1e-5)};
  dem::WallParams box;
  box.name = "box";
  box.kind = dem::WallKind::box;
  box.material = "steel";
  box.box_min = {0, 0, 0};
  box.box_max = {0.1, 0.1, 0.2};
  p.walls = {box};
  p.domain_min = box.box_min;
  p.domain_max = box.box_max;
  p.dt = 1e-6;
  return p;
}

TEST(StepLimitCase, SpeedBoundPairsAndRadii) {
  dem::DemParams p = small_case();
  p.gravity = {0, -3, -4};  // |b| = 5, tilted: H = (3 * 0.1 + 4 * 0.2) / 5 = 0.22 m
  p.fluid_density = 1000;   // g' = 5 |1 - 1000/2500| = 3 (glass only: steel has no particles)
  p.walls[0].velocity = {0.3, 0, 0.4};  // a conveyor-like surface speed of 0.5 m/s
  ParticleSet ps;
  ps.add(0, {0.05, 0.05, 0.05}, 1e-3, 0, 2500, {0, 0, -0.2});
  ps.add(1, {0.05, 0.05, 0.10}, 2e-3, 0, 2500, {0.1, 0, 0});
  const StepLimit s = estimate_step_limit(p, ps, 0.25);
  EXPECT_DOUBLE_EQ(s.speed.initial, 0.2);
  EXPECT_NEAR(s.speed.height, 0.22, 1e-15);
  EXPECT_NEAR(s.speed.gravity, 3.0, 1e-15);
  EXPECT_NEAR(s.speed.free_fall, std::sqrt(2 * 3.0 * 0.22), 1e-15);
  EXPECT_DOUBLE_EQ(s.speed.fluid, 0.25);
  EXPECT_DOUBLE_EQ(s.speed.wall, 0.5);
  const double vp = s.speed.particle();
  // glass-glass at radii (1, 1), (1, 2), (2, 2) mm; glass-wall at 1 and 2 mm.
  ASSERT_EQ(s.pairs.size(), 5u);
  int walls = 0;
  for (const PairEstimate& e : s.pairs) {
    EXPECT_DOUBLE_EQ(e.speed, e.wall ? vp + 0.5 : 2 * vp);
    walls += e.wall;
  }
  EXPECT_EQ(walls, 2);
  // Among the particle pairs the smallest spheres meet fastest (t_H ~ R at equal density),
  // against the wall the smaller sphere; the overall minimum is the smaller of the two.
  const PairEstimate* pair = nullptr;
  const PairEstimate* wall = nullptr;
  for (const PairEstimate& e : s.pairs) {
    const PairEstimate*& best = e.wall ? wall : pair;
    if (!best || e.hertz_time < best->hertz_time) best = &e;
  }
  ASSERT_TRUE(pair && wall);
  EXPECT_DOUBLE_EQ(pair->radius_i, 1e-3);
  EXPECT_DOUBLE_EQ(pair->radius_j, 1e-3);
  EXPECT_DOUBLE_EQ(wall->radius_i, 1e-3);
  const PairEstimate& fast = s.pairs[static_cast<std::size_t>(s.shortest_contact)];
  EXPECT_DOUBLE_EQ(fast.hertz_time, std::min(pair->hertz_time, wall->hertz_time));
  // Damping ratio zeta = A omega / 2 with the pair's A (the mean, here 1e-5 s).
  EXPECT_NEAR(fast.damping_ratio, 0.5 * 1e-5 * fast.omega, 1e-12);
  ASSERT_EQ(s.rayleigh.size(), 1u);  // only glass has particles
  EXPECT_DOUBLE_EQ(s.rayleigh[0].radius, 1e-3);
  EXPECT_DOUBLE_EQ(s.rayleigh_time(), rayleigh_time(1e-3, 2500, 2e7, 0.3));
}

TEST(StepLimitCase, RulesWarnAndRefuse) {
  dem::DemParams p = small_case();
  ParticleSet ps;
  ps.add(0, {0.05, 0.05, 0.05}, 1e-3, 0, 2500);
  ps.add(1, {0.05, 0.05, 0.10}, 1e-3, 0, 2500);
  StepLimit s = estimate_step_limit(p, ps, 0.0);
  const double quiet = s.largest_quiet_step();
  EXPECT_GT(quiet, 0);
  s.dt = 0.99 * quiet;
  EXPECT_TRUE(s.warnings().empty());
  EXPECT_FALSE(s.refused());
  EXPECT_EQ(s.refusal(), "");
  s.dt = 0.99 * s.stable_step();
  EXPECT_FALSE(s.refused());
  EXPECT_FALSE(s.warnings().empty());
  s.dt = 1.01 * s.stable_step();
  EXPECT_TRUE(s.refused());
  EXPECT_NE(s.refusal().find("stability limit"), std::string::npos) << s.refusal();
  EXPECT_NE(s.refusal().find("glass-glass"), std::string::npos) << s.refusal();
  // Without a normal law nothing collides; without motion there is no contact time but the
  // Rayleigh time still bounds the step.
  p.contact.normal = dem::NormalLaw::none;
  s = estimate_step_limit(p, ps, 0.0);
  EXPECT_TRUE(s.pairs.empty());
  EXPECT_TRUE(s.rayleigh.empty());
  s.dt = 1.0;
  EXPECT_FALSE(s.refused());
  p = small_case();
  p.gravity = {0, 0, 0};
  s = estimate_step_limit(p, ps, 0.0);
  EXPECT_TRUE(std::isinf(s.hertz_time()));
  EXPECT_TRUE(std::isinf(s.stable_step()));
  s.dt = 1.01 * s.rayleigh_time();
  EXPECT_TRUE(s.refused());
  EXPECT_NE(s.refusal().find("Rayleigh time"), std::string::npos) << s.refusal();
}

}  // namespace
}  // namespace tumble::dem
