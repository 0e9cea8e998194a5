/// DemSystem: the particle half of tumble. Owns particles, walls, the contact model, the
/// neighbour lists and the integrator, and advances (P3)-(P4) by one DEM step dt_D:
///   predict -> (rebuild neighbour lists if needed) -> contact forces -> correct.
/// Contact forces are computed per list entry in parallel and then reduced per particle in a
/// fixed order, so results are bitwise independent of the number of threads.
/// save_state() / restore_state() (DemState) are the checkpoint of the whole dynamic state:
/// a restored system continues bit for bit as the original (DESIGN.md section 6).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/timer.hpp"
#include "dem/contact/contact_model.hpp"
#include "dem/contact/pair_table.hpp"
#include "dem/dem_settings.hpp"
#include "dem/integrator.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/particle_set.hpp"
#include "dem/wall_list.hpp"
#include "dem/walls.hpp"

namespace tumble::dem {

/// Figures of the last force evaluation.
struct DemStatistics {
  std::size_t contacts = 0;  ///< active particle-particle + particle-wall contacts
  std::size_t wall_contacts = 0;
  double max_overlap_ratio = 0;    ///< largest overlap / diameter of the smaller sphere
  std::size_t rebuilds = 0;        ///< neighbour-list rebuilds so far
  std::size_t pair_list_size = 0;  ///< entries in the Verlet list
};

/// The complete dynamic state of a DemSystem as plain data (a checkpoint). Why a restore is
/// exact: the contact loads are summed per particle in a fixed order over the active entries
/// only (rows by partner index, then the transpose, then walls), so they do not depend on which
/// inactive entries the lists hold; what must be carried over exactly is the particle state,
/// the integrator state and every contact history (incl. the JKR a0 and warm-start root).
/// With `list_positions` the lists are moreover rebuilt from the positions of their last
/// build, so rebuild times, counts and list sizes continue as in the original run too.
struct DemState {
  double time = 0;
  std::size_t steps = 0;
  double dt = 0;
  std::size_t material_count = 0;      ///< size of the material table
  std::size_t wall_surface_count = 0;  ///< number of wall surfaces (wall history keys)
  ParticleSet particles;               ///< every field, incl. loads and contact counts
  IntegratorState integrator;
  /// Positions at the last neighbour-list build; empty: rebuild at the current positions.
  std::vector<Vec3> list_positions;
  std::size_t list_builds = 0;                  ///< builds of the pair list so far
  std::vector<PairHistoryRecord> pair_history;  ///< every non-empty pair history
  std::vector<WallHistoryRecord> wall_history;  ///< every non-empty wall history
  DemStatistics statistics;
};

class DemSystem {
 public:
  DemSystem(const DemParams& params, ParticleSet particles);

  /// One step of size dt_D (params.dt).
  void step();
  /// Steps until time() >= t_end - 0.5 dt.
  void run_until(double t_end);

  double time() const { return time_; }
  /// Stamps the current state with the run clock's time t (app/run_clock.hpp; in a coupled run
  /// the end of the fluid step after the DEM sub-steps), so that the particles carry the same
  /// time as the fluid for the same instant; t may differ from step_count() x dt by round-off
  /// only (core::Error beyond max(1e-9 dt, 1e-12 t)). The next step() counts on from step_count()
  /// again.
  void stamp_time(double t);
  double dt() const { return dt_; }
  std::size_t step_count() const { return steps_; }
  ParticleSet& particles() { return particles_; }
  const ParticleSet& particles() const { return particles_; }
  const std::vector<WallSurface>& walls() const { return walls_; }
  const DemStatistics& statistics() const { return stats_; }
  const PairList& pair_list() const { return pairs_; }
  core::PhaseTimers& timers() { return timers_; }
  const core::PhaseTimers& timers() const { return timers_; }

  /// Recomputes contact forces and torques for the current state without advancing time
  /// (for output at t = 0 and for tests). History is updated as in a step.
  void compute_forces();

  /// Total potential energy of gravity/buoyancy, (rho - rho_f) V (-b . X) summed [J].
  double potential_energy() const;

  /// The complete dynamic state (see DemState).
  DemState save_state() const;
  /// Empty when `s` fits this system (built from the case), else one sentence naming the first
  /// mismatch ("... in the checkpoint, ... in the case"): particle count, particle ids (in
  /// order), material count, wall surface count, integrator kind or Gear orders, dt.
  std::string check_compatible(const DemState& s) const;
  /// Replaces the dynamic state by `s`: particles, integrator, time and step count; rebuilds
  /// the lists (from s.list_positions when given) and re-attaches the histories by id.
  /// Throws core::Error with check_compatible()'s message, or when `s` is inconsistent in
  /// itself (array lengths, material indices, a history entry not in the rebuilt lists); in the
  /// latter case the system is left in an unspecified state.
  void restore_state(const DemState& s);

 private:
  void rebuild_lists();

  DemParams params_;
  ParticleSet particles_;
  std::vector<WallSurface> walls_;
  contact::PairTable pair_table_;
  std::vector<contact::PairProperties> wall_props_;  ///< [surface * n_materials + material]
  contact::ContactModel model_;
  std::unique_ptr<TimeIntegrator> integrator_;
  PairList pairs_;
  WallList wall_pairs_;
  double skin_ = 0;
  double dt_ = 0;
  double time_ = 0;
  std::size_t steps_ = 0;
  DemStatistics stats_;
  core::PhaseTimers timers_;
  int t_neigh_ = 0, t_contact_ = 0, t_integrate_ = 0;
  // per-entry results for the race-free reduction
  /// Per list entry, valid where pair_active_ is 1: force on i (the partner gets -force) and
  /// torque on the partner j, summed into j's row in pass 2.
  std::vector<Vec3> pair_force_;
  std::vector<Vec3> pair_torque_j_;
  std::vector<std::uint8_t> pair_active_;
  std::vector<double> inv_radius_;  ///< 1/R_i, refreshed with the lists
};

}  // namespace tumble::dem
