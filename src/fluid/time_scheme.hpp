/// One-step theta schemes of the Navier-Stokes time discretisation (DESIGN.md section 2,
/// seed (P29); Glowinski 2003 / Turek 1999, "Efficient Solvers for Incompressible Flow
/// Problems", 3.1): a macro step of size K is a sequence of sub-steps; sub-step j advances
/// the time by fraction_j K and solves
///   [M + implicit_j K N(u^{j})] u^{j} + fraction_j K B p^{j}
///     = [M - explicit_j K N(u^{j-1})] u^{j-1} + implicit_j K f^{j} + explicit_j K f^{j-1},
///   B^T u^{j} = 0,
/// where N(u) v = nu L v + K(u) v (the pressure is fully implicit in every sub-step).
///   fractional-step theta: theta = 1 - sqrt(2)/2, theta' = 1 - 2 theta,
///     alpha = (1 - 2 theta)/(1 - theta), beta = 1 - alpha; three sub-steps
///     fractions (theta, theta', theta), implicit (alpha theta, beta theta', alpha theta),
///     explicit (beta theta, alpha theta', beta theta): second order, strongly A-stable;
///   Crank-Nicolson: one sub-step (1, 1/2, 1/2): second order, A-stable;
///   backward Euler: one sub-step (1, 1, 0): first order, L-stable;
///   steady: no time discretisation; each step solves the steady equations for the data at
///   its end time (steady_solve.hpp); sub_steps() gives one (1, 1, 0) entry for the report.
#pragma once

#include <vector>

#include "core/enum_names.hpp"

namespace tumble::fluid {

enum class TimeScheme { fractional_step_theta, crank_nicolson, backward_euler, steady };
/// The case-file spellings of [fluid.time] scheme (core/enum_names.hpp).
constexpr auto enum_names(TimeScheme) {
  return core::in_order<TimeScheme>(
      {"fractional_step_theta", "crank_nicolson", "backward_euler", "steady"});
}
/// The case-file spelling of s (core::to_string).
const char* to_string(TimeScheme s);

struct SubStep {
  double fraction = 1.0;         ///< length of the sub-step / K
  double implicit_weight = 1.0;  ///< weight of N(u^{j}) / K
  double explicit_weight = 0.0;  ///< weight of N(u^{j-1}) / K
};

/// The sub-steps of a macro step (fractions sum to 1, implicit + explicit = fraction).
std::vector<SubStep> sub_steps(TimeScheme s);

}  // namespace tumble::fluid
