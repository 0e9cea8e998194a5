/// The DEM time-step check (see dem_step_check.hpp).
#include "app/dem_step_check.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.hpp"
#include "core/log.hpp"
#include "dem/particle_init.hpp"
#include "dem/step_limit.hpp"

namespace tumble::app {

double fluid_velocity_scale(const config::CaseParams& p) {
  if (!p.coupled()) return 0.0;
  double u = 0;
  for (const config::FluidBoundaryParams& b : p.fluid->boundaries) {
    switch (b.type) {
      case config::FluidBoundaryType::moving_wall:
        u = std::max(u, norm(b.velocity));
        break;
      case config::FluidBoundaryType::inflow:
        u = std::max(u, b.profile == config::InflowProfile::constant ? norm(b.velocity) : b.u_max);
        break;
      default:
        break;
    }
  }
  return u;
}

DemStepCheck check_dem_step(const config::CaseParams& p) {
  DemStepCheck out;
  if (!p.has_dem) return out;
  const dem::StepLimit s = dem::estimate_step_limit(p.dem, dem::make_initial_particles(p.dem, p),
                                                    fluid_velocity_scale(p));
  const int line = p.line_of("dem.dt");
  if (s.refused()) throw core::InputError(p.source_file, line, "dem.dt", s.refusal());
  const std::string where = line > 0 ? fmt::format("{}:{}", p.source_file, line) : p.source_file;
  for (const std::string& w : s.warnings()) core::log_warning("{}: key 'dem.dt': {}", where, w);

  const dem::SpeedBound& v = s.speed;
  std::string& r = out.report;
  r = fmt::format(
      "  dem step: dt = {:g} s against the contact time scales (docs/integrators.md, "
      "\"Time-step limit\")\n",
      s.dt);
  double v_pairs = 0, v_walls = 0;
  for (const dem::PairEstimate& e : s.pairs) {
    double& largest = e.wall ? v_walls : v_pairs;
    largest = std::max(largest, e.speed);
  }
  std::string relative;
  if (v_pairs > 0) relative += fmt::format("two particles {:.3g} m/s", v_pairs);
  if (v_walls > 0)
    relative +=
        fmt::format("{}a particle and a wall {:.3g} m/s", relative.empty() ? "" : ", ", v_walls);
  r += fmt::format(
      "    speed bound {:.3g} m/s = initial {:.3g} + free fall {:.3g} (H = {:.3g} m, "
      "g' = {:.3g} m/s^2) + fluid {:.3g} + walls {:.3g}{}\n",
      v.particle(), v.initial, v.free_fall, v.height, v.gravity, v.fluid, v.wall,
      relative.empty() ? std::string() : "; relative: " + relative);
  if (s.pairs.empty()) {
    r += "    no contacts (no normal contact law, or nothing can collide)\n";
  } else if (s.shortest_contact < 0) {
    r += "    Hertz contact time: none (nothing moves: the speed bound is 0)\n";
  } else {
    const dem::PairEstimate& h = s.pairs[static_cast<std::size_t>(s.shortest_contact)];
    r += fmt::format(
        "    Hertz contact time t_H = {:.3g} s ({}, R = {:.3g}{} m, v = {:.3g} m/s, "
        "delta_max = {:.3g} m): dt = t_H / {:.1f} (warn below {:g} steps)\n",
        h.hertz_time, h.name, h.radius_i,
        h.wall ? std::string() : fmt::format(" and {:.3g}", h.radius_j), h.speed, h.max_overlap,
        h.hertz_time / s.dt, dem::kHertzStepsWarn);
  }
  if (s.least_stable >= 0) {
    const dem::PairEstimate& q = s.pairs[static_cast<std::size_t>(s.least_stable)];
    r += fmt::format(
        "    stability limit dt_s = {:.3g} s ({}: omega = {:.3g} 1/s, damping ratio "
        "{:.2f}, {} stable for omega dt < {:.3g}): dt = {:.3f} dt_s (warn above "
        "{:g}, refuse above 1)\n",
        q.stable_step, q.name, q.omega, q.damping_ratio, s.integrator, q.omega_dt_limit,
        s.dt / q.stable_step, dem::kStabilityWarn);
  }
  if (s.shortest_rayleigh >= 0) {
    const dem::RayleighEstimate& t = s.rayleigh[static_cast<std::size_t>(s.shortest_rayleigh)];
    r += fmt::format(
        "    Rayleigh time t_R = {:.3g} s ({}, R = {:.3g} m): dt = {:.3f} t_R (warn "
        "above {:g}, refuse above 1)\n",
        t.time, t.material, t.radius, s.dt / t.time, dem::kRayleighWarn);
  }
  out.summary = fmt::format(
      "DEM step dt = {:g} s: {} steps per Hertz contact, {:.2f} of the "
      "stability limit, {:.3f} of the Rayleigh time (speed bound {:.3g} m/s;"
      " `tumble check` shows the estimate)",
      s.dt,
      s.shortest_contact < 0 ? std::string("inf") : fmt::format("{:.1f}", s.hertz_time() / s.dt),
      s.dt / s.stable_step(), s.dt / s.rayleigh_time(), v.particle());
  return out;
}

}  // namespace tumble::app
