/// The option enums of the fictitious boundary coupling that a case file chooses
/// ([coupling] loads, staircase_traction, outside_rule; docs/case-file.md section "Coupling"):
/// defined here once with their case-file spellings (core/enum_names.hpp), read straight into
/// by config/. Standard headers and core only, so that config can include it.
#pragma once

#include <cstdint>

#include "core/enum_names.hpp"

namespace tumble::coupling {

/// Hydrodynamic load method: AP1 (Lebedev quadrature of the element-mean stress
/// (P22)-(P23)) or AP2 (staircase surface of element faces (P24)-(P25));
/// coupling/hydrodynamic_loads.hpp.
enum class LoadMethod { lebedev, staircase };  ///< AP1, AP2
constexpr auto enum_names(LoadMethod) {
  return core::in_order<LoadMethod>({"lebedev", "staircase"});
}

/// Traction of AP2's staircase faces (coupling/hydrodynamic_loads.hpp): the face mean of the
/// outside element's stress, the outside element's part of the momentum residual, or that
/// plus the flagged elements' parts and the inside rigid fluid's momentum change (the
/// reaction force).
enum class StaircaseTraction { face_mean, residual, reaction };
constexpr auto enum_names(StaircaseTraction) {
  return core::in_order<StaircaseTraction>({"face_mean", "residual", "reaction"});
}

/// The rule of the faces outside a particle (of its boundary elements;
/// coupling/velocity_constraints.hpp).
enum class OutsideRule : std::uint8_t {
  exp_blend,           ///< (P28), the seed's
  line_interpolation,  ///< reconstruction from the fluid face beyond
};
constexpr auto enum_names(OutsideRule) {
  return core::in_order<OutsideRule>({"exp_blend", "line_interpolation"});
}

}  // namespace tumble::coupling
