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

const KeyTable<FluidTimeParams>& fluid_time_keys() {
  using T = FluidTimeParams;
  static const KeyTable<T> keys = {
      number_key("dt", &T::dt, Need::required, positive(), "macro time step K [s]"),
      enum_key("scheme", &T::scheme, "time scheme (fluid/time_scheme.hpp)"),
      optional_number_key("cfl", &T::cfl, positive(),
                          "each step min(dt, cfl min_T h_T / |u_T|) (fluid-only cases)"),
      optional_number_key("steady_tol", &T::steady_tol, Bound{0.0, 1.0, true, true},
                          "stop once the relative velocity change of a step falls below it"),
  };
  return keys;
}

const KeyTable<FluidStabilisationParams>& fluid_stabilisation_keys() {
  using S = FluidStabilisationParams;
  using Kind = fem::ConvectionOptions::Stabilisation;
  auto kind_is = [](Kind k, const char* applies_to) {
    return std::pair{std::function<bool(const S&)>([=](const S& s) { return s.kind == k; }),
                     std::function<std::string(const S&)>([=](const S& s) {
                       return "not used with kind = '" + std::string(core::to_string(s.kind)) +
                              "' (applies to " + applies_to + ")";
                     })};
  };
  const auto sd = kind_is(Kind::streamline_diffusion, "'streamline_diffusion'");
  const auto upwind = kind_is(Kind::upwind, "'upwind'");
  const auto not_upwind =
      std::pair{std::function<bool(const S&)>([](const S& s) { return s.kind != Kind::upwind; }),
                kind_is(Kind::upwind, "'streamline_diffusion' and 'none'").second};
  static const KeyTable<S> keys = {
      enum_key("kind", &S::kind, "the stabilisation of the convection K(u)"),
      only_if(number_key("delta_star", &S::delta_star, Need::defaulted, non_negative(),
                         "streamline diffusion delta*; 0 = Galerkin"),
              sd.first, sd.second),
      only_if(enum_key("local_h", &S::local_h, "h_T of the streamline diffusion"), sd.first,
              sd.second),
      only_if(enum_key("velocity_scale", &S::velocity_scale, "U in delta_T"), sd.first, sd.second),
      only_if(number_key("upwind_theta", &S::upwind_theta, Need::defaulted, any_number(),
                         "Samarskij parameter of the upwind"),
              upwind.first, upwind.second),
      only_if(enum_key("form", &S::form, "form of the Galerkin convection term"), not_upwind.first,
              not_upwind.second),
  };
  return keys;
}

const KeyTable<FluidNonlinearParams>& fluid_nonlinear_keys() {
  using N = FluidNonlinearParams;
  using M = fluid::Linearisation;
  const std::function<bool(const N&)> iterated = [](const N& n) {
    return n.method == M::defect_correction;
  };
  const std::function<std::string(const N&)> why = [](const N& n) {
    return "not used with method = '" + std::string(core::to_string(n.method)) +
           "' (one linear solve per sub-step; applies to 'defect_correction')";
  };
  static const KeyTable<N> keys = {
      enum_key("method", &N::method,
               "fixed-point defect correction, or one solve about the extrapolated velocity"),
      only_if(number_key("rel_tol", &N::rel_tol, Need::defaulted, Bound{0.0, 1.0, false, true},
                         "converged when ||defect|| <= rel_tol ||initial defect||"),
              iterated, why),
      only_if(number_key("abs_tol", &N::abs_tol, Need::defaulted, non_negative(),
                         "... or ||defect|| <= abs_tol"),
              iterated, why),
      only_if(integer_key("max_iter", &N::max_iter, Need::defaulted, 1, 10000, "iteration limit"),
              iterated, why),
      only_if(integer_key("min_iter", &N::min_iter, Need::defaulted, 0, 10000,
                          "iterations done at least (<= max_iter)"),
              iterated, why),
      only_if(number_key("damping", &N::damping, Need::defaulted, Bound{0.0, 2.0, true, true},
                         "u += damping * correction"),
              iterated, why),
  };
  return keys;
}

const KeyTable<fluid::SteadyControl>& fluid_steady_keys() {
  using S = fluid::SteadyControl;
  static const KeyTable<S> keys = {
      number_key("rel_tol", &S::rel_tol, Need::defaulted, Bound{0.0, 1.0, false, true},
                 "Picard: converged when ||defect|| <= rel_tol max(||initial defect||, "
                 "||defect of the boundary data alone||)"),
      number_key("abs_tol", &S::abs_tol, Need::defaulted, non_negative(),
                 "... or ||defect|| <= abs_tol (velocity and pressure rows)"),
      integer_key("max_iter", &S::max_iter, Need::defaulted, 1, 100000, "Picard iteration limit"),
      number_key("linear_rel_tol", &S::linear_rel_tol, Need::defaulted,
                 Bound{0.0, 1.0, true, true}, "each Oseen solve: FGMRES residual reduction"),
      integer_key("linear_max_iter", &S::linear_max_iter, Need::defaulted, 1, 100000,
                  "FGMRES iterations per Oseen solve"),
      integer_key("restart", &S::restart, Need::defaulted, 1, 1000,
                  "FGMRES restart length (memory: 2 restart + 1 vectors of all unknowns)"),
      number_key("pseudo_dt", &S::pseudo_dt, Need::defaulted, non_negative(),
                 "adds M / pseudo_dt to the Oseen operator (damped Picard); 0 = none"),
      number_key("schur_dt", &S::schur_dt, Need::defaulted, non_negative(),
                 "time scale k_s of the S^-1 / k_s term of the Schur approximation; 0 = "
                 "min_T h_T / |u_T| of the iterate"),
      integer_key("momentum_cycles", &S::momentum_cycles, Need::defaulted, 0, 1000,
                  "fixed cycles of the momentum solver per preconditioner application; 0 = the "
                  "solver with its own tolerance"),
      integer_key("schur_iterations", &S::schur_iterations, Need::defaulted, 0, 1000,
                  "fixed iterations of the pressure solver per S^-1 of the preconditioner; 0 = "
                  "the solver with its own tolerance"),
  };
  return keys;
}

const KeyTable<FluidProbeParams>& fluid_probe_keys() {
  using P = FluidProbeParams;
  static const KeyTable<P> keys = {
      string_key("name", &P::name, "column p_<name>", Need::required),
      vec3_key("position", &P::position, Need::required, "a point inside the mesh [m]"),
  };
  return keys;
}

const KeyTable<FluidBoundaryParams>& fluid_boundary_keys() {
  using B = FluidBoundaryParams;
  using T = FluidBoundaryType;
  using P = InflowProfile;
  using Cond = std::function<bool(const B&)>;
  // Why a key does not apply: the type, or for an inflow its profile.
  auto why = [](const char* extra) {
    return std::function<std::string(const B&)>([=](const B& b) {
      if (b.type != T::inflow)
        return "not used by a boundary of type '" + std::string(core::to_string(b.type)) + "'";
      return "not used by an inflow profile '" + std::string(core::to_string(b.profile)) + "'" +
             extra;
    });
  };
  const Cond inflow = [](const B& b) { return b.type == T::inflow; };
  const Cond profiled = [](const B& b) { return b.type == T::inflow && b.profile != P::constant; };
  const Cond dfg = [](const B& b) { return b.type == T::inflow && b.profile == P::dfg; };
  const Cond tube = [](const B& b) {
    return b.type == T::inflow && b.profile == P::poiseuille_tube;
  };
  const Cond moving = [](const B& b) { return b.type == T::moving_wall || b.type == T::inflow; };
  const Cond velocity = [](const B& b) {
    return b.type == T::moving_wall || (b.type == T::inflow && b.profile == P::constant);
  };
  static const KeyTable<B> keys = {
      string_key("part", &B::part, "a boundary part of the mesh", Need::required),
      required_enum_key("type", &B::type, "the condition"),
      only_if(documented_default(required_enum_key("profile", &B::profile, "inflow profile"),
                                 "required for `inflow`"),
              inflow, why("")),
      only_if(documented_default(
                  vec3_key("velocity", &B::velocity, Need::required, "wall or inflow velocity"),
                  "required for `moving_wall` and `profile = \"constant\"`"),
              velocity, why(" (give u_max)")),
      only_if(documented_default(number_key("u_max", &B::u_max, Need::required, any_number(),
                                            "peak velocity U_m [m/s]"),
                                 "required for `dfg`, `poiseuille_tube`"),
              profiled, why("")),
      only_if(number_key("height", &B::height, Need::defaulted, positive(), "channel height H"),
              dfg, why("")),
      only_if(vec3_key("corner", &B::corner, Need::defaulted, "lower channel corner"), dfg,
              why("")),
      only_if(vec3_key("axis_point", &B::axis_point, Need::defaulted, "a point of the axis"), tube,
              why("")),
      only_if(vec3_key("axis_direction", &B::axis_direction, Need::defaulted, "flow direction"),
              tube, why("")),
      only_if(documented_default(
                  number_key("radius", &B::radius, Need::required, positive(), "tube radius R [m]"),
                  "required for `poiseuille_tube`"),
              tube, why("")),
      only_if(number_key("ramp_time", &B::ramp_time, Need::defaulted, non_negative(),
                         "smooth start over this time [s]; 0 = none"),
              moving, why("")),
  };
  return keys;
}

const KeyTable<FluidForceParams>& fluid_force_keys() {
  using F = FluidForceParams;
  static const KeyTable<F> keys = {
      // The default is the part, read after it (read_force).
      custom_key<F>(
          "name", "the part name", "non-empty string", "column prefix",
          [](TableReader& r, F& f) { f.name = r.string("name", ""); },
          [](const F& f) { return toml_text::str(f.name); }),
      string_key("part", &F::part, "the boundary part", Need::required),
      optional_number_key("reference_velocity", &F::reference_velocity, positive(),
                          "U of the coefficients [m/s]"),
      optional_number_key("reference_area", &F::reference_area, positive(),
                          "A of the coefficients [m^2]"),
  };
  return keys;
}

}  // namespace tumble::config

namespace tumble::config::schema {

namespace {

void read_nonlinear(TableReader r, FluidNonlinearParams& n) {
  read_keys(r, fluid_nonlinear_keys(), n);
  if (n.rel_tol == 0.0 && n.abs_tol == 0.0)
    r.fail(r.has("rel_tol") ? "rel_tol" : "abs_tol",
           "rel_tol and abs_tol are both 0: the fixed-point iteration could never converge");
  if (n.min_iter > n.max_iter)  // the message of an integer out of its range
    r.fail("min_iter", fmt::format("must be in [0, {}] (got {})", n.max_iter, n.min_iter));
  r.finish();
}

FluidBoundaryParams read_boundary(TableReader r) {
  FluidBoundaryParams b;
  b.line = r.line();
  read_keys(r, fluid_boundary_keys(), b);
  const core::Vec3& a = b.axis_direction;
  if (b.profile == InflowProfile::poiseuille_tube && !(a.x * a.x + a.y * a.y + a.z * a.z > 0))
    r.fail("axis_direction", "must not be the zero vector");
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
  read_keys(r, fluid_force_keys(), f);
  if (f.name.empty()) f.name = f.part;
  check_column_name(r, r.has("name") ? "name" : "part", f.name);
  const bool u = f.reference_velocity.has_value(), a = f.reference_area.has_value();
  if (u != a)
    r.fail(u ? "reference_velocity" : "reference_area",
           std::string("the coefficients c = 2 F / (rho U^2 A) need both reference_velocity "
                       "and reference_area; ") +
               (u ? "reference_area" : "reference_velocity") + " is missing");
  r.finish();
  return f;
}

FluidProbeParams read_probe(TableReader r) {
  FluidProbeParams p;
  p.line = r.line();
  read_keys(r, fluid_probe_keys(), p);
  check_column_name(r, "name", p.name);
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
  r.declare({"time", "stabilisation", "nonlinear", "steady", "boundary", "momentum", "pressure",
             "force", "probe"});
  r.finish();
  read_table(r.table("time"), fluid_time_keys(), f.time);
  read_table(r.table("stabilisation"), fluid_stabilisation_keys(), f.stabilisation);
  read_nonlinear(r.table("nonlinear"), f.nonlinear);
  const bool steady = f.time.scheme == fluid::TimeScheme::steady;
  f.steady_given = r.has("steady");
  if (f.steady_given && !steady) r.fail("steady", "applies only to [fluid.time] scheme = 'steady'");
  if (steady && r.has("nonlinear"))
    r.fail("nonlinear",
           "not used with [fluid.time] scheme = 'steady' (its Picard iteration is set in "
           "[fluid.steady])");
  if (steady && f.time.cfl)
    r.table("time").fail("cfl", "not used with scheme = 'steady' (no time step to limit)");
  {
    TableReader st = r.table("steady");
    read_keys(st, fluid_steady_keys(), f.steady);
    if (f.steady.rel_tol == 0.0 && f.steady.abs_tol == 0.0)
      st.fail(st.has("rel_tol") ? "rel_tol" : "abs_tol",
              "rel_tol and abs_tol are both 0: the Picard iteration could never converge");
    st.finish();
  }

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
