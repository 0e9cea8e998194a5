/// The shared part of the preconditioned Krylov methods (krylov_solver.hpp).
#include "solvers/krylov_solver.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "linalg/vector_ops.hpp"

namespace tumble::solvers {

KrylovSolver::KrylovSolver(std::shared_ptr<const linalg::CsrMatrix> a,
                           std::shared_ptr<const linalg::Filter> filter,
                           std::shared_ptr<Solver> preconditioner)
    : a_(std::move(a)), filter_(std::move(filter)), precond_(std::move(preconditioner)) {
  if (!a_ || a_->rows() != a_->cols()) throw core::Error("Krylov solver: needs a square matrix");
  set_stop_criteria(StopCriteria{});
}

void KrylovSolver::init_symbolic() {
  work_size_ = static_cast<std::size_t>(a_->rows());
  resize_work(work_size_);
  if (precond_) precond_->init_symbolic();
}

void KrylovSolver::init_numeric() {
  if (work_size_ != static_cast<std::size_t>(a_->rows())) init_symbolic();
  if (precond_) precond_->init_numeric();
}

void KrylovSolver::begin_apply(Vector& cor, const Vector& def, Vector& r) {
  const auto n = static_cast<std::size_t>(a_->rows());
  if (def.size() != n) throw core::Error(std::string(method()) + " apply: wrong size");
  if (work_size_ != n) init_symbolic();
  cor.assign(n, 0.0);
  linalg::copy(def, r);
  filter_def(r);
}

void KrylovSolver::precondition(Vector& out, const Vector& in) {
  if (precond_)
    precond_->apply(out, in);
  else
    linalg::copy(in, out);
  filter_cor(out);
}

void KrylovSolver::product(const Vector& x, Vector& y) const {
  a_->apply(x, y);
  filter_def(y);
}

std::string KrylovSolver::describe(int indent) const {
  std::string s = fmt::format("{:{}}{} {}\n", "", indent, method(), describe_iteration());
  if (precond_) s += precond_->describe(indent + 2);
  return s;
}

}  // namespace tumble::solvers
