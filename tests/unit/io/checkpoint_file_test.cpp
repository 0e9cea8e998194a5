/// Checkpoint file (io/checkpoint_file.hpp) and DemSystem state import/export:
///  - a DemState written and read back is bitwise the same in every field (particles incl.
///    external loads, integrator arrays for Gear 5/4 and velocity Verlet, list build positions,
///    pair and wall histories, statistics) with the output cursor, case name and index;
///  - CheckpointWriter numbers the files, points checkpoint_latest.h5 at the newest, and a
///    stale temporary file (a write killed midway) does not matter;
///  - a missing file, a non-HDF5 file, an HDF5 file that is no checkpoint, another format
///    version, a missing or mis-sized dataset are core::InputError naming the problem;
///  - check_compatible() names the first mismatch (ids, integrator orders), restore_state()
///    refuses such a state, and a restored state saves back to itself;
///  - pair and wall histories are re-attached by id whatever the particle order.
#include "io/checkpoint_file.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/hdf5_file.hpp"

namespace fs = std::filesystem;
using namespace tumble;
using core::Vec3;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(TUMBLE_TEST_TMP) / "io_checkpoint" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

dem::DemParams params(dem::IntegratorKind kind) {
  dem::DemParams p;
  dem::MaterialParams m;
  m.name = "glass";
  m.youngs_modulus = 2e7;
  m.density = 2500;
  m.tangential_stiffness = 300;
  m.tangential_damping = 0.02;
  m.rolling_stiffness = 7.5e-5;
  m.rolling_damping = 5e-9;
  m.rolling_critical_torque = 5e-9;
  m.dissipative_factor = 1e-5;
  p.materials.push_back(m);
  p.adhesion.push_back({"glass", "glass", 0.05, 0});
  dem::WallParams w;
  w.name = "floor";
  w.material = "glass";
  w.work_of_adhesion = 0.02;
  p.walls.push_back(w);  // plane z = 0, normal +z
  p.integrator.kind = kind;
  p.integrator.gear_order_translation = 5;
  p.integrator.gear_order_rotation = 4;
  p.dt = 2e-6;
  p.neighbours.skin = 2e-4;
  p.domain_min = {-1, -1, -1};
  p.domain_max = {1, 1, 1};
  return p;
}

/// 2 x 2 x 2 spheres in slight contact with each other and the floor, spinning and sliding,
/// with sparse ids and an external load on some.
dem::ParticleSet cluster() {
  dem::ParticleSet ps;
  const double r = 1e-3, s = 1.999e-3;
  for (int k = 0; k < 8; ++k) {
    const Vec3 x{s * (k % 2), s * ((k / 2) % 2), 0.9995e-3 + s * (k / 4)};
    ps.add(100 + 7 * k, x, r, 0, 2500.0, {0.002 * k, -0.004, -0.01}, {3.0 * k, 0.0, -5.0});
  }
  ps.external_force[3] = {1e-5, 2e-5, -3e-5};
  ps.external_torque[5] = {1e-9, 0.0, 4e-9};
  return ps;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_history(const dem::contact::ContactHistory& a, const dem::contact::ContactHistory& b) {
  return std::memcmp(&a.tangential_spring, &b.tangential_spring, sizeof(Vec3)) == 0 &&
         std::memcmp(&a.rolling_spring, &b.rolling_spring, sizeof(Vec3)) == 0 &&
         std::memcmp(&a.jkr_a0, &b.jkr_a0, sizeof(double)) == 0 &&
         std::memcmp(&a.jkr_root, &b.jkr_root, sizeof(double)) == 0 && a.flags == b.flags;
}

void expect_same_state(const dem::DemState& a, const dem::DemState& b) {
  EXPECT_EQ(std::memcmp(&a.time, &b.time, sizeof(double)), 0);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.material_count, b.material_count);
  EXPECT_EQ(a.wall_surface_count, b.wall_surface_count);
  const dem::ParticleSet &p = a.particles, &q = b.particles;
  EXPECT_TRUE(same_bits(p.id, q.id) && same_bits(p.material, q.material) &&
              same_bits(p.radius, q.radius) && same_bits(p.mass, q.mass) &&
              same_bits(p.inv_mass, q.inv_mass) && same_bits(p.inv_inertia, q.inv_inertia));
  EXPECT_TRUE(same_bits(p.position, q.position) && same_bits(p.velocity, q.velocity) &&
              same_bits(p.omega, q.omega) && same_bits(p.force, q.force) &&
              same_bits(p.torque, q.torque) && same_bits(p.external_force, q.external_force) &&
              same_bits(p.external_torque, q.external_torque) && same_bits(p.contacts, q.contacts));
  EXPECT_EQ(a.integrator.kind, b.integrator.kind);
  EXPECT_EQ(a.integrator.order_translation, b.integrator.order_translation);
  EXPECT_EQ(a.integrator.order_rotation, b.integrator.order_rotation);
  EXPECT_EQ(a.integrator.dt, b.integrator.dt);
  ASSERT_EQ(a.integrator.arrays.size(), b.integrator.arrays.size());
  for (std::size_t k = 0; k < a.integrator.arrays.size(); ++k) {
    EXPECT_EQ(a.integrator.arrays[k].name, b.integrator.arrays[k].name);
    EXPECT_TRUE(same_bits(a.integrator.arrays[k].values, b.integrator.arrays[k].values));
  }
  EXPECT_TRUE(same_bits(a.list_positions, b.list_positions));
  EXPECT_EQ(a.list_builds, b.list_builds);
  ASSERT_EQ(a.pair_history.size(), b.pair_history.size());
  for (std::size_t k = 0; k < a.pair_history.size(); ++k) {
    EXPECT_EQ(a.pair_history[k].id_i, b.pair_history[k].id_i);
    EXPECT_EQ(a.pair_history[k].id_j, b.pair_history[k].id_j);
    EXPECT_TRUE(same_history(a.pair_history[k].history, b.pair_history[k].history)) << k;
  }
  ASSERT_EQ(a.wall_history.size(), b.wall_history.size());
  for (std::size_t k = 0; k < a.wall_history.size(); ++k) {
    EXPECT_EQ(a.wall_history[k].particle_id, b.wall_history[k].particle_id);
    EXPECT_EQ(a.wall_history[k].surface, b.wall_history[k].surface);
    EXPECT_TRUE(same_history(a.wall_history[k].history, b.wall_history[k].history)) << k;
  }
  EXPECT_EQ(a.statistics.contacts, b.statistics.contacts);
  EXPECT_EQ(a.statistics.wall_contacts, b.statistics.wall_contacts);
  EXPECT_EQ(a.statistics.max_overlap_ratio, b.statistics.max_overlap_ratio);
  EXPECT_EQ(a.statistics.rebuilds, b.statistics.rebuilds);
  EXPECT_EQ(a.statistics.pair_list_size, b.statistics.pair_list_size);
}

io::Checkpoint stepped_checkpoint(dem::IntegratorKind kind) {
  dem::DemSystem sys(params(kind), cluster());
  for (int k = 0; k < 100; ++k) sys.step();
  io::Checkpoint c;
  c.case_name = "unit";
  c.kind = "dem";
  c.index = 7;
  c.dem = sys.save_state();
  c.time = c.dem->time;
  c.steps = static_cast<std::int64_t>(c.dem->steps);
  c.dt = c.dem->dt;
  c.output = {3, 11, 2, 5};
  return c;
}

/// The InputError message of read_checkpoint(path), or "" when it reads.
std::string read_error(const fs::path& path) {
  try {
    io::read_checkpoint(path);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

class CheckpointRoundTrip : public ::testing::TestWithParam<dem::IntegratorKind> {};

TEST_P(CheckpointRoundTrip, EveryFieldReadsBackBitwise) {
  const io::Checkpoint c = stepped_checkpoint(GetParam());
  ASSERT_GE(c.dem->pair_history.size(), 4u) << "the cluster must be in contact";
  ASSERT_GE(c.dem->wall_history.size(), 4u);
  const fs::path file =  // one folder per parameter: ctest runs them in parallel
      fresh_dir("round_trip_" + std::to_string(static_cast<int>(GetParam()))) / "c.h5";
  io::write_checkpoint(file, c);
  EXPECT_FALSE(fs::exists(fs::path(file.string() + ".tmp")));
  const io::Checkpoint r = io::read_checkpoint(file);
  EXPECT_EQ(r.case_name, "unit");
  EXPECT_EQ(r.index, 7);
  EXPECT_EQ(r.output.next_frame, 3);
  EXPECT_EQ(r.output.next_series, 11);
  EXPECT_EQ(r.output.next_checkpoint, 2);
  EXPECT_EQ(r.output.frame_count, 5);
  expect_same_state(*c.dem, *r.dem);
}

TEST_P(CheckpointRoundTrip, RestoredSystemSavesTheSameState) {
  const io::Checkpoint c = stepped_checkpoint(GetParam());
  dem::DemSystem fresh(params(GetParam()), cluster());
  fresh.restore_state(*c.dem);
  expect_same_state(*c.dem, fresh.save_state());
}

INSTANTIATE_TEST_SUITE_P(Integrators, CheckpointRoundTrip,
                         ::testing::Values(dem::IntegratorKind::gear,
                                           dem::IntegratorKind::velocity_verlet));

TEST(CheckpointWriter, NumbersFilesAndPointsLatestAtTheNewest) {
  const fs::path dir = fresh_dir("writer");
  io::CheckpointWriter w(dir);
  io::Checkpoint c = stepped_checkpoint(dem::IntegratorKind::gear);
  for (std::int64_t k = 0; k < 3; ++k) {
    c.index = k;
    c.dem->time = 0.5 * static_cast<double>(k);
    EXPECT_EQ(w.write(c), dir / "checkpoints" / ("checkpoint_00000" + std::to_string(k) + ".h5"));
    EXPECT_EQ(io::read_checkpoint(w.latest_path()).index, k);
  }
  // A write killed midway leaves temporaries (here garbage); the next write is unaffected.
  std::ofstream(dir / "checkpoints" / "checkpoint_000003.h5.tmp") << "torn";
  std::ofstream(dir / "checkpoint_latest.h5.tmp") << "torn";
  c.index = 3;
  w.write(c);
  EXPECT_EQ(io::read_checkpoint(w.latest_path()).index, 3);
  EXPECT_EQ(io::read_checkpoint(w.path(1)).dem->time, 0.5);
  EXPECT_FALSE(fs::exists(dir / "checkpoints" / "checkpoint_000003.h5.tmp"));
  EXPECT_FALSE(fs::exists(dir / "checkpoint_latest.h5.tmp"));
  EXPECT_FALSE(fs::is_symlink(w.latest_path())) << "a hard link or copy, not a symlink";
}

TEST(CheckpointRead, BadFilesAreInputErrorsNamingTheProblem) {
  const fs::path dir = fresh_dir("bad");
  EXPECT_NE(read_error(dir / "none.h5").find("none.h5: cannot open the checkpoint"),
            std::string::npos);
  std::ofstream(dir / "text.h5") << "not hdf5\n";
  EXPECT_NE(read_error(dir / "text.h5").find("not HDF5"), std::string::npos);
  {
    io::h5::File f = io::h5::create_file(dir / "other.h5");
    io::h5::write_attribute(f.get(), "time", 1.0);
  }
  EXPECT_NE(read_error(dir / "other.h5").find("not a tumble checkpoint"), std::string::npos);

  const io::Checkpoint c = stepped_checkpoint(dem::IntegratorKind::gear);
  const hsize_t n = c.dem->particles.size();
  auto edited = [&](const std::string& name, auto&& edit) {
    const fs::path p = dir / name;
    io::write_checkpoint(p, c);
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    edit(f);
    H5Fclose(f);
    return read_error(p);
  };
  const std::string version = edited("version.h5", [](hid_t f) {
    H5Adelete(f, "version");
    io::h5::write_attribute(f, "version", std::int64_t{99});
  });
  EXPECT_NE(version.find("format version 99"), std::string::npos) << version;
  const std::string missing =
      edited("missing.h5", [](hid_t f) { H5Ldelete(f, "dem/particles/velocity", H5P_DEFAULT); });
  EXPECT_NE(missing.find("invalid checkpoint: HDF5: no dataset 'velocity'"), std::string::npos)
      << missing;
  const std::string short_radius = edited("short.h5", [&](hid_t f) {
    H5Ldelete(f, "dem/particles/radius", H5P_DEFAULT);
    const std::vector<double> r(n - 1, 1e-3);
    const hid_t g = H5Gopen2(f, "dem/particles", H5P_DEFAULT);
    io::h5::write_dataset(g, "radius", r.data(), {n - 1});
    H5Gclose(g);
  });
  EXPECT_NE(short_radius.find("dataset 'radius' has shape (7), expected (8)"), std::string::npos)
      << short_radius;
}

TEST(CheckpointCompatibility, MismatchesAreNamedAndRefused) {
  const io::Checkpoint c = stepped_checkpoint(dem::IntegratorKind::gear);
  // Same count, other ids.
  dem::ParticleSet other = cluster();
  for (auto& id : other.id) id -= 100;
  dem::DemSystem renumbered(params(dem::IntegratorKind::gear), other);
  EXPECT_EQ(renumbered.check_compatible(*c.dem),
            "particle ids differ: particle 0 has id 100 in the checkpoint, 0 in the case");
  EXPECT_THROW(renumbered.restore_state(*c.dem), core::Error);
  // Other Gear orders.
  dem::DemParams p43 = params(dem::IntegratorKind::gear);
  p43.integrator.gear_order_translation = 4;
  p43.integrator.gear_order_rotation = 3;
  dem::DemSystem gear43(p43, cluster());
  EXPECT_EQ(gear43.check_compatible(*c.dem),
            "integrator differs: gear with orders 5/4 (translation/rotation) in the checkpoint, "
            "gear with orders 4/3 (translation/rotation) in the case");
  // A history entry of a pair that is not in the rebuilt list: an error, not silently lost.
  dem::DemState bad = *c.dem;
  bad.pair_history.push_back({100, 100 + 7 * 7, {}});
  bad.pair_history.back().history.flags = dem::contact::HistoryFlag::bonded;
  dem::DemSystem fresh(params(dem::IntegratorKind::gear), cluster());
  try {
    fresh.restore_state(bad);
    ADD_FAILURE() << "restore_state accepted a pair that is not in the list";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("particles 100 and 149 has no entry"), std::string::npos)
        << e.what();
  }
}

/// Histories are re-attached by id, whatever the particle order of the new list: a pair
/// recorded as (id_i, id_j) that is now stored as (id_j, id_i) gets its tangential spring
/// negated (g^t is the slip of i relative to j), the rolling spring and scalars unchanged.
TEST(CheckpointHistory, ReattachedByIdInEitherOrder) {
  dem::ParticleSet ps;
  ps.add(5, {0, 0, 0}, 1e-3, 0, 2500.0);
  ps.add(9, {1.9e-3, 0, 0}, 1e-3, 0, 2500.0);
  dem::ParticleSet reversed;
  reversed.add(9, {1.9e-3, 0, 0}, 1e-3, 0, 2500.0);
  reversed.add(5, {0, 0, 0}, 1e-3, 0, 2500.0);
  dem::contact::ContactHistory h;
  h.tangential_spring = {1e-6, -2e-6, 3e-6};
  h.rolling_spring = {4e-7, 5e-7, -6e-7};
  h.jkr_a0 = 1e-4;
  h.jkr_root = 0.9;
  h.flags = dem::contact::HistoryFlag::bonded | dem::contact::HistoryFlag::sliding;
  const dem::PairHistoryRecord rec{5, 9, h};

  dem::PairList same, other;
  same.build(ps, 2e-4);
  other.build(reversed, 2e-4);
  same.restore_history({&rec, 1});
  other.restore_history({&rec, 1});
  ASSERT_EQ(same.size(), 1u);
  ASSERT_EQ(other.size(), 1u);
  EXPECT_TRUE(same_history(same.history()[0], h));
  dem::contact::ContactHistory flipped = h;
  flipped.tangential_spring = -h.tangential_spring;
  EXPECT_TRUE(same_history(other.history()[0], flipped));
  // Exported again, the record is keyed by the new row order.
  const auto out = other.export_history();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id_i, 9);
  EXPECT_EQ(out[0].id_j, 5);

  // Walls: by particle id and surface index.
  std::vector<dem::WallSurface> walls(2);
  walls[1].point = {0, 0, -1.05e-3};  // touches only this plane (normal +z)
  walls[0].point = {0, 0, -5e-3};
  dem::WallList wl;
  wl.build(reversed, walls, 2e-4);
  const dem::WallHistoryRecord wrec{9, 1, h};
  wl.restore_history({&wrec, 1});
  for (std::size_t k = wl.offsets()[0]; k < wl.offsets()[1]; ++k)
    EXPECT_EQ(same_history(wl.history()[k], h), wl.surface()[k] == 1);
  EXPECT_EQ(wl.export_history().size(), 1u);
  const dem::WallHistoryRecord missing{9, 0, h};  // surface 0 is out of reach
  EXPECT_THROW(wl.restore_history({&missing, 1}), core::Error);
}

namespace {

/// A small fluid state of 5 faces and 2 elements (the format does not need a real mesh).
io::FluidCheckpoint small_fluid(double time) {
  io::FluidCheckpoint f;
  f.time = time;
  f.steps = 3;
  f.dt = 0.01;
  f.mesh.vertices = 12;
  f.mesh.faces = 5;
  f.mesh.elements = 2;
  f.mesh.levels = 1;
  f.mesh.hi = {1, 1, 2};
  for (int c = 0; c < 3; ++c) {
    f.velocity[c] = {0.1 * c, 0.2, 0.3, 0.4, 0.5};
    f.previous_velocity[c] = {0.0, 0.1, 0.2 * c, 0.3, 0.4};
  }
  f.pressure = {1.5, -2.5};
  return f;
}

}  // namespace

/// The one format of every kind of run: a coupled checkpoint carries /dem, /fluid,
/// /time_stepping and /coupling and reads back exactly, with the clock at the root.
TEST(CheckpointFormat, CoupledCheckpointRoundTripsEveryGroup) {
  io::Checkpoint c = stepped_checkpoint(dem::IntegratorKind::gear);
  c.kind = "coupled";
  c.fluid = small_fluid(c.time);
  c.fluid_stepping = {0.01, "fractional_step_theta", 0.0};
  const std::size_t n = c.dem->particles.size();
  c.coupling = io::CouplingCheckpoint{std::vector<core::Vec3>(n, {1e-3, -2e-3, 3e-3}),
                                      std::vector<core::Vec3>(n, {0.5, 0.25, -0.125})};
  const fs::path file = fresh_dir("format") / "coupled.h5";
  io::write_checkpoint(file, c);
  const io::Checkpoint r = io::read_checkpoint(file);
  EXPECT_EQ(r.kind, "coupled");
  EXPECT_EQ(r.time, c.time);
  EXPECT_EQ(r.steps, c.steps);
  EXPECT_EQ(r.dt, c.dt);
  expect_same_state(*c.dem, *r.dem);
  ASSERT_TRUE(r.fluid && r.coupling);
  EXPECT_EQ(r.fluid->velocity, c.fluid->velocity);
  EXPECT_EQ(r.fluid->previous_velocity, c.fluid->previous_velocity);
  EXPECT_EQ(r.fluid->pressure, c.fluid->pressure);
  EXPECT_EQ(r.fluid_stepping.scheme, "fractional_step_theta");
  ASSERT_EQ(r.coupling->constraint_velocity.size(), n);
  EXPECT_EQ(r.coupling->constraint_omega[n - 1].z, -0.125);
  EXPECT_EQ(r.coupling->constraint_velocity[0].y, -2e-3);
}

TEST(CheckpointFormat, AFluidCheckpointHasNoDemGroup) {
  io::Checkpoint c;
  c.case_name = "lid";
  c.kind = "fluid";
  c.time = 0.03;
  c.steps = 3;
  c.dt = 0.01;
  c.fluid = small_fluid(0.03);
  c.fluid_stepping = {0.01, "crank_nicolson", 0.5};
  const fs::path file = fresh_dir("format_fluid") / "fluid.h5";
  io::write_checkpoint(file, c);
  {
    io::h5::File f = io::h5::open_file_read(file);
    EXPECT_FALSE(io::h5::has_member(f.get(), "dem"));
    EXPECT_FALSE(io::h5::has_member(f.get(), "coupling"));
  }
  const io::Checkpoint r = io::read_checkpoint(file);
  EXPECT_FALSE(r.dem.has_value());
  EXPECT_EQ(r.fluid_stepping.cfl, 0.5);
  // Parts that do not fit the kind are refused when writing.
  c.kind = "dem";
  EXPECT_THROW(io::write_checkpoint(file.parent_path() / "bad.h5", c), core::Error);
}

TEST(CheckpointFormat, VersionOneIsRefusedSayingWhy) {
  const fs::path dir = fresh_dir("format_v1");
  const io::Checkpoint c = stepped_checkpoint(dem::IntegratorKind::gear);
  const fs::path p = dir / "v1.h5";
  io::write_checkpoint(p, c);
  {
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Adelete(f, "version");
    io::h5::write_attribute(f, "version", std::int64_t{1});
    H5Fclose(f);
  }
  const std::string why = read_error(p);
  EXPECT_NE(why.find("checkpoint format version 1, this tumble reads version 2"), std::string::npos)
      << why;
  EXPECT_NE(why.find("before the one run loop"), std::string::npos) << why;
}
