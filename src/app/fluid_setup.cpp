/// [fluid] + mesh hierarchy -> fluid::FluidSetup, force/probe outputs and the check report,
/// with every error mapped to a case-file key (see fluid_setup.hpp).
#include "app/fluid_setup.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "config/toml_reader.hpp"
#include "core/enum_names.hpp"
#include "core/error.hpp"
#include "fluid/inflow_profiles.hpp"
#include "solvers/iterative_solver.hpp"

namespace tumble::app {

namespace {

using config::FluidBoundaryType;
using config::InflowProfile;
using Stabilisation = fem::ConvectionOptions::Stabilisation;

/// InputError on `key` (its line, or `fallback_line` if the key was defaulted).
[[noreturn]] void fail(const config::CaseParams& p, const std::string& key, int fallback_line,
                       const std::string& what) {
  const int line = p.line_of(key);
  throw core::InputError(p.source_file, line > 0 ? line : fallback_line, key, what);
}

std::string part_list(const mesh::MeshLevel& m) {
  std::string out;
  for (const mesh::BoundaryPart& b : m.boundary_parts)
    out += (out.empty() ? "'" : ", '") + b.name + "'";
  return out.empty() ? "none" : out;
}

/// Part id of `name`, or an InputError on `key` listing the mesh's parts.
fluid::Index part_id(const config::CaseParams& p, const mesh::MeshLevel& m, const std::string& key,
                     int fallback_line, const std::string& name) {
  const mesh::Index id = m.boundary_id(name);
  if (id != mesh::kNone) return id;
  std::vector<std::string> names;
  for (const mesh::BoundaryPart& b : m.boundary_parts) names.push_back(b.name);
  const std::string guess = config::closest_match(name, names);
  fail(p, key, fallback_line,
       "unknown boundary part '" + name + "'; the mesh's boundary parts are " + part_list(m) +
           (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
}

fluid::VelocityField profile(const config::FluidBoundaryParams& b) {
  if (b.type == FluidBoundaryType::moving_wall) return fluid::constant_velocity(b.velocity);
  switch (b.profile) {
    case InflowProfile::constant:
      return fluid::constant_velocity(b.velocity);
    case InflowProfile::dfg:
      return fluid::dfg_inflow(b.u_max, b.height, b.corner);
    case InflowProfile::poiseuille_tube: {
      const core::Vec3 a = b.axis_direction;
      const double n = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
      return fluid::poiseuille_tube(b.axis_point, core::Vec3{a.x / n, a.y / n, a.z / n}, b.radius,
                                    b.u_max);
    }
  }
  return {};
}

fluid::VelocityBoundary boundary(const config::FluidBoundaryParams& b, fluid::Index id) {
  fluid::VelocityBoundary v;
  v.part = id;
  switch (b.type) {
    case FluidBoundaryType::no_slip:
      break;  // empty value: zero
    case FluidBoundaryType::outflow:
      v.kind = fluid::VelocityBoundary::Kind::outflow;
      break;
    case FluidBoundaryType::moving_wall:
    case FluidBoundaryType::inflow:
      v.value = profile(b);
      if (b.ramp_time > 0) {
        v.value = fluid::ramped(std::move(v.value), b.ramp_time);
        v.time_dependent = true;
      }
      break;
  }
  return v;
}

fem::ConvectionOptions convection(const config::FluidStabilisationParams& s) {
  fem::ConvectionOptions c;
  c.kind = s.kind;
  c.delta_star = s.kind == Stabilisation::streamline_diffusion ? s.delta_star : 0.0;
  c.upwind_theta = s.upwind_theta;
  c.local_h = s.local_h;
  c.velocity_scale = s.velocity_scale;
  c.form = s.form;
  return c;
}

std::string iteration(const solvers::SolverConfig& c) {
  if (c.fixed_steps) return fmt::format("steps={}", c.steps);
  std::string s = "rel_tol=" + solvers::format_number(c.stop.rel_tol);
  if (c.stop.abs_tol > 0.0) s += " abs_tol=" + solvers::format_number(c.stop.abs_tol);
  s += fmt::format(" max_iter={}", c.stop.max_iter);
  if (c.stop.min_iter > 0) s += fmt::format(" min_iter={}", c.stop.min_iter);
  return s;
}

/// " blocks=N" of SSOR / ILU(0) as their describe() writes it (nothing for one block).
std::string blocks(const solvers::SolverConfig& c) {
  return c.blocks > 1 ? fmt::format(" blocks={}", c.blocks) : "";
}

/// `mean`: the system has a mean-value filter (closed-domain pressure), which UMFPACK's
/// automatic pinning follows.
std::string describe_tree(const solvers::SolverConfig& c, int levels, int indent, bool mean) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  switch (c.type) {
    case solvers::SolverType::jacobi:
      return pad + "jacobi omega=" + solvers::format_number(c.omega) + " " + iteration(c) + "\n";
    case solvers::SolverType::ssor: {
      const std::string var = c.variant == solvers::SsorVariant::symmetric
                                  ? ""
                                  : " variant=" + std::string(solvers::to_string(c.variant));
      return pad + "ssor" + var + " omega=" + solvers::format_number(c.omega) + blocks(c) + " " +
             iteration(c) + "\n";
    }
    case solvers::SolverType::ilu0:
      return pad + "ilu0" + blocks(c) + " " + iteration(c) + "\n";
    case solvers::SolverType::umfpack:
      return pad + "umfpack" +
             (c.pin == solvers::MeanPin::always || (c.pin == solvers::MeanPin::automatic && mean)
                  ? " pin_mean=true"
                  : "") +
             "\n";
    case solvers::SolverType::cg:
    case solvers::SolverType::bicgstab: {
      std::string s = pad + solvers::to_string(c.type) + " " + iteration(c) + "\n";
      if (c.preconditioner) s += describe_tree(*c.preconditioner, levels, indent + 2, mean);
      return s;
    }
    case solvers::SolverType::multigrid: {
      std::string s =
          fmt::format("{}multigrid {}({},{}) levels={} {}\n", pad, solvers::to_string(c.cycle),
                      c.pre_steps, c.post_steps, levels, iteration(c));
      solvers::SolverConfig ssor;  // build_solver's default smoother
      ssor.type = solvers::SolverType::ssor;
      ssor.fixed_steps = true;
      const solvers::SolverConfig& pre = c.smoother ? *c.smoother : ssor;
      if (levels > 1) {
        if (c.post_smoother) {
          s += solvers::with_role(describe_tree(pre, 1, indent + 2, mean), indent + 2,
                                  "pre-smoother");
          s += solvers::with_role(describe_tree(*c.post_smoother, 1, indent + 2, mean), indent + 2,
                                  "post-smoother");
        } else {
          s += solvers::with_role(describe_tree(pre, 1, indent + 2, mean), indent + 2, "smoother");
        }
      }
      solvers::SolverConfig umf;
      umf.type = solvers::SolverType::umfpack;
      s += solvers::with_role(describe_tree(c.coarse ? *c.coarse : umf, 1, indent + 2, mean),
                              indent + 2, "coarse");
      return s;
    }
  }
  return pad + "?\n";
}

std::string vec(const core::Vec3& v) { return fmt::format("({:g}, {:g}, {:g})", v.x, v.y, v.z); }

std::string condition(const config::FluidBoundaryParams& b) {
  std::string s(core::to_string(b.type));
  if (b.type == FluidBoundaryType::moving_wall) s += " velocity " + vec(b.velocity);
  if (b.type == FluidBoundaryType::inflow) {
    s += fmt::format(" profile {}", core::to_string(b.profile));
    switch (b.profile) {
      case InflowProfile::constant:
        s += " velocity " + vec(b.velocity);
        break;
      case InflowProfile::dfg:
        s += fmt::format(" u_max {:g} m/s, height {:g} m, corner {}", b.u_max, b.height,
                         vec(b.corner));
        break;
      case InflowProfile::poiseuille_tube:
        s += fmt::format(" u_max {:g} m/s, radius {:g} m, axis {} through {}", b.u_max, b.radius,
                         vec(b.axis_direction), vec(b.axis_point));
        break;
    }
  }
  if (b.ramp_time > 0) s += fmt::format(", smooth start over {:g} s", b.ramp_time);
  return s;
}

}  // namespace

solvers::SolverConfig momentum_solver_config(const config::FluidParams& f) {
  return f.momentum_solver.present() ? *f.momentum_solver.config : fluid::default_momentum_solver();
}

solvers::SolverConfig pressure_solver_config(const config::FluidParams& f) {
  return f.pressure_solver.present() ? *f.pressure_solver.config : fluid::default_pressure_solver();
}

FluidCase make_fluid_case(const config::CaseParams& p, const mesh::MeshHierarchy& h) {
  if (!p.fluid) throw core::InputError(p.source_file, 0, "fluid", "the case has no [fluid] table");
  const config::FluidParams& f = *p.fluid;
  const mesh::MeshLevel& m = h.finest();
  FluidCase c;
  fluid::FluidSetup& s = c.setup;
  s.density = f.density;
  s.viscosity = f.viscosity;
  s.scheme = f.time.scheme;
  s.convection = convection(f.stabilisation);
  s.convection_enabled = f.convection;
  s.lumped_mass = f.lumped_mass;
  s.nonlinear.method = f.nonlinear.method;
  s.nonlinear.rel_tol = f.nonlinear.rel_tol;
  s.nonlinear.abs_tol = f.nonlinear.abs_tol;
  s.nonlinear.max_iter = f.nonlinear.max_iter;
  s.nonlinear.min_iter = f.nonlinear.min_iter;
  s.nonlinear.damping = f.nonlinear.damping;
  s.steady = f.steady;

  std::vector<bool> outflow(m.boundary_parts.size(), false);
  for (std::size_t i = 0; i < f.boundaries.size(); ++i) {
    const config::FluidBoundaryParams& b = f.boundaries[i];
    const fluid::Index id =
        part_id(p, m, fmt::format("fluid.boundary[{}].part", i), b.line, b.part);
    s.boundaries.push_back(boundary(b, id));
    if (b.type == FluidBoundaryType::outflow) outflow[static_cast<std::size_t>(id)] = true;
  }
  s.momentum_solver = momentum_solver_config(f);
  s.pressure_solver = pressure_solver_config(f);

  for (std::size_t i = 0; i < f.forces.size(); ++i) {
    const config::FluidForceParams& fp = f.forces[i];
    const std::string key = fmt::format("fluid.force[{}].part", i);
    FluidForceOutput out;
    out.name = fp.name;
    out.part = part_id(p, m, key, fp.line, fp.part);
    if (outflow[static_cast<std::size_t>(out.part)])
      fail(p, key, fp.line,
           "part '" + fp.part +
               "' is an outflow: forces are evaluated on wall and inflow parts "
               "(a Dirichlet velocity)");
    if (fp.reference_velocity)
      out.coefficient_scale =
          2.0 / (f.density * *fp.reference_velocity * *fp.reference_velocity * *fp.reference_area);
    c.forces.push_back(out);
  }
  for (const config::FluidProbeParams& pr : f.probes) {
    c.probe_names.push_back(pr.name);
    c.probe_points.push_back(pr.position);
  }
  return c;
}

fluid::PressureProbes locate_probes(const config::CaseParams& p, const FluidCase& c,
                                    const mesh::MeshLevel& finest) {
  try {
    return fluid::PressureProbes(finest, c.probe_points);
  } catch (const core::Error& e) {
    // Find the probe responsible (only on this error path: one search per probe).
    for (std::size_t i = 0; i < c.probe_points.size(); ++i) {
      try {
        fluid::PressureProbes one(finest, {c.probe_points[i]});
      } catch (const core::Error& e1) {
        const std::string key = fmt::format("fluid.probe[{}].position", i);
        fail(p, key, p.line_of(fmt::format("fluid.probe[{}]", i)),
             "probe '" + c.probe_names[i] + "' at " + vec(c.probe_points[i]) +
                 " is not inside the mesh: " + e1.what());
      }
    }
    throw core::InputError(p.source_file, p.line_of("fluid"), "fluid.probe",
                           std::string("cannot locate the pressure probes: ") + e.what());
  }
}

std::string describe_solver_config(const solvers::SolverConfig& c, int levels, int indent,
                                   bool mean_filter) {
  return describe_tree(c, levels, indent, mean_filter);
}

std::string fluid_report(const config::CaseParams& p, const FluidCase& c,
                         const mesh::MeshHierarchy& h, const std::string& in) {
  const config::FluidParams& f = *p.fluid;
  const mesh::MeshLevel& m = h.finest();
  std::string out =
      fmt::format("{}fluid: nu = mu / rho = {:g} m^2/s, {}{}\n", in, f.viscosity / f.density,
                  f.convection ? "Navier-Stokes" : "Stokes", f.lumped_mass ? ", lumped mass" : "");
  out += fmt::format("{}  boundary conditions:\n", in);
  for (std::size_t id = 0; id < m.boundary_parts.size(); ++id) {
    std::string cond = "no_slip (not listed)";
    for (const config::FluidBoundaryParams& b : f.boundaries)
      if (m.boundary_id(b.part) == static_cast<mesh::Index>(id)) cond = condition(b);
    out += fmt::format("{}    part '{}' (id {}): {}\n", in, m.boundary_parts[id].name, id, cond);
  }
  for (const FluidForceOutput& fo : c.forces)
    out += fmt::format("{}  force '{}' on part '{}'{}\n", in, fo.name,
                       m.boundary_parts[static_cast<std::size_t>(fo.part)].name,
                       fo.coefficient_scale
                           ? fmt::format(", coefficients c = {:g} F", *fo.coefficient_scale)
                           : "");
  if (!c.probe_points.empty()) {
    const fluid::PressureProbes probes = locate_probes(p, c, m);
    for (std::size_t i = 0; i < c.probe_points.size(); ++i)
      out += fmt::format("{}  probe '{}' at {}: element {} of the finest level\n", in,
                         c.probe_names[i], vec(c.probe_points[i]), probes.elements()[i]);
  }
  out += fmt::format("{}  momentum solver (per velocity component){}:\n", in,
                     f.momentum_solver.present() ? "" : " (default)");
  const int sub = static_cast<int>(in.size()) + 4;
  out += describe_tree(c.setup.momentum_solver, h.num_levels(), sub, false);
  out +=
      fmt::format("{}  pressure solver{}:\n", in, f.pressure_solver.present() ? "" : " (default)");
  // A closed domain (no outflow part) fixes the pressure mean by a mean filter.
  bool closed = true;
  for (const fluid::VelocityBoundary& b : c.setup.boundaries)
    closed = closed && b.kind != fluid::VelocityBoundary::Kind::outflow;
  out += describe_tree(c.setup.pressure_solver, h.num_levels(), sub, closed);
  return out;
}

}  // namespace tumble::app
