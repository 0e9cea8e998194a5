/// KrylovSolver: what the preconditioned Krylov methods (CgSolver, BicgstabSolver) share: the
/// square matrix, the optional filter and preconditioner, the work vectors sized to the
/// matrix, the filtered product and preconditioner application, and the start of an apply
/// (the correction zeroed, the defect copied and defect-filtered). No equations of its own.
#pragma once

#include <memory>
#include <string>

#include "solvers/iterative_solver.hpp"

namespace tumble::solvers {

class KrylovSolver : public IterativeSolver {
 public:
  /// preconditioner: any Solver (null: none). Throws core::Error unless `a` is a square
  /// matrix. Criteria mode by default (StopCriteria{}). The methods inherit this constructor.
  explicit KrylovSolver(std::shared_ptr<const linalg::CsrMatrix> a,
                        std::shared_ptr<const linalg::Filter> filter = nullptr,
                        std::shared_ptr<Solver> preconditioner = nullptr);
  void init_symbolic() override;
  void init_numeric() override;
  /// "<method> <iteration>" and the preconditioner's description below it.
  std::string describe(int indent = 0) const final;

 protected:
  /// The method's name in describe() and in errors ("cg").
  virtual const char* method() const = 0;
  /// Sizes the method's own work vectors to n entries.
  virtual void resize_work(std::size_t n) = 0;

  /// Checks def's size and sizes the work vectors if needed; cor = 0, r = def, defect-filtered.
  void begin_apply(Vector& cor, const Vector& def, Vector& r);
  /// out = M^-1 in (out = in without a preconditioner), correction-filtered.
  void precondition(Vector& out, const Vector& in);
  /// y = A x, defect-filtered.
  void product(const Vector& x, Vector& y) const;
  void filter_def(Vector& v) const {
    if (filter_) filter_->filter_def(v);
  }
  void filter_cor(Vector& v) const {
    if (filter_) filter_->filter_cor(v);
  }

 private:
  std::shared_ptr<const linalg::CsrMatrix> a_;
  std::shared_ptr<const linalg::Filter> filter_;
  std::shared_ptr<Solver> precond_;
  std::size_t work_size_ = 0;  ///< size of the work vectors (0: not sized yet)
};

}  // namespace tumble::solvers
