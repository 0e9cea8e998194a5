// Fluid checkpoint state (io/fluid_checkpoint.hpp): a state round-trips bit for bit (as the
// /fluid group of a run checkpoint, io/checkpoint_file.hpp, and in a group of another file);
// a restart on another mesh and an inconsistent state are clear errors; a failed write leaves
// the previous checkpoint untouched and no temporary file behind.
#include "io/fluid_checkpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/checkpoint_file.hpp"
#include "io/hdf5_file.hpp"
#include "mesh/box_generator.hpp"

namespace fs = std::filesystem;
using tumble::io::FluidCheckpoint;
using tumble::io::MeshSignature;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(TUMBLE_TEST_TMP) / "io_fluid_checkpoint" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A fluid-run checkpoint holding `state` written to `file` (write_checkpoint).
void write_state(const fs::path& file, const FluidCheckpoint& state) {
  tumble::io::Checkpoint c;
  c.case_name = "fluid_checkpoint_test";
  c.kind = "fluid";
  c.time = state.time;
  c.steps = state.steps;
  c.dt = 0.1;
  c.fluid = state;
  c.fluid_stepping = {0.1, "fractional_step_theta", 0.0};
  tumble::io::write_checkpoint(file, c);
}

/// The /fluid state of the checkpoint `file` (read_checkpoint).
FluidCheckpoint read_state(const fs::path& file) {
  return tumble::io::read_checkpoint(file).fluid.value();
}

tumble::mesh::MeshHierarchy hierarchy(int n, int refinements, double length = 1.0) {
  auto g = tumble::mesh::make_box(n, n, n, {0, 0, 0}, {length, 1, 1});
  return tumble::mesh::MeshHierarchy(std::move(g.coarse), refinements, g.projections);
}

/// Awkward doubles (thirds, pi, subnormal, -0, huge, nextafter) varying with i and salt.
std::vector<double> values(std::size_t n, int salt) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double k = static_cast<double>(i) + 1 + 0.5 * salt;
    switch (i % 6) {
      case 0:
        v[i] = k / 3.0;
        break;
      case 1:
        v[i] = -M_PI * k;
        break;
      case 2:
        v[i] = 4.9e-324 * k;
        break;
      case 3:
        v[i] = -0.0;
        break;
      case 4:
        v[i] = 1e300 / k;
        break;
      default:
        v[i] = std::nextafter(k, 1e9);
    }
  }
  return v;
}

FluidCheckpoint make_state(const tumble::mesh::MeshHierarchy& h, bool previous = true) {
  FluidCheckpoint c;
  c.time = 0.1 + 0.2;
  c.steps = 123456789012;
  c.dt = 1.0 / 3.0;
  c.mesh = tumble::io::mesh_signature(h);
  const std::size_t nf = h.finest().face_vertices.size(), ne = h.finest().elem_vertices.size();
  for (int k = 0; k < 3; ++k) {
    c.velocity[k] = values(nf, k);
    if (previous) c.previous_velocity[k] = values(nf, 10 + k);
  }
  c.pressure = values(ne, 20);
  c.extra["pressure_previous"] = values(ne, 30);
  c.extra["empty"] = {};
  c.extra["cfl.history"] = values(5, 40);
  return c;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void expect_same(const FluidCheckpoint& a, const FluidCheckpoint& b) {
  EXPECT_EQ(std::memcmp(&a.time, &b.time, sizeof a.time), 0);
  EXPECT_EQ(std::memcmp(&a.dt, &b.dt, sizeof a.dt), 0);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(tumble::io::signature_mismatch(a.mesh, b.mesh), "");
  EXPECT_EQ(a.mesh.lo, b.mesh.lo);
  EXPECT_EQ(a.mesh.hi, b.mesh.hi);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(same_bits(a.velocity[k], b.velocity[k])) << k;
    EXPECT_TRUE(same_bits(a.previous_velocity[k], b.previous_velocity[k])) << k;
  }
  EXPECT_TRUE(same_bits(a.pressure, b.pressure));
  ASSERT_EQ(a.extra.size(), b.extra.size());
  for (const auto& [name, v] : a.extra) {
    ASSERT_TRUE(b.extra.count(name)) << name;
    EXPECT_TRUE(same_bits(v, b.extra.at(name))) << name;
  }
}

}  // namespace

TEST(FluidCheckpoint, RoundTripIsBitExact) {
  const auto h = hierarchy(2, 1);
  const MeshSignature sig = tumble::io::mesh_signature(h);
  EXPECT_EQ(sig.levels, 2);
  EXPECT_EQ(sig.elements, 64);
  EXPECT_EQ(sig.vertices, 125);
  EXPECT_EQ(sig.faces, 3 * 4 * 4 * 5);  // 4 x 4 faces in each of 5 planes per direction
  EXPECT_EQ(sig.hi, (tumble::core::Vec3{1, 1, 1}));
  const fs::path file = fresh_dir("roundtrip") / "fluid.h5";
  const FluidCheckpoint c = make_state(h);
  write_state(file, c);
  const FluidCheckpoint read = read_state(file);
  expect_same(read, c);
  EXPECT_EQ(tumble::io::signature_mismatch(read.mesh, sig), "");
  // Without a previous velocity (before the first step): read back empty.
  const FluidCheckpoint first = make_state(h, false);
  write_state(file, first);
  const FluidCheckpoint back = read_state(file);
  for (const auto& p : back.previous_velocity) EXPECT_TRUE(p.empty());
  expect_same(back, first);
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
}

// The state as a group of a larger file (e.g. next to the DEM state of a coupled checkpoint).
TEST(FluidCheckpoint, EmbeddedInGroupRoundTrips) {
  const auto h = hierarchy(2, 0);
  const FluidCheckpoint c = make_state(h);
  const fs::path file = fresh_dir("group") / "run.h5";
  {
    tumble::io::h5::File f = tumble::io::h5::create_file(file);
    tumble::io::h5::write_attribute(f.get(), "format", std::string("something else"));
    tumble::io::h5::Group g = tumble::io::h5::create_group(f.get(), "fluid");
    tumble::io::write_fluid_state(g.get(), c);
  }
  tumble::io::h5::File f = tumble::io::h5::open_file_read(file);
  tumble::io::h5::Group g = tumble::io::h5::open_group(f.get(), "fluid");
  expect_same(tumble::io::read_fluid_state(g.get()), c);
  EXPECT_THROW(tumble::io::read_fluid_state(f.get()), tumble::core::Error);  // root: not ours
}

// Restarting on another mesh names the difference: refinement level, element count, and, for
// the same counts, the domain.
TEST(FluidCheckpoint, MismatchedMeshIsClearError) {
  const auto h = hierarchy(2, 1);
  const fs::path file = fresh_dir("mismatch") / "fluid.h5";
  write_state(file, make_state(h));
  const MeshSignature written = read_state(file).mesh;
  auto message = [&](const MeshSignature& s) { return tumble::io::signature_mismatch(written, s); };
  const std::string levels = message(tumble::io::mesh_signature(hierarchy(4, 0)));
  EXPECT_NE(levels.find("the checkpoint has 2 levels, the mesh 1"), std::string::npos) << levels;
  const std::string finer = message(tumble::io::mesh_signature(hierarchy(4, 1)));
  EXPECT_NE(finer.find("the checkpoint has 64 elements, the mesh 512"), std::string::npos) << finer;
  const std::string longer = message(tumble::io::mesh_signature(hierarchy(2, 1, 2.0)));
  EXPECT_NE(longer.find("spans [0, 1]"), std::string::npos) << longer;
}

// An inconsistent state is refused before the file is touched.
TEST(FluidCheckpoint, InconsistentStateLeavesPreviousFile) {
  const auto h = hierarchy(2, 0);
  const fs::path file = fresh_dir("atomic") / "fluid.h5";
  const FluidCheckpoint good = make_state(h);
  write_state(file, good);
  using tumble::core::Error;
  FluidCheckpoint bad = good;
  bad.velocity[1].pop_back();
  EXPECT_THROW(write_state(file, bad), Error);
  bad = good;
  bad.pressure.push_back(1.0);
  EXPECT_THROW(write_state(file, bad), Error);
  bad = good;
  bad.previous_velocity[2].clear();  // neither complete nor empty
  EXPECT_THROW(write_state(file, bad), Error);
  bad = good;
  bad.extra["a/b"] = {1.0};
  EXPECT_THROW(write_state(file, bad), Error);
  expect_same(read_state(file), good);
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
}
