/// Restart of a fluid-only run gives the same answer, bit for bit (DESIGN.md section 6), on the
/// lid-driven cavity of restart_fluid_case.hpp:
///  - NavierStokes level: the state saved after 4 steps, written to a fluid-run checkpoint
///    file, read back and restored into a fresh solver, gives bitwise the same momentum
///    residual (hence volume force) at once and the same velocity, pressure and residual after
///    4 more steps; restoring only velocity, pressure and time (set_state) gives the same flow
///    but another volume force in the first row (the previous step's velocity is needed, so the
///    comparison can fail);
///  - run level (app::run_case, checkpoint_interval = 0.1 s): a run to t_end = 0.6 s and a
///    run stopped at t_end = 0.25 s (checkpoints at 0.1 and 0.2 s; a row and a frame at 0.25 s
///    after its last checkpoint, as a killed run leaves) continued with --restart to 0.6 s give
///    byte-identical fluid.csv and fluid.xdmf, bitwise identical frames and the same final
///    checkpoint (velocity, pressure, previous velocity, cursor); for fixed steps (fractional-
///    step theta) and for CFL-limited varying steps (Crank-Nicolson);
///  - a restart into an empty folder starts fluid.csv afresh with the rows after the
///    checkpoint and continues the frame numbering.
/// The checkpoint interval is set on the parsed parameters (the case-file check of
/// run.checkpoint_interval for fluid-only cases is in config/case_schema.cpp).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "app/fluid_setup.hpp"
#include "app/fluid_state_io.hpp"
#include "app/mesh_setup.hpp"
#include "app/simulation.hpp"
#include "config/case_schema.hpp"
#include "fluid/navier_stokes.hpp"
#include "fluid/wall_forces.hpp"
#include "io/checkpoint_file.hpp"
#include "io/hdf5_file.hpp"
#include "regression/restart_fluid_case.hpp"
#include "support/run_files.hpp"

using namespace tumble;
namespace fs = std::filesystem;
namespace h5 = tumble::io::h5;

namespace {

using test::row_time;
std::string slurp(const fs::path& p) { return test::file_bytes(p); }
std::vector<std::string> lines(const fs::path& p) { return test::file_lines(p); }
fs::path fresh_dir(const std::string& name) { return test::fresh_dir("restart_fluid", name); }
std::map<double, fs::path> frames(const fs::path& dir) { return test::frame_files(dir, "fluid"); }

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

bool same_field(const std::array<fluid::Vector, 3>& a, const std::array<fluid::Vector, 3>& b) {
  return same_bits(a[0], b[0]) && same_bits(a[1], b[1]) && same_bits(a[2], b[2]);
}

bool same_vec(const core::Vec3& a, const core::Vec3& b) {
  return std::memcmp(&a, &b, sizeof(core::Vec3)) == 0;
}

config::CaseParams case_params(double t_end, const std::string& time, double checkpoint) {
  config::CaseParams p =
      config::parse_case(restart_fluid_test::case_text(t_end, time), "lid_restart.toml");
  p.run.checkpoint_interval = checkpoint;
  return p;
}

/// Runs the case into `out` (optionally from `restart`); returns the exit status.
int run(const config::CaseParams& p, const fs::path& out, const fs::path& restart = {}) {
  app::RunOptions o;
  o.output_dir = out.string();
  o.quiet = true;
  o.restart_file = restart.string();
  return app::run_case(p, o);
}

std::vector<double> dataset(const fs::path& file, const char* group, const char* name) {
  h5::File f = h5::open_file_read(file);
  h5::Group g = h5::open_group(f.get(), group);
  const std::vector<hsize_t> shape = h5::dataset_shape(g.get(), name);
  hsize_t n = 1;
  for (const hsize_t d : shape) n *= d;
  std::vector<double> v(n);
  if (shape.size() == 1)
    h5::read_dataset(g.get(), name, v.data(), {shape[0]});
  else
    h5::read_dataset(g.get(), name, v.data(), {shape[0], shape[1]});
  return v;
}

/// Bitwise comparison of every field of two frame files.
bool same_frame(const fs::path& a, const fs::path& b) {
  for (const auto& [group, name] :
       std::vector<std::pair<const char*, const char*>>{{"cell", "velocity"},
                                                        {"cell", "pressure"},
                                                        {"cell", "divergence"},
                                                        {"cell", "vorticity"},
                                                        {"node", "velocity"}})
    if (!same_bits(dataset(a, group, name), dataset(b, group, name))) return false;
  return true;
}

void expect_same_state(const io::Checkpoint& a, const io::Checkpoint& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.fluid->time, b.fluid->time);
  EXPECT_EQ(a.fluid->steps, b.fluid->steps);
  EXPECT_EQ(a.fluid->dt, b.fluid->dt);
  for (int c = 0; c < 3; ++c) {
    EXPECT_TRUE(same_bits(a.fluid->velocity[c], b.fluid->velocity[c])) << "velocity " << c;
    EXPECT_TRUE(same_bits(a.fluid->previous_velocity[c], b.fluid->previous_velocity[c])) << c;
    EXPECT_EQ(a.fluid->previous_velocity[c].size(), a.fluid->velocity[c].size());
  }
  EXPECT_TRUE(same_bits(a.fluid->pressure, b.fluid->pressure));
  EXPECT_EQ(a.output.next_frame, b.output.next_frame);
  EXPECT_EQ(a.output.next_series, b.output.next_series);
  EXPECT_EQ(a.output.next_checkpoint, b.output.next_checkpoint);
  EXPECT_EQ(a.output.frame_count, b.output.frame_count);
}

}  // namespace

TEST(RestartFluid, SolverStateThroughTheFileContinuesBitwise) {
  const config::CaseParams p = case_params(1.0, restart_fluid_test::kFixedStep, 0.0);
  const mesh::MeshHierarchy h = app::build_mesh_hierarchy(p);
  const app::FluidCase fc = app::make_fluid_case(p, h);
  const fluid::Index lid = fc.forces.at(0).part;
  fluid::NavierStokes a(h, fc.setup);
  for (int k = 0; k < 4; ++k) a.step(0.05);
  EXPECT_EQ(a.step_count(), 4);
  EXPECT_EQ(a.last_step_size(), 0.05);

  io::Checkpoint c;
  c.case_name = p.run.name;
  c.kind = "fluid";
  c.fluid_stepping = app::fluid_time_stepping(p);
  c.fluid = app::fluid_checkpoint(a);
  c.time = a.time();
  c.steps = a.step_count();
  c.dt = 0.05;
  const fs::path file = fresh_dir("state") / "state.h5";
  io::write_checkpoint(file, c);
  const io::Checkpoint back = io::read_checkpoint(file);
  EXPECT_EQ(back.fluid_stepping.scheme, "fractional_step_theta");
  EXPECT_EQ(back.fluid_stepping.dt, 0.05);

  fluid::NavierStokes b(h, fc.setup);
  b.restore_state(app::fluid_state(*back.fluid));
  EXPECT_EQ(b.time(), a.time());
  EXPECT_EQ(b.step_count(), 4);
  EXPECT_EQ(b.last_step_size(), 0.05);
  EXPECT_TRUE(same_field(b.momentum_residual(), a.momentum_residual()));
  const fluid::WallForce fa = fluid::wall_force(a, lid), fb = fluid::wall_force(b, lid);
  EXPECT_TRUE(same_vec(fa.volume, fb.volume) && same_vec(fa.surface, fb.surface));

  // Velocity, pressure and time only (set_state): no time term in the residual, so the volume
  // force of the same state differs (by the fluid's acceleration, far above round-off: the
  // cavity is still spinning up at t = 0.2 s).
  fluid::NavierStokes s(h, fc.setup);
  s.set_state(a.velocity(), a.kinematic_pressure(), a.time());
  const fluid::WallForce fs_ = fluid::wall_force(s, lid);
  EXPECT_TRUE(same_vec(fs_.surface, fa.surface));  // the surface method uses u and p only
  EXPECT_GT(core::norm(fs_.volume - fa.volume), 1e-3 * core::norm(fa.volume));

  for (int k = 0; k < 4; ++k) {
    a.step(0.05);
    b.step(0.05);
    s.step(0.05);
  }
  EXPECT_EQ(b.time(), a.time());
  EXPECT_EQ(b.step_count(), 8);
  EXPECT_TRUE(same_field(b.velocity(), a.velocity()));
  EXPECT_TRUE(same_bits(b.kinematic_pressure(), a.kinematic_pressure()));
  EXPECT_TRUE(same_field(b.momentum_residual(), a.momentum_residual()));
  // ... and the previous velocity enters nothing but that force: once a step has been taken,
  // the set_state solver is bitwise in step too (no other state carries over between steps).
  EXPECT_TRUE(same_field(s.velocity(), a.velocity()));
  EXPECT_TRUE(same_bits(s.kinematic_pressure(), a.kinematic_pressure()));
  EXPECT_EQ(s.step_count(), 4);  // counted from set_state
}

class RestartFluidRun : public ::testing::TestWithParam<const char*> {};

TEST_P(RestartFluidRun, StoppedRunContinuesToTheStraightRunsFiles) {
  const std::string time = GetParam();
  const bool cfl = time != restart_fluid_test::kFixedStep;
  const bool extrapolated = time == restart_fluid_test::kCflExtrapolated;
  const fs::path dir = fresh_dir(extrapolated ? "run_cfl_extrapolated"
                                 : cfl        ? "run_cfl"
                                              : "run_fixed");
  const fs::path straight = dir / "straight", out = dir / "out";
  ASSERT_EQ(run(case_params(0.6, time, 0.1), straight), 0);
  ASSERT_EQ(run(case_params(0.25, time, 0.1), out), 0);

  const fs::path latest = out / "checkpoint_latest.h5";
  const io::Checkpoint at_stop = io::read_checkpoint(latest);
  EXPECT_EQ(at_stop.index, 1);  // checkpoints at 0.1 and 0.2 s
  const double t1 = at_stop.fluid->time;
  // Fixed steps: the second multiple of the interval up to the summed round-off; CFL steps
  // (<= 0.03 s): the first step end t with t + h/2 >= 0.2 s.
  if (cfl) {
    EXPECT_TRUE(t1 >= 0.2 - 0.015 && t1 < 0.2 + 0.03) << t1;
  } else {
    EXPECT_NEAR(t1, 0.2, 1e-12);
  }
  // The first run's last row and frame (t_end = 0.25 s, up to the summed round-off) lie after
  // its last checkpoint: they must be dropped by the restart.
  EXPECT_NEAR(row_time(lines(out / "fluid.csv").back()), 0.25, 1e-12);
  EXPECT_NEAR(frames(out).rbegin()->first, 0.25, 1e-12);

  ASSERT_EQ(run(case_params(0.6, time, 0.1), out, latest), 0);
  EXPECT_EQ(slurp(out / "fluid.csv"), slurp(straight / "fluid.csv"));
  EXPECT_GE(lines(out / "fluid.csv").size(), 8u);  // header, t = 0, 0.1, ..., 0.6
  EXPECT_EQ(slurp(out / "fluid.xdmf"), slurp(straight / "fluid.xdmf"));
  const auto want = frames(straight), got = frames(out);
  // t = 0, 0.1, ..., 0.6 (CFL steps: also a frame at the step that reaches 0.6 - h/2 before
  // the shortened last step ends at t_end)
  EXPECT_GE(got.size(), 7u);
  ASSERT_EQ(want.size(), got.size());
  for (const auto& [t, f] : want) {
    ASSERT_TRUE(got.count(t)) << t;
    EXPECT_EQ(got.at(t).filename(), f.filename());
    EXPECT_TRUE(same_frame(f, got.at(t))) << "frame at t = " << t;
  }
  // The continued run's checkpoints continue the numbering and the schedule: 2, ..., 5.
  const io::Checkpoint last = io::read_checkpoint(latest);
  EXPECT_EQ(last.index, 5);
  if (!cfl) {
    EXPECT_NEAR(last.fluid->time, 0.6, 1e-12);
  }
  EXPECT_FALSE(fs::exists(out / "checkpoints" / "checkpoint_000006.h5"));
  for (int k = 0; k <= 5; ++k) {
    const std::string name = "checkpoint_00000" + std::to_string(k) + ".h5";
    expect_same_state(io::read_checkpoint(out / "checkpoints" / name),
                      io::read_checkpoint(straight / "checkpoints" / name));
  }
  EXPECT_NE(slurp(out / "summary.txt").find(" (from step "), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Steps, RestartFluidRun,
                         ::testing::Values(restart_fluid_test::kFixedStep.c_str(),
                                           restart_fluid_test::kCfl.c_str(),
                                           restart_fluid_test::kCflExtrapolated.c_str()),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           const std::string t = i.param;
                           return t == restart_fluid_test::kCflExtrapolated ? "CflExtrapolated"
                                  : t == restart_fluid_test::kCfl           ? "Cfl"
                                                                            : "Fixed";
                         });

TEST(RestartFluidRun, RestartIntoAnEmptyFolderStartsTheFilesAfresh) {
  const fs::path dir = fresh_dir("empty");
  const std::string time = restart_fluid_test::kFixedStep;
  ASSERT_EQ(run(case_params(0.4, time, 0.0), dir / "straight"), 0);
  ASSERT_EQ(run(case_params(0.2, time, 0.2), dir / "first"), 0);
  const fs::path ck = dir / "first" / "checkpoint_latest.h5";
  const io::Checkpoint c = io::read_checkpoint(ck);
  EXPECT_EQ(c.output.frame_count, 3);  // t = 0, 0.1, 0.2
  ASSERT_EQ(run(case_params(0.4, time, 0.0), dir / "second", ck), 0);

  const std::vector<std::string> want = lines(dir / "straight" / "fluid.csv");
  std::vector<std::string> after{want.front()};
  for (std::size_t k = 1; k < want.size(); ++k)
    if (row_time(want[k]) > c.fluid->time) after.push_back(want[k]);
  EXPECT_EQ(after.size(), 3u);  // header, 0.3, 0.4
  EXPECT_EQ(lines(dir / "second" / "fluid.csv"), after);
  const auto got = frames(dir / "second");
  ASSERT_EQ(got.size(), 2u);  // 0.3, 0.4 as frames 3 and 4
  EXPECT_EQ(got.begin()->second.filename(), "fluid_000003.h5");
  EXPECT_TRUE(same_frame(got.rbegin()->second, frames(dir / "straight").rbegin()->second));
  EXPECT_FALSE(fs::exists(dir / "second" / "checkpoint_latest.h5"));  // interval 0: none
}
