/// `tumble run` and `tumble check` of coupled fluid-particle cases (app/coupled_run.hpp,
/// app/coupled_run_output.hpp, config/coupling_schema.hpp; docs/case-file.md "Coupling") on a
/// closed 40 mm cube of 8^3 elements with one sphere (d = 15 mm, rho 1120 kg/m^3) in the ten
/// Cate E4 oil, released at rest:
///  - a run exits 0 and writes every documented file: coupling.csv with its header and one row
///    per step plus t = 0, fluid.csv and series.csv with as many rows, fluid and particle
///    frames together; the sphere sinks (vz < 0) and the hydrodynamic force opposes the motion
///    (fz > 0) but stays below the net weight (rho_p - rho_f) V g, since the sphere accelerates
///    downwards from rest; the effective configuration has the [coupling] table and
///    dem.fluid_density = fluid.density (filled in);
///  - `check` reports the coupling and the sub-cycling;
///  - AP2's default traction is the residual one (check names it, the effective configuration
///    records it); AP2 with `staircase_traction = "face_mean"` is named by check, kept in the
///    effective configuration, and gives a force that opposes the motion below the net weight;
///  - a run continued from a checkpoint writes the same rows as the straight run, bit for bit,
///    and two identical runs write identical files;
///  - input errors (fluid step not a multiple of the DEM step, a differing dem.fluid_density,
///    fluid.time.cfl, the steady scheme, an unknown staircase_traction or outside_rule,
///    outside_rule with blend_outside = false, a particle outside the mesh, a DEM checkpoint for a
///    coupled case and a coupled checkpoint for a DEM or fluid-only case) exit 2 naming file, line
///    and key; outside_rule = "line_interpolation" is named by check.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_run.hpp"
#include "support/run_files.hpp"
#include "support/run_folder_compare.hpp"

namespace {

namespace fs = std::filesystem;
using Result = tumble::test::CliResult;
using tumble::test::csv_fields;
using tumble::test::file_lines;
using tumble::test::line_containing;
using tumble::test::listing;
using tumble::test::replace_once;
using tumble::test::slurp;

const tumble::test::CliScratch cli("coupled_cli");

const std::string kRunAndOutput = R"([run]
name = "cube"
t_end = 0.05
progress_interval = 1e-9
checkpoint_interval = 0.03

[output]
directory = "out"
frame_interval = 0.02
)";

const std::string kMeshAndFluid = R"(
[mesh]
kind = "box"
cells = [2, 2, 2]
upper = [0.04, 0.04, 0.04]
refinements = 2

[fluid]
density = 960.0
viscosity = 0.058

[fluid.time]
dt = 0.01
)";

const std::string kCoupling = R"(
[coupling]
loads = "staircase"
)";

const std::string kDem = R"(
[dem]
dt = 1e-4
domain_min = [0, 0, 0]
domain_max = [0.04, 0.04, 0.04]

[[dem.materials]]
name = "nylon"
youngs_modulus = 1e7
density = 1120
tangential_stiffness = 1e3
rolling_stiffness = 1e-4

[[dem.walls]]
kind = "box"
material = "nylon"
box_min = [0, 0, 0]
box_max = [0.04, 0.04, 0.04]

[[dem.fill]]
kind = "lattice"
region_min = [0.0125, 0.0125, 0.015]
region_max = [0.0275, 0.0275, 0.03]
count = 1
radius = 0.0075
material = "nylon"
)";

const std::string kCube = kRunAndOutput + kMeshAndFluid + kCoupling + kDem;

/// `given.h5` in the case folder: a copy of `from`.
std::function<void(const std::string&)> given_checkpoint(const std::string& from) {
  return [from](const std::string& dir) { fs::copy_file(from, dir + "/given.h5"); };
}

TEST(CoupledRunCli, RunWritesTheCoupledOutputAndTheSphereSinks) {
  const std::string dir = cli.make_case("run", kCube);
  const Result r = cli.tumble("run case.toml --threads 1", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("density ratio rho_p / rho_f: nylon 1.167"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("staggered coupling (docs/coupling.md): step-to-step oscillation"),
            std::string::npos)
      << r.err;  // the stability diagnostic
  EXPECT_NE(r.err.find("coupled run summary: 5 steps"), std::string::npos) << r.err;
  const std::string out = dir + "/out";
  for (const char* f :
       {"case.effective.toml", "solvers.txt", "fluid.csv", "series.csv", "coupling.csv",
        "fluid.xdmf", "particles.xdmf", "walls.xdmf", "summary.txt", "checkpoint_latest.h5"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;

  const std::vector<std::string> c = file_lines(out + "/coupling.csv");
  ASSERT_EQ(c.size(), 7u);  // header, t = 0 and 5 steps
  EXPECT_EQ(c[0], "time,id,radius,x,y,z,vx,vy,vz,wx,wy,wz,fx,fy,fz,tx,ty,tz");
  EXPECT_EQ(file_lines(out + "/fluid.csv").size(), 7u);
  EXPECT_EQ(file_lines(out + "/series.csv").size(), 7u);
  const std::vector<double> last = csv_fields(c.back());
  ASSERT_EQ(last.size(), 18u);
  EXPECT_NEAR(last[0], 0.05, 1e-12);
  EXPECT_EQ(last[2], 0.0075);
  const double vz = last[8], fz = last[14];
  // Net weight (rho_p - rho_f) V g of the sphere (P3).
  const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(0.0075, 3);
  const double weight = (1120.0 - 960.0) * volume * 9.81;
  EXPECT_LT(vz, 0.0);
  // The force opposes the motion and, while the sphere still accelerates, is below the net
  // weight; the free-fall bound: |vz| < (rho_p - rho_f) g t / rho_p.
  EXPECT_GT(fz, 0.0);
  EXPECT_LT(fz, weight);
  EXPECT_LT(-vz, (1120.0 - 960.0) / 1120.0 * 9.81 * 0.05);

  // Frames at 0, 0.02, 0.04 and the end, fluid and particles together.
  auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(slurp(out + "/fluid.xdmf"), "<Time Value="), 4u);
  EXPECT_EQ(count(slurp(out + "/particles.xdmf"), "<Time Value="), 4u);
  const std::string effective = slurp(out + "/case.effective.toml");
  EXPECT_NE(effective.find("[coupling]\nloads = \"staircase\""), std::string::npos) << effective;
  EXPECT_NE(effective.find("staircase_traction = \"residual\""), std::string::npos) << effective;
  EXPECT_NE(effective.find("fluid_density = 960.0"), std::string::npos) << effective;
}

TEST(CoupledRunCli, StaircaseWithTheFaceMeanTractionRunsAndTheForceOpposesTheMotion) {
  // AP2 with staircase_traction = "face_mean" (coupling/hydrodynamic_loads.hpp) through the
  // case file, and the default (residual) named by check: check names each, the effective
  // configuration keeps the choice, and the run's force is physical (opposes the motion, below
  // the net weight while the sphere accelerates; the same bounds as the default run above).
  const Result d = cli.tumble("check case.toml", cli.make_case("default_traction", kCube));
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_NE(d.out.find("AP2, staircase of element faces, residual traction"), std::string::npos)
      << d.out;
  const std::string text =
      replace_once(kCube, "loads = \"staircase\"\n",
                   "loads = \"staircase\"\nstaircase_traction = \"face_mean\"\n");
  const std::string dir = cli.make_case("face_mean", text);
  const Result c = cli.tumble("check case.toml", dir);
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("AP2, staircase of element faces, face_mean traction"), std::string::npos)
      << c.out;
  const Result r = cli.tumble("run case.toml --threads 1", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(dir + "/out/case.effective.toml").find("staircase_traction = \"face_mean\""),
            std::string::npos);
  const std::vector<double> last = csv_fields(file_lines(dir + "/out/coupling.csv").back());
  ASSERT_EQ(last.size(), 18u);
  const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(0.0075, 3);
  const double weight = (1120.0 - 960.0) * volume * 9.81;
  EXPECT_LT(last[8], 0.0);
  EXPECT_GT(last[14], 0.0);
  EXPECT_LT(last[14], weight);
}

TEST(CoupledRunCli, CheckReportsTheCouplingAndTheSubCycling) {
  const std::string dir = cli.make_case("check", kCube);
  const Result r = cli.tumble("check case.toml", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("coupling: loads staircase (AP2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fluid dt = 0.01 s = 100 DEM steps of 0.0001 s; buoyancy with rho_f = "
                       "960 kg/m^3"),
            std::string::npos)
      << r.out;
}

TEST(CoupledRunCli, RestartFromACheckpointWritesTheStraightRunsRows) {
  // AP2 with the default (residual) traction, and with the reaction traction, whose force
  // depends on the rigid motion the step before imposed (carried in the checkpoint: without it
  // the first step after the restart would see no inside acceleration and the rows differ).
  for (const std::string traction : {"", "reaction"}) {
    const std::string text =
        traction.empty()
            ? kCube
            : replace_once(kCube, "loads = \"staircase\"\n",
                           "loads = \"staircase\"\nstaircase_traction = \"" + traction + "\"\n");
    const std::string dir = cli.make_case("restart" + traction, text);
    ASSERT_EQ(cli.tumble("run case.toml -o straight --threads 1", dir).status, 0);
    const std::string ckpt = dir + "/straight/checkpoints/checkpoint_000000.h5";  // t = 0.03
    ASSERT_TRUE(fs::exists(ckpt));
    const Result r = cli.tumble("run case.toml -o again --threads 2 --restart " + ckpt, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* f : {"coupling.csv", "fluid.csv", "series.csv"}) {
      const std::vector<std::string> a = file_lines(dir + "/straight/" + f);
      const std::vector<std::string> b = file_lines(dir + "/again/" + f);
      // A restart into an empty folder writes the header and the rows after the checkpoint:
      // steps 4 and 5 (one row each; coupling.csv has one particle).
      ASSERT_EQ(b.size(), 3u) << f << traction;
      EXPECT_EQ(b[0], a[0]) << f << traction;
      EXPECT_EQ(b[1], a[a.size() - 2]) << f << traction;  // bit for bit (17 significant digits)
      EXPECT_EQ(b[2], a[a.size() - 1]) << f << traction;
    }
  }
}

TEST(CoupledRunCli, RestartInItsOwnFolderContinuesEveryOutputFileExactly) {
  // The reaction traction (it carries the coupling's state in the checkpoint's /coupling).
  const std::string text = replace_once(kCube, "loads = \"staircase\"\n",
                                        "loads = \"staircase\"\nstaircase_traction = "
                                        "\"reaction\"\n");
  const std::string dir = cli.make_case("own_folder", text);
  ASSERT_EQ(cli.tumble("run case.toml -o straight --threads 1", dir).status, 0);
  // A run to 0.04 s: its checkpoint at 0.03 s, then a row and a frame at 0.04 s after it (as
  // a killed run leaves them); continued from the checkpoint to 0.05 s with two threads.
  std::ofstream(dir + "/case.toml") << replace_once(text, "t_end = 0.05", "t_end = 0.04");
  ASSERT_EQ(cli.tumble("run case.toml -o out --threads 1", dir).status, 0);
  std::ofstream(dir + "/case.toml") << text;
  const Result r =
      cli.tumble("run case.toml -o out --threads 2 --restart out/checkpoint_latest.h5", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  // fluid.csv, series.csv, coupling.csv, the XDMF files, every frame (fluid and particles),
  // the checkpoint and the walls are those of the straight run.
  EXPECT_GE(tumble::test::expect_same_run_files(dir + "/straight", dir + "/out"), 16u);
}

/// The "<Time Value=...>" stamps of an XDMF collection, in order.
std::vector<std::string> xdmf_times(const std::string& text) {
  std::vector<std::string> out;
  const std::string key = "<Time Value=\"";
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
    const std::size_t from = at + key.size();
    out.push_back(text.substr(from, text.find('"', from) - from));
  }
  return out;
}

TEST(CoupledRunCli, FluidAndParticlesCarryTheSameTimeStampForTheSameInstant) {
  // Seven fluid steps of 0.01 s, a frame every 0.01 s: the fluid's sum of sub-steps and the
  // DEM's 70 x 1e-4 s differ from 7 x 0.01 in the last bits; the one clock stamps both, and
  // every row, with n x dt.
  const std::string text = replace_once(replace_once(kCube, "t_end = 0.05", "t_end = 0.07"),
                                        "frame_interval = 0.02", "frame_interval = 0.01");
  const std::string dir = cli.make_case("clock", text);
  ASSERT_EQ(cli.tumble("run case.toml -q --threads 1", dir).status, 0);
  const std::vector<std::string> fluid = xdmf_times(slurp(dir + "/out/fluid.xdmf"));
  const std::vector<std::string> particles = xdmf_times(slurp(dir + "/out/particles.xdmf"));
  ASSERT_EQ(fluid.size(), 8u);  // t = 0 and 7 steps
  EXPECT_EQ(fluid, particles);
  for (std::size_t n = 0; n < fluid.size(); ++n)
    EXPECT_EQ(std::stod(fluid[n]), static_cast<double>(n) * 0.01) << n;
  const std::vector<std::string> f = file_lines(dir + "/out/fluid.csv");
  const std::vector<std::string> c = file_lines(dir + "/out/coupling.csv");
  ASSERT_EQ(f.size(), c.size());  // one particle: a row each per output time
  for (std::size_t k = 1; k < f.size(); ++k)
    EXPECT_EQ(f[k].substr(0, f[k].find(',')), c[k].substr(0, c[k].find(','))) << k;
}

TEST(CoupledRunCli, AFolderHoldingARunIsRefusedUnlessOverwritten) {
  const std::string dir = cli.make_case("refused", kCube);
  ASSERT_EQ(cli.tumble("run case.toml --threads 1", dir).status, 0);
  const std::set<std::string> before = listing(dir);
  const Result again = cli.tumble("run case.toml --threads 1", dir);
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("case.toml:" + std::to_string(line_containing(kCube, "directory")) +
                           ": key 'output.directory': the output folder 'out' already holds a "
                           "run"),
            std::string::npos)
      << again.err;
  EXPECT_EQ(listing(dir), before) << "a refused run writes nothing";
  EXPECT_EQ(cli.tumble("run case.toml -o out --threads 1", dir).status, 2);  // -o names it too
  // --overwrite clears the earlier run's files (a stale frame and checkpoint included) and
  // keeps other files in the folder.
  std::ofstream(dir + "/out/notes.txt") << "mine";
  std::ofstream(dir + "/out/frames/particles_000099.h5") << "stale";
  std::ofstream(dir + "/out/checkpoints/checkpoint_000099.h5") << "stale";
  const Result over = cli.tumble("run case.toml --overwrite --threads 1", dir);
  ASSERT_EQ(over.status, 0) << over.err;
  EXPECT_TRUE(fs::exists(dir + "/out/notes.txt"));
  EXPECT_FALSE(fs::exists(dir + "/out/frames/particles_000099.h5"));
  EXPECT_FALSE(fs::exists(dir + "/out/checkpoints/checkpoint_000099.h5"));
  EXPECT_EQ(cli.tumble("run case.toml --overwrite --restart out/checkpoint_latest.h5", dir).status,
            2);
  const Result empty = cli.tumble("run case.toml -o \"\"", dir);
  EXPECT_EQ(empty.status, 2);
  EXPECT_NE(empty.err.find("-o"), std::string::npos) << empty.err;
}

TEST(CoupledRunCli, TwoIdenticalRunsWriteIdenticalRows) {
  const std::string dir = cli.make_case("twice", kCube);
  ASSERT_EQ(cli.tumble("run case.toml -o first --threads 2", dir).status, 0);
  ASSERT_EQ(cli.tumble("run case.toml -o second --threads 2", dir).status, 0);
  for (const char* f : {"coupling.csv", "fluid.csv", "series.csv"}) {
    const std::string a = slurp(dir + "/first/" + f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, slurp(dir + "/second/" + f)) << f;  // byte for byte
  }
}

TEST(CoupledRunCli, BadInputExits2NamingFileLineAndKeyAndWritesNothing) {
  const std::string not_multiple = replace_once(kCube, "dt = 1e-4", "dt = 3e-4");
  cli.expect_refused("not_multiple", not_multiple, "check case.toml",
                     "case.toml:" + std::to_string(line_containing(not_multiple, "dt = 0.01")) +
                         ": key 'fluid.time.dt': the fluid step 0.01 s must be a whole multiple of "
                         "the DEM step dem.dt = 0.0003 s");
  const std::string density =
      replace_once(kCube, "dt = 1e-4\n", "dt = 1e-4\nfluid_density = 1000\n");
  cli.expect_refused("density", density, "run case.toml",
                     "case.toml:" + std::to_string(line_containing(density, "fluid_density")) +
                         ": key 'dem.fluid_density': 1000 kg/m^3 differs from fluid.density = 960");
  const std::string cfl = replace_once(kCube, "dt = 0.01\n", "dt = 0.01\ncfl = 0.5\n");
  cli.expect_refused("cfl", cfl, "run case.toml",
                     "case.toml:" + std::to_string(line_containing(cfl, "cfl")) +
                         ": key 'fluid.time.cfl': not used by a coupled case");
  const std::string steady = replace_once(kCube, "dt = 0.01\n", "dt = 0.01\nscheme = \"steady\"\n");
  cli.expect_refused("steady", steady, "check case.toml",
                     "case.toml:" + std::to_string(line_containing(steady, "scheme")) +
                         ": key 'fluid.time.scheme': 'steady' is for fluid-only cases");
  const std::string traction = replace_once(
      kCube, "loads = \"staircase\"\n", "loads = \"staircase\"\nstaircase_traction = \"exact\"\n");
  cli.expect_refused(
      "traction", traction, "check case.toml",
      "case.toml:" + std::to_string(line_containing(traction, "staircase_traction")) +
          ": key 'coupling.staircase_traction'");
  const std::string rule = replace_once(kCube, "loads = \"staircase\"\n",
                                        "loads = \"staircase\"\noutside_rule = \"ghost\"\n");
  cli.expect_refused("rule", rule, "check case.toml",
                     "case.toml:" + std::to_string(line_containing(rule, "outside_rule")) +
                         ": key 'coupling.outside_rule'");
  const std::string unused =
      replace_once(kCube, "loads = \"staircase\"\n",
                   "loads = \"staircase\"\nblend_outside = false\noutside_rule = \"exp_blend\"\n");
  cli.expect_refused(
      "unused_rule", unused, "check case.toml",
      "case.toml:" + std::to_string(line_containing(unused, "outside_rule")) +
          ": key 'coupling.outside_rule': has no effect with coupling.blend_outside");
  // blend_outside = false alone: the effective configuration leaves the rule out and checks.
  const std::string no_outside = replace_once(kCube, "loads = \"staircase\"\n",
                                              "loads = \"staircase\"\nblend_outside = false\n");
  const std::string no_outside_dir = cli.make_case("no_outside", no_outside);
  const Result nr = cli.tumble("run case.toml --threads 1", no_outside_dir);
  ASSERT_EQ(nr.status, 0) << nr.err;
  const std::string no_outside_effective = slurp(no_outside_dir + "/out/case.effective.toml");
  EXPECT_EQ(no_outside_effective.find("outside_rule"), std::string::npos);
  const Result nc = cli.tumble("check out/case.effective.toml", no_outside_dir);
  EXPECT_EQ(nc.status, 0) << nc.err;
  const std::string interpolated =
      replace_once(kCube, "loads = \"staircase\"\n",
                   "loads = \"staircase\"\noutside_rule = \"line_interpolation\"\n");
  const Result li =
      cli.tumble("check case.toml", cli.make_case("line_interpolation", interpolated));
  ASSERT_EQ(li.status, 0) << li.err;
  EXPECT_NE(li.out.find("outside_rule = \"line_interpolation\""), std::string::npos) << li.out;
  const std::string outside =
      replace_once(kCube, "upper = [0.04, 0.04, 0.04]", "upper = [0.04, 0.04, 0.02]");
  cli.expect_refused(
      "outside", outside, "run case.toml",
      "case.toml:" + std::to_string(line_containing(outside, "[mesh]")) +
          ": key 'mesh': particle 0 (centre (0.02, 0.02, 0.0225) m, radius 0.0075 m) "
          "is not inside the mesh's bounding box");

  // Checkpoints of other kinds of run.
  const std::string dem_only = kRunAndOutput + kDem;
  const std::string dem_dir = cli.make_case("dem_run", dem_only);
  ASSERT_EQ(cli.tumble("run case.toml -o res", dem_dir).status, 0);
  cli.expect_refused("dem_checkpoint", kCube, "run case.toml --restart given.h5",
                     "given.h5: this is the checkpoint of a DEM run; the case is a coupled "
                     "(fluid-particle) case",
                     given_checkpoint(dem_dir + "/res/checkpoint_latest.h5"));
  const std::string coupled_dir = cli.make_case("coupled_run", kCube);
  ASSERT_EQ(cli.tumble("run case.toml -o res", coupled_dir).status, 0);
  const std::string coupled_ckpt = coupled_dir + "/res/checkpoint_latest.h5";
  cli.expect_refused("to_dem", dem_only, "run case.toml --restart given.h5",
                     "given.h5: this is the checkpoint of a coupled (fluid-particle) run; the case "
                     "is a DEM-only case",
                     given_checkpoint(coupled_ckpt));
  cli.expect_refused("to_fluid", kRunAndOutput + kMeshAndFluid, "run case.toml --restart given.h5",
                     "given.h5: this is the checkpoint of a coupled (fluid-particle) run; the case "
                     "is a fluid-only case",
                     given_checkpoint(coupled_ckpt));
}

}  // namespace
