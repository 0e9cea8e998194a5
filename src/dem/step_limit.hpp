/// StepLimit: the contact time scales a DEM step dt_D must resolve, estimated before a run from
/// the materials, the particle radii, the walls and a bound on the relative speed the case can
/// reach (issue 19; docs/integrators.md, "Time-step limit", derives and cites every number).
///
/// Per material pair in use (particle-particle, and particle-wall with the wall's material;
/// effective E*, R*, m*, damping A as the contact model combines them, dem/contact/pair_table.hpp):
///  - Hertz contact duration of a head-on elastic impact at relative normal speed v ((P7);
///    Johnson 1985, Contact Mechanics, chapter 11; shared/reference/contact_theory.md):
///      t_H = 2.8683 (m*^2 / (R* E*^2 v))^(1/5) = 2.943 delta_max / v,
///      delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5).
///    The constant is 2 (2/5) B(2/5, 1/2) (15/16)^(2/5) = 2.86827 (the integral of the
///    compression phase), quoted as 2.87 by Johnson and by LIGGGHTS' check/timestep/gran.
///  - Stability: the largest contact stiffness of that impact, the tangent k = dF/d delta =
///    2 E* a_max (a = contact radius; Hertz a^2 = R* delta), gives omega = sqrt(k / m*)
///    (= 4.03 / t_H for Hertz) and, with Brilliantov damping (P13) F_d = A delta' dF/d delta, the
///    damping ratio zeta = A omega / 2. The integrator is stable for the linear spring-dashpot
///    x'' = -omega^2 x - 2 zeta omega x' while omega dt < h_crit(integrator, zeta)
///    (stable_omega_dt below: velocity Verlet 2 at zeta = 0, the default 5-value Gear 0.60 ...
///    0.15 for zeta = 0 ... 1), so the stable step is dt_s = h_crit / omega.
///    With adhesion (W > 0) a_max comes from the JKR energy balance (P8)-(P12): a slow adhesive
///    impact is captured and oscillates about a0 with a stiffer contact than Hertz predicts.
///  - Rayleigh time of each particle material at its smallest radius, the time a Rayleigh
///    surface wave (speed ~ (0.1631 nu + 0.8766) sqrt(G / rho)) needs for half a circumference,
///    velocity independent (the form of LIGGGHTS' fix check/timestep/gran and of EDEM):
///      t_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766),  G = E / (2 (1 + nu)).
/// The radii are the set's own: per pair the four combinations of the smallest and largest
/// radius of each material (m*^2 / R* rises and then falls in each radius, so the minimum of t_H
/// over the radius ranges is at one of them); walls are spheres of infinite radius and mass.
///
/// Speed bound (SpeedBound): a particle's speed never exceeds its largest initial speed plus
/// free fall over the domain's extent along gravity with the buoyancy-reduced gravity,
/// sqrt(2 |b| |1 - rho_f / rho| H), plus the fluid's velocity scale (from the caller: largest
/// inflow or moving-wall speed) plus the largest wall surface speed; two particles meet at
/// most at twice that, a particle and a wall at that plus the wall's speed (LIGGGHTS' rule
/// max(2 v, v + v_wall)). Conservative for a dilute case (drag only slows a particle); the
/// energy of a dense granular collapse can focus on a few particles, which it does not cover.
///
/// Rules (StepLimit::warnings, StepLimit::refusal):
///  - warn when dt > t_H / kHertzStepsWarn (fewer than 20 steps per fastest contact), when
///    dt > kRayleighWarn t_R (20 % of the Rayleigh time), or when dt > kStabilityWarn dt_s;
///  - refuse when dt > dt_s (the stability limit itself) or dt > t_R (the Rayleigh time itself,
///    the theoretical largest step of a quasi-static packing).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "dem/dem_settings.hpp"
#include "dem/particle_set.hpp"

namespace tumble::dem {

/// 2 (2/5) B(2/5, 1/2) (15/16)^(2/5): t_H = kHertzTimeConstant (m^2 / (R E^2 v))^(1/5).
inline constexpr double kHertzTimeConstant = 2.8682657;
/// Warn below this many DEM steps per Hertz contact at the speed bound.
inline constexpr double kHertzStepsWarn = 20.0;
/// Warn above this fraction of the Rayleigh time; refuse above the Rayleigh time itself.
inline constexpr double kRayleighWarn = 0.2;
/// Warn above this fraction of the stability limit dt_s; refuse above dt_s itself.
inline constexpr double kStabilityWarn = 0.5;

/// Hertz contact duration t_H [s] of a head-on elastic impact (infinity for v = 0).
double hertz_contact_time(double mass_eff, double radius_eff, double youngs_eff, double speed);
/// Largest Hertz overlap delta_max [m] of that impact.
double hertz_max_overlap(double mass_eff, double radius_eff, double youngs_eff, double speed);
/// Largest contact radius a [m] of a head-on impact with the JKR law (P8)-(P12), from the energy
/// balance (1/2) m* v^2 = int F d delta over the stable branch from first touch (delta = 0); for
/// W = 0 the Hertz a = sqrt(R* delta_max).
double impact_contact_radius(double mass_eff, double radius_eff, double youngs_eff,
                             double work_of_adhesion, double speed);
/// Tangent stiffness dF/d delta [N/m] of the elastic(-adhesive) force at contact radius a:
/// 2 E* a for Hertz, 2 E* a (1 - 3 eta) / (1 - eta), eta = (1/6) (a/a0)^(-3/2), with JKR.
double contact_stiffness(double contact_radius, double radius_eff, double youngs_eff,
                         double work_of_adhesion);
/// Rayleigh time t_R [s] of a sphere of radius R.
double rayleigh_time(double radius, double density, double youngs, double poisson);

/// Largest h = omega dt for which the integrator's step matrix for x'' = -omega^2 x -
/// 2 zeta omega x' (loads at the predicted state, as DemSystem evaluates them) has spectral
/// radius <= 1 + 1e-3, tabulated for zeta = 0, 0.05, ..., 1 (each value rounded down; between
/// two entries the smaller one) and h_crit(1) / zeta above 1 (conservative: h zeta grows
/// slowly towards a constant). docs/integrators.md has the table.
double stable_omega_dt(const IntegratorParams& integrator, double damping_ratio);

/// The relative speed bound of a case and its parts [m/s].
struct SpeedBound {
  double initial = 0;    ///< largest initial particle speed
  double free_fall = 0;  ///< sqrt(2 g' H)
  double height = 0;     ///< H: extent of [domain_min, domain_max] along gravity [m]
  double gravity = 0;    ///< g' = |b| max over the particle materials of |1 - rho_f / rho| [m/s^2]
  double fluid = 0;      ///< fluid velocity scale (given)
  double wall = 0;       ///< largest wall surface speed
  /// Bound on a particle's speed.
  double particle() const { return initial + free_fall + fluid + wall; }
};

/// The estimate for one contact pair.
struct PairEstimate {
  std::string name;  ///< "glass-glass", "glass-wall 'box'"
  bool wall = false;
  double radius_i = 0;        ///< R_i [m]
  double radius_j = 0;        ///< R_j [m] (0 for a wall)
  double mass_eff = 0;        ///< m* [kg]
  double radius_eff = 0;      ///< R* [m]
  double youngs_eff = 0;      ///< E* [Pa]
  double speed = 0;           ///< relative normal speed v [m/s]
  double hertz_time = 0;      ///< t_H [s]
  double max_overlap = 0;     ///< Hertz delta_max [m]
  double omega = 0;           ///< sqrt(k_max / m*) [1/s]
  double damping_ratio = 0;   ///< zeta = A omega / 2
  double omega_dt_limit = 0;  ///< h_crit = stable_omega_dt(integrator, zeta)
  double stable_step = 0;     ///< dt_s = h_crit / omega [s]
};

struct RayleighEstimate {
  std::string material;
  double radius = 0;  ///< smallest radius of the material's particles [m]
  double time = 0;    ///< t_R [s]
};

struct StepLimit {
  static constexpr double kNone = std::numeric_limits<double>::infinity();

  double dt = 0;           ///< the case's dem.dt [s]
  std::string integrator;  ///< "Gear integrator (5 values)", "velocity Verlet integrator"
  SpeedBound speed;
  std::vector<PairEstimate> pairs;
  std::vector<RayleighEstimate> rayleigh;
  int shortest_contact = -1;   ///< index into pairs of the smallest t_H (-1: none)
  int least_stable = -1;       ///< index into pairs of the smallest dt_s (-1: none)
  int shortest_rayleigh = -1;  ///< index into rayleigh of the smallest t_R (-1: none)

  double hertz_time() const {
    return shortest_contact < 0 ? kNone : pairs[shortest_contact].hertz_time;
  }
  double stable_step() const { return least_stable < 0 ? kNone : pairs[least_stable].stable_step; }
  double rayleigh_time() const {
    return shortest_rayleigh < 0 ? kNone : rayleigh[shortest_rayleigh].time;
  }
  /// dt above the stability limit or the Rayleigh time.
  bool refused() const { return dt > stable_step() || dt > rayleigh_time(); }
  /// Why the step is refused ("" when it is not): the limit, the ratio and the pair.
  std::string refusal() const;
  /// One message per warning rule that dt exceeds (empty when none).
  std::vector<std::string> warnings() const;
  /// The largest step that none of the rules warns about.
  double largest_quiet_step() const;
};

/// The estimate for the particles `particles` (their radii, materials and initial velocities)
/// of a case with DEM settings `dem`, and a fluid velocity scale `fluid_speed` [m/s] (0 for a
/// dry case). Without a normal contact law (dem.contact.normal == none) nothing collides: no
/// pairs, no Rayleigh times, never refused. Throws core::Error for an unknown wall material.
StepLimit estimate_step_limit(const DemParams& dem, const ParticleSet& particles,
                              double fluid_speed);

}  // namespace tumble::dem
