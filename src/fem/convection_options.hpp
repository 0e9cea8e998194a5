/// ConvectionOptions: the settings of the convection operator K(u) and of its stabilisation
/// (fem/convection.hpp, whose header comment gives the formulas). Its enums are the options a
/// case file chooses in [fluid.stabilisation] (docs/case-file.md section "Fluid"): defined here
/// once with their case-file spellings (below), read straight into by config/. Standard headers,
/// core/enum_names.hpp and the mesh index type only, so that config can include it.
#pragma once

#include <vector>

#include "core/enum_names.hpp"
#include "mesh/mesh_types.hpp"

namespace tumble::fem {

struct ConvectionOptions {
  enum class Stabilisation { none, streamline_diffusion, upwind };
  /// h_T of the streamline diffusion: chord along the mean velocity, or |T|^(1/3).
  enum class LocalH { ray, volume };
  /// U in delta_T = delta* h_T / U ...: the level's max face velocity, or ||u||_T.
  enum class VelocityScale { domain_max, element };
  /// Form of the Galerkin convection (with or without streamline diffusion; the upwind has
  /// its own): advective K, the skew-symmetric form with the outflow flux, or the
  /// divergence-corrected form (fem/convection.hpp).
  enum class Form { advective, skew_symmetric, divergence_corrected };

  Stabilisation kind = Stabilisation::none;
  double delta_star = 0.0;  ///< SD parameter delta* >= 0 (FEATFLOW's UPSAM); 0 = Galerkin
  double viscosity = 1.0;   ///< nu >= 0: in Re_T (SD) and in the Samarskij weight (upwind)
  /// Samarskij parameter theta of the upwind: >= 1 keeps negative Laplacian couplings
  /// negative for any Peclet number; 0 = central; < 0 = simple upwind.
  double upwind_theta = 1.0;
  LocalH local_h = LocalH::ray;
  VelocityScale velocity_scale = VelocityScale::domain_max;
  Form form = Form::advective;
  /// Boundary part ids (MeshLevel::boundary_parts, the same on every level) whose faces carry
  /// the flux term of the skew-symmetric form: the natural (do-nothing outflow) parts.
  std::vector<mesh::Index> flux_parts;
};

/// The case-file spellings of the [fluid.stabilisation] kind, local_h, velocity_scale and
/// form (core/enum_names.hpp). The case file offers the advective and the skew-symmetric form;
/// the divergence-corrected one has no spelling (fem/convection.hpp, for tests).
constexpr core::EnumNames<ConvectionOptions::Stabilisation> enum_names(
    ConvectionOptions::Stabilisation) {
  return {{"streamline_diffusion", ConvectionOptions::Stabilisation::streamline_diffusion},
          {"upwind", ConvectionOptions::Stabilisation::upwind},
          {"none", ConvectionOptions::Stabilisation::none}};
}
constexpr auto enum_names(ConvectionOptions::LocalH) {
  return core::in_order<ConvectionOptions::LocalH>({"ray", "volume"});
}
constexpr auto enum_names(ConvectionOptions::Form) {
  return core::in_order<ConvectionOptions::Form>({"advective", "skew_symmetric"});
}
constexpr auto enum_names(ConvectionOptions::VelocityScale) {
  return core::in_order<ConvectionOptions::VelocityScale>({"domain_max", "element"});
}
inline const char* to_string(ConvectionOptions::Stabilisation s) {
  return core::to_string(s).data();
}

}  // namespace tumble::fem
