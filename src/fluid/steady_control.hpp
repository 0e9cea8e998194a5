/// Settings of the steady Navier-Stokes solve (TimeScheme::steady; the method is described in
/// steady_solve.hpp, the case-file keys of [fluid.steady] in docs/case-file.md).
#pragma once

namespace tumble::fluid {

/// The steady solve's settings ([fluid.steady]).
struct SteadyControl {
  double rel_tol = 1e-8;        ///< Picard: ||d|| <= rel_tol max(||d_0||, ||d_data||)
  double abs_tol = 1e-12;       ///< ... or ||d|| <= abs_tol
  int max_iter = 50;            ///< Picard iteration limit
  double linear_rel_tol = 0.3;  ///< each Oseen solve: FGMRES residual reduction
  int linear_max_iter = 200;    ///< FGMRES iterations per Oseen solve
  int restart = 20;             ///< FGMRES restart length (2 restart + 1 work vectors)
  double pseudo_dt = 0.0;       ///< alpha = 1 / pseudo_dt; 0: alpha = 0
  double schur_dt = 0.0;        ///< k_s of the Schur approximation; 0: min_T h_T / |u_T|
  int momentum_cycles = 1;      ///< fixed momentum solver cycles per A^-1; 0: as configured
  int schur_iterations = 1;     ///< fixed pressure solver iterations per S^-1; 0: as configured
};

}  // namespace tumble::fluid
