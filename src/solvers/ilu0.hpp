/// ILU(0): incomplete LU factorisation on the sparsity pattern of A (no fill-in), A ~ L U with
/// L unit lower and U upper triangular, both stored in one array on A's pattern (Saad,
/// Iterative Methods, 2nd ed., 10.3.2, the IKJ variant). Meant for the non-symmetric
/// convection-diffusion (Burgers) operators; for a tridiagonal matrix there is no fill-in, so
/// the factorisation is exact and one step solves the system. One step from zero is
/// c = U^-1 L^-1 d; further steps are defect corrections c += (LU)^-1 (d - A c).
/// With blocks > 1 (row_blocks.hpp) the factorisation is that of the block-diagonal part of A
/// (couplings between blocks dropped: block Jacobi with ILU(0) blocks), factorised and solved
/// block by block in parallel; the defect corrections use the whole A. The blocks depend only
/// on the size, so the result does not depend on the number of threads.
/// Default: fixed-steps mode, one step; set_stop_criteria() makes it a solver.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "solvers/matrix_smoother.hpp"
#include "solvers/row_blocks.hpp"

namespace tumble::solvers {

class Ilu0Solver final : public MatrixSmoother {
 public:
  explicit Ilu0Solver(std::shared_ptr<const linalg::CsrMatrix> a,
                      std::shared_ptr<const linalg::Filter> filter = nullptr, int blocks = 1);
  /// Work arrays sized for the pattern.
  void init_symbolic() override;
  /// Factorises (throws core::Error naming the row of a zero pivot or a missing diagonal).
  void init_numeric() override;
  SolveReport apply(Vector& cor, const Vector& def) override;
  /// One pass over the factors for all m components (fixed-steps mode without monitoring, as
  /// a smoother; other modes use the component-by-component default): apply() per component
  /// to round-off.
  void apply_multi(int m, Vector& cor, Vector& def, SolveReport* reports) override;
  std::string describe(int indent = 0) const override;
  int blocks() const { return blocks_; }  ///< requested (the matrix size may allow fewer)

 private:
  /// Factorises rows [lo, hi) with the couplings inside [lo, hi) only.
  void factorise_block(Index lo, Index hi);
  /// x = (LU)^-1 d (lu_solve_multi<1>).
  void lu_solve(Vector& x, const Vector& d) const;
  /// x_c = (LU)^-1 d_c for M interleaved components (row blocks in parallel).
  template <int M>
  void lu_solve_multi(Vector& x, const Vector& d) const;

  std::vector<double> lu_;     ///< L (strictly lower, unit diagonal implied) and U, A's pattern
  std::vector<double> udinv_;  ///< 1 / u_ii
  std::vector<std::int64_t> mark_;  ///< blocks touch disjoint column ranges of it
  int blocks_;
  RowBlocks row_blocks_;
  Vector r_, t_;  ///< defect corrections (more than one step, or a monitored apply)
  bool factored_ = false;
};

}  // namespace tumble::solvers
