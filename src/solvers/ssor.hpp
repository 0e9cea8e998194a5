/// SSOR / SOR / Gauss-Seidel smoother and solver. One step of the symmetric variant is a
/// forward sweep x_i += omega (d_i - sum_j a_ij x_j) / a_ii over i = 0..n-1 followed by the same
/// sweep over i = n-1..0 (Saad, Iterative Methods, 2nd ed., 4.1); with omega = 1 it is the
/// symmetric Gauss-Seidel method, and one step from zero is a symmetric preconditioner for a
/// symmetric matrix. The forward (SOR; omega = 1: Gauss-Seidel) and backward variants do one
/// sweep per step; forward pre- and backward post-smoothing make a symmetric multigrid cycle.
/// With blocks = 1 the sweeps are sequential (natural ordering). With blocks > 1 the rows are
/// split into contiguous blocks (row_blocks.hpp) swept in parallel: inside a block the
/// Gauss-Seidel sweep as above, couplings to other blocks with the values from before the
/// sweep (hybrid Gauss-Seidel; from zero the symmetric step is M^-1 = (D + U_B)^-1 (D - O)
/// (D + L_B)^-1 with L_B, U_B the in-block triangles and O the off-block part, symmetric for
/// a symmetric A). The blocks depend only on the size, so the result does not depend on the
/// number of threads either way.
/// Default: fixed-steps mode, one step; set_stop_criteria() makes it a solver.
#pragma once

#include <memory>
#include <string>

#include "core/enum_names.hpp"
#include "solvers/matrix_smoother.hpp"
#include "solvers/row_blocks.hpp"

namespace tumble::solvers {

enum class SsorVariant { symmetric, forward, backward };
/// The case-file spellings of `variant` (core/enum_names.hpp).
constexpr auto enum_names(SsorVariant) {
  return core::in_order<SsorVariant>({"symmetric", "forward", "backward"});
}
inline const char* to_string(SsorVariant v) { return core::to_string(v).data(); }

class SsorSolver final : public MatrixSmoother {
 public:
  SsorSolver(std::shared_ptr<const linalg::CsrMatrix> a,
             std::shared_ptr<const linalg::Filter> filter = nullptr, double omega = 1.0,
             SsorVariant variant = SsorVariant::symmetric, int blocks = 1);
  /// omega / a_ii (throws core::Error naming a row with a zero or missing diagonal).
  void init_numeric() override;
  SolveReport apply(Vector& cor, const Vector& def) override;
  std::string describe(int indent = 0) const override;
  double omega() const { return omega_; }
  SsorVariant variant() const { return variant_; }
  int blocks() const { return blocks_; }  ///< requested (the matrix size may allow fewer)

 private:
  /// One step on x (zero_start: x is taken as 0 and the first sweep only reads the
  /// triangle already computed), over row_blocks_.count() blocks in parallel when > 1.
  void step(Vector& x, const Vector& d, bool zero_start);

  double omega_;
  SsorVariant variant_;
  int blocks_;
  RowBlocks row_blocks_;
  Vector omega_dinv_;
  Vector x_old_;  ///< blocked sweeps: the iterate before the sweep
  Vector r_;
};

}  // namespace tumble::solvers
