/// The steady-state criterion of steady marches (DFG benchmarks, the sphere in a uniform
/// stream, the Poiseuille tube): the relative change of the velocity over one time step,
///   ||u^{n+1} - u^n|| / ||u^{n+1}||,
/// with the Euclidean norm over the three components of every face DoF.
#pragma once

#include <array>

#include "linalg/csr_matrix.hpp"  // linalg::Vector

namespace tumble::fluid {

class VelocityChange {
 public:
  /// Starts from the velocity u^0 (e.g. NavierStokes::velocity() before the first step).
  explicit VelocityChange(const std::array<linalg::Vector, 3>& u0);

  /// ||u - u_prev|| / ||u|| against the velocity of the previous call (or u^0), then
  /// remembers u. 0 if u and u_prev are both zero; +inf if only u is. The components must
  /// keep their sizes.
  double update(const std::array<linalg::Vector, 3>& u);

 private:
  std::array<linalg::Vector, 3> prev_;
};

}  // namespace tumble::fluid
