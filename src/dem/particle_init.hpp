/// Initial particles of a case: rows of the [dem.particles] CSV file
/// (x,y,z,radius,vx,vy,vz,wx,wy,wz,material with a header row; material by name; path relative
/// to the case file's folder) followed by the seeded [[dem.fill]] regions, in that order, with
/// ids 0..N-1 in order of creation and the density of their material.
///
/// Fills never overlap earlier particles or walls and keep each sphere inside its region:
///  - random: random sequential placement (rejection sampling, std::mt19937_64 seeded with the
///    fill's seed) with a hashed cell grid, O(1) per trial, so O(N) overall;
///  - lattice: simple cubic or hexagonal close-packed (ABAB) sites of spacing
///    2 r_max (1 + 1e-6), filled layer by layer from region_min upwards (x fastest, then y, z).
/// A fill that cannot place `count` particles is an error, never silently fewer particles.
///
/// Then the whole set is validated (O(N) with the same grid): no two spheres overlap, every
/// sphere (with its radius) lies in [domain_min, domain_max], none penetrates a wall, tracked
/// ids exist, and the Verlet skin exceeds the largest JKR detachment distance
/// delta_c = a0^2 / (48^(1/3) R) (seed (P10) and the text after it), so that a stretched
/// adhesive contact cannot leave the neighbour list before it breaks.
/// Every failure is a core::InputError naming the CSV file and row or the case file, key path
/// and line (both particles for an overlap).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/key_source.hpp"
#include "dem/dem_settings.hpp"
#include "dem/particle_set.hpp"

namespace tumble::dem {

/// One row of the [dem.particles] CSV file.
struct CsvParticle {
  Vec3 x, v, w;       ///< position [m], velocity [m/s], angular velocity [rad/s]
  double radius = 0;  ///< [m], > 0
  int material = 0;   ///< index into the materials
  int line = 0;       ///< line of the row in the file (1-based)
};

/// The rows of a [dem.particles] CSV file from its text `csv` (make_initial_particles reads the
/// file and calls this). `file` names the file in errors; material names are looked up in
/// `materials`. Throws core::InputError naming the file, line and column.
std::vector<CsvParticle> parse_particle_csv(std::string_view csv, const std::string& file,
                                            const std::vector<MaterialParams>& materials);

/// The initial particles of `dem`; `source` names the case file and the lines of its keys in
/// the errors (config::CaseParams is one).
ParticleSet make_initial_particles(const DemParams& dem, const core::KeySource& source);

/// Upper bound of the JKR detachment distance delta_c over the adhesive material pairs
/// (W_PP > 0) and adhesive walls (W_PW > 0) [m], with the largest radius of the set
/// (R = R_max / 2 for pairs, R_max against walls); 0 without adhesion.
double max_jkr_detachment_distance(const DemParams& dem, const ParticleSet& particles);

}  // namespace tumble::dem
