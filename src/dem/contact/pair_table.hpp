/// PairTable: effective contact properties of every pair of materials, precomputed once, and
/// of a particle material against a wall material (seed section 3; DESIGN.md section 3).
///
/// Combination rules for materials i and j:
///   youngs_modulus        E: 1/E = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j (Hertz, (P7))
///   work_of_adhesion      W: the [[dem.adhesion]] entry naming both materials (either order),
///                            0 if there is none; for walls the wall's own W_PW
///   dissipative_factor A, friction_static mu_s, friction_dynamic mu_d,
///   tangential_stiffness c^t, tangential_damping d^t, rolling_stiffness c^phi,
///   rolling_damping d^phi, rolling_critical_torque M_c^r:
///                            arithmetic mean (x_i + x_j)/2, which for i == j is the
///                            material's own value and keeps mu_d <= mu_s.
/// A wall is a material like any other; its pair with a particle uses the same rules.
#pragma once

#include <string>
#include <vector>

#include "dem/contact/contact_types.hpp"
#include "dem/dem_settings.hpp"

namespace tumble::dem::contact {

class PairTable {
 public:
  PairTable() = default;
  /// Throws core::Error for a non-positive effective modulus, an adhesion entry naming an
  /// unknown material, a negative W, or two entries for the same pair with different W.
  PairTable(const std::vector<MaterialParams>& materials,
            const std::vector<AdhesionParams>& adhesion);

  /// Properties of two particle materials (indices into the material list), symmetric.
  const PairProperties& particle_pair(int mat_i, int mat_j) const {
    return table_[static_cast<std::size_t>(mat_i) * count_ + static_cast<std::size_t>(mat_j)];
  }

  /// Properties of a particle material against a wall material with the wall's W_PW.
  PairProperties wall_pair(int mat_particle, int mat_wall, double work_of_adhesion) const {
    PairProperties p = combine(materials_[static_cast<std::size_t>(mat_particle)],
                               materials_[static_cast<std::size_t>(mat_wall)]);
    p.work_of_adhesion = work_of_adhesion;
    return p;
  }

  std::size_t material_count() const { return count_; }
  /// Index of a material by name, -1 if there is none.
  int material_index(const std::string& name) const;

  /// The combination rule above for two materials, W = 0.
  static PairProperties combine(const MaterialParams& a, const MaterialParams& b);

 private:
  std::vector<MaterialParams> materials_;
  std::vector<PairProperties> table_;  ///< count_ x count_, row-major
  std::size_t count_ = 0;
};

}  // namespace tumble::dem::contact
