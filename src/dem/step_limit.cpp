/// StepLimit: closed forms, the integrators' stability table and the case estimate
/// (see step_limit.hpp and docs/integrators.md, "Time-step limit").
#include "dem/step_limit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "dem/contact/normal_jkr.hpp"
#include "dem/contact/pair_table.hpp"

namespace tumble::dem {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// h_crit(zeta) at zeta = 0, 0.05, ..., 1: the largest omega dt with spectral radius <= 1 + 1e-3
/// of the step matrix for x'' = -omega^2 x - 2 zeta omega x' (velocity-dependent load at the
/// predicted velocity: Gear's r_1 / dt, Verlet's half-step velocity), rounded down to 3 digits.
/// Computed from the step matrices with the coefficients of gear_integrator.hpp; checked
/// against the integrators themselves in tests/unit/dem/step_limit_test.cpp. At zeta = 0 the
/// 5- and 6-value Gear methods let the energy grow slowly already for small h (rho - 1 = 2e-6
/// at h = 0.2, docs/integrators.md); 1e-3 per step is 1 % over a contact of ten steps.
constexpr std::size_t kZetaCount = 21;
constexpr double kZetaStep = 0.05;
constexpr std::array<double, kZetaCount> kVerlet = {2.0,  1.9,  1.81,  1.72,  1.63,  1.56,  1.48,
                                                    1.41, 1.35, 1.29,  1.23,  1.18,  1.13,  1.08,
                                                    1.04, 1.0,  0.961, 0.925, 0.891, 0.858, 0.828};
constexpr std::array<double, kZetaCount> kGear3 = {1.41,  1.24,  1.09,  0.967, 0.86,  0.769, 0.692,
                                                   0.626, 0.571, 0.523, 0.482, 0.446, 0.415, 0.388,
                                                   0.364, 0.342, 0.323, 0.306, 0.29,  0.276, 0.263};
constexpr std::array<double, kZetaCount> kGear4 = {0.601, 0.921, 0.771, 0.653, 0.559, 0.485, 0.426,
                                                   0.378, 0.34,  0.308, 0.281, 0.258, 0.238, 0.221,
                                                   0.207, 0.194, 0.182, 0.172, 0.163, 0.155, 0.147};
constexpr std::array<double, kZetaCount> kGear5 = {
    0.61,  0.627, 0.499, 0.405, 0.336, 0.285, 0.246,  0.216,  0.192,  0.173, 0.157,
    0.143, 0.132, 0.122, 0.114, 0.107, 0.1,   0.0949, 0.0897, 0.0851, 0.0809};

const std::array<double, kZetaCount>& stability_table(const IntegratorParams& p) {
  if (p.kind == IntegratorKind::velocity_verlet) return kVerlet;
  switch (p.gear_order_translation) {
    case 3:
      return kGear3;
    case 4:
      return kGear4;
    case 5:
      return kGear5;
    default:
      break;
  }
  throw core::Error(fmt::format("step limit: no stability table for a Gear order {} (3..5)",
                                p.gear_order_translation));
}

std::string integrator_name(const IntegratorParams& p) {
  if (p.kind == IntegratorKind::velocity_verlet) return "velocity Verlet integrator";
  return fmt::format("Gear integrator ({} values)", p.gear_order_translation + 1);
}

/// P(x) with int F d delta = F_c delta_c 6^(1/3) (P(x) - P(x0)) on the JKR stable branch,
/// x = a / a0 (from (P11), (P12): F / F_c = 4 x^3 - 4 x^(3/2),
/// d delta / dx = delta_c 6^(1/3) (4 x - (2/3) x^(-1/2))).
double jkr_work_polynomial(double x) {
  return 3.2 * std::pow(x, 5) - (16.0 / 3.0) * std::pow(x, 3.5) + (4.0 / 3.0) * x * x;
}

struct MaterialUse {
  long count = 0;
  double r_min = kInf, r_max = 0;
};

}  // namespace

double hertz_contact_time(double mass_eff, double radius_eff, double youngs_eff, double speed) {
  if (!(speed > 0)) return kInf;
  return kHertzTimeConstant *
         std::pow(mass_eff * mass_eff / (radius_eff * youngs_eff * youngs_eff * speed), 0.2);
}

double hertz_max_overlap(double mass_eff, double radius_eff, double youngs_eff, double speed) {
  return std::pow(15.0 * mass_eff * speed * speed / (16.0 * youngs_eff * std::sqrt(radius_eff)),
                  0.4);
}

double impact_contact_radius(double mass_eff, double radius_eff, double youngs_eff,
                             double work_of_adhesion, double speed) {
  if (!(work_of_adhesion > 0))
    return std::sqrt(radius_eff * hertz_max_overlap(mass_eff, radius_eff, youngs_eff, speed));
  const contact::JkrScales js = contact::jkr_scales(radius_eff, youngs_eff, work_of_adhesion);
  // (1/2) m v^2 = F_c delta_c 6^(1/3) (P(x) - P(x0)) with x0 = (2/3)^(2/3) at first touch; the
  // right side falls to its minimum at x = 1 (a = a0, F = 0) and then grows monotonically.
  const double target =
      0.5 * mass_eff * speed * speed / (js.force_c * js.delta_c * contact::kCbrt6) +
      jkr_work_polynomial(std::pow(2.0 / 3.0, 2.0 / 3.0));
  double lo = 1.0, hi = 2.0;
  while (jkr_work_polynomial(hi) < target) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (jkr_work_polynomial(mid) < target ? lo : hi) = mid;
  }
  return hi * js.a0;
}

double contact_stiffness(double contact_radius, double radius_eff, double youngs_eff,
                         double work_of_adhesion) {
  const double hertz = 2.0 * youngs_eff * contact_radius;
  if (!(work_of_adhesion > 0)) return hertz;
  const double a0 = contact::jkr_scales(radius_eff, youngs_eff, work_of_adhesion).a0;
  const double eta = 1.0 / (6.0 * std::pow(contact_radius / a0, 1.5));
  return hertz * (1.0 - 3.0 * eta) / (1.0 - eta);
}

double rayleigh_time(double radius, double density, double youngs, double poisson) {
  const double shear = youngs / (2.0 * (1.0 + poisson));
  return std::numbers::pi * radius * std::sqrt(density / shear) / (0.1631 * poisson + 0.8766);
}

double stable_omega_dt(const IntegratorParams& integrator, double damping_ratio) {
  const std::array<double, kZetaCount>& h = stability_table(integrator);
  const double z = std::max(damping_ratio, 0.0);
  const double z_last = kZetaStep * static_cast<double>(kZetaCount - 1);
  if (z >= z_last) return h.back() * z_last / z;
  const auto i = static_cast<std::size_t>(z / kZetaStep);
  return std::min(h[i], h[i + 1]);
}

StepLimit estimate_step_limit(const DemParams& dem, const ParticleSet& particles,
                              double fluid_speed) {
  StepLimit out;
  out.dt = dem.dt;
  out.integrator = integrator_name(dem.integrator);
  const std::size_t nm = dem.materials.size();
  std::vector<MaterialUse> use(nm);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    MaterialUse& u = use.at(static_cast<std::size_t>(particles.material[i]));
    ++u.count;
    u.r_min = std::min(u.r_min, particles.radius[i]);
    u.r_max = std::max(u.r_max, particles.radius[i]);
    out.speed.initial = std::max(out.speed.initial, norm(particles.velocity[i]));
  }

  // Speed bound.
  const double g = norm(dem.gravity);
  if (g > 0) {
    const Vec3 extent = dem.domain_max - dem.domain_min;
    out.speed.height = (std::abs(dem.gravity.x) * extent.x + std::abs(dem.gravity.y) * extent.y +
                        std::abs(dem.gravity.z) * extent.z) /
                       g;
    double reduction = 0;
    for (std::size_t m = 0; m < nm; ++m)
      if (use[m].count > 0)
        reduction =
            std::max(reduction, std::abs(1.0 - dem.fluid_density / dem.materials[m].density));
    out.speed.gravity = g * reduction;
    out.speed.free_fall = std::sqrt(2.0 * out.speed.gravity * out.speed.height);
  }
  out.speed.fluid = std::max(fluid_speed, 0.0);
  for (const WallParams& w : dem.walls) out.speed.wall = std::max(out.speed.wall, norm(w.velocity));
  if (dem.contact.normal == NormalLaw::none) return out;

  const contact::PairTable table(dem.materials, dem.adhesion);
  const bool damping = dem.contact.damping == NormalDamping::brilliantov;
  const double v_particle = out.speed.particle();
  const auto mass = [&](std::size_t m, double r) {
    return dem.materials[m].density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  };
  const auto add = [&](std::string name, bool wall, double ri, double rj, double mi, double mj,
                       const contact::PairProperties& pp, double v) {
    PairEstimate e;
    e.name = std::move(name);
    e.wall = wall;
    e.radius_i = ri;
    e.radius_j = rj;
    e.mass_eff = wall ? mi : mi * mj / (mi + mj);
    e.radius_eff = wall ? ri : ri * rj / (ri + rj);
    e.youngs_eff = pp.youngs_modulus;
    e.speed = v;
    e.hertz_time = hertz_contact_time(e.mass_eff, e.radius_eff, e.youngs_eff, v);
    e.max_overlap = hertz_max_overlap(e.mass_eff, e.radius_eff, e.youngs_eff, v);
    const double a =
        v > 0 || pp.work_of_adhesion > 0
            ? impact_contact_radius(e.mass_eff, e.radius_eff, e.youngs_eff, pp.work_of_adhesion, v)
            : 0.0;
    const double k =
        a > 0 ? contact_stiffness(a, e.radius_eff, e.youngs_eff, pp.work_of_adhesion) : 0.0;
    e.omega = std::sqrt(k / e.mass_eff);
    e.damping_ratio = damping ? 0.5 * pp.dissipative_factor * e.omega : 0.0;
    e.omega_dt_limit = stable_omega_dt(dem.integrator, e.damping_ratio);
    e.stable_step = e.omega > 0 ? e.omega_dt_limit / e.omega : kInf;
    out.pairs.push_back(std::move(e));
  };

  for (std::size_t a = 0; a < nm; ++a) {
    if (use[a].count == 0) continue;
    const std::array<double, 2> ra = {use[a].r_min, use[a].r_max};
    for (std::size_t b = a; b < nm; ++b) {
      if (use[b].count == 0 || (a == b && use[a].count < 2)) continue;
      const std::array<double, 2> rb = {use[b].r_min, use[b].r_max};
      const contact::PairProperties& pp =
          table.particle_pair(static_cast<int>(a), static_cast<int>(b));
      // t_H is unimodal in each radius: its minimum over the ranges is at a corner.
      for (std::size_t p = 0; p < 2; ++p)
        for (std::size_t q = 0; q < 2; ++q) {
          if ((p == 1 && ra[1] == ra[0]) || (q == 1 && rb[1] == rb[0])) continue;
          if (a == b && p == 1 && q == 0) continue;  // the same pair as (0, 1)
          add(dem.materials[a].name + "-" + dem.materials[b].name, false, ra[p], rb[q],
              mass(a, ra[p]), mass(b, rb[q]), pp, 2.0 * v_particle);
        }
    }
    for (const WallParams& w : dem.walls) {
      const int mw = table.material_index(w.material);
      if (mw < 0)
        throw core::Error("step limit: wall '" + w.name + "' has an unknown material '" +
                          w.material + "'");
      const contact::PairProperties pp =
          table.wall_pair(static_cast<int>(a), mw, w.work_of_adhesion);
      for (std::size_t p = 0; p < 2; ++p) {
        if (p == 1 && ra[1] == ra[0]) continue;
        add(dem.materials[a].name + "-wall '" + w.name + "'", true, ra[p], 0.0, mass(a, ra[p]), 0.0,
            pp, v_particle + norm(w.velocity));
      }
    }
    const MaterialParams& m = dem.materials[a];
    out.rayleigh.push_back(
        {m.name, use[a].r_min,
         rayleigh_time(use[a].r_min, m.density, m.youngs_modulus, m.poisson_ratio)});
  }

  for (std::size_t i = 0; i < out.pairs.size(); ++i) {
    const auto k = static_cast<int>(i);
    if (out.pairs[i].hertz_time < out.hertz_time()) out.shortest_contact = k;
    if (out.pairs[i].stable_step < out.stable_step()) out.least_stable = k;
  }
  for (std::size_t i = 0; i < out.rayleigh.size(); ++i)
    if (out.rayleigh[i].time < out.rayleigh_time()) out.shortest_rayleigh = static_cast<int>(i);
  return out;
}

namespace {

std::string pair_text(const PairEstimate& p) {
  const std::string radii = p.wall
                                ? fmt::format("R = {:.3g} m", p.radius_i)
                                : fmt::format("R = {:.3g} m and {:.3g} m", p.radius_i, p.radius_j);
  return fmt::format("the {} contact ({}, impact at {:.3g} m/s)", p.name, radii, p.speed);
}

}  // namespace

double StepLimit::largest_quiet_step() const {
  return std::min({hertz_time() / kHertzStepsWarn, kRayleighWarn * rayleigh_time(),
                   kStabilityWarn * stable_step()});
}

std::string StepLimit::refusal() const {
  std::string why;
  if (dt > stable_step()) {
    const PairEstimate& p = pairs[static_cast<std::size_t>(least_stable)];
    why = fmt::format(
        "the DEM step {:g} s is above the stability limit {:.3g} s of the {} for {}: "
        "omega dt = {:.3g} > {:.3g} at damping ratio {:.2f}",
        dt, p.stable_step, integrator, pair_text(p), p.omega * dt, p.omega_dt_limit,
        p.damping_ratio);
  }
  if (dt > rayleigh_time()) {
    const RayleighEstimate& r = rayleigh[static_cast<std::size_t>(shortest_rayleigh)];
    why += fmt::format(
        "{}the DEM step {:g} s is above the Rayleigh time {:.3g} s of material "
        "'{}' (R = {:.3g} m)",
        why.empty() ? "" : "; ", dt, r.time, r.material, r.radius);
  }
  if (why.empty()) return why;
  return why + fmt::format(
                   "; the speed bound is {:.3g} m/s per particle; steps up to {:.3g} s "
                   "raise no warning (docs/integrators.md, \"Time-step limit\")",
                   speed.particle(), largest_quiet_step());
}

std::vector<std::string> StepLimit::warnings() const {
  std::vector<std::string> out;
  if (dt > hertz_time() / kHertzStepsWarn) {
    const PairEstimate& p = pairs[static_cast<std::size_t>(shortest_contact)];
    out.push_back(fmt::format(
        "the DEM step {:g} s resolves the Hertz contact time {:.3g} s of {} with {:.1f} steps "
        "(fewer than {:g})",
        dt, p.hertz_time, pair_text(p), p.hertz_time / dt, kHertzStepsWarn));
  }
  if (dt > kRayleighWarn * rayleigh_time()) {
    const RayleighEstimate& r = rayleigh[static_cast<std::size_t>(shortest_rayleigh)];
    out.push_back(
        fmt::format("the DEM step {:g} s is {:.1f} % of the Rayleigh time {:.3g} s of "
                    "material '{}' (R = {:.3g} m; above {:g} %)",
                    dt, 100.0 * dt / r.time, r.time, r.material, r.radius, 100.0 * kRayleighWarn));
  }
  if (dt > kStabilityWarn * stable_step()) {
    const PairEstimate& p = pairs[static_cast<std::size_t>(least_stable)];
    out.push_back(fmt::format(
        "the DEM step {:g} s is {:.2f} of the stability limit {:.3g} s of "
        "the {} for {} (above {:g})",
        dt, dt / p.stable_step, p.stable_step, integrator, pair_text(p), kStabilityWarn));
  }
  return out;
}

}  // namespace tumble::dem
