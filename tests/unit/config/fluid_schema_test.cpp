/// The [fluid] table of the case-file schema (config/fluid_schema.hpp, docs/case-file.md
/// "Fluid") and its mapping onto the solver (app/fluid_setup.hpp): omitted keys get the
/// documented defaults; every error class (unknown key with a suggestion, missing dt, wrong
/// range such as a negative viscosity, unknown spelling, key that does not apply, duplicate
/// part, incomplete coefficient scale, [fluid] without [mesh])
/// names the file, the line and the key path; part names are checked against the mesh with the
/// line of the key and the list of parts; a bad key in a solver table is reported by
/// read_solver_config with its own line and full key path; the effective configuration (solver
/// tables included) reads back to the same parameters and text.
#include "config/fluid_schema.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/fluid_setup.hpp"
#include "app/mesh_setup.hpp"
#include "config/case_schema.hpp"
#include "core/error.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tumble;
using config::FluidBoundaryType;
using config::FluidParams;
using config::InflowProfile;
using core::InputError;

const std::string kHead = R"([run]
t_end = 1.0

[mesh]
kind = "box"
cells = [2, 2, 2]
upper = [1, 1, 1]
side_names = ["inflow", "outflow", "wall", "wall", "wall", "wall"]
)";

const std::string kMinimal = kHead + R"(
[fluid]
density = 1000
viscosity = 1e-3

[fluid.time]
dt = 0.01
)";

/// Every key with a non-default value (numbers that need 17 digits where it matters).
const std::string kFull = kHead + R"(
[fluid]
density = 998.2
viscosity = 1.0016e-3
convection = false
lumped_mass = true

[fluid.time]
dt = 0.30000000000000004
scheme = "crank_nicolson"
cfl = 0.7
steady_tol = 1e-9

[fluid.stabilisation]
kind = "upwind"
upwind_theta = 0.5

[fluid.nonlinear]
rel_tol = 1e-7
abs_tol = 1e-14
max_iter = 20
min_iter = 2
damping = 0.8

[[fluid.boundary]]
part = "inflow"
type = "inflow"
profile = "poiseuille_tube"
u_max = 0.25
radius = 0.5
axis_point = [0, 0.5, 0.5]
axis_direction = [1, 0, 0]
ramp_time = 0.5

[[fluid.boundary]]
part = "outflow"
type = "outflow"

[[fluid.boundary]]
part = "wall"
type = "moving_wall"
velocity = [0, 0, 1e-3]

[fluid.momentum.solver]
type = "bicgstab"
rel_tol = 1e-6
[fluid.momentum.solver.preconditioner]
type = "ilu0"

[fluid.pressure.solver]
type = "cg"
rel_tol = 1e-9
max_iter = 77
[fluid.pressure.solver.preconditioner]
type = "multigrid"
cycle = "W"
[fluid.pressure.solver.preconditioner.smoother]
type = "jacobi"
omega = 0.6
steps = 2

[[fluid.force]]
name = "walls"
part = "wall"
reference_velocity = 0.2
reference_area = 0.041

[[fluid.force]]
part = "inflow"

[[fluid.probe]]
name = "centre"
position = [0.5, 0.5, 0.5]
)";

std::string dir(const std::string& name) {
  const std::string d = std::string(TUMBLE_TEST_TMP) + "/fluid_schema/" + name;
  fs::create_directories(d);
  return d;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = dir("cases") + "/" + name + ".toml";
  std::ofstream(path) << text;
  return path;
}

int line_containing(const std::string& text, const std::string& needle) {
  const std::size_t pos = text.find(needle);
  if (pos == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const std::size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "case lacks: " << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// Loads `text`; expects an InputError on `key` at the line containing `at`.
void expect_error(const std::string& name, const std::string& text, const std::string& key,
                  const std::string& at, const std::string& fragment) {
  const std::string path = write(name, text);
  const int line = line_containing(text, at);
  ASSERT_GT(line, 0) << name << ": no line with " << at;
  try {
    config::load_case(path);
    ADD_FAILURE() << "no error for " << name;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.key(), key) << name << ": " << msg;
    EXPECT_EQ(e.line(), line) << name << ": " << msg;
    EXPECT_NE(msg.find(path + ":" + std::to_string(line) + ": key '" + key + "'"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << name << ": " << msg;
  }
}

TEST(FluidSchema, FluidOnlyCaseAcceptsCheckpointInterval) {
  // Fluid-only runs write checkpoints (app/run_output.hpp): the key is accepted as given.
  const config::CaseParams p = config::parse_case(
      replace_once(kMinimal, "t_end = 1.0", "t_end = 1.0\ncheckpoint_interval = 0.5"), "c.toml");
  EXPECT_EQ(p.run.checkpoint_interval, 0.5);
}

TEST(FluidSchema, OmittedKeysGetTheDocumentedDefaults) {
  const config::CaseParams p = config::parse_case(kMinimal, "min.toml");
  ASSERT_TRUE(p.fluid.has_value());
  EXPECT_FALSE(p.has_dem);
  const FluidParams& f = *p.fluid;
  EXPECT_EQ(f.density, 1000.0);
  EXPECT_EQ(f.viscosity, 1e-3);
  EXPECT_TRUE(f.convection);
  EXPECT_FALSE(f.lumped_mass);
  EXPECT_EQ(f.time.dt, 0.01);
  EXPECT_EQ(f.time.scheme, fluid::TimeScheme::fractional_step_theta);
  EXPECT_FALSE(f.time.cfl.has_value());
  EXPECT_FALSE(f.time.steady_tol.has_value());
  EXPECT_EQ(f.stabilisation.kind, fem::ConvectionOptions::Stabilisation::upwind);
  EXPECT_EQ(f.stabilisation.upwind_theta, 1.0);
  EXPECT_EQ(f.nonlinear.method, fluid::Linearisation::defect_correction);
  EXPECT_EQ(f.nonlinear.rel_tol, 1e-5);
  EXPECT_EQ(f.nonlinear.abs_tol, 1e-12);
  EXPECT_EQ(f.nonlinear.max_iter, 10);
  EXPECT_EQ(f.nonlinear.min_iter, 1);
  EXPECT_EQ(f.nonlinear.damping, 1.0);
  EXPECT_TRUE(f.boundaries.empty());
  EXPECT_FALSE(f.momentum_solver.present());
  EXPECT_FALSE(f.pressure_solver.present());
  EXPECT_TRUE(f.forces.empty());
  EXPECT_TRUE(f.probes.empty());
  EXPECT_EQ(p.line_of("fluid.time.dt"), line_containing(kMinimal, "dt = 0.01"));

  // Onto the solver: every unlisted part is a no-slip wall (no VelocityBoundary entry), the
  // solver tables are the fluid module's defaults.
  const mesh::MeshHierarchy h = app::build_mesh_hierarchy(p);
  const app::FluidCase c = app::make_fluid_case(p, h);
  EXPECT_TRUE(c.setup.boundaries.empty());
  EXPECT_EQ(c.setup.density, 1000.0);
  EXPECT_EQ(c.setup.viscosity, 1e-3);
  EXPECT_EQ(c.setup.convection.kind, fem::ConvectionOptions::Stabilisation::upwind);
  EXPECT_EQ(c.setup.convection.upwind_theta, 1.0);
  EXPECT_EQ(c.setup.momentum_solver.type, fluid::default_momentum_solver().type);
  EXPECT_EQ(c.setup.pressure_solver.type, fluid::default_pressure_solver().type);
}

TEST(FluidSchema, StreamlineDiffusionHasItsOwnDefaults) {
  const std::string text = kMinimal + "\n[fluid.stabilisation]\nkind = \"streamline_diffusion\"\n";
  const config::CaseParams p = config::parse_case(text, "sd.toml");
  const config::FluidStabilisationParams& s = p.fluid->stabilisation;
  EXPECT_EQ(s.kind, fem::ConvectionOptions::Stabilisation::streamline_diffusion);
  EXPECT_EQ(s.delta_star, 0.1);
  EXPECT_EQ(s.local_h, fem::ConvectionOptions::LocalH::ray);
  EXPECT_EQ(s.velocity_scale, fem::ConvectionOptions::VelocityScale::domain_max);
  const mesh::MeshHierarchy h = app::build_mesh_hierarchy(p);
  const fem::ConvectionOptions c = app::make_fluid_case(p, h).setup.convection;
  EXPECT_EQ(c.kind, fem::ConvectionOptions::Stabilisation::streamline_diffusion);
  EXPECT_EQ(c.delta_star, 0.1);
  EXPECT_EQ(c.local_h, fem::ConvectionOptions::LocalH::ray);
  EXPECT_EQ(c.velocity_scale, fem::ConvectionOptions::VelocityScale::domain_max);
  EXPECT_EQ(s.form, fem::ConvectionOptions::Form::advective);
  EXPECT_EQ(c.form, fem::ConvectionOptions::Form::advective);
  // The skew-symmetric form reaches the solver with the outflow parts as flux parts (the
  // Burgers step fills them from the outflow boundaries).
  const config::CaseParams q =
      config::parse_case(text + "form = \"skew_symmetric\"\n", "skew.toml");
  EXPECT_EQ(q.fluid->stabilisation.form, fem::ConvectionOptions::Form::skew_symmetric);
  EXPECT_EQ(app::make_fluid_case(q, h).setup.convection.form,
            fem::ConvectionOptions::Form::skew_symmetric);
  EXPECT_NE(config::effective_config_toml(q).find("form = \"skew_symmetric\""), std::string::npos);
}

TEST(FluidSchema, ExtrapolatedLinearisationReachesTheSolver) {
  const std::string text = kMinimal + "\n[fluid.nonlinear]\nmethod = \"extrapolated\"\n";
  const config::CaseParams p = config::parse_case(text, "lin.toml");
  EXPECT_EQ(p.fluid->nonlinear.method, fluid::Linearisation::extrapolated);
  const mesh::MeshHierarchy h = app::build_mesh_hierarchy(p);
  EXPECT_EQ(app::make_fluid_case(p, h).setup.nonlinear.method, fluid::Linearisation::extrapolated);
  // The effective configuration writes the method and none of the iteration keys it ignores.
  const std::string eff = config::effective_config_toml(p);
  EXPECT_NE(eff.find("method = \"extrapolated\""), std::string::npos) << eff;
}

TEST(FluidSchema, SteadySchemeHasItsOwnTable) {
  const std::string text =
      replace_once(kMinimal, "dt = 0.01", "dt = 0.01\nscheme = \"steady\"") +
      "\n[fluid.steady]\nrel_tol = 1e-9\nabs_tol = 1e-14\nmax_iter = 12\nlinear_rel_tol = 0.05\n"
      "linear_max_iter = 77\nrestart = 30\npseudo_dt = 2.0\nschur_dt = 0.5\nmomentum_cycles = 2\n"
      "schur_iterations = 3\n";
  const config::CaseParams p = config::parse_case(text, "steady.toml");
  EXPECT_EQ(p.fluid->time.scheme, fluid::TimeScheme::steady);
  const mesh::MeshHierarchy h = app::build_mesh_hierarchy(p);
  const fluid::SteadyControl s = app::make_fluid_case(p, h).setup.steady;
  EXPECT_EQ(s.rel_tol, 1e-9);
  EXPECT_EQ(s.abs_tol, 1e-14);
  EXPECT_EQ(s.max_iter, 12);
  EXPECT_EQ(s.linear_rel_tol, 0.05);
  EXPECT_EQ(s.linear_max_iter, 77);
  EXPECT_EQ(s.restart, 30);
  EXPECT_EQ(s.pseudo_dt, 2.0);
  EXPECT_EQ(s.schur_dt, 0.5);
  EXPECT_EQ(s.momentum_cycles, 2);
  EXPECT_EQ(s.schur_iterations, 3);
  // The effective configuration has [fluid.steady] and not [fluid.nonlinear] (which a steady
  // case refuses), and it loads again to the same settings.
  const std::string eff = config::effective_config_toml(p);
  EXPECT_NE(eff.find("[fluid.steady]"), std::string::npos) << eff;
  EXPECT_EQ(eff.find("[fluid.nonlinear]"), std::string::npos) << eff;
  const config::CaseParams q = config::parse_case(eff, "steady_effective.toml");
  EXPECT_EQ(q.fluid->steady.restart, 30);
  EXPECT_EQ(q.fluid->steady.pseudo_dt, 2.0);
  // Defaults (docs/case-file.md).
  const config::CaseParams d = config::parse_case(
      replace_once(kMinimal, "dt = 0.01", "dt = 0.01\nscheme = \"steady\""), "steady_d.toml");
  EXPECT_EQ(d.fluid->steady.rel_tol, 1e-8);
  EXPECT_EQ(d.fluid->steady.restart, 20);
  EXPECT_EQ(d.fluid->steady.pseudo_dt, 0.0);
  EXPECT_EQ(d.fluid->steady.schur_dt, 0.0);
  EXPECT_EQ(d.fluid->steady.momentum_cycles, 1);
  EXPECT_EQ(d.fluid->steady.schur_iterations, 1);
}

TEST(FluidSchema, EveryKeyIsReadAndMappedOntoTheSolver) {
  const std::string path = write("full", kFull);
  const config::CaseParams p = config::load_case(path);
  const FluidParams& f = *p.fluid;
  EXPECT_EQ(f.time.dt, 0.30000000000000004);
  EXPECT_EQ(f.time.scheme, fluid::TimeScheme::crank_nicolson);
  EXPECT_EQ(*f.time.cfl, 0.7);
  EXPECT_EQ(*f.time.steady_tol, 1e-9);
  ASSERT_EQ(f.boundaries.size(), 3u);
  EXPECT_EQ(f.boundaries[0].profile, InflowProfile::poiseuille_tube);
  EXPECT_EQ(f.boundaries[1].type, FluidBoundaryType::outflow);
  EXPECT_EQ(f.boundaries[2].velocity, (core::Vec3{0, 0, 1e-3}));
  EXPECT_EQ(f.forces[1].name, "inflow");  // the part name by default
  EXPECT_FALSE(f.forces[1].reference_velocity.has_value());
  EXPECT_EQ(f.pressure_solver.line, line_containing(kFull, "[fluid.pressure.solver]"));

  const mesh::MeshHierarchy h = app::build_mesh_hierarchy(p);
  const app::FluidCase c = app::make_fluid_case(p, h);
  const fluid::FluidSetup& s = c.setup;
  EXPECT_EQ(s.scheme, fluid::TimeScheme::crank_nicolson);
  EXPECT_FALSE(s.convection_enabled);
  EXPECT_TRUE(s.lumped_mass);
  EXPECT_EQ(s.convection.kind, fem::ConvectionOptions::Stabilisation::upwind);
  EXPECT_EQ(s.convection.upwind_theta, 0.5);
  EXPECT_EQ(s.nonlinear.max_iter, 20);
  EXPECT_EQ(s.nonlinear.damping, 0.8);
  EXPECT_EQ(s.nonlinear.method, fluid::Linearisation::defect_correction);
  const mesh::MeshLevel& m = h.finest();
  ASSERT_EQ(s.boundaries.size(), 3u);
  EXPECT_EQ(s.boundaries[0].part, m.boundary_id("inflow"));
  EXPECT_TRUE(s.boundaries[0].time_dependent);  // ramp_time > 0
  EXPECT_EQ(s.boundaries[1].kind, fluid::VelocityBoundary::Kind::outflow);
  EXPECT_FALSE(s.boundaries[2].time_dependent);
  // Profiles: Poiseuille u_max (1 - r^2/R^2) along x, times the ramp (1 - cos(pi t/T))/2;
  // at t = T/2 the ramp is 1/2, at r = R/2 the profile is 3/4 u_max: 0.25 * 0.75 * 0.5.
  const core::Vec3 u = s.boundaries[0].value({0.0, 0.75, 0.5}, 0.25);
  EXPECT_NEAR(u.x, 0.09375, 1e-15);  // round-off of the cosine only
  EXPECT_EQ(s.boundaries[2].value({0.3, 0.0, 0.7}, 5.0), (core::Vec3{0, 0, 1e-3}));
  EXPECT_EQ(s.momentum_solver.type, solvers::SolverType::bicgstab);
  EXPECT_EQ(s.momentum_solver.stop.rel_tol, 1e-6);
  ASSERT_TRUE(s.momentum_solver.preconditioner);
  EXPECT_EQ(s.momentum_solver.preconditioner->type, solvers::SolverType::ilu0);
  EXPECT_EQ(s.pressure_solver.stop.max_iter, 77);
  ASSERT_TRUE(s.pressure_solver.preconditioner);
  const solvers::SolverConfig& mg = *s.pressure_solver.preconditioner;
  EXPECT_EQ(mg.cycle, solvers::CycleType::W);
  ASSERT_TRUE(mg.smoother);
  EXPECT_EQ(mg.smoother->omega, 0.6);
  EXPECT_EQ(mg.smoother->steps, 2);
  EXPECT_EQ(mg.smoother->key_path, "fluid.pressure.solver.preconditioner.smoother");
  EXPECT_EQ(mg.smoother->line,
            line_containing(kFull, "[fluid.pressure.solver.preconditioner.smoother]"));
  // c = 2 F / (rho U^2 A) with rho = 998.2, U = 0.2, A = 0.041.
  ASSERT_EQ(c.forces.size(), 2u);
  EXPECT_NEAR(*c.forces[0].coefficient_scale, 2.0 / (998.2 * 0.04 * 0.041), 1e-12);
  EXPECT_EQ(c.forces[0].part, m.boundary_id("wall"));
  EXPECT_FALSE(c.forces[1].coefficient_scale.has_value());
}

TEST(FluidSchema, ErrorsNameTheFileLineAndKey) {
  const std::string f = "[fluid]\ndensity = 1000\nviscosity = 1e-3\n";
  expect_error("unknown_key", replace_once(kFull, "cfl = 0.7", "cfll = 0.7"), "fluid.time.cfll",
               "cfll", "did you mean 'fluid.time.cfl'");
  expect_error("unknown_table", replace_once(kMinimal, "[fluid.time]", "[fluid.tme]"), "fluid.tme",
               "[fluid.tme]", "did you mean 'fluid.time'");
  expect_error("missing_dt", replace_once(kMinimal, "dt = 0.01", "dtt = 0.01"), "fluid.time.dt",
               "[fluid.time]", "missing required key (found unknown key 'dtt'");
  expect_error("no_time_table", kHead + "\n" + f, "fluid.time.dt", "[fluid]",
               "table [fluid.time] is absent");
  expect_error("negative_viscosity",
               replace_once(kMinimal, "viscosity = 1e-3", "viscosity = -1e-3"), "fluid.viscosity",
               "viscosity = -1e-3", "must be > 0 (got -0.001)");
  expect_error("zero_dt", replace_once(kMinimal, "dt = 0.01", "dt = 0"), "fluid.time.dt", "dt = 0",
               "must be > 0");
  expect_error("bad_scheme", replace_once(kFull, "\"crank_nicolson\"", "\"crank_nicholson\""),
               "fluid.time.scheme", "crank_nicholson", "did you mean 'crank_nicolson'");
  expect_error("bad_type", replace_once(kFull, "type = \"outflow\"", "type = \"noslip\""),
               "fluid.boundary[1].type", "noslip", "did you mean 'no_slip'");
  expect_error("key_of_other_kind",
               replace_once(kFull, "upwind_theta = 0.5", "upwind_theta = 0.5\ndelta_star = 0.2"),
               "fluid.stabilisation.delta_star", "delta_star = 0.2",
               "not used with kind = 'upwind'");
  expect_error(
      "iteration_key_with_extrapolation",
      replace_once(kFull, "[fluid.nonlinear]", "[fluid.nonlinear]\nmethod = \"extrapolated\""),
      "fluid.nonlinear.rel_tol", "rel_tol = 1e-7", "not used with method = 'extrapolated'");
  expect_error(
      "bad_linearisation",
      replace_once(kFull, "[fluid.nonlinear]", "[fluid.nonlinear]\nmethod = \"extrapolate\""),
      "fluid.nonlinear.method", "extrapolate", "did you mean 'extrapolated'");
  expect_error(
      "form_with_upwind",
      replace_once(kFull, "upwind_theta = 0.5", "upwind_theta = 0.5\nform = \"advective\""),
      "fluid.stabilisation.form", "form = \"advective\"", "not used with kind = 'upwind'");
  expect_error(
      "velocity_on_outflow",
      replace_once(kFull, "type = \"outflow\"", "type = \"outflow\"\nvelocity = [1, 0, 0]"),
      "fluid.boundary[1].velocity", "velocity = [1, 0, 0]",
      "not used by a boundary of type 'outflow'");
  expect_error("radius_on_dfg", replace_once(kFull, "\"poiseuille_tube\"", "\"dfg\""),
               "fluid.boundary[0].axis_point", "axis_point = [0, 0.5, 0.5]",
               "not used by an inflow profile 'dfg'");
  expect_error("missing_moving_velocity", replace_once(kFull, "velocity = [0, 0, 1e-3]\n", ""),
               "fluid.boundary[2].velocity", "[[fluid.boundary]]\npart = \"wall\"",
               "missing required key");
  expect_error("duplicate_part",
               replace_once(kFull, "part = \"outflow\"\ntype", "part = \"inflow\"\ntype"),
               "fluid.boundary[1].part", "part = \"inflow\"\ntype = \"outflow\"",
               "a condition for part 'inflow' is already given at line " +
                   std::to_string(line_containing(kFull, "[[fluid.boundary]]")));
  expect_error("half_scale", replace_once(kFull, "reference_area = 0.041\n", ""),
               "fluid.force[0].reference_velocity", "reference_velocity",
               "need both reference_velocity and reference_area");
  expect_error("bad_probe_name", replace_once(kFull, "name = \"centre\"", "name = \"a,b\""),
               "fluid.probe[0].name", "a,b", "CSV column names");
  const std::string steady = replace_once(kMinimal, "dt = 0.01", "dt = 0.01\nscheme = \"steady\"");
  expect_error("steady_table_without_steady", kMinimal + "\n[fluid.steady]\nrel_tol = 1e-9\n",
               "fluid.steady", "[fluid.steady]", "applies only to [fluid.time] scheme = 'steady'");
  expect_error("nonlinear_with_steady", replace_once(kFull, "\"crank_nicolson\"", "\"steady\""),
               "fluid.nonlinear", "[fluid.nonlinear]",
               "not used with [fluid.time] scheme = 'steady'");
  expect_error("cfl_with_steady",
               replace_once(steady, "scheme = \"steady\"", "scheme = \"steady\"\ncfl = 0.5"),
               "fluid.time.cfl", "cfl = 0.5", "not used with scheme = 'steady'");
  expect_error("steady_tolerances_zero", steady + "\n[fluid.steady]\nrel_tol = 0\nabs_tol = 0\n",
               "fluid.steady.rel_tol", "rel_tol = 0", "could never converge");
  expect_error("steady_restart_zero", steady + "\n[fluid.steady]\nrestart = 0\n",
               "fluid.steady.restart", "restart = 0", "must be");
  expect_error("no_mesh", "[run]\nt_end = 1\n\n" + f + "[fluid.time]\ndt = 0.1\n", "fluid",
               "[fluid]", "a [fluid] needs a [mesh] table");
}

/// The solver tables are read and validated with the case (config/solver_schema.hpp): a bad
/// solver key is refused by load_case itself, before any mesh is built or operator assembled
/// (`tumble check` and `tumble run` alike), with its own line and full key path.
TEST(FluidSchema, SolverTablesAreValidatedWhenTheCaseIsLoaded) {
  expect_error("bad_solver_key", replace_once(kFull, "omega = 0.6", "omga = 0.6"),
               "fluid.pressure.solver.preconditioner.smoother.omga", "omga",
               "did you mean 'fluid.pressure.solver.preconditioner.smoother.omega'");
  expect_error("bad_solver_value", replace_once(kFull, "max_iter = 77", "max_iter = 0"),
               "fluid.pressure.solver.max_iter", "max_iter = 0", "must be in [1, ");
  expect_error("no_solver_type", replace_once(kFull, "type = \"bicgstab\"\n", ""),
               "fluid.momentum.solver.type", "[fluid.momentum.solver]", "missing required key");
  // Read into the solvers module's settings, defaults filled in, lines and paths kept.
  const config::CaseParams p = config::load_case(write("solver_tables", kFull));
  ASSERT_TRUE(p.fluid->pressure_solver.present());
  const solvers::SolverConfig& ps = *p.fluid->pressure_solver.config;
  EXPECT_EQ(ps.key_path, "fluid.pressure.solver");
  EXPECT_EQ(ps.line, line_containing(kFull, "[fluid.pressure.solver]"));
  EXPECT_EQ(ps.stop.max_iter, 77);
  ASSERT_TRUE(ps.preconditioner);
  EXPECT_EQ(ps.preconditioner->type, solvers::SolverType::multigrid);
}

/// Errors found against the mesh (the app layer; `tumble check` runs the same code): the key,
/// its line, the list of parts.
TEST(FluidSchema, PartNamesAreCheckedWithTheirLines) {
  auto setup_error = [](const std::string& name, const std::string& text, const std::string& key,
                        const std::string& at, const std::string& fragment) {
    const std::string path = write(name, text);
    const config::CaseParams p = config::load_case(path);  // the schema accepts it
    const int line = line_containing(text, at);
    try {
      const mesh::MeshHierarchy h = app::build_mesh_hierarchy(p);
      app::make_fluid_case(p, h);
      ADD_FAILURE() << "no error for " << name;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  setup_error("bad_part", replace_once(kFull, "part = \"wall\"\ntype", "part = \"walls\"\ntype"),
              "fluid.boundary[2].part", "part = \"walls\"",
              "unknown boundary part 'walls'; the mesh's boundary parts are 'inflow', 'outflow', "
              "'wall' (did you mean 'wall'?)");
  setup_error("bad_force_part",
              replace_once(kFull, "part = \"inflow\"\n\n[[fluid.probe]]",
                           "part = \"cylinder\"\n\n[[fluid.probe]]"),
              "fluid.force[1].part", "part = \"cylinder\"", "unknown boundary part 'cylinder'");
  setup_error("force_on_outflow",
              replace_once(kFull, "part = \"inflow\"\n\n[[fluid.probe]]",
                           "part = \"outflow\"\n\n[[fluid.probe]]"),
              "fluid.force[1].part", "part = \"outflow\"\n\n[[fluid.probe]]", "is an outflow");

  // A probe outside the mesh: named by its key when the probes are located.
  const std::string text = replace_once(kFull, "[0.5, 0.5, 0.5]", "[0.5, 0.5, 1.5]");
  const config::CaseParams p = config::load_case(write("probe_outside", text));
  const mesh::MeshHierarchy h = app::build_mesh_hierarchy(p);
  const app::FluidCase c = app::make_fluid_case(p, h);
  try {
    app::locate_probes(p, c, h.finest());
    ADD_FAILURE() << "probe outside the mesh accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "fluid.probe[0].position") << e.what();
    EXPECT_EQ(e.line(), line_containing(text, "[0.5, 0.5, 1.5]")) << e.what();
    EXPECT_NE(std::string(e.what()).find("probe 'centre' at (0.5, 0.5, 1.5) is not inside"),
              std::string::npos)
        << e.what();
  }
}

/// Lines without comments (the effective configuration names its source in a comment).
std::string without_comments(const std::string& text) {
  std::string out, line;
  std::istringstream in(text);
  while (std::getline(in, line))
    if (line.rfind('#', 0) != 0) out += line + "\n";
  return out;
}

TEST(FluidSchema, EffectiveConfigRoundTripsWithTheSolverTables) {
  for (const std::string* text : {&kMinimal, &kFull}) {
    const config::CaseParams a = config::load_case(write("rt_source", *text));
    const std::string eff = config::effective_config_toml(a);
    const std::string copy = dir("rt_copy") + "/effective.toml";
    std::ofstream(copy) << eff;
    const config::CaseParams b = config::load_case(copy);
    ASSERT_TRUE(b.fluid.has_value()) << eff;
    const FluidParams &x = *a.fluid, &y = *b.fluid;
    EXPECT_EQ(x.density, y.density);
    EXPECT_EQ(x.viscosity, y.viscosity);
    EXPECT_EQ(x.convection, y.convection);
    EXPECT_EQ(x.lumped_mass, y.lumped_mass);
    EXPECT_EQ(x.time.dt, y.time.dt);
    EXPECT_EQ(x.time.scheme, y.time.scheme);
    EXPECT_EQ(x.time.cfl, y.time.cfl);
    EXPECT_EQ(x.time.steady_tol, y.time.steady_tol);
    EXPECT_EQ(x.stabilisation.kind, y.stabilisation.kind);
    EXPECT_EQ(x.stabilisation.delta_star, y.stabilisation.delta_star);
    EXPECT_EQ(x.stabilisation.upwind_theta, y.stabilisation.upwind_theta);
    EXPECT_EQ(x.nonlinear.rel_tol, y.nonlinear.rel_tol);
    EXPECT_EQ(x.nonlinear.min_iter, y.nonlinear.min_iter);
    EXPECT_EQ(x.nonlinear.damping, y.nonlinear.damping);
    ASSERT_EQ(x.boundaries.size(), y.boundaries.size());
    for (std::size_t i = 0; i < x.boundaries.size(); ++i) {
      const config::FluidBoundaryParams &u = x.boundaries[i], &v = y.boundaries[i];
      EXPECT_EQ(u.part, v.part);
      EXPECT_EQ(u.type, v.type);
      EXPECT_EQ(u.profile, v.profile);
      EXPECT_EQ(u.velocity, v.velocity);
      EXPECT_EQ(u.u_max, v.u_max);
      EXPECT_EQ(u.radius, v.radius);
      EXPECT_EQ(u.axis_point, v.axis_point);
      EXPECT_EQ(u.axis_direction, v.axis_direction);
      EXPECT_EQ(u.ramp_time, v.ramp_time);
    }
    ASSERT_EQ(x.forces.size(), y.forces.size());
    for (std::size_t i = 0; i < x.forces.size(); ++i) {
      EXPECT_EQ(x.forces[i].name, y.forces[i].name);
      EXPECT_EQ(x.forces[i].part, y.forces[i].part);
      EXPECT_EQ(x.forces[i].reference_velocity, y.forces[i].reference_velocity);
      EXPECT_EQ(x.forces[i].reference_area, y.forces[i].reference_area);
    }
    ASSERT_EQ(x.probes.size(), y.probes.size());
    for (std::size_t i = 0; i < x.probes.size(); ++i) {
      EXPECT_EQ(x.probes[i].name, y.probes[i].name);
      EXPECT_EQ(x.probes[i].position, y.probes[i].position);
    }
    EXPECT_EQ(x.momentum_solver.present(), y.momentum_solver.present());
    EXPECT_EQ(x.pressure_solver.present(), y.pressure_solver.present());
    // The solver tables read back to the same configuration (key paths and values).
    const solvers::SolverConfig pa = app::pressure_solver_config(x),
                                pb = app::pressure_solver_config(y);
    EXPECT_EQ(app::describe_solver_config(pa, 3), app::describe_solver_config(pb, 3));
    EXPECT_EQ(app::describe_solver_config(app::momentum_solver_config(x), 3),
              app::describe_solver_config(app::momentum_solver_config(y), 3));
    // And the text is a fixed point.
    EXPECT_EQ(without_comments(config::effective_config_toml(b)), without_comments(eff));
  }
  // The full case: the solver tables are in the text, under their full paths.
  const std::string eff = config::effective_config_toml(config::load_case(write("rt2", kFull)));
  EXPECT_NE(eff.find("[fluid.pressure.solver.preconditioner.smoother]\nomega = 0.6\nsteps = 2\n"
                     "type = \"jacobi\"\n"),
            std::string::npos)
      << eff;
  EXPECT_NE(eff.find("[fluid.momentum.solver]\nrel_tol = 1e-06\ntype = \"bicgstab\"\n"),
            std::string::npos)
      << eff;
}

}  // namespace
