/// TimeIntegrator: the interface through which DemSystem advances the equations of motion of
/// the spheres, (P3) translation and (P4) rotation, by one DEM step dt_D (seed section 5.2).
///
///   M X'' = (rho - rho_f) V b + F + F_f                                           (P3)
///   theta omega' + omega x (theta omega) = T + T_f                                (P4)
///
/// For a sphere theta = 2/5 M R^2 I is isotropic, so omega x (theta omega) = 0 exactly and (P4)
/// reduces to omega' = (T + T_f) / theta: the rotation needs no orientation and no gyroscopic
/// term. With rho = M / V, (P3) gives the acceleration a = (F + F_f) / M + (1 - rho_f / rho) b.
///
/// Protocol per step (DemSystem): predict() moves ps.position / velocity / omega to their
/// predicted values at t + dt; DemSystem zeroes ps.force / torque and computes the contact loads
/// at the predicted state (velocity-dependent forces use the predicted velocity); correct() turns
/// F + F_f, T + T_f into accelerations and corrects. start() is called once after the first force
/// evaluation at t = 0. Implementations: GearIntegrator (gear_integrator.hpp, the default) and
/// VelocityVerlet (velocity_verlet.hpp, the reference). See docs/integrators.md.
/// save_state() / restore_state() copy the complete internal state bit for bit (checkpoints:
/// a restored integrator continues exactly as the original would have).
#pragma once

#include <cstddef>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "dem/dem_settings.hpp"
#include "dem/particle_set.hpp"

namespace tumble::dem {

/// Body force of (P3): gravity b and the fluid density rho_f of the buoyancy term
/// (rho - rho_f) V b. rho_f = 0 for a dry case.
struct BodyForce {
  Vec3 gravity{};
  double fluid_density = 0;
};

/// Translational acceleration of particle i from (P3): (F + F_f) / M + (1 - rho_f / rho_i) b with
/// rho_i = M_i / (4/3 pi R_i^3), F_f = external_force - k (U - U_ref) (k = external_drag, 0
/// unless the coupling's semi-implicit drag is on). With rho_f = 0 the buoyancy factor is
/// exactly 1.
inline Vec3 translational_acceleration(const ParticleSet& ps, std::size_t i,
                                       const BodyForce& body) {
  const double r = ps.radius[i];
  const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double buoyancy = 1.0 - body.fluid_density * volume * ps.inv_mass[i];
  const Vec3 fluid =
      ps.external_force[i] - ps.external_drag[i] * (ps.velocity[i] - ps.external_drag_velocity[i]);
  return (ps.force[i] + fluid) * ps.inv_mass[i] + buoyancy * body.gravity;
}

/// Angular acceleration of sphere i from (P4): (T + T_f) / theta_i (no gyroscopic term).
inline Vec3 angular_acceleration(const ParticleSet& ps, std::size_t i) {
  return (ps.torque[i] + ps.external_torque[i]) * ps.inv_inertia[i];
}

/// One per-particle array of an integrator's internal state, e.g. Gear's "translation_2".
struct IntegratorArray {
  std::string name;
  std::vector<Vec3> values;  ///< one entry per particle
};

/// The complete internal state of a started integrator, as plain data (checkpoints).
/// Gear: the scaled Nordsieck values r_j (j = 2..k_t, "translation_j") and w_j (j = 1..k_r,
/// "rotation_j") for step `dt`; velocity Verlet: "acceleration" and "angular_acceleration"
/// (orders 0, dt unused).
struct IntegratorState {
  IntegratorKind kind = IntegratorKind::gear;
  int order_translation = 0;
  int order_rotation = 0;
  double dt = 0;
  std::vector<IntegratorArray> arrays;

  /// The array called `name`, or nullptr.
  const IntegratorArray* find(const std::string& name) const {
    for (const IntegratorArray& a : arrays)
      if (a.name == name) return &a;
    return nullptr;
  }
  /// The values of the array called `name`, which must have n entries; otherwise throws
  /// core::Error("<who>: restored state lacks / has ... entries").
  const std::vector<Vec3>& values(const std::string& name, std::size_t n,
                                  const std::string& who) const;
};

class TimeIntegrator {
 public:
  virtual ~TimeIntegrator() = default;

  /// Adapts the per-particle state to n particles. Particles appended at the end get zero
  /// higher derivatives (Gear) or zero stored acceleration (Verlet); existing ones keep theirs.
  virtual void resize(std::size_t n) = 0;

  /// Initialises the integrator state from the loads evaluated at t = 0 (ps.force / torque /
  /// external_*) for steps of size dt. Resizes to ps.size().
  virtual void start(ParticleSet& ps, double dt, const BodyForce& body) = 0;

  /// Moves ps.position, ps.velocity, ps.omega to the predicted values at t + dt.
  virtual void predict(ParticleSet& ps, double dt) = 0;

  /// Corrects with the loads evaluated at the predicted state.
  virtual void correct(ParticleSet& ps, double dt, const BodyForce& body) = 0;

  /// One line naming the scheme and its parameters (printed at start-up).
  virtual std::string describe() const = 0;

  /// Copy of the internal state (throws core::Error before start()).
  virtual IntegratorState save_state() const = 0;
  /// Replaces the internal state by `s` for n particles (afterwards the integrator is started).
  /// Throws core::Error naming the problem when `s` is of another kind or order, or an array
  /// is missing or has a length other than n; the state is then unchanged.
  virtual void restore_state(const IntegratorState& s, std::size_t n) = 0;
};

/// Builds the integrator a case asks for. Throws core::Error for a Gear order outside 3..5.
std::unique_ptr<TimeIntegrator> make_integrator(const IntegratorParams& p);

}  // namespace tumble::dem
