/// Restart of a DemSystem through a checkpoint file gives the same answer, bit for bit
/// (DESIGN.md section 6): a run straight to t_end and a run checkpointed at t1 (save_state ->
/// io::write_checkpoint -> io::read_checkpoint -> restore_state into a fresh system built from
/// the case) and continued to t_end have bitwise identical particle states, integrator states,
/// contact histories and per-step figures after t1 (also when continued with another thread
/// count). Case: restart_case.hpp (adhesive, frictional, rolling resistance, walls), for Gear
/// 4/3 (default), Gear 5/5 and velocity Verlet. Further: with other lists after the restart
/// (twice the skin, built at the restart positions) the particle states are still identical
/// (contact loads are summed in a fixed order over the active entries, so which inactive
/// entries the lists hold and when they are rebuilt does not matter); and dropping the contact
/// histories, only the JKR warm starts, or the Gear higher derivatives from the checkpoint does
/// change the answer (the comparison can fail).
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "config/case_schema.hpp"
#include "dem/dem_system.hpp"
#include "dem/particle_init.hpp"
#include "io/checkpoint_file.hpp"
#include "regression/restart_case.hpp"

using namespace tumble;
namespace fs = std::filesystem;
namespace HistoryFlag = dem::contact::HistoryFlag;

namespace {

constexpr std::size_t kSteps = 16000;      // t_end = 0.04 s at dt = 2.5 us
constexpr std::size_t kCheckpoint = 6000;  // t1 = 0.015 s: the pile is colliding and bonding

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_history(const dem::contact::ContactHistory& a, const dem::contact::ContactHistory& b) {
  return std::memcmp(&a.tangential_spring, &b.tangential_spring, sizeof(core::Vec3)) == 0 &&
         std::memcmp(&a.rolling_spring, &b.rolling_spring, sizeof(core::Vec3)) == 0 &&
         std::memcmp(&a.jkr_a0, &b.jkr_a0, sizeof(double)) == 0 &&
         std::memcmp(&a.jkr_root, &b.jkr_root, sizeof(double)) == 0 && a.flags == b.flags;
}

bool same_particles(const dem::ParticleSet& a, const dem::ParticleSet& b) {
  return same_bits(a.id, b.id) && same_bits(a.position, b.position) &&
         same_bits(a.velocity, b.velocity) && same_bits(a.omega, b.omega) &&
         same_bits(a.force, b.force) && same_bits(a.torque, b.torque) &&
         same_bits(a.contacts, b.contacts);
}

/// Figures of one step (the CSV series row of the run loop, without the formatting).
struct StepFigures {
  double ke_t, ke_r, max_overlap;
  std::size_t contacts, wall_contacts, rebuilds, list_size;
  bool operator==(const StepFigures& o) const {
    return std::memcmp(&ke_t, &o.ke_t, sizeof(double)) == 0 &&
           std::memcmp(&ke_r, &o.ke_r, sizeof(double)) == 0 &&
           std::memcmp(&max_overlap, &o.max_overlap, sizeof(double)) == 0 &&
           contacts == o.contacts && wall_contacts == o.wall_contacts && rebuilds == o.rebuilds &&
           list_size == o.list_size;
  }
};

std::vector<StepFigures> run_to(dem::DemSystem& s, std::size_t steps) {
  std::vector<StepFigures> out;
  while (s.step_count() < steps) {
    s.step();
    const auto& st = s.statistics();
    out.push_back({s.particles().kinetic_energy_translational(),
                   s.particles().kinetic_energy_rotational(), st.max_overlap_ratio, st.contacts,
                   st.wall_contacts, st.rebuilds, st.pair_list_size});
  }
  return out;
}

class RestartDem : public ::testing::TestWithParam<const char*> {
 protected:
  config::CaseParams params() const {
    return config::parse_case(restart_test::case_text(GetParam(), 0.04), "restart.toml");
  }
  /// A fresh system of the case with `state` restored.
  dem::DemSystem restored(const config::CaseParams& p, const dem::DemState& state) const {
    dem::DemSystem s(p.dem, dem::make_initial_particles(p.dem, p));
    s.restore_state(state);
    return s;
  }
};

std::string integrator_name(const ::testing::TestParamInfo<const char*>& info) {
  const std::string s = info.param;
  if (s == restart_test::kGear) return "Gear43";
  if (s == restart_test::kGear55) return "Gear55";
  return "Verlet";
}

}  // namespace

TEST_P(RestartDem, CheckpointFileRestartIsBitwiseIdentical) {
  const config::CaseParams p = params();
  dem::DemSystem straight(p.dem, dem::make_initial_particles(p.dem, p));
  run_to(straight, kCheckpoint);

  // The checkpoint goes through the HDF5 file.
  io::Checkpoint c;
  c.case_name = p.run.name;
  c.kind = "dem";
  c.dem = straight.save_state();
  c.time = c.dem->time;
  c.steps = static_cast<std::int64_t>(c.dem->steps);
  c.dt = c.dem->dt;
  const fs::path dir = fs::path(TUMBLE_TEST_TMP) / "restart_dem";
  fs::create_directories(dir);
  const fs::path file = dir / (integrator_name({GetParam(), 0}) + ".h5");
  io::write_checkpoint(file, c);
  const dem::DemState at_t1 = *io::read_checkpoint(file).dem;

  // The case must exercise everything a restart has to carry over.
  std::size_t sliding = 0, rolling_slip = 0, warm = 0;
  for (const auto& r : at_t1.pair_history) {
    sliding += r.history.has(HistoryFlag::sliding);
    rolling_slip += r.history.has(HistoryFlag::rolling_slip);
    warm += r.history.jkr_root > 0;
  }
  EXPECT_GT(at_t1.pair_history.size(), 20u);
  EXPECT_GT(at_t1.wall_history.size(), 10u);
  EXPECT_GT(sliding, 0u);
  EXPECT_GT(rolling_slip, 0u);
  EXPECT_GT(warm, 0u);

  const std::vector<StepFigures> figures = run_to(straight, kSteps);
  const dem::DemState end = straight.save_state();
  EXPECT_GT(end.list_builds, at_t1.list_builds + 20) << "lists must be rebuilt after t1";

  // Continued with two OpenMP threads (the straight run had the test's default, one under
  // ctest): the force reduction is thread-count independent, so this must not matter either.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  dem::DemSystem again = restored(p, at_t1);
  EXPECT_EQ(again.time(), at_t1.time);
  const std::vector<StepFigures> figures_again = run_to(again, kSteps);
  omp_set_num_threads(threads);
  const dem::DemState end_again = again.save_state();

  EXPECT_TRUE(same_particles(end.particles, end_again.particles));
  ASSERT_EQ(figures.size(), figures_again.size());
  for (std::size_t k = 0; k < figures.size(); ++k)
    ASSERT_TRUE(figures[k] == figures_again[k]) << "step " << kCheckpoint + k + 1;
  ASSERT_EQ(end.integrator.arrays.size(), end_again.integrator.arrays.size());
  for (std::size_t a = 0; a < end.integrator.arrays.size(); ++a)
    EXPECT_TRUE(same_bits(end.integrator.arrays[a].values, end_again.integrator.arrays[a].values))
        << end.integrator.arrays[a].name;
  ASSERT_EQ(end.pair_history.size(), end_again.pair_history.size());
  for (std::size_t k = 0; k < end.pair_history.size(); ++k) {
    EXPECT_EQ(end.pair_history[k].id_i, end_again.pair_history[k].id_i);
    EXPECT_EQ(end.pair_history[k].id_j, end_again.pair_history[k].id_j);
    EXPECT_TRUE(same_history(end.pair_history[k].history, end_again.pair_history[k].history));
  }
  ASSERT_EQ(end.wall_history.size(), end_again.wall_history.size());
  for (std::size_t k = 0; k < end.wall_history.size(); ++k)
    EXPECT_TRUE(same_history(end.wall_history[k].history, end_again.wall_history[k].history));
  EXPECT_EQ(end.list_builds, end_again.list_builds);
  EXPECT_TRUE(same_bits(end.list_positions, end_again.list_positions));
}

TEST_P(RestartDem, ListRebuildTimesDoNotChangeTheParticleStates) {
  const config::CaseParams p = params();
  dem::DemSystem straight(p.dem, dem::make_initial_particles(p.dem, p));
  run_to(straight, kCheckpoint);
  dem::DemState at_t1 = straight.save_state();
  const std::vector<StepFigures> figures = run_to(straight, kSteps);
  const dem::DemState end = straight.save_state();

  // Restart with other lists: a doubled Verlet skin, built at the restart positions.
  config::CaseParams wide = p;
  wide.dem.neighbours.skin = 2.0 * p.dem.neighbours.skin;
  at_t1.list_positions.clear();
  dem::DemSystem again = restored(wide, at_t1);
  const std::vector<StepFigures> figures_again = run_to(again, kSteps);
  const dem::DemState end_again = again.save_state();
  EXPECT_TRUE(same_particles(end.particles, end_again.particles));
  // ... while the lists were different (larger at every step, rebuilt less often), and the
  // contact counts the same.
  std::size_t larger = 0;
  for (std::size_t k = 0; k < figures.size(); ++k) {
    larger += figures_again[k].list_size > figures[k].list_size;
    EXPECT_EQ(figures[k].contacts, figures_again[k].contacts);
  }
  EXPECT_EQ(larger, figures.size());
  EXPECT_LT(end_again.list_builds - at_t1.list_builds, end.list_builds - at_t1.list_builds);
}

INSTANTIATE_TEST_SUITE_P(Integrators, RestartDem,
                         ::testing::Values(restart_test::kGear.c_str(),
                                           restart_test::kGear55.c_str(),
                                           restart_test::kVerlet.c_str()),
                         integrator_name);

/// The comparison above can fail: a checkpoint without contact histories, without only the JKR
/// Newton warm starts, or without the Gear derivatives above the acceleration, continues to a
/// different state.
TEST(RestartDemControl, MissingHistoryOrIntegratorStateChangesTheAnswer) {
  const config::CaseParams p =
      config::parse_case(restart_test::case_text(restart_test::kGear, 0.04), "restart.toml");
  dem::DemSystem straight(p.dem, dem::make_initial_particles(p.dem, p));
  run_to(straight, kCheckpoint);
  const dem::DemState at_t1 = straight.save_state();
  run_to(straight, kSteps);
  const dem::ParticleSet& end = straight.particles();

  dem::DemState no_history = at_t1;
  no_history.pair_history.clear();
  no_history.wall_history.clear();
  dem::DemSystem a(p.dem, dem::make_initial_particles(p.dem, p));
  a.restore_state(no_history);
  run_to(a, kSteps);
  EXPECT_FALSE(same_bits(end.position, a.particles().position));

  dem::DemState no_warm_start = at_t1;
  for (auto& r : no_warm_start.pair_history) r.history.jkr_root = 0.0;  // 0 = "no warm start"
  dem::DemSystem c(p.dem, dem::make_initial_particles(p.dem, p));
  c.restore_state(no_warm_start);
  run_to(c, kSteps);
  EXPECT_FALSE(same_bits(end.position, c.particles().position));

  dem::DemState no_jerk = at_t1;
  for (auto& arr : no_jerk.integrator.arrays)
    if (arr.name == "translation_3")
      for (auto& v : arr.values) v = core::Vec3{};
  dem::DemSystem b(p.dem, dem::make_initial_particles(p.dem, p));
  b.restore_state(no_jerk);
  run_to(b, kSteps);
  EXPECT_FALSE(same_bits(end.position, b.particles().position));
}
