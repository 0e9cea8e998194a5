/// The linearisation of the Burgers step's convection (burgers_step.hpp, navier_stokes.hpp;
/// docs/fluid.md, "Linearisation"): the option and its case-file spellings
/// ([fluid.nonlinear] method).
#pragma once

#include "core/enum_names.hpp"

namespace tumble::fluid {

/// How the Burgers step treats its nonlinearity K(u~) u~ (docs/fluid.md, "Linearisation").
enum class Linearisation {
  /// Fixed-point defect correction, the matrix re-assembled at every iterate, until the
  /// defect meets rel_tol / abs_tol (Turek 1999, 3.3).
  defect_correction,
  /// One linear solve per sub-step, [M + implicit K N(w)] u~ = rhs, with the convecting
  /// velocity w extrapolated linearly in time from the two latest states (the start of the
  /// macro step and the current one; in the first sub-step the previous macro step's start):
  /// w - u(t_new) = O(K^2), so the scheme keeps second order without a nonlinear loop. The
  /// boundary data and constraints at t_new are imposed on w. rel_tol, abs_tol, max_iter,
  /// min_iter and damping are not used; the momentum solver's tolerance is the only one.
  extrapolated,
};
constexpr auto enum_names(Linearisation) {
  return core::in_order<Linearisation>({"defect_correction", "extrapolated"});
}

}  // namespace tumble::fluid
