/// `tumble run` and `tumble check` of fluid-only cases (app/fluid_run.hpp, app/fluid_setup.hpp,
/// docs/case-file.md "Fluid") on a lid-driven cavity of 4 x 4 x 4 cubes (2^3 refined once):
/// a 3-step run exits 0 and writes fluid.csv with the documented columns and one row per step
/// plus t = 0 (times, dt, coefficients = 2 F / (rho U^2 A), kinetic energy growing from rest,
/// divergence at solver tolerance), frames every frame_interval, rows every series_interval plus
/// the last; `check` prints the configured solver trees, which are exactly the trees of the
/// run's solvers.txt; the CFL limit gives the closed-form first step and the last step ends at
/// t_end; steady_tol stops a Stokes run early; SIGINT stops with status 130 after a complete
/// last row; a diverging pressure solve exits 3; bad solver keys, part names, a missing
/// --restart checkpoint, mesh-only cases and a [coupling] without [dem] exit 2 naming file,
/// line and key and write nothing.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_run.hpp"
#include "support/run_files.hpp"

namespace {

namespace fs = std::filesystem;
using Result = tumble::test::CliResult;
using tumble::test::line_containing;
using tumble::test::read_csv;
using tumble::test::replace_once;
using tumble::test::slurp;
using Csv = tumble::test::Csv;

const tumble::test::CliScratch cli("fluid_cli");

/// A lid-driven cavity [0, 1]^3, 4^3 cubes, lid z = 1 moving with 1 m/s in x.
const std::string kLid = R"([run]
name = "lid"
t_end = 0.3
progress_interval = 1e-9

[output]
directory = "out"

[mesh]
kind = "box"
cells = [2, 2, 2]
upper = [1, 1, 1]
side_names = ["wall", "wall", "wall", "wall", "wall", "lid"]
refinements = 1

[fluid]
density = 2.0
viscosity = 0.02

[fluid.time]
dt = 0.1

[[fluid.boundary]]
part = "lid"
type = "moving_wall"
velocity = [1, 0, 0]

[[fluid.force]]
part = "lid"
reference_velocity = 0.5
reference_area = 2.0

[[fluid.probe]]
name = "centre"
position = [0.5, 0.5, 0.5]
)";

const std::string kHeader =
    "time,dt,kinetic_energy,lid_fx_volume,lid_fy_volume,lid_fz_volume,lid_fx_surface,"
    "lid_fy_surface,lid_fz_surface,lid_cx_volume,lid_cy_volume,lid_cz_volume,lid_cx_surface,"
    "lid_cy_surface,lid_cz_surface,p_centre,nonlinear_iterations,momentum_iterations,"
    "pressure_iterations,pressure_residual,max_divergence,velocity_change,converged";

TEST(FluidRunCli, ThreeStepsWriteTheSeriesAndTheSummary) {
  const std::string dir = cli.make_case("three_steps", kLid);
  const Result r = cli.tumble("run case.toml --threads 1", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  for (const char* f : {"case.effective.toml", "solvers.txt", "fluid.csv", "summary.txt"})
    EXPECT_TRUE(fs::exists(dir + "/out/" + f)) << f;
  EXPECT_FALSE(fs::exists(dir + "/out/fluid.xdmf"));  // frame_interval = 0: no frames
  EXPECT_EQ(slurp(dir + "/out/fluid.csv").substr(0, kHeader.size() + 1), kHeader + "\n");

  const Csv c = read_csv(dir + "/out/fluid.csv");
  ASSERT_EQ(c.rows.size(), 4u);  // t = 0 and 3 steps (series_interval = 0: every step)
  // Coefficient scale 2 / (rho U^2 A) = 2 / (2 * 0.25 * 2) = 2; the product is exact.
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(c.at(i, "time"), 0.1 * static_cast<double>(i), 1e-15);  // summed steps
    EXPECT_EQ(c.at(i, "dt"), i == 0 ? 0.0 : 0.1);
    EXPECT_EQ(c.at(i, "converged"), 1.0);
    for (const char* m : {"volume", "surface"})
      for (const char* x : {"x", "y", "z"})
        EXPECT_EQ(c.at(i, std::string("lid_c") + x + "_" + m),
                  2.0 * c.at(i, std::string("lid_f") + x + "_" + m));
    if (i == 0) continue;
    EXPECT_GT(c.at(i, "nonlinear_iterations"), 0);
    EXPECT_GT(c.at(i, "momentum_iterations"), 0);
    EXPECT_GT(c.at(i, "pressure_iterations"), 0);
    // Projection: B^T u at the pressure solver's tolerance (rel 1e-10 of an O(1e-2) defect).
    EXPECT_LT(c.at(i, "max_divergence"), 1e-9);
    // The lid drives the fluid from rest: the energy grows during the spin-up, and the fluid
    // drags the lid backwards (both force methods).
    EXPECT_GT(c.at(i, "kinetic_energy"), c.at(i - 1, "kinetic_energy"));
    EXPECT_LT(c.at(i, "lid_fx_volume"), 0.0);
    EXPECT_LT(c.at(i, "lid_fx_surface"), 0.0);
    EXPECT_GT(c.at(i, "velocity_change"), 0.0);
    EXPECT_TRUE(std::isfinite(c.at(i, "p_centre")));
  }
  // Progress line (progress_interval ~ 0: every step) and the summary, on stderr and in the file.
  EXPECT_NE(r.err.find("t = 0.3 s (100.0%)  step 3  "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("  dt 0.1 s  nonlinear "), std::string::npos) << r.err;
  const std::string summary = slurp(dir + "/out/summary.txt");
  EXPECT_NE(summary.find("fluid run summary: 3 steps to t = 0.3 s (reached t_end), 64 elements "
                         "/ 240 faces on the finest of 2 levels"),
            std::string::npos)
      << summary;
  for (const char* phase :
       {"setup", "assembly", "momentum solves", "pressure solves", "projection update", "rows"})
    EXPECT_NE(summary.find(phase), std::string::npos) << phase;
  EXPECT_NE(r.err.find(summary), std::string::npos);
}

TEST(FluidRunCli, FramesAndRowsFollowTheirIntervals) {
  const std::string dir = cli.make_case(
      "intervals",
      replace_once(kLid, "directory = \"out\"",
                   "directory = \"out\"\nframe_interval = 0.1\nseries_interval = 0.2"));
  const Result r = cli.tumble("run case.toml -o res -q", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const Csv c = read_csv(dir + "/res/fluid.csv");
  ASSERT_EQ(c.rows.size(), 3u);  // t = 0, 0.2 (a multiple of 0.2) and the last step 0.3
  EXPECT_NEAR(c.at(1, "time"), 0.2, 1e-15);
  EXPECT_NEAR(c.at(2, "time"), 0.3, 1e-15);
  for (int k = 0; k < 4; ++k)  // t = 0, 0.1, 0.2, 0.3
    EXPECT_TRUE(fs::exists(dir + "/res/frames/fluid_00000" + std::to_string(k) + ".h5")) << k;
  EXPECT_FALSE(fs::exists(dir + "/res/frames/fluid_000004.h5"));
  const std::string xdmf = slurp(dir + "/res/fluid.xdmf");
  for (const char* field : {"velocity", "pressure", "divergence", "vorticity"})
    EXPECT_NE(xdmf.find("Name=\"" + std::string(field) + "\""), std::string::npos) << field;
  EXPECT_TRUE(r.err.find("t = 0.3 s (100.0%)") == std::string::npos) << "quiet run printed";
}

/// Lines without leading blanks and without the two headers of NavierStokes::describe().
std::vector<std::string> tree_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t b = line.find_first_not_of(' ');
    if (b == std::string::npos) continue;
    out.push_back(line.substr(b));
  }
  return out;
}

TEST(FluidRunCli, CheckPrintsTheSolverTreesThatTheRunUses) {
  const std::string solvers = R"(
[fluid.momentum.solver]
type = "bicgstab"
rel_tol = 1e-6
[fluid.momentum.solver.preconditioner]
type = "multigrid"
cycle = "F"
pre_steps = 1
[fluid.momentum.solver.preconditioner.smoother]
type = "ssor"
omega = 0.9

[fluid.pressure.solver]
type = "cg"
rel_tol = 1e-9
max_iter = 60
[fluid.pressure.solver.preconditioner]
type = "multigrid"
[fluid.pressure.solver.preconditioner.smoother]
type = "jacobi"
omega = 0.6
steps = 2
)";
  for (const std::string& text : {kLid, kLid + solvers}) {
    const std::string dir =
        cli.make_case("trees", replace_once(text, "t_end = 0.3", "t_end = 0.1"));
    const Result check = cli.tumble("check case.toml", dir);
    ASSERT_EQ(check.status, 0) << check.err;
    EXPECT_NE(check.out.find("[fluid] density = 2.0, viscosity = 0.02"), std::string::npos)
        << check.out;
    EXPECT_NE(check.out.find("fluid: nu = mu / rho = 0.01 m^2/s"), std::string::npos) << check.out;
    EXPECT_NE(check.out.find("part 'wall' (id 0): no_slip (not listed)"), std::string::npos);
    EXPECT_NE(check.out.find("part 'lid' (id 1): moving_wall velocity (1, 0, 0)"),
              std::string::npos);
    const Result run = cli.tumble("run case.toml -q", dir);
    ASSERT_EQ(run.status, 0) << run.err;
    // The run's assembled trees (solvers.txt), line by line, in the check output in order.
    const std::vector<std::string> trees = tree_lines(slurp(dir + "/out/solvers.txt"));
    const std::vector<std::string> printed = tree_lines(check.out);
    std::size_t pos = 0, matched = 0;
    for (const std::string& line : trees) {
      if (line.rfind("momentum (", 0) == 0 || line.rfind("pressure Poisson", 0) == 0) continue;
      const auto it = std::find(printed.begin() + static_cast<long>(pos), printed.end(), line);
      EXPECT_NE(it, printed.end()) << "not in the check output: " << line << "\n" << check.out;
      if (it != printed.end()) pos = static_cast<std::size_t>(it - printed.begin()) + 1;
      ++matched;
    }
    EXPECT_GE(matched, 5u);  // at least the MG solve, its smoother and coarse solver, CG + MG
  }
  EXPECT_NE(slurp(cli.root() + "/trees/out/solvers.txt").find("bicgstab rel_tol=1e-6"),
            std::string::npos);
}

TEST(FluidRunCli, CflLimitsTheStepAndTheLastStepEndsAtTEnd) {
  std::string text = replace_once(kLid, "dt = 0.1", "dt = 0.1\ncfl = 0.01");
  text = replace_once(text, "t_end = 0.3", "t_end = 0.05");
  const std::string dir = cli.make_case("cfl", text);
  const Result r = cli.tumble("run case.toml -q", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const Csv c = read_csv(dir + "/out/fluid.csv");
  ASSERT_GE(c.rows.size(), 4u);
  // At rest only the lid faces carry u = (1, 0, 0): the elements below the lid have the mean
  // velocity 1/6 of it and h = |T|^(1/3) = 1/4, so the first step is 0.01 * 0.25 * 6 = 0.015.
  EXPECT_NEAR(c.at(1, "dt"), 0.015, 1e-15);
  double sum = 0;
  for (std::size_t i = 1; i < c.rows.size(); ++i) {
    EXPECT_LE(c.at(i, "dt"), 0.1);
    sum += c.at(i, "dt");
  }
  EXPECT_NEAR(c.at(c.rows.size() - 1, "time"), 0.05, 1e-15);  // the last step is shortened
  EXPECT_NEAR(sum, 0.05, 1e-15);
}

TEST(FluidRunCli, SteadyTolStopsAStokesRunEarly) {
  // Stokes flow with a steady lid: the discrete projection approaches the steady solution
  // geometrically (viscous decay, nu = 0.05 m^2/s, and the pressure splitting; measured: about
  // 0.75 per step at dt = 0.25 s), so steady_tol = 1e-6 is met after some 35 of the 400 steps
  // to t_end.
  std::string text = replace_once(kLid, "viscosity = 0.02", "viscosity = 0.1\nconvection = false");
  text =
      replace_once(text, "dt = 0.1", "dt = 0.25\nscheme = \"backward_euler\"\nsteady_tol = 1e-6");
  text = replace_once(text, "t_end = 0.3", "t_end = 100.0");
  const std::string dir = cli.make_case("steady", text);
  const Result r = cli.tumble("run case.toml -q", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const Csv c = read_csv(dir + "/out/fluid.csv");
  const std::size_t n = c.rows.size();
  ASSERT_GE(n, 3u);
  EXPECT_LT(n, 100u) << "did not stop early";
  EXPECT_LT(c.at(n - 1, "time"), 100.0);
  EXPECT_LT(c.at(n - 1, "velocity_change"), 1e-6);
  for (std::size_t i = 1; i + 1 < n; ++i) EXPECT_GE(c.at(i, "velocity_change"), 1e-6) << i;
  EXPECT_NE(r.err.find("steady state: relative velocity change"), std::string::npos) << r.err;
  EXPECT_NE(slurp(dir + "/out/summary.txt").find("(steady state: relative velocity change"),
            std::string::npos);
}

TEST(FluidRunCli, SigintStopsAfterACompleteLastRow) {
  const std::string dir = cli.make_case("sigint", replace_once(kLid, "t_end = 0.3", "t_end = 1e6"));
  // Interrupted once the row of t = 0.2 s is there (header, t = 0, 0.1, 0.2: four lines).
  tumble::test::SignalRun how;
  how.series = "fluid.csv";
  how.seconds_after = 0;
  how.give_up_seconds = 60;
  how.threads = "1";
  how.quiet = false;
  how.stderr_file = dir + "/stderr.txt";
  const int status =
      tumble::test::run_and_signal(dir + "/case.toml", dir + "/out", 0.15, SIGINT, how);
  EXPECT_EQ(status, 130);
  const std::string csv = slurp(dir + "/out/fluid.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');  // the last row is complete
  const Csv c = read_csv(dir + "/out/fluid.csv");
  ASSERT_GE(c.rows.size(), 4u);
  for (std::size_t i = 1; i < c.rows.size(); ++i) EXPECT_GT(c.at(i, "time"), c.at(i - 1, "time"));
  EXPECT_NE(slurp(dir + "/stderr.txt").find("stopped by signal 2"), std::string::npos);
  EXPECT_NE(slurp(dir + "/out/summary.txt").find("(stopped by signal 2)"), std::string::npos);
}

TEST(FluidRunCli, ADivergingSolveExits3WithTheNumbers) {
  // Jacobi with omega = 1.95 as the pressure solver: omega * lambda_max(D^-1 A) > 2 for the
  // Schur complement, so the iteration grows and reports `diverged`.
  const std::string dir =
      cli.make_case("diverged", kLid +
                                    "\n[fluid.pressure.solver]\ntype = \"jacobi\"\nomega = 1.95\n"
                                    "rel_tol = 1e-10\nmax_iter = 1000\ndivergence_factor = 10\n");
  const Result r = cli.tumble("run case.toml -q", dir);
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("the fluid solver diverged in step 1 (t = 0.1 s, dt = 0.1 s): sub-step "
                       "1: the pressure solve diverged (residual "),
            std::string::npos)
      << r.err;
  EXPECT_EQ(read_csv(dir + "/out/fluid.csv").rows.size(), 2u);  // t = 0 and the failed step
  EXPECT_NE(slurp(dir + "/out/summary.txt").find("(diverged)"), std::string::npos);
}

TEST(FluidRunCli, BadInputExits2NamingFileLineAndKeyAndWritesNothing) {
  const std::string bad_solver =
      kLid +
      "\n[fluid.pressure.solver]\ntype = \"cg\"\n[fluid.pressure.solver.preconditioner]\n"
      "type = \"multigrid\"\n[fluid.pressure.solver.preconditioner.smoother]\n"
      "type = \"jacobi\"\nomga = 0.6\n";
  const std::string solver_msg =
      "case.toml:" + std::to_string(line_containing(bad_solver, "omga")) +
      ": key 'fluid.pressure.solver.preconditioner.smoother.omga': unknown key (did you mean "
      "'fluid.pressure.solver.preconditioner.smoother.omega'?)";
  for (const char* cmd : {"check case.toml", "run case.toml"})
    cli.expect_refused("bad_solver", bad_solver, cmd, solver_msg);

  const std::string bad_part = replace_once(kLid, "part = \"lid\"\ntype", "part = \"lids\"\ntype");
  for (const char* cmd : {"check case.toml", "run case.toml -o res"})
    cli.expect_refused(
        "bad_part", bad_part, cmd,
        "case.toml:" + std::to_string(line_containing(bad_part, "\"lids\"")) +
            ": key 'fluid.boundary[0].part': unknown boundary part 'lids'; the mesh's "
            "boundary parts are 'wall', 'lid' (did you mean 'lid'?)");

  // Restart itself: tests/regression/restart_fluid_*_test.cpp; a missing checkpoint is found
  // before anything is written.
  cli.expect_refused("restart", kLid, "run case.toml --restart out/checkpoint_latest.h5",
                     "out/checkpoint_latest.h5: cannot open the checkpoint (no such regular file)");

  const std::string mesh_only = kLid.substr(0, kLid.find("[fluid]"));
  cli.expect_refused("mesh_only", mesh_only, "run case.toml",
                     "case.toml:" + std::to_string(line_containing(mesh_only, "[mesh]")) +
                         ": the case has a [mesh] but neither a [dem] nor a [fluid] table: nothing "
                         "to run");
  // A coupling table needs particles (coupled runs: tests/unit/app/coupled_run_cli_test.cpp).
  const std::string coupling = kLid + "\n[coupling]\nloads = \"staircase\"\n";
  for (const char* cmd : {"check case.toml", "run case.toml"})
    cli.expect_refused("coupling_without_dem", coupling, cmd,
                       "case.toml:" + std::to_string(line_containing(coupling, "[coupling]")) +
                           ": key 'coupling': a [coupling] table needs [dem], [mesh] and [fluid]");
}

/// Every step fails to converge: one nonlinear iteration with a tolerance it cannot meet.
std::string never_converging(int max_unconverged) {
  return replace_once(
             kLid, "progress_interval = 1e-9\n",
             "progress_interval = 1e-9\ncheckpoint_interval = 0\nmax_unconverged_steps = " +
                 std::to_string(max_unconverged) + "\n") +
         "\n[fluid.nonlinear]\nrel_tol = 1e-14\nabs_tol = 1e-30\nmax_iter = 1\n";
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(FluidRunCli, StepsThatNeverConvergeStopTheRunWithStatus3AndACheckpoint) {
  // run.max_unconverged_steps = 1: the second non-converged step stops the run.
  const std::string dir = cli.make_case("unconverged", never_converging(1));
  const Result r = cli.tumble("run case.toml", dir);
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("2 fluid steps did not converge, more than run.max_unconverged_steps = 1"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(dir + "/out/checkpoint_latest.h5")) << "a final checkpoint";
  EXPECT_EQ(read_csv(dir + "/out/fluid.csv").rows.size(), 3u);  // t = 0 and the two steps
  const std::string summary = slurp(dir + "/out/summary.txt");
  EXPECT_NE(summary.find("(too many steps not converged)"), std::string::npos) << summary;
  // The repeated warning is printed once; the summary counts both.
  EXPECT_EQ(occurrences(r.err, "did not converge: sub-step"), 1u) << r.err;
  EXPECT_NE(summary.find("fluid steps that did not converge: 2 times"), std::string::npos)
      << summary;
}

TEST(FluidRunCli, StepsThatDoNotConvergeWithinTheLimitRunToTheEnd) {
  const std::string dir = cli.make_case("unconverged_ok", never_converging(3));
  const Result r = cli.tumble("run case.toml", dir);
  EXPECT_EQ(r.status, 0) << r.err;  // 3 steps, all within the limit of 3
  EXPECT_NE(slurp(dir + "/out/summary.txt").find("3 steps not converged"), std::string::npos);
}

TEST(FluidRunCli, TheClockStampsRowsAndFramesWithStepTimesDt) {
  // Seven steps of 0.1: a running sum of the steps gives 0.69999999999999996 (and the sum of
  // the theta-scheme's sub-steps another value), the clock's 7 x 0.1 is 0.70000000000000007,
  // the time every row and frame of that instant must carry.
  const std::string text =
      replace_once(replace_once(kLid, "t_end = 0.3", "t_end = 0.7"), "directory = \"out\"\n",
                   "directory = \"out\"\nframe_interval = 0.1\n");
  const std::string dir = cli.make_case("clock", text);
  ASSERT_EQ(cli.tumble("run case.toml -q", dir).status, 0);
  const Csv c = read_csv(dir + "/out/fluid.csv");
  ASSERT_EQ(c.rows.size(), 8u);
  for (std::size_t n = 0; n < c.rows.size(); ++n)
    EXPECT_EQ(c.at(n, "time"), static_cast<double>(n) * 0.1) << n;  // bitwise: n x dt
  EXPECT_NE(slurp(dir + "/out/fluid.xdmf").find("<Time Value=\"0.70000000000000007\""),
            std::string::npos);
}

TEST(FluidRunCli, ThreadsAboveTheCoresAreCappedWithAWarning) {
  const std::string dir =
      cli.make_case("threads", replace_once(kLid, "t_end = 0.3", "t_end = 0.1"));
  const Result r = cli.tumble("run case.toml -q --threads 100000", dir);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("100000 threads asked for (--threads), the machine has"), std::string::npos)
      << r.err;
}

}  // namespace
