/// Schema of [fluid]: material, [fluid.time], [fluid.stabilisation], [fluid.nonlinear],
/// [[fluid.boundary]], [fluid.momentum.solver] / [fluid.pressure.solver] (solver_schema.hpp),
/// [[fluid.force]] and [[fluid.probe]] (docs/case-file.md, section "Fluid").
#include "config/fluid_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <utility>

#include "config/key_tables.hpp"
#include "config/solver_schema.hpp"
#include "config/toml_writer.hpp"

namespace tumble::config {

const KeyTable<FluidParams>& fluid_keys() {
  using F = FluidParams;
  static const KeyTable<F> keys = {
      number_key("density", &F::density, Need::required, positive(), "rho [kg/m^3]"),
      number_key("viscosity", &F::viscosity, Need::required, positive(),
                 "dynamic viscosity mu [Pa s]"),
      bool_key("convection", &F::convection, "false: Stokes equations (no convection term)"),
      bool_key("lumped_mass", &F::lumped_mass,
               "lumped mass M_L instead of M in the momentum (Burgers) step"),
  };
  return keys;
}

}  // namespace tumble::config

namespace tumble::config::schema {

namespace {

using Conv = fem::ConvectionOptions;

void read_time(TableReader r, FluidTimeParams& t) {
  t.dt = r.number("dt", std::nullopt, positive());
  t.scheme = r.enumeration<fluid::TimeScheme>("scheme", fluid::TimeScheme::fractional_step_theta);
  r.declare({"cfl", "steady_tol"});  // optional without a default: known even when absent
  if (r.has("cfl")) t.cfl = r.number("cfl", std::nullopt, positive());
  if (r.has("steady_tol"))
    t.steady_tol = r.number("steady_tol", std::nullopt, Bound{0.0, 1.0, true, true});
  r.finish();
}

void read_stabilisation(TableReader r, FluidStabilisationParams& s) {
  s.kind = r.enumeration<Conv::Stabilisation>("kind", Conv::Stabilisation::upwind);
  const std::string not_kind =
      "not used with kind = '" + std::string(core::to_string(s.kind)) + "'";
  if (s.kind == Conv::Stabilisation::streamline_diffusion) {
    s.delta_star = r.number("delta_star", 0.1, non_negative());
    s.local_h = r.enumeration<Conv::LocalH>("local_h", Conv::LocalH::ray);
    s.velocity_scale =
        r.enumeration<Conv::VelocityScale>("velocity_scale", Conv::VelocityScale::domain_max);
  } else {
    r.reject({"delta_star", "local_h", "velocity_scale"},
             not_kind + " (applies to 'streamline_diffusion')");
  }
  if (s.kind == Conv::Stabilisation::upwind) {
    s.upwind_theta = r.number("upwind_theta", 1.0, any_number());
    r.reject({"form"}, not_kind + " (applies to 'streamline_diffusion' and 'none')");
  } else {
    r.reject({"upwind_theta"}, not_kind + " (applies to 'upwind')");
    s.form = r.enumeration<Conv::Form>("form", Conv::Form::advective);
  }
  r.finish();
}

void read_nonlinear(TableReader r, FluidNonlinearParams& n) {
  n.rel_tol = r.number("rel_tol", 1e-5, Bound{0.0, 1.0, false, true});
  n.abs_tol = r.number("abs_tol", 1e-12, non_negative());
  if (n.rel_tol == 0.0 && n.abs_tol == 0.0)
    r.fail(r.has("rel_tol") ? "rel_tol" : "abs_tol",
           "rel_tol and abs_tol are both 0: the fixed-point iteration could never converge");
  n.max_iter = static_cast<int>(r.integer("max_iter", 10, 1, 10000));
  n.min_iter = static_cast<int>(r.integer("min_iter", 1, 0, n.max_iter));
  n.damping = r.number("damping", 1.0, Bound{0.0, 2.0, true, true});
  r.finish();
}

/// Keys of [[fluid.boundary]] beyond part and type, each with the types it applies to.
const std::vector<std::string_view> kProfileKeys = {"u_max",      "height",         "corner",
                                                    "axis_point", "axis_direction", "radius"};

FluidBoundaryParams read_boundary(TableReader r) {
  FluidBoundaryParams b;
  b.line = r.line();
  b.part = r.string("part", std::nullopt);
  b.type = r.enumeration<FluidBoundaryType>("type", std::nullopt);
  const std::string of_type =
      "not used by a boundary of type '" + std::string(core::to_string(b.type)) + "'";
  switch (b.type) {
    case FluidBoundaryType::no_slip:
    case FluidBoundaryType::outflow:
      r.reject({"velocity", "profile", "ramp_time"}, of_type);
      for (std::string_view k : kProfileKeys) r.reject({k}, of_type);
      break;
    case FluidBoundaryType::moving_wall:
      r.reject({"profile"}, of_type);
      for (std::string_view k : kProfileKeys) r.reject({k}, of_type);
      b.velocity = r.vec3("velocity", std::nullopt);
      b.ramp_time = r.number("ramp_time", 0.0, non_negative());
      break;
    case FluidBoundaryType::inflow: {
      b.profile = r.enumeration<InflowProfile>("profile", std::nullopt);
      const std::string of_profile =
          "not used by an inflow profile '" + std::string(core::to_string(b.profile)) + "'";
      if (b.profile == InflowProfile::constant) {
        for (std::string_view k : kProfileKeys) r.reject({k}, of_profile);
        b.velocity = r.vec3("velocity", std::nullopt);
      } else {
        r.reject({"velocity"}, of_profile + " (give u_max)");
        b.u_max = r.number("u_max", std::nullopt, any_number());
      }
      if (b.profile == InflowProfile::dfg) {
        r.reject({"axis_point", "axis_direction", "radius"}, of_profile);
        b.height = r.number("height", 0.41, positive());
        b.corner = r.vec3("corner", core::Vec3{0, 0, 0});
      } else if (b.profile == InflowProfile::poiseuille_tube) {
        r.reject({"height", "corner"}, of_profile);
        b.radius = r.number("radius", std::nullopt, positive());
        b.axis_point = r.vec3("axis_point", core::Vec3{0, 0, 0});
        b.axis_direction = r.vec3("axis_direction", core::Vec3{0, 0, 1});
        const core::Vec3& a = b.axis_direction;
        if (!(a.x * a.x + a.y * a.y + a.z * a.z > 0))
          r.fail("axis_direction", "must not be the zero vector");
      }
      b.ramp_time = r.number("ramp_time", 0.0, non_negative());
      break;
    }
  }
  r.finish();
  return b;
}

/// A name usable in a CSV column: letters, digits, '_', '-', '.'.
void check_column_name(TableReader& r, std::string_view key, const std::string& name) {
  const bool ok = std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
  if (!ok)
    r.fail(key, "'" + name +
                    "' is used in CSV column names: use letters, digits, '_', '-' or "
                    "'.' only");
}

FluidForceParams read_force(TableReader r) {
  FluidForceParams f;
  f.line = r.line();
  f.part = r.string("part", std::nullopt);
  f.name = r.string("name", f.part);
  check_column_name(r, r.has("name") ? "name" : "part", f.name);
  r.declare({"reference_velocity", "reference_area"});
  const bool u = r.has("reference_velocity"), a = r.has("reference_area");
  if (u != a)
    r.fail(u ? "reference_velocity" : "reference_area",
           std::string("the coefficients c = 2 F / (rho U^2 A) need both reference_velocity "
                       "and reference_area; ") +
               (u ? "reference_area" : "reference_velocity") + " is missing");
  if (u) {
    f.reference_velocity = r.number("reference_velocity", std::nullopt, positive());
    f.reference_area = r.number("reference_area", std::nullopt, positive());
  }
  r.finish();
  return f;
}

FluidProbeParams read_probe(TableReader r) {
  FluidProbeParams p;
  p.line = r.line();
  p.name = r.string("name", std::nullopt);
  check_column_name(r, "name", p.name);
  p.position = r.vec3("position", std::nullopt);
  r.finish();
  return p;
}

/// [fluid.<what>] with its only key `solver`: its path and line (the table is read by
/// read_solver_tables).
SolverTableParams read_solver_table(TableReader& fluid, std::string_view what) {
  SolverTableParams s;
  TableReader holder = fluid.table(what);
  TableReader solver = holder.table("solver");
  holder.finish();
  s.key_path = solver.path();
  s.file = fluid.file();
  s.line = solver.line();
  return s;
}

template <class T>
void check_unique(std::vector<TableReader>& readers, const std::vector<T>& items,
                  std::string_view key, auto name_of, const char* what) {
  for (std::size_t i = 0; i < items.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (name_of(items[i]) == name_of(items[j]))
        readers[i].fail(key, fmt::format("{} '{}' is already given at line {}", what,
                                         name_of(items[i]), items[j].line));
}

}  // namespace

FluidParams read_fluid(TableReader& r) {
  FluidParams f;
  read_keys(r, fluid_keys(), f);
  // Unknown keys first, so that a misspelt sub-table is reported as such.
  r.declare(
      {"time", "stabilisation", "nonlinear", "boundary", "momentum", "pressure", "force", "probe"});
  r.finish();
  read_time(r.table("time"), f.time);
  read_stabilisation(r.table("stabilisation"), f.stabilisation);
  read_nonlinear(r.table("nonlinear"), f.nonlinear);

  std::vector<TableReader> boundary = r.tables("boundary");
  for (TableReader& b : boundary) f.boundaries.push_back(read_boundary(b));
  check_unique(
      boundary, f.boundaries, "part", [](const FluidBoundaryParams& b) { return b.part; },
      "a condition for part");

  f.momentum_solver = read_solver_table(r, "momentum");
  f.pressure_solver = read_solver_table(r, "pressure");

  std::vector<TableReader> forces = r.tables("force");
  for (TableReader& t : forces) f.forces.push_back(read_force(t));
  check_unique(
      forces, f.forces, "name", [](const FluidForceParams& x) { return x.name; }, "a force named");

  std::vector<TableReader> probes = r.tables("probe");
  for (TableReader& t : probes) f.probes.push_back(read_probe(t));
  check_unique(
      probes, f.probes, "name", [](const FluidProbeParams& x) { return x.name; }, "a probe named");
  r.finish();
  return f;
}

void read_solver_tables(FluidParams& f, const toml::table& root) {
  for (const auto& [what, t] :
       {std::pair{"momentum", &f.momentum_solver}, std::pair{"pressure", &f.pressure_solver}}) {
    // read_fluid checked that fluid.<what>.solver is a table when present.
    const toml::table* table = root["fluid"][what]["solver"].as_table();
    if (!table) continue;
    // Its own key record: the solver keys are not part of CaseParams::key_lines.
    ReadContext ctx{t->file, nullptr};
    TableReader r(table, t->key_path, t->line, ctx);
    t->config = read_solver_config(r, solvers::SolverRole::solver);
    t->written = toml_text::table_text(*table, t->key_path);
  }
}

}  // namespace tumble::config::schema
