/// CouplingParams: the validated [coupling] table of a case file (docs/case-file.md, section
/// "Coupling"): the settings of the fictitious boundary coupling of a case with [dem], [mesh]
/// and [fluid] (DESIGN.md section 4; seed sections 4.1-4.2): the hydrodynamic load method
/// (AP1: Lebedev quadrature of the element-mean stress (P22)-(P23); AP2: staircase surface
/// (P24)-(P25)), which velocity blends of (P27)-(P28) are used, the element bin size and the
/// semi-implicit drag of the DEM sub-cycle.
/// Plain data; the option enums are the coupling module's own (coupling/coupling_options.hpp,
/// with their case-file spellings). src/app/coupled_stepper.cpp copies it into
/// coupling::CouplingSettings.
#pragma once

#include "coupling/coupling_options.hpp"

namespace tumble::config {

struct CouplingParams {
  /// AP1 (lebedev) or AP2 (staircase)
  coupling::LoadMethod loads = coupling::LoadMethod::lebedev;
  /// AP2's face traction: the outside element's part of the momentum residual (default), the
  /// face mean of the outside element's stress, or the reaction force of all constrained faces
  /// plus the inside rigid fluid's momentum change (coupling/hydrodynamic_loads.hpp)
  coupling::StaircaseTraction staircase_traction = coupling::StaircaseTraction::residual;
  bool blend_inside = true;   ///< (P27) area-fraction blend on inside faces next to the fluid
  bool blend_outside = true;  ///< constrain the boundary-element faces outside the particle
  /// ...by (P28)'s exp(-Re_p |alpha|) blend or by the interpolation from the fluid beyond
  coupling::OutsideRule outside_rule = coupling::OutsideRule::exp_blend;
  double bin_edge = 0;              ///< element-bin cell edge [m]; 0 = two element sizes per level
  bool semi_implicit_drag = false;  ///< the held fluid force corrected by -k (U - U^n)
};

}  // namespace tumble::config
