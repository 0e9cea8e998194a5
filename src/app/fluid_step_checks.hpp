/// Checks of one fluid macro step, shared by the fluid-only and the coupled run: the figures a
/// CSV row and the progress line show (StepFigures from fluid::StepReport), the reason a step
/// diverged (NaN/inf anywhere, a diverged pressure solve, or the kinetic energy growing by more
/// than kBlowUp in one step), the numbers of a step that did not converge, and the relative
/// velocity change ||u - u_prev|| / ||u||.
#pragma once

#include <array>
#include <string>

#include "app/fluid_output_files.hpp"
#include "fluid/navier_stokes.hpp"

namespace tumble::app {

/// Growth of the kinetic energy in one step taken as a blow-up (a smooth start from rest grows
/// like t^4, i.e. by 16 from the first to the second step).
inline constexpr double kBlowUp = 1e6;

/// The figures of a step's report, with the velocity change computed by the caller.
StepFigures figures(const fluid::StepReport& r, double velocity_change);

/// Why the step diverged ("" if it did not).
std::string divergence_reason(const fluid::StepReport& r, double kinetic_energy,
                              double previous_energy);

/// The numbers of a step that did not converge ("" when every part converged).
std::string not_converged(const fluid::StepReport& r, const fluid::FluidSetup& setup);

/// ||u - u_prev|| / ||u|| over the three components (0 for a fluid at rest).
double relative_change(const std::array<fluid::Vector, 3>& u,
                       const std::array<fluid::Vector, 3>& prev);

}  // namespace tumble::app
