/// CoupledStepper (coupled_stepper.hpp).
#include "app/coupled_stepper.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "app/fluid_state_io.hpp"
#include "app/mesh_setup.hpp"
#include "app/particle_checks.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "coupling/staggered_stability.hpp"
#include "dem/particle_init.hpp"

namespace tumble::app {

namespace {

/// Bounding box of a level's vertices.
void bounding_box(const mesh::MeshLevel& m, core::Vec3& lo, core::Vec3& hi) {
  lo = m.vertices.empty() ? core::Vec3{} : m.vertices[0];
  hi = lo;
  for (const core::Vec3& v : m.vertices) {
    lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)};
    hi = {std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
  }
}

/// Every particle (with its radius) must lie inside the bounding box of the mesh: the fluid
/// cannot see a particle outside it. core::InputError at the [mesh] line otherwise.
void check_particles_in_mesh(const config::CaseParams& params, const dem::ParticleSet& p,
                             const core::Vec3& lo, const core::Vec3& hi) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const core::Vec3& x = p.position[i];
    const double r = p.radius[i];
    if (x.x - r < lo.x || x.y - r < lo.y || x.z - r < lo.z || x.x + r > hi.x || x.y + r > hi.y ||
        x.z + r > hi.z)
      throw core::InputError(
          params.source_file, params.line_of("mesh"), "mesh",
          fmt::format("particle {} (centre ({:g}, {:g}, {:g}) m, radius {:g} m) is not inside the "
                      "mesh's bounding box ({:g}, {:g}, {:g}) .. ({:g}, {:g}, {:g}) m: the fluid "
                      "cannot act on it",
                      p.id[i], x.x, x.y, x.z, r, lo.x, lo.y, lo.z, hi.x, hi.y, hi.z));
  }
}

/// The density ratio of every material used by a particle, and the stability warning of the
/// staggered coupling (coupling/staggered_stability.hpp) for the particle with the least
/// damped step-to-step oscillation.
void report_density_ratios(const config::CaseParams& params, const dem::ParticleSet& p) {
  const config::FluidParams& f = *params.fluid;
  const bool semi = params.coupling.semi_implicit_drag;
  std::vector<bool> used(params.dem.materials.size(), false);
  std::size_t worst = 0;
  double worst_lambda = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto m = static_cast<std::size_t>(p.material[i]);
    used[m] = true;
    const coupling::StaggeredStability s = coupling::staggered_stability(
        params.dem.materials[m].density, f.density, f.viscosity, p.radius[i], f.time.dt, semi);
    // The unstable-at-any-dt case (b >= 1) first, then the largest |lambda_osc|.
    const double key = s.added_mass_ratio >= 1.0 ? 1e300 : -s.lambda_osc;
    if (key > worst_lambda) {
      worst_lambda = key;
      worst = i;
    }
  }
  std::string list;
  for (std::size_t m = 0; m < used.size(); ++m) {
    if (!used[m]) continue;
    const double r = params.dem.materials[m].density / f.density;
    list += fmt::format("{}{} {:.4g}", list.empty() ? "" : ", ", params.dem.materials[m].name, r);
  }
  core::log_info("density ratio rho_p / rho_f: {}", list);
  if (p.size() == 0) return;
  const double rho_p = params.dem.materials[static_cast<std::size_t>(p.material[worst])].density;
  const coupling::StaggeredStability s = coupling::staggered_stability(
      rho_p, f.density, f.viscosity, p.radius[worst], f.time.dt, semi);
  core::log_info(
      "staggered coupling (docs/coupling.md){}: step-to-step oscillation factor "
      "{:.3g} per step, largest stable fluid dt {} (model)",
      semi ? " with the semi-implicit drag" : "", -s.lambda_osc,
      std::isinf(s.dt_max) ? std::string("unlimited") : fmt::format("{:.3g} s", s.dt_max));
  const std::string w = coupling::staggered_stability_warning(rho_p, f.density, f.viscosity,
                                                              p.radius[worst], f.time.dt, semi);
  if (!w.empty()) core::log_warning("{}", w);
}

}  // namespace

coupling::CouplingSettings coupling_settings(const config::CouplingParams& c) {
  coupling::CouplingSettings s;
  s.loads = c.loads;
  s.staircase_traction = c.staircase_traction;
  s.constraints.blend_inside = c.blend_inside;
  s.constraints.blend_outside = c.blend_outside;
  s.constraints.outside_rule = c.outside_rule;
  s.bin_edge = c.bin_edge;
  s.semi_implicit_drag = c.semi_implicit_drag;
  return s;
}

CoupledStepper::CoupledStepper(const config::CaseParams& params) : Stepper(params), fluid_(params) {
  dem_ =
      std::make_unique<dem::DemSystem>(params.dem, dem::make_initial_particles(params.dem, params));
  bounding_box(fluid_.hierarchy.finest(), mesh_lo_, mesh_hi_);
  check_particles_in_mesh(params, dem_->particles(), mesh_lo_, mesh_hi_);
  fluid_.make_solver();  // after the particle checks: the expensive part of the set-up
  coupled_ = std::make_unique<coupling::CoupledSystem>(fluid_.hierarchy, *fluid_.ns, *dem_,
                                                       coupling_settings(params.coupling));
}

StepOutcome CoupledStepper::advance(double h, double t_end) {
  previous_ = fluid_.ns->velocity();
  const double previous_energy = fluid_.ns->kinetic_energy();
  const coupling::CoupledStepReport rep = coupled_->step(h, t_end);
  StepOutcome out = check_fluid_step(
      *fluid_.ns, rep.fluid, previous_, previous_energy, fluid_.fluid_case.setup,
      "Try a smaller fluid.time.dt (mind the density-ratio warning), a stabilisation "
      "(fluid.stabilisation) or other solver settings");
  effort_.add(out.figures);
  out.points_outside = rep.points_outside;
  const dem::ParticleSet& p = dem_->particles();
  if (out.diverged.empty()) {
    out.diverged = non_finite_particle(p);
    out.diverged_subject = "the DEM";
  }
  if (out.diverged.empty()) {
    out.left_domain = particle_outside(p, mesh_lo_, mesh_hi_, "the mesh's bounding box");
    if (out.left_domain.empty())
      out.left_domain = particle_outside(p, params_.dem.domain_min, params_.dem.domain_max,
                                         "dem.domain_min .. dem.domain_max");
  }
  return out;
}

void CoupledStepper::announce(const std::string& out_dir) const {
  const config::FluidParams& fp = *params_.fluid;
  const mesh::MeshLevel& finest = fluid_.hierarchy.finest();
  const double dt = fp.time.dt;
  core::log_info(
      "tumble: coupled case '{}', {} particles, {} wall surfaces; fluid: {} levels, finest {} "
      "elements / {} faces, rho = {:g} kg/m^3, mu = {:g} Pa s, {}; dt = {:g} s, DEM dt = {:g} s "
      "({} sub-steps), loads {}, t_end = {:g} s, {} threads, output in {}",
      params_.run.name, dem_->particles().size(), dem_->walls().size(),
      fluid_.hierarchy.num_levels(), finest.num_elements(), finest.num_faces(), fp.density,
      fp.viscosity, fluid::to_string(fluid_.fluid_case.setup.scheme), dt, dem_->dt(),
      std::lround(dt / dem_->dt()),
      params_.coupling.loads == coupling::LoadMethod::lebedev ? "AP1 (Lebedev 302)"
                                                              : "AP2 (staircase)",
      params_.run.t_end, omp_get_max_threads(), out_dir);
  report_density_ratios(params_, dem_->particles());
  if (dem_->walls().empty())
    core::log_warning(
        "the case has no [[dem.walls]]: nothing keeps the particles inside the "
        "fluid mesh (a box wall on the mesh's boundary is the usual choice)");
  core::log_info("solver trees (also in {}/solvers.txt):\n{}", out_dir, fluid_.ns->describe());
}

std::string CoupledStepper::progress(const StepOutcome& last) const {
  const StepFigures& s = last.figures;
  const dem::ParticleSet& p = dem_->particles();
  double v_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) v_max = std::max(v_max, norm(p.velocity[i]));
  return fmt::format(
      "nonlinear {}  MG {}  pressure {}  div {:.2e}  particle |v| max {:.4g} m/s  "
      "contacts {}",
      s.nonlinear, s.momentum, s.pressure, s.divergence, v_max, dem_->statistics().contacts);
}

std::string CoupledStepper::summary(long steps, double /*wall*/) const {
  const coupling::CouplingTimings& ct = coupled_->timings();
  const double coupling_share =
      ct.total() > 0 ? (ct.flags + ct.constraints + ct.loads) / ct.total() : 0.0;
  return fmt::format(
      "{} particles, {} elements on the finest of {} levels, {:.4g} s per step (coupling: flags "
      "+ constraints + loads {:.2f} % of the step); {}",
      dem_->particles().size(), fluid_.hierarchy.finest().num_elements(),
      fluid_.hierarchy.num_levels(), steps > 0 ? ct.total() / static_cast<double>(steps) : 0.0,
      100.0 * coupling_share, effort_.per_step(steps));
}

void CoupledStepper::add_timings(core::PhaseTimers& timers) const {
  const coupling::CouplingTimings& ct = coupled_->timings();
  const fluid::FluidTimings& ft = fluid_.ns->timings();
  timers.add(timers.phase("flags"), ct.flags);
  timers.add(timers.phase("constraints"), ct.constraints);
  timers.add(timers.phase("fluid: assembly"), ft.assembly);
  timers.add(timers.phase("fluid: momentum solves"), ft.momentum);
  timers.add(timers.phase("fluid: pressure solves"), ft.pressure);
  timers.add(timers.phase("fluid: projection update"), ft.update);
  timers.add(timers.phase("fluid: rest"),
             std::max(0.0, ct.fluid - ft.assembly - ft.momentum - ft.pressure - ft.update));
  timers.add(timers.phase("loads"), ct.loads);
  timers.add(timers.phase("DEM"), ct.dem);
}

}  // namespace tumble::app
