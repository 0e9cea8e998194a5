/// The settings of the particle (DEM) part of a case, in SI units: the dem module's own plain
/// structs and option enums, with the case-file spellings of the enums (core/enum_names.hpp).
/// config/ reads the [dem] tables straight into them (config/dem_schema.cpp; every field in
/// docs/case-file.md); code may also build them directly. Standard headers and core only.
/// Contact laws: seed (P6)-(P21); integrators and neighbour search: seed 5.2, 5.3.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/vec3.hpp"

namespace tumble::dem {

using core::EnumNames;
using core::Vec3;

/// One material [[dem.materials]].
struct MaterialParams {
  std::string name;
  double youngs_modulus = 0;           ///< E [Pa], > 0
  double poisson_ratio = 0.3;          ///< nu [-], in (-1, 0.5)
  double density = 0;                  ///< rho [kg/m^3], > 0
  double friction_static = 0.5;        ///< mu_s [-], >= mu_d
  double friction_dynamic = 0.4;       ///< mu_d [-], >= 0
  double tangential_stiffness = 0;     ///< c^t [N/m], > 0 when friction is on
  double tangential_damping = 0;       ///< d^t [N s/m], >= 0
  double rolling_stiffness = 0;        ///< c^phi [N m/rad], >= 0
  double rolling_damping = 0;          ///< d^phi [N m s/rad], >= 0
  double rolling_critical_torque = 0;  ///< M_c^r [N m], >= 0
  double dissipative_factor = 0;       ///< A [s], >= 0 (Brilliantov (P13))
  int line = 0;                        ///< case-file line of the [[dem.materials]] entry (0: none)
};

/// Work of adhesion between two particle materials [[dem.adhesion]] (W_PP) [J/m^2].
struct AdhesionParams {
  std::string material_a, material_b;
  double work_of_adhesion = 0;
  int line = 0;  ///< case-file line of the [[dem.adhesion]] entry (0: none)
};

/// Slot selection of the contact model [dem.contact] (DESIGN.md section 6): the normal law
/// (P7)-(P12) (W = 0 gives Hertz), the normal damping (P13), the tangential law (P14)-(P16)
/// and the rolling law (P17)-(P21), each with its case-file spellings.
enum class NormalLaw { hertz_jkr, none };
constexpr auto enum_names(NormalLaw) { return core::in_order<NormalLaw>({"hertz_jkr", "none"}); }
enum class NormalDamping { brilliantov, none };
constexpr auto enum_names(NormalDamping) {
  return core::in_order<NormalDamping>({"brilliantov", "none"});
}
enum class TangentialLaw { spring_coulomb, none };
constexpr auto enum_names(TangentialLaw) {
  return core::in_order<TangentialLaw>({"spring_coulomb", "none"});
}
enum class RollingLaw { spring_slider, none };
constexpr auto enum_names(RollingLaw) {
  return core::in_order<RollingLaw>({"spring_slider", "none"});
}

struct ContactModelParams {
  NormalLaw normal = NormalLaw::hertz_jkr;
  NormalDamping damping = NormalDamping::brilliantov;
  TangentialLaw tangential = TangentialLaw::spring_coulomb;
  RollingLaw rolling = RollingLaw::spring_slider;
};

enum class WallKind { plane, box, cylinder, revolution };
constexpr auto enum_names(WallKind) {
  return core::in_order<WallKind>({"plane", "box", "cylinder", "revolution"});
}

/// One wall [[dem.walls]]. Which fields are read depends on kind.
struct WallParams {
  std::string name;
  WallKind kind = WallKind::plane;
  std::string material;         ///< name of a MaterialParams
  double work_of_adhesion = 0;  ///< W_PW [J/m^2]
  Vec3 velocity{};              ///< translational velocity of the wall surface [m/s]
  // plane: a point and the unit normal pointing into the particle side
  Vec3 point{};
  Vec3 normal{0, 0, 1};
  // box: axis-aligned container, particles inside
  Vec3 box_min{}, box_max{};
  // cylinder and revolution: axis through `point` along unit `axis`
  Vec3 axis{0, 0, 1};
  double radius = 0;   ///< cylinder radius [m]
  bool inside = true;  ///< cylinder: particles inside (container) or outside
  /// revolution: table of (s, r(s)), s along the axis from `point`, strictly increasing s.
  std::vector<std::array<double, 2>> profile;
  int line = 0;  ///< case-file line of the [[dem.walls]] entry (0: none)
};

enum class IntegratorKind { gear, velocity_verlet };
constexpr auto enum_names(IntegratorKind) {
  return core::in_order<IntegratorKind>({"gear", "velocity_verlet"});
}

struct IntegratorParams {
  IntegratorKind kind = IntegratorKind::gear;
  int gear_order_translation = 4;  ///< 3..5; order k uses k+1 values (4 -> 5 values)
  int gear_order_rotation = 3;     ///< 3..5; order k uses k+1 values (3 -> 4 values)
};

struct NeighbourParams {
  double skin = 0;                ///< Verlet skin v_d [m]; 0 means 0.1 * largest diameter
  double rebuild_fraction = 0.5;  ///< rebuild when max displacement >= fraction * skin, (0,1]
};

/// Initial particles from a CSV file: x,y,z,radius,vx,vy,vz,wx,wy,wz,material (header row).
struct ParticleFileParams {
  std::string path;  ///< relative to the case file's folder
  int line = 0;      ///< case-file line of the `file` key (0: none)
};

enum class FillKind { random, lattice };
constexpr auto enum_names(FillKind) { return core::in_order<FillKind>({"random", "lattice"}); }
/// Lattice of a kind = "lattice" fill: simple cubic, or hexagonal close packing (ABAB layers).
enum class LatticePacking { cubic, hexagonal };
constexpr auto enum_names(LatticePacking) {
  return core::in_order<LatticePacking>({"cubic", "hexagonal"});
}

/// A seeded fill of an axis-aligned region [[dem.fill]] without overlaps.
struct FillParams {
  FillKind kind = FillKind::random;
  Vec3 region_min{}, region_max{};
  int count = 0;             ///< number of particles to place
  double radius = 0;         ///< mean radius [m]
  double radius_spread = 0;  ///< uniform radius in radius*(1 +- spread), [0, 1)
  std::string material;
  Vec3 velocity{};
  unsigned seed = 1;
  LatticePacking packing = LatticePacking::cubic;  ///< lattice fills only
  int line = 0;  ///< case-file line of the [[dem.fill]] entry (0: none)
};

/// Particles the CSV time series follows individually (per-particle rows).
struct TrackParams {
  std::vector<long> ids;
};

struct DemParams {
  std::vector<MaterialParams> materials;
  std::vector<AdhesionParams> adhesion;
  ContactModelParams contact;
  std::vector<WallParams> walls;
  IntegratorParams integrator;
  NeighbourParams neighbours;
  std::optional<ParticleFileParams> particle_file;
  std::vector<FillParams> fills;
  TrackParams track;
  Vec3 domain_min{}, domain_max{};  ///< every particle must lie inside [m]
  Vec3 gravity{0, 0, -9.81};        ///< b [m/s^2]
  double fluid_density = 0;         ///< rho_f for buoyancy (rho - rho_f) V b (P3); 0 = dry
  double dt = 0;                    ///< DEM step dt_D [s], > 0
};

}  // namespace tumble::dem
