/// DemSystem implementation: the DEM step (predict, neighbour lists, contact forces with a
/// race-free fixed-order reduction, correct) of seed sections 3, 5.2 and 5.3.
#include "dem/dem_system.hpp"
#include "core/force_inline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "dem/particle_init.hpp"

namespace tumble::dem {

namespace {

using contact::ContactGeometry;
using contact::ContactHistory;
using contact::ContactResult;
namespace HistoryFlag = contact::HistoryFlag;

/// Raw pointers to the particle arrays the force pass reads, taken once per pass: the
/// per-entry byte stores (flags) may alias anything, so reading through the vectors would
/// reload their data pointers after every store.
struct ParticleView {
  const Vec3* x;
  const Vec3* v;
  const Vec3* w;
  const double* r;
  const double* inv_r;
  const int* material;
};

/// The row particle i of the force pass, loaded once per row.
struct RowParticle {
  Vec3 x, v, w;
  double r, inv_r;
  int material;
};

inline RowParticle row_particle(const ParticleView& p, std::size_t i) {
  return {p.x[i], p.v[i], p.w[i], p.r[i], p.inv_r[i], p.material[i]};
}

/// Geometry and kinematics of the pair (i, j) from the current state, d = X_i - X_j,
/// dist = |d|. With the inverse radii at hand the only division is 1/dist. The slip
/// velocity uses w_i x (-R_i n) - w_j x (R_j n) = -(R_i w_i + R_j w_j) x n, and its normal
/// part is -overlap_rate because that cross product is orthogonal to n.
TUMBLE_FORCE_INLINE ContactGeometry pair_geometry(const RowParticle& pi, const ParticleView& p,
                                                  std::size_t j, double dist, const Vec3& d) {
  ContactGeometry g;
  const double rj = p.r[j];
  g.normal = d * (1.0 / dist);
  g.overlap = pi.r + rj - dist;
  const Vec3 dv = pi.v - p.v[j];
  g.overlap_rate = -core::dot(dv, g.normal);
  g.radius_i = pi.r;
  g.radius_j = rj;
  g.inv_radius_i = pi.inv_r;
  g.inv_radius_j = p.inv_r[j];
  g.inv_radius_eff = g.inv_radius_i + g.inv_radius_j;
  g.radius_eff = 1.0 / g.inv_radius_eff;
  const Vec3 wj = p.w[j];
  g.velocity_slip = dv - core::cross(pi.r * pi.w + rj * wj, g.normal);
  g.velocity_tangential = g.velocity_slip + g.overlap_rate * g.normal;
  g.omega_rel = pi.w - wj;
  return g;
}

TUMBLE_FORCE_INLINE ContactGeometry wall_geometry(const RowParticle& pi, const WallSurface& w,
                                                  double dist, const Vec3& n) {
  ContactGeometry g;
  g.normal = n;
  g.overlap = pi.r - dist;
  const Vec3 dv = pi.v - w.velocity;
  g.overlap_rate = -core::dot(dv, n);
  g.radius_i = pi.r;
  g.radius_j = 0.0;
  g.inv_radius_i = pi.inv_r;
  g.inv_radius_j = 0.0;
  g.radius_eff = pi.r;
  g.inv_radius_eff = pi.inv_r;
  g.velocity_slip = dv - core::cross(pi.r * pi.w, n);
  g.velocity_tangential = g.velocity_slip + g.overlap_rate * n;
  g.omega_rel = pi.w;
  return g;
}

/// A contact exists only if it is touching now or is a JKR bond not yet broken; everything
/// else is skipped without calling the model (and its history is cleared).
/// Below this many particles a parallel region costs more than it saves.
constexpr std::size_t kParallelMin = 256;

inline bool may_interact(double overlap, const ContactHistory& h) {
  return overlap >= 0.0 || h.has(HistoryFlag::bonded);
}

}  // namespace

DemSystem::DemSystem(const DemParams& params, ParticleSet particles)
    : params_(params),
      particles_(std::move(particles)),
      walls_(make_wall_surfaces(params)),
      pair_table_(params.materials, params.adhesion),
      model_(params.contact),
      integrator_(make_integrator(params.integrator)),
      dt_(params.dt) {
  if (!(dt_ > 0)) throw core::Error("dem.dt must be > 0");
  const double rmax = particles_.max_radius();
  skin_ = params.neighbours.skin > 0 ? params.neighbours.skin : 0.2 * rmax;
  if (!(skin_ > 0)) skin_ = 1e-3;  // no particles: any positive skin
  // A bonded JKR contact lives up to a separation delta_c: it must stay in the lists.
  const double detach = max_jkr_detachment_distance(params, particles_);
  const int nm = static_cast<int>(params.materials.size());
  if (!(skin_ > detach))
    throw core::Error("dem.neighbours.skin (" + std::to_string(skin_) +
                      " m) must exceed the largest JKR detachment distance delta_c (" +
                      std::to_string(detach) + " m)");
  for (const WallSurface& w : walls_)
    for (int a = 0; a < nm; ++a)
      wall_props_.push_back(pair_table_.wall_pair(a, w.material, w.work_of_adhesion));
  t_neigh_ = timers_.phase("neighbour search");
  t_contact_ = timers_.phase("contacts");
  t_integrate_ = timers_.phase("integration");
  integrator_->resize(particles_.size());
  rebuild_lists();
  compute_forces();
  integrator_->start(particles_, dt_, BodyForce{params_.gravity, params_.fluid_density});
}

void DemSystem::rebuild_lists() {
  core::ScopedPhase timer(timers_, t_neigh_);
  pairs_.build(particles_, skin_);
  inv_radius_.resize(particles_.size());  // radii change only where the lists are rebuilt
  for (std::size_t i = 0; i < particles_.size(); ++i) inv_radius_[i] = 1.0 / particles_.radius[i];
  wall_pairs_.build(particles_, walls_, skin_);
  pair_force_.resize(pairs_.size());
  pair_torque_j_.resize(pairs_.size());
  pair_active_.assign(pairs_.size(), 0);
  stats_.rebuilds = pairs_.builds();
  stats_.pair_list_size = pairs_.size();
}

void DemSystem::compute_forces() {
  core::ScopedPhase timer(timers_, t_contact_);
  ParticleSet& ps = particles_;
  const std::size_t n = ps.size();
  const ParticleView view{ps.position.data(), ps.velocity.data(), ps.omega.data(),
                          ps.radius.data(),   inv_radius_.data(), ps.material.data()};
  const std::size_t* const offsets = pairs_.offsets().data();
  const std::int32_t* const partner = pairs_.partner().data();
  ContactHistory* const history = pairs_.history().data();
  std::uint8_t* const active = pair_active_.data();
  Vec3* const pair_force = pair_force_.data();
  Vec3* const pair_torque_j = pair_torque_j_.data();
  Vec3* const force = ps.force.data();
  Vec3* const torque = ps.torque.data();
  std::int32_t* const n_contacts = ps.contacts.data();
  const double dt = dt_;

  // Pass 1: every row i evaluated by one thread; each entry writes only its own slots. The
  // row's own sums (in entry order) go straight into force/torque; the partner's share is
  // stored per entry for pass 2. Static schedules: rows of a dense bed cost about the same, and
  // both passes and the integrator then give each thread the same particles (its own cache).
  double max_ratio = 0.0;
  std::size_t contacts = 0;
#pragma omp parallel for schedule(static) reduction(max : max_ratio) \
    reduction(+ : contacts) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const RowParticle pi = row_particle(view, i);
    Vec3 f{}, t{};
    std::int32_t count = 0;
    for (std::size_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const std::size_t j = static_cast<std::size_t>(partner[k]);
      const Vec3 d = pi.x - view.x[j];
      const double rsum = pi.r + view.r[j];
      const double dist2 = core::norm2(d);
      ContactHistory& h = history[k];
      // Most list entries are apart and not bonded: no square root, and nothing written but
      // the flag (an entry without the bonded flag has an empty history: the model and the
      // branch below clear it whenever a contact ends).
      if (dist2 > rsum * rsum && !h.has(HistoryFlag::bonded)) {
        active[k] = 0;
        continue;
      }
      const double dist = std::sqrt(dist2);
      const double overlap = rsum - dist;
      if (!may_interact(overlap, h)) {
        h = ContactHistory{};
        active[k] = 0;
        continue;
      }
      const ContactResult r =
          model_.evaluate(pair_geometry(pi, view, j, dist, d),
                          pair_table_.particle_pair(pi.material, view.material[j]), h, dt);
      active[k] = r.active ? 1 : 0;
      if (!r.active) continue;
      pair_force[k] = r.force_i;
      pair_torque_j[k] = r.torque_j;
      f += r.force_i;
      t += r.torque_i;
      ++count;
      max_ratio = std::max(max_ratio, overlap / (2.0 * std::min(pi.r, view.r[j])));
    }
    force[i] = f;
    torque[i] = t;
    n_contacts[i] = count;
    contacts += static_cast<std::size_t>(count);  // each pair counted once, from its row
  }

  // Pass 2: per-particle sums in a fixed order (row from pass 1, then transpose, then walls).
  const std::size_t* const toff = pairs_.transpose_offsets().data();
  const auto* const tent = pairs_.transpose_entries().data();
  const std::size_t* const woff = wall_pairs_.offsets().data();
  const auto* const wsurf = wall_pairs_.surface().data();
  ContactHistory* const whist = wall_pairs_.history().data();
  const WallSurface* const walls = walls_.data();
  const contact::PairProperties* const wall_props = wall_props_.data();
  const std::size_t n_materials = params_.materials.size();
  std::size_t wall_contacts = 0;
#pragma omp parallel for schedule(static) reduction(+ : wall_contacts) \
    reduction(max : max_ratio) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 f = force[i], t = torque[i];
    std::int32_t count = n_contacts[i];
    for (std::size_t q = toff[i]; q < toff[i + 1]; ++q) {
      const std::size_t k = static_cast<std::size_t>(tent[q]);
      if (!active[k]) continue;
      f -= pair_force[k];
      t += pair_torque_j[k];
      ++count;
    }
    if (woff[i] != woff[i + 1]) {
      const RowParticle pi = row_particle(view, i);
      for (std::size_t k = woff[i]; k < woff[i + 1]; ++k) {
        const WallSurface& w = walls[static_cast<std::size_t>(wsurf[k])];
        Vec3 normal;
        const double dist = w.distance(pi.x, normal);
        const double overlap = pi.r - dist;
        ContactHistory& h = whist[k];
        if (!may_interact(overlap, h)) {
          h = ContactHistory{};
          continue;
        }
        const ContactResult r =
            model_.evaluate(wall_geometry(pi, w, dist, normal),
                            wall_props[static_cast<std::size_t>(wsurf[k]) * n_materials +
                                       static_cast<std::size_t>(pi.material)],
                            h, dt);
        if (!r.active) continue;
        f += r.force_i;
        t += r.torque_i;
        ++count;
        ++wall_contacts;
        max_ratio = std::max(max_ratio, overlap / (2.0 * pi.r));
      }
    }
    force[i] = f;
    torque[i] = t;
    n_contacts[i] = count;
  }
  stats_.contacts = contacts + wall_contacts;
  stats_.wall_contacts = wall_contacts;
  stats_.max_overlap_ratio = max_ratio;
}

void DemSystem::step() {
  const BodyForce body{params_.gravity, params_.fluid_density};
  {
    core::ScopedPhase timer(timers_, t_integrate_);
    integrator_->predict(particles_, dt_);
  }
  if (pairs_.needs_rebuild(particles_, params_.neighbours.rebuild_fraction)) rebuild_lists();
  compute_forces();
  {
    core::ScopedPhase timer(timers_, t_integrate_);
    integrator_->correct(particles_, dt_, body);
  }
  ++steps_;
  time_ = static_cast<double>(steps_) * dt_;
}

void DemSystem::stamp_time(double t) {
  const double counted = static_cast<double>(steps_) * dt_;
  if (!(std::abs(t - counted) <= std::max(1e-9 * dt_, 1e-12 * std::abs(t))))
    throw core::Error(
        fmt::format("DemSystem::stamp_time: the time {} s is not the time of step "
                    "{} ({} s)",
                    t, steps_, counted));
  time_ = t;
}

void DemSystem::run_until(double t_end) {
  while (time_ < t_end - 0.5 * dt_) step();
}

double DemSystem::potential_energy() const {
  const ParticleSet& ps = particles_;
  double e = 0.0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double r = ps.radius[i];
    const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double weight_mass = ps.mass[i] - params_.fluid_density * volume;
    e -= weight_mass * core::dot(params_.gravity, ps.position[i]);
  }
  return e;
}

DemState DemSystem::save_state() const {
  DemState s;
  s.time = time_;
  s.steps = steps_;
  s.dt = dt_;
  s.material_count = params_.materials.size();
  s.wall_surface_count = walls_.size();
  s.particles = particles_;
  s.integrator = integrator_->save_state();
  s.list_positions = pairs_.build_positions();
  s.list_builds = pairs_.builds();
  s.pair_history = pairs_.export_history();
  s.wall_history = wall_pairs_.export_history();
  s.statistics = stats_;
  return s;
}

std::string DemSystem::check_compatible(const DemState& s) const {
  const ParticleSet& ps = particles_;
  if (s.particles.size() != ps.size())
    return fmt::format("particle count differs: {} in the checkpoint, {} in the case",
                       s.particles.size(), ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (s.particles.id[i] != ps.id[i])
      return fmt::format(
          "particle ids differ: particle {} has id {} in the checkpoint, {} in the case", i,
          s.particles.id[i], ps.id[i]);
  if (s.material_count != params_.materials.size())
    return fmt::format("material count differs: {} in the checkpoint, {} in the case",
                       s.material_count, params_.materials.size());
  if (s.wall_surface_count != walls_.size())
    return fmt::format("wall surface count differs: {} in the checkpoint, {} in the case",
                       s.wall_surface_count, walls_.size());
  const IntegratorParams& ip = params_.integrator;
  auto describe = [](IntegratorKind kind, int kt, int kr) {
    if (kind == IntegratorKind::velocity_verlet) return std::string("velocity_verlet");
    return fmt::format("gear with orders {}/{} (translation/rotation)", kt, kr);
  };
  const std::string here = describe(ip.kind, ip.gear_order_translation, ip.gear_order_rotation);
  const std::string there =
      describe(s.integrator.kind, s.integrator.order_translation, s.integrator.order_rotation);
  if (here != there)
    return fmt::format("integrator differs: {} in the checkpoint, {} in the case", there, here);
  if (s.dt != dt_)
    return fmt::format("time step dt differs: {} s in the checkpoint, {} s in the case", s.dt, dt_);
  return {};
}

void DemSystem::restore_state(const DemState& s) {
  if (const std::string why = check_compatible(s); !why.empty()) throw core::Error(why);
  const ParticleSet& p = s.particles;
  const std::size_t n = p.size();
  if (p.material.size() != n || p.radius.size() != n || p.mass.size() != n ||
      p.inv_mass.size() != n || p.inv_inertia.size() != n || p.position.size() != n ||
      p.velocity.size() != n || p.omega.size() != n || p.force.size() != n ||
      p.torque.size() != n || p.external_force.size() != n || p.external_torque.size() != n ||
      p.external_drag.size() != n || p.external_drag_velocity.size() != n || p.contacts.size() != n)
    throw core::Error("restored state: particle arrays of different lengths");
  for (std::size_t i = 0; i < n; ++i)
    if (p.material[i] < 0 || static_cast<std::size_t>(p.material[i]) >= s.material_count)
      throw core::Error(
          fmt::format("restored state: particle {} has material index {}", p.id[i], p.material[i]));
  if (!s.list_positions.empty() && s.list_positions.size() != n)
    throw core::Error("restored state: list positions of another particle count");
  integrator_->restore_state(s.integrator, n);  // validates before it changes anything

  particles_ = p;
  if (s.list_positions.empty()) {
    rebuild_lists();
    pairs_.set_build_count(s.list_builds + 1);
  } else {
    std::vector<Vec3> current = s.list_positions;
    particles_.position.swap(current);  // build from the positions of the original build
    rebuild_lists();
    particles_.position.swap(current);
    pairs_.set_build_count(s.list_builds);
  }
  pairs_.restore_history(s.pair_history);
  wall_pairs_.restore_history(s.wall_history);
  time_ = s.time;
  steps_ = s.steps;
  stats_ = s.statistics;
  stats_.rebuilds = pairs_.builds();
  stats_.pair_list_size = pairs_.size();
}

}  // namespace tumble::dem
