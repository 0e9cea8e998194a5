/// Checks of one fluid macro step (fluid_step_checks.hpp).
#include "app/fluid_step_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tumble::app {

StepFigures figures(const fluid::StepReport& r, double velocity_change) {
  StepFigures s;
  s.dt = r.dt;
  s.nonlinear = r.nonlinear_iterations();
  s.momentum = r.momentum_iterations();
  s.pressure = r.pressure_iterations();
  for (const fluid::SubStepReport& sub : r.sub_steps)
    s.pressure_residual = std::max(s.pressure_residual, sub.pressure.final_residual);
  s.divergence = r.max_divergence();
  s.velocity_change = velocity_change;
  s.ok = r.ok();
  return s;
}

/// Why the step diverged ("" if it did not): NaN/inf anywhere, a diverged pressure solve, or
/// the kinetic energy growing by more than kBlowUp in one step.
std::string divergence_reason(const fluid::StepReport& r, double kinetic_energy,
                              double previous_energy) {
  if (!std::isfinite(kinetic_energy)) return "the kinetic energy is not finite";
  if (previous_energy > 0 && kinetic_energy > kBlowUp * previous_energy)
    return fmt::format("the kinetic energy grew from {:.3e} J to {:.3e} J in one step",
                       previous_energy, kinetic_energy);
  for (std::size_t j = 0; j < r.sub_steps.size(); ++j) {
    const fluid::SubStepReport& s = r.sub_steps[j];
    if (!std::isfinite(s.nonlinear_final) || !std::isfinite(s.nonlinear_initial))
      return fmt::format("sub-step {}: the Burgers defect is not finite", j + 1);
    if (s.pressure.status == solvers::SolveStatus::diverged ||
        !std::isfinite(s.pressure.final_residual))
      return fmt::format("sub-step {}: the pressure solve diverged (residual {:.3e} -> {:.3e})",
                         j + 1, s.pressure.initial_residual, s.pressure.final_residual);
    if (!std::isfinite(s.divergence))
      return fmt::format("sub-step {}: the divergence is not finite", j + 1);
  }
  return "";
}

/// The numbers of a step that did not converge.
std::string not_converged(const fluid::StepReport& r, const fluid::FluidSetup& setup) {
  std::string out;
  for (std::size_t j = 0; j < r.sub_steps.size(); ++j) {
    const fluid::SubStepReport& s = r.sub_steps[j];
    std::string what;
    if (!s.nonlinear_converged)
      what += fmt::format(
          "; nonlinear iteration not converged after {} iterations (defect "
          "{:.3e} -> {:.3e}, rel_tol {:g}, abs_tol {:g})",
          s.nonlinear_iterations, s.nonlinear_initial, s.nonlinear_final, setup.nonlinear.rel_tol,
          setup.nonlinear.abs_tol);
    if (!s.momentum_ok)
      what += fmt::format("; a momentum solve did not converge ({} multigrid cycles in all)",
                          s.momentum_iterations);
    if (!s.pressure.ok())
      what += fmt::format("; pressure solve {} after {} iterations (residual {:.3e} -> {:.3e})",
                          solvers::to_string(s.pressure.status), s.pressure.iterations,
                          s.pressure.initial_residual, s.pressure.final_residual);
    if (!what.empty()) out += fmt::format(" sub-step {}{}", j + 1, what);
  }
  return out;
}

/// ||u - u_prev|| / ||u|| over the three components (0 for a fluid at rest).
double relative_change(const std::array<fluid::Vector, 3>& u,
                       const std::array<fluid::Vector, 3>& prev) {
  double d2 = 0, n2 = 0;
  for (int c = 0; c < 3; ++c)
    for (std::size_t f = 0; f < u[c].size(); ++f) {
      const double d = u[c][f] - prev[c][f];
      d2 += d * d;
      n2 += u[c][f] * u[c][f];
    }
  return n2 > 0 ? std::sqrt(d2 / n2) : 0.0;
}

}  // namespace tumble::app
